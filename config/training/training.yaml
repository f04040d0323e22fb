# The training set of `formation tune` (docs/tuning.md, "Protocol"): five flights, none of them an
# evaluation scenario (the paper's, or a scenario of config/evaluation/heldout.yaml; tune refuses
# to start otherwise). Formation steps of several sizes (100-900 m) and directions (forward, back,
# left, right, up, down), headings 090-340, 2000-5200 m, 175-225 m/s, 2-4 followers; wind,
# turbulence and initial dispersion per run. Each flight is 130 s, the change at t = 25 s, so
# the metrics' window [t_c, t_c + 100 s] fits. Ideal sensors, as the held-out family's clean
# condition (its robust condition, default sensors and model mismatch, stays out of sample).
# Scenarios: config/training/scenarios/.
name: default
description: "formation steps at five flight conditions, wind, light turbulence, dispersion"
apf: "off"
runs:
  - {scenario: trio_east_3800,      seed: 101, wind_north_m_s: 3.0,  wind_east_m_s: -5.0, turbulence: light, dispersion_pos_m: 15.0, dispersion_alt_m: 8.0, sensors: ideal}
  - {scenario: quad_southwest_2500, seed: 102, wind_north_m_s: -6.0, wind_east_m_s: 2.0,  turbulence: none,  dispersion_pos_m: 15.0, dispersion_alt_m: 8.0, sensors: ideal}
  - {scenario: pair_northwest_5200, seed: 103, wind_north_m_s: 0.0,  wind_east_m_s: 7.0,  turbulence: light, dispersion_pos_m: 15.0, dispersion_alt_m: 8.0, sensors: ideal}
  - {scenario: five_south_3500,     seed: 104, wind_north_m_s: 4.0,  wind_east_m_s: 4.0,  turbulence: light, dispersion_pos_m: 15.0, dispersion_alt_m: 8.0, sensors: ideal}
  - {scenario: trio_northwest_2000, seed: 105, wind_north_m_s: -3.0, wind_east_m_s: -3.0, turbulence: none,  dispersion_pos_m: 15.0, dispersion_alt_m: 8.0, sensors: ideal}
