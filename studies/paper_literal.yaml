# The paper's study with the paper-literal constraint handling: eq. (10)'s element sums for the two
# temperature constraints and eq. (11)'s multiplicative penalty. Everything else is studies/paper.yaml.
# Kept so the difference is visible: this search runs to the sharpest nose (one very hot panel is
# "less violating" than many warm ones under the sum) and ends with no feasible design (issue 14).
# Units at this edge: metres, degrees (names ending in _deg), SI otherwise.
# Every modelling choice the paper leaves open is a commented value here.
name: paper-literal
description: >
  Minimum-mass winged re-entry vehicle for four crew: Coons-patch shape, modified Newtonian
  aerodynamics with a low-speed model, 3-DOF glide from 120 km / 7830 m/s with Soyuz-scaled drag
  parachutes, Tauber heating, LI-900 TPS with 1-D conduction, the paper's GA (Table 2).
seed: 1

atmosphere: {use: ussa1976}

vehicle:
  shape:
    use: coons-rvw
    crew_layout: "2+2"        # the paper: "the crew layout is the 2+2 type, for the most"
    n_stream: 40              # panels streamwise; 40 x 24 per half -> 1920 panels (mirrored model)
    n_girth: 24
    validate: true            # watertight / orientation / cabin checks on every build

aero:
  use: buildup                # paper: "CL, CD by the mean of panel method"; the low-speed glide needs more
  blend_mach_low: 2.0         # low-speed model below, modified Newtonian above blend_mach_high
  blend_mach_high: 5.0        #   (cosine blend between; not in the paper)
  cp_mach: 20.0               # Mach of the panel-pressure snapshot used to split windward/leeward

trajectory:
  use: planar-3dof
  entry_altitude_m: 120000.0  # eq. (2)
  entry_velocity_m_s: 7830.0  # eq. (2)
  earth_radius_m: 6371000.0   # spherical, non-rotating Earth
  alpha_low_deg: 15.0         # not in the paper: subsonic angle of attack after the ramp
  mach_ramp_high: 6.0         # the design alpha is flown above this Mach ...
  mach_ramp_low: 1.5          # ... and ramps linearly to alpha_low_deg by this Mach
  parachutes:                 # the Soyuz sequence (paper: deploy at Mach 0.8 and 0.25, CD 0.8)
    - {name: drogue, deploy_mach: 0.8, cd: 0.8, area_m2: 14.0, fill_time_s: 2.0}    # 14 m^2: ru.wiki; CD 0.8 gives the reported ~90 m/s
    - {name: main, deploy_mach: 0.25, cd: 0.8, area_m2: 1000.0, fill_time_s: 4.0,   # 1000 m^2 main canopy (Rostec)
       reefed_fraction: 0.1, reefed_time_s: 4.0}                                  # reefed ~4 s, then disreefed
  alpha_bounds_deg: [35.0, 42.0]       # Table 3
  gamma0_bounds_deg: [-3.0, -0.5]      # the paper: negative, "assumed as a parameter"

heating:
  stagnation: {use: tauber-stagnation}               # eq. (5)-(6), C = 1.83e-4 rn^-1/2 (1 - cp Tw / (V^2/2))
  windward: {use: tauber-flat-plate, constant: 2.42e-5}   # eq. (7) as printed in the paper
                                                          #   (Tauber's TP-2914 gives 2.53e-5, the plugin default)
  leeward: {use: laminar-boundary-layer}             # eq. (8), Eckert reference temperature
  time_step_s: 10.0           # heating and conduction time grid. Converged: peak wall and inner-face
                              #   temperatures within 0.1 % of a 2.5 s grid with 40 nodes (see
                              #   tests/integration/evaluation/test_time_grid_convergence.py)
  end: mach_2                 # paper: "the thermal problem time integration is extended until Mach <= 2"
  stagnation_angle_deg: 75.0  # panels whose surface is within 15 deg of normal to the flow near the nose: stagnation
  nose_treatment: cap         # x^-1/2 singularity: flat-plate flux capped by the stagnation value
  windward_envelope_deg: 10.0 # not in the paper: windward panels within 10 deg of grazing get
                              #   max(flat plate, boundary layer), so no windward band is colder than the
                              #   leeward surface next to it (0 = the paper's literal split)

tps:
  material: {use: li900}      # Table 1, with the k exponent misprint fixed (0.0476 W/mK)
  layout: {use: five-parameter}   # Fig. 9: bilinear along the keel, linear windward -> leeward per rib
  thermal: {use: implicit-1d, n_nodes: 20, substeps: 1, boundary: prescribed}   # eq. (3): outer face at T_re,
                              #   inner adiabatic; Crank-Nicolson, N = 20 nodes, dt = 10 s (converged, tested)
  initial_temperature_K: 285.0    # eq. (3)

mass:
  use: statistical            # HASA subsystem MERs + stated assumptions (ECLSS, crew, parachutes)
  parachute_reference_mass_kg: 2900.0  # Soyuz descent module (physics.md 4): canopy areas (weighed here,
                                       #   flown by the trajectory) scale with m / this
  max_dynamic_pressure_Pa: 14000.0     # design q for the structure MERs = the constraint limit

design:                       # Table 3 ranges are the shape plugin's bounds; narrow or fix here
  alpha_deg: {lower: 35.0, upper: 42.0}

constraints:                  # eq. (10); limits from section 5
  dynamic_pressure: {limit: 14000.0}       # Pa
  normal_load_factor: {limit: 2.5}
  touchdown_velocity: {limit: 10.0}        # m/s
  tps_outer_temperature: {limit: 1760.0}   # K, LI-900 limit (Table 1); eq. (10) element sum of excesses
  tps_inner_temperature: {limit: 422.0}    # K, crew livability / structure; eq. (10) sum
  # aggregate: max (peak ratio max T / limit) instead of eq. (10)'s element sum of excesses: the same
  # feasible set (every panel within the limit), but it cannot prefer one very hot panel (a sharp
  # nose) to many slightly hot ones while the search is still infeasible. The paper-literal sum and
  # penalty are studies/paper_literal.yaml.

objective: mass

optimiser:                    # Table 2
  use: paper-ga
  generations: 80
  pop_size: 50                # individuals per standard population
  offspring: 50               # new individuals at each generation
  initial_population: 100     # "extended" starting population: sample 100, keep the best 50
  constraint_handling: penalty   # eq. (11), the paper's
  m_teo_kg: 100000.0          # eq. (11) m_TEO, above any design's mass

parallel: {backend: process}  # workers default to all cores
output: runs/{name}
# shown beside the optimum in `rvw run`'s summary and the run report, with this run's mass against
# each: the best-known optimum of this study (how far the run fell short of it) and the paper's
# Table 4 design (infeasible under the printed equations; README)
reference_design: [designs/best_known_paper.yaml, designs/table4_optimum.yaml]
