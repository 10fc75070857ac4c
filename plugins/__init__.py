"""Built-in plugins of rvw, installed as the import package ``rvw_plugins``.

The package lists its own plugins (the way llm and datasette list their default plugins), so a new
built-in module is found as soon as it is named here, without reinstalling. Third-party plugins use
the entry-point group ``rvw``. Names are those ``RVW_DISABLE_PLUGINS`` accepts.
"""

#: plugin name -> module holding its ``@hookimpl`` functions
BUILTIN_PLUGINS: dict[str, str] = {
    "atmosphere.ussa1976": "rvw_plugins.atmosphere.ussa1976",
    "atmosphere.exponential": "rvw_plugins.atmosphere.exponential",
    "shape.coons_rvw": "rvw_plugins.shape.coons_rvw",
    "shape.primitives": "rvw_plugins.shape.primitives",
    "shape.stl_mesh": "rvw_plugins.shape.stl_mesh",
    "aero.tabulated": "rvw_plugins.aero.tabulated",
    "aero.newtonian": "rvw_plugins.aero.newtonian",
    "aero.low_speed": "rvw_plugins.aero.low_speed",
    "aero.buildup": "rvw_plugins.aero.buildup",
    "trajectory.planar_3dof": "rvw_plugins.trajectory.planar_3dof",
    "trajectory.entry_3dof": "rvw_plugins.trajectory.entry_3dof",
    "heating.tauber": "rvw_plugins.heating.tauber",
    "heating.sutton_graves": "rvw_plugins.heating.sutton_graves",
    "heating.fay_riddell": "rvw_plugins.heating.fay_riddell",
    "heating.detra_kemp_riddell": "rvw_plugins.heating.detra_kemp_riddell",
    "heating.laminar_boundary_layer": "rvw_plugins.heating.laminar_boundary_layer",
    "tps.materials": "rvw_plugins.tps.materials",
    "tps.reusable_materials": "rvw_plugins.tps.reusable_materials",
    "tps.zoned": "rvw_plugins.tps.zoned",
    "tps.five_parameter": "rvw_plugins.tps.five_parameter",
    "tps.implicit_1d": "rvw_plugins.tps.implicit_1d",
    "mass.fixed": "rvw_plugins.mass.fixed",
    "mass.statistical": "rvw_plugins.mass.statistical",
    "optimisers.paper_ga": "rvw_plugins.optimisers.paper_ga",
    "optimisers.pymoo_algorithms": "rvw_plugins.optimisers.pymoo_algorithms",
    "optimisers.refinement": "rvw_plugins.optimisers.refinement",
    "optimisers.design_list": "rvw_plugins.optimisers.design_list",
    "optimisers.pymoo_constrained": "rvw_plugins.optimisers.pymoo_constrained",
    "quantities.flight": "rvw_plugins.quantities.flight",
    "quantities.thermal": "rvw_plugins.quantities.thermal",
    "quantities.mass": "rvw_plugins.quantities.mass",
    "quantities.footprint": "rvw_plugins.quantities.footprint",
    "quantities.reliability": "rvw_plugins.quantities.reliability",
}
