# Typical conceptual-design dispersions (1 sigma unless said), for `rvw montecarlo STUDY --dispersions`.
# Heating correlations are the largest uncertainty (20-30 % at 2 sigma); the others are a few per cent.
method: lhs
crn_samples: 16               # the reliability quantities' fixed sample (dispersed_quantile, probability_of_success)
inputs:
  density_factor: {distribution: normal, mean: 1.0, std: 0.05,
                   altitude_knots_m: [0.0, 40000.0, 80000.0, 120000.0]}   # independent at each knot, linear between
  cl_factor: {distribution: normal, mean: 1.0, std: 0.05}
  cd_factor: {distribution: normal, mean: 1.0, std: 0.05}
  stagnation_heating_factor: {distribution: lognormal, mu: 0.0, sigma: 0.10}
  windward_heating_factor: {distribution: lognormal, mu: 0.0, sigma: 0.15}
  leeward_heating_factor: {distribution: lognormal, mu: 0.0, sigma: 0.20}
  entry_flight_path_angle_offset_deg: {distribution: normal, mean: 0.0, std: 0.05}
  entry_velocity_offset_m_s: {distribution: normal, mean: 0.0, std: 10.0}
  mass_factor: {distribution: truncnormal, mean: 1.0, std: 0.03, lower: 0.95, upper: 1.10}
  conductivity_factor: {distribution: lognormal, mu: 0.0, sigma: 0.10}
