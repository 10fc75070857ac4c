# A quick version of the paper's study (coarse mesh: 320 panels, 12 conduction nodes; the paper's GA
# budget): a few seconds of evaluations on a quiet 2-core machine.
# Same physics as paper.yaml; see that file for the meaning of each value.
name: quick
description: Coarse-mesh version of the paper's study (same search and budget) for trying things out.
seed: 1
atmosphere: {use: ussa1976}
vehicle:
  shape: {use: coons-rvw, crew_layout: "2+2", n_stream: 16, n_girth: 10}   # 320 panels
aero: {use: buildup, blend_mach_low: 2.0, blend_mach_high: 5.0}
trajectory:
  use: planar-3dof
  entry_altitude_m: 120000.0
  entry_velocity_m_s: 7830.0
  rtol: 1.0e-6
heating:
  stagnation: {use: tauber-stagnation}
  windward: {use: tauber-flat-plate, constant: 2.42e-5}   # the paper's constant (eq. 7)
  leeward: {use: laminar-boundary-layer}
  time_step_s: 10.0
  end: mach_2
  windward_envelope_deg: 10.0
tps:
  material: {use: li900}
  layout: {use: five-parameter}
  thermal: {use: implicit-1d, n_nodes: 12}
mass: {use: statistical, parachute_reference_mass_kg: 2900.0}
constraints:
  dynamic_pressure: {limit: 14000.0}
  normal_load_factor: {limit: 2.5}
  touchdown_velocity: {limit: 10.0}
  tps_outer_temperature: {limit: 1760.0, aggregate: max}   # peak ratio, as paper.yaml
  tps_inner_temperature: {limit: 422.0, aggregate: max}
objective: mass
optimiser:                    # Table 2 GA + compass, 4,100 evaluations (paper.yaml's until 2026-12-23) on
  use: paper-ga               #   the coarse mesh: smaller budgets do not reach the feasible sliver (264,
  generations: 80             #   624, 1,488 and 2,008 evaluations all ended infeasible; see the README)
  pop_size: 50
  offspring: 50
  initial_population: 100
  refine_evaluations: 1500    # not paper.yaml's newer search (2,000 evaluations with epsilon levels): on
  refine_step: 1.0            #   this coarse mesh that ended infeasible on seed 2 (0.02 K over the wall
                              #   limit) and heavier on seeds 3-4 (README); this one is feasible in 5 of 5
  refine_model_radii: [0.5, 1, 2, 4, 8]   # paper.yaml's model search step in the compass (README):
                              #   seeds 1-5 median 3,441.8 kg with it, 3,590.2 kg without
  constraint_handling: deb
  m_teo_kg: 100000.0
parallel: {backend: process}  # workers default to all cores
output: runs/{name}
