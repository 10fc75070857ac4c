# The paper's study with a zoned TPS (issue 16): RCC nose cap and wing leading edges (a thin RCC
# shell over internal insulation), LI-900 tiles on the windward and leeward acreage; every panel's
# outer face against its own material's limit (RCC 1922 K, LI-900 1760 K), inner face 422 K
# everywhere. Everything else is studies/paper.yaml (see that file for each value's meaning).
# The paper's study: "Design of mass saving configurations for winged re-entry vehicles".
# Units at this edge: metres, degrees (names ending in _deg), SI otherwise.
# Every modelling choice the paper leaves open is a commented value here.
name: paper_zoned
description: >
  The paper's problem with zoned TPS (RCC nose cap and leading edges, LI-900 acreage) and stagnation
  heating at the real stagnation point. Minimum-mass winged re-entry vehicle for four crew: Coons-patch shape, modified Newtonian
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
  stagnation_point: local     # not the paper: heat the point where the flow stagnates, with the surface's
                              #   principal radii there (effective radius 2 R1 R2 / (R1 + R2)), not the fillet rn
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
  layout:
    use: zoned
    law: {use: five-parameter}      # the acreage (windward and leeward): the paper's Fig. 9 law
    boundaries:
      cap_station: {lower: 0.02, upper: 0.20, default: 0.05}   # nose cap: the first 2-20 % of the
                                    #   length (x/L), the design variable tps_zone_cap_station (a number fixes it)
    zones:
      nose_cap:
        select: {station_max: cap_station}
        material: {use: rcc}        # faces the flow: eps 0.80, limit 1922 K
        shell_thickness_m: 0.00635  # Shuttle RCC shell, 0.25 in (Curry, NASA TM-104773)
        insulation: {use: li900}    # internal insulation under the shell (conducted slab)
        law: {use: constant, variable: true, value_m: 0.05, min_thickness_m: 0.01, max_thickness_m: 0.15}
      leading_edges:
        select: {station_min: cap_station, region: leading_edge}
        material: {use: rcc}
        shell_thickness_m: 0.00635
        insulation: {use: li900}
        law: {use: constant, variable: true, value_m: 0.05, min_thickness_m: 0.01, max_thickness_m: 0.15}
      windward:
        select: {station_min: cap_station, region_not: leading_edge, incidence: windward}
        material: {use: li900}
      leeward:
        select: {station_min: cap_station, region_not: leading_edge, incidence: leeward}
        material: {use: li900}
  thermal: {use: implicit-1d, n_nodes: 20, substeps: 1, boundary: prescribed}
  initial_temperature_K: 285.0

mass:
  use: statistical            # HASA subsystem MERs + stated assumptions (ECLSS, crew, parachutes)
  parachute_reference_mass_kg: 2900.0  # Soyuz descent module (physics.md 4): canopy areas scale with m / this
  max_dynamic_pressure_Pa: 14000.0     # design q for the structure MERs = the constraint limit

design:                       # Table 3 ranges are the shape plugin's bounds; narrow or fix here
  alpha_deg: {lower: 35.0, upper: 42.0}

constraints:                  # eq. (10); limits from section 5
  dynamic_pressure: {limit: 14000.0}       # Pa
  normal_load_factor: {limit: 2.5}
  touchdown_velocity: {limit: 10.0}        # m/s
  tps_outer_temperature: {limit: material, aggregate: max}   # every panel against its surface material's
                                           #   limit (RCC 1922 K, LI-900 1760 K): the peak ratio max T_i / T_lim,i
  tps_inner_temperature: {limit: 422.0, aggregate: max}      # K, crew livability / structure
  # aggregate: max as in studies/paper.yaml (the peak ratio instead of eq. (10)'s element sum: the
  # same feasible set, but it cannot prefer one very hot panel to many slightly hot ones while the
  # search is still infeasible).

objective: mass

optimiser:                    # Table 2
  use: paper-ga
  generations: 80
  pop_size: 50                # individuals per standard population
  offspring: 50               # new individuals at each generation
  initial_population: 100     # "extended" starting population: sample 100, keep the best 50
  constraint_handling: deb   # as studies/paper.yaml: Deb's feasibility rules on normalised violations
  refine_evaluations: 1000    # the last 1,000 of the 4,100 evaluations are a compass search (step 0.05)
                              #   from the GA's best: the settings this study's figures were measured
                              #   with (studies/paper.yaml has since moved to 1,500, a bound poll and
                              #   epsilon levels)
  m_teo_kg: 100000.0          # eq. (11) m_TEO (used only by constraint_handling: penalty)

parallel: {backend: process}  # workers default to all cores
output: runs/{name}
# shown beside the optimum in `rvw run`'s summary and the run report
reference_design: designs/table4_optimum.yaml
