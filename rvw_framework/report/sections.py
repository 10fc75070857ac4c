"""Report sections about one evaluated design (shared by the run report and the design report).

Each function adds one section to an :class:`~rvw_framework.report.html.HtmlReport` and says in a
note what it could not draw (a stage the study does not run, a failed evaluation), so a report is
never silently incomplete.
"""
from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from rvw_framework.model import Evaluation
from rvw_framework.report import figures
from rvw_framework.report.html import HtmlReport, Markup


def constraint_limits(study: Any, evaluation: Evaluation | None = None) -> dict[str, float]:
    """Limit per constrained *quantity* (``dynamic_pressure``, ``tps_outer_temperature`` ...).

    From the study's constraint specs (name -> quantity); without a study, from the evaluation's
    constraints whose name is the quantity.
    """
    out: dict[str, float] = {}
    for c in getattr(study, "constraints", None) or []:
        if not isinstance(c.limit, str):  # 'material': one limit per panel, none to mark on a scale
            out.setdefault(c.quantity, float(c.limit))
    if evaluation is not None:
        for name, c in evaluation.constraints.items():
            if not (c.unit == "-" and name.startswith("tps_")):  # a ratio to per-panel material limits
                out.setdefault(name, float(c.limit))
    return out


def _space_rows(study: Any, design: Mapping[str, float]) -> tuple[list[str], np.ndarray, np.ndarray, np.ndarray, list[str]]:
    """names, values, lower, upper, units of the free variables (all given ones without a study)."""
    space = getattr(study, "design_space", None)
    if space is not None and space.free:
        free = [v for v in space.free if v.name in design]
        return ([v.name for v in free], np.array([design[v.name] for v in free], float),
                np.array([v.lower for v in free], float), np.array([v.upper for v in free], float),
                [v.unit for v in free])
    names = list(design)
    x = np.array([design[n] for n in names], float)
    return names, x, np.full(len(x), np.nan), np.full(len(x), np.nan), [""] * len(x)


def summary_cards(rep: HtmlReport, ev: Evaluation) -> None:
    items: list[tuple[str, Any]] = [
        ("mass (kg)", float(ev.mass_kg)),
        ("feasible", bool(ev.feasible)),
        ("status", ev.status),
    ]
    if ev.vehicle is not None:
        items += [("length (m)", ev.vehicle.length_m), ("span (m)", ev.vehicle.span_m),
                  ("panels", ev.vehicle.mesh.n_panels)]
    if ev.flight is not None and ev.flight.time_s.size:
        items += [("max q_inf (kPa)", float(np.nanmax(ev.flight.dynamic_pressure_Pa)) / 1e3),
                  ("max n_z (-)", float(np.nanmax(ev.flight.normal_load_factor))),
                  ("flight time (s)", float(ev.flight.time_s[-1]))]
    if ev.thermal is not None:
        items += [("max wall T (K)", float(ev.thermal.max_wall_temperature_K.max())),
                  ("max inner T (K)", float(ev.thermal.max_inner_temperature_K.max()))]
    rep.cards(items)


def design_section(rep: HtmlReport, study: Any, ev: Evaluation, key: str, label: str) -> None:
    """Variables against their bounds (Table 4 style, table and figure) and the mass breakdown."""
    rep.section(f"{key}-design", f"{label}: design variables and mass",
                "Free design variables against their bounds, and the mass breakdown of the subsystems.")
    summary_cards(rep, ev)
    names, x, lo, hi, units = _space_rows(study, ev.design)
    pos = (x - lo) / np.where(hi > lo, hi - lo, 1.0)
    rep.table(["variable", "value", "unit", "lower", "upper", "position in bounds (%)"],
              [[n, float(v), u, float(a), float(b), float(100 * p)] for n, v, u, a, b, p in zip(names, x, units, lo, hi, pos)])
    if names and np.isfinite(lo).all():
        rep.figure(figures.variables_vs_bounds(names, x, lo, hi, units,
                                               title=f"{label}: design variables within their bounds (paper Table 4)"),
                   f"{key}_variables", "Position of each variable between its lower (0) and upper (1) bound; "
                   "orange points lie within 2 % of a bound.")
    if ev.mass is not None and ev.mass.items:
        rep.figure(figures.mass_breakdown(ev.mass, title=f"{label}: mass breakdown"), f"{key}_mass_breakdown")
        total = ev.mass.total_kg
        rep.table(["item", "mass (kg)", "share (%)"],
                  [[k, float(v), float(100 * v / total) if total else float("nan")] for k, v in ev.mass.items.items()]
                  + [[Markup("<b>total</b>"), total, 100.0]])
    else:
        rep.note("No mass breakdown: the mass stage did not run for this design.")


def shape_section(rep: HtmlReport, ev: Evaluation, key: str, label: str) -> None:
    if ev.vehicle is None:
        rep.note(f"{label}: no vehicle geometry (the study has no shape model, or the shape failed: {ev.status}).")
        return
    v = ev.vehicle
    rep.figure(figures.shape_views(v, f"{label}: three views and isometric"), f"{key}_shape",
               f"length {v.length_m:.3g} m, span {v.span_m:.3g} m, planform area {v.reference_area_m2:.3g} m², "
               f"volume {v.volume_m3:.3g} m³, nose radius {v.nose_radius_m:.3g} m, {v.mesh.n_panels} panels.")


def flight_section(rep: HtmlReport, study: Any, ev: Evaluation, key: str, label: str) -> None:
    """Altitude-velocity map with the q_inf and n_z boundaries; time histories with events."""
    rep.section(f"{key}-flight", f"{label}: flight",
                "Trajectory in the velocity-altitude plane with the dynamic-pressure and load-factor "
                "boundaries of the study (shaded beyond), and the time histories with the flight events.")
    fl = ev.flight
    if fl is None or fl.time_s.size == 0:
        rep.note(f"No flight to show ({ev.status}).")
        return
    lim = constraint_limits(study, ev)
    q_lim, n_lim = lim.get("dynamic_pressure"), lim.get("normal_load_factor")
    atm = getattr(study, "atmosphere", None)
    try:
        fig = figures.altitude_velocity_map(fl, atm, ev.aero, q_lim, n_lim, title=f"{label}: altitude-velocity map")
    except Exception as exc:  # the atmosphere of a study must not stop the report
        rep.note(f"atmosphere could not be evaluated ({exc}); boundaries drawn from the flight's own states")
        fig = figures.altitude_velocity_map(fl, None, ev.aero, q_lim, n_lim, title=f"{label}: altitude-velocity map")
    rep.figure(fig, f"{key}_altitude_velocity",
               "q_inf = rho(h) V²/2 from the study's atmosphere; n_z = q_inf S C_N(Mach)/(m g0) with "
               "C_N = C_L cos(alpha) + C_D sin(alpha) of the flown aero table.")
    rep.figure(figures.flight_histories(fl, q_lim, n_lim, title=f"{label}: flight time histories"),
               f"{key}_flight_histories", "Dotted vertical lines: flight events (parachute deployments, Mach 2, touchdown).")
    if fl.status != "ok":
        rep.note(f"flight status: {fl.status}")
    if fl.events:
        rep.table(["event", "time (s)", "altitude (km)", "velocity (m/s)", "Mach (-)"],
                  [[e.name, e.time_s, e.altitude_m / 1e3, e.velocity_m_s, e.mach] for e in fl.events])


def surface_section(rep: HtmlReport, study: Any, ev: Evaluation, key: str, label: str) -> None:
    """TPS thickness, maximum wall and inner-face temperature on the vehicle, limits marked."""
    rep.section(f"{key}-surface", f"{label}: TPS and temperatures on the surface",
                "Per-panel TPS thickness and the maximum outer-face (wall) and inner-face temperatures over "
                "the flight, in windward, leeward and side views (paper Figs. 9-10).")
    if ev.vehicle is None:
        rep.note("No surface maps: no vehicle geometry.")
        return
    lim = constraint_limits(study, ev)
    P = ev.vehicle.mesh.n_panels
    if ev.thickness_m is not None and np.size(ev.thickness_m) == P:
        rep.figure(figures.surface_map(ev.vehicle, 1e3 * np.asarray(ev.thickness_m), "TPS thickness", "mm",
                                       f"{label}: TPS thickness", cmap="viridis"), f"{key}_tps_thickness")
    else:
        rep.note("No TPS thickness (the study has no TPS layout, or it did not run).")
    layout = getattr(ev, "tps_layout", None)
    if layout is not None and layout.zoned and np.size(layout.zone) == P:
        _zones_part(rep, ev, layout, key, label)
    if ev.thermal is None:
        rep.note(f"No temperature maps: the thermal stage did not run ({ev.status}).")
        return
    for attr, q, name in (("max_wall_temperature_K", "tps_outer_temperature", "maximum wall temperature"),
                          ("max_inner_temperature_K", "tps_inner_temperature", "maximum inner-face temperature")):
        vals = np.asarray(getattr(ev.thermal, attr))
        if vals.size != P:
            rep.note(f"{name}: {vals.size} values for {P} panels; not drawn")
            continue
        limit, ll = lim.get(q), "limit"
        if limit is None and q == "tps_outer_temperature" and getattr(study, "material", None) is not None:
            limit, ll = float(study.material.max_temperature_K), "material max"
        rep.figure(figures.surface_map(ev.vehicle, vals, name, "K", f"{label}: {name}", limit=limit, limit_label=ll),
                   f"{key}_{attr}")


def _zones_part(rep: HtmlReport, ev: Evaluation, layout: Any, key: str, label: str) -> None:
    """The zone map and, per zone, its material, mass and outer-face margin against the material's
    limit (1 - max T / T_lim over the zone's panels) and inner-face peak."""
    rep.figure(figures.surface_map(ev.vehicle, layout.zone.astype(float), "TPS zone", "index",
                                   f"{label}: TPS zones ({', '.join(f'{i} {z}' for i, z in enumerate(layout.zone_names))})",
                                   cmap="tab10"), f"{key}_tps_zones")
    names = [type(m).__name__ for m in layout.materials]
    wall = inner = None
    if ev.thermal is not None:
        wall, inner = np.asarray(ev.thermal.max_wall_temperature_K), np.asarray(ev.thermal.max_inner_temperature_K)
    limit = layout.max_temperature_K
    rows = []
    for i, z in enumerate(layout.zone_names):
        sel = layout.zone == i
        surf = ", ".join(sorted({names[j] for j in np.unique(layout.surface_material[sel])}))
        cond = ", ".join(sorted({names[j] for j in np.unique(layout.conduction_material[sel])}))
        peak = "-" if wall is None else float(wall[sel].max())
        margin = "-" if wall is None else float(100 * (1 - np.max(wall[sel] / limit[sel])))
        rows.append([z, int(sel.sum()), surf, cond, float(layout.zone_mass_kg[z]), float(limit[sel].min()), peak,
                     margin, "-" if inner is None else float(inner[sel].max())])
    rep.table(["zone", "panels", "surface", "conducted", "mass (kg)", "limit (K)", "peak wall (K)",
               "wall margin (%)", "peak inner (K)"], rows)


def constraints_section(rep: HtmlReport, ev: Evaluation, key: str, label: str, study: Any = None) -> None:
    from rvw_framework.evaluation.diagnosis import diagnose

    rep.section(f"{key}-constraints", f"{label}: constraints and feasibility",
                "Each constraint's value, limit and margin (>= 0: satisfied; 1 - value/limit, for temperatures "
                "that of the hottest panel). Temperature constraints are given as the peak over panels and the "
                "number of panels over the limit; the paper's eq. (10) value is the sum of the excesses over panels.")
    if not ev.constraints:
        rep.note("The study has no constraints, or they could not be evaluated.")
        return
    rep.figure(figures.constraint_margins(ev.constraints, title=f"{label}: constraint margins"), f"{key}_constraints")
    specs = getattr(study, "constraints", None) or []
    dg = diagnose(ev, specs, getattr(study, "design_space", None)) if specs else None
    if dg is None:
        rep.table(["constraint", "value", "limit", "unit", "margin (%)", "satisfied"],
                  [[n, c.value, c.limit, c.unit, 100 * c.margin, c.satisfied] for n, c in ev.constraints.items()])
        return
    rows = []
    for c in dg.constraints:
        margin = c.margin if c.peak is None else -c.excess_fraction
        rows.append([c.name, c.value, "sum of excesses" if c.aggregate == "sum" else ("peak" if c.aggregate else "value"),
                     c.limit, c.unit, 100 * margin, "-" if c.peak is None else c.peak,
                     "-" if c.count_over is None else f"{c.count_over} of {c.count}", c.satisfied])
    rep.table(["constraint", "value", "value is", "limit", "unit", "margin (%)", "peak", "panels over", "satisfied"], rows)
    rep.paragraph(dg.verdict())
    if dg.active_bounds:
        rep.paragraph("Design bounds active: " + ", ".join(b.describe() for b in dg.active_bounds) + ".")


def comparison_section(rep: HtmlReport, study: Any, ev: Evaluation, refs: Sequence[Evaluation], label: str,
                       ref_labels: Sequence[str], key: str = "reference") -> None:
    """A design beside one or more reference designs, variable by variable, with their masses (and
    this design's mass against each, in per cent) and constraint values."""
    from rvw_framework.evaluation.diagnosis import diagnose, percent_against

    rep.section(f"{key}-comparison", f"{label} beside {', '.join(ref_labels)}",
                f"All designs evaluated under this study's model; temperatures are peaks over panels.")
    space = study.design_space
    designs = [ev, *refs]
    rows = [[v.name, v.unit, *[float(d.design.get(v.name, v.default)) for d in designs]] for v in space.variables]
    rows.append(["mass", "kg", *[d.mass_kg for d in designs]])
    rows.append([f"{label}'s mass against it", "%", "-",
                 *[f"{percent_against(ev.mass_kg, r.mass_kg):+.2f}" for r in refs]])
    found = [diagnose(d, study.constraints) for d in designs]
    shown = (lambda c: "-" if c is None else
             f"{(c.peak if c.peak is not None else c.value):.6g} ({'met' if c.satisfied else 'violated'})")
    for ca in found[0].constraints:
        cells = [shown(next((x for x in dg.constraints if x.name == ca.name), None)) for dg in found]
        rows.append([ca.name + (" (peak)" if ca.peak is not None else ""), ca.unit, *cells])
    rep.table(["", "unit", label, *ref_labels], rows)
    rep.paragraph(" ".join(f"{n}: {dg.verdict()}" for n, dg in zip([label, *ref_labels], found)))


def evaluation_sections(rep: HtmlReport, study: Any, ev: Evaluation, key: str = "design", label: str = "Design") -> None:
    """Every section about one design, in the report's order."""
    design_section(rep, study, ev, key, label)
    shape_section(rep, ev, key, label)
    flight_section(rep, study, ev, key, label)
    surface_section(rep, study, ev, key, label)
    constraints_section(rep, ev, key, label, study)
