# Onboard NDI autopilot gains and limits (docs/vehicle.md; the paper's four time-scale loops).
fast:                      # INDI body-rate loop, p q r -> aileron elevator rudder
  k_p_1_s: 10.0
  k_q_1_s: 8.0
  k_r_1_s: 5.0
  sync_filter_hz: 20.0     # first-order filter applied to both measured angular accel and surfaces
  effectiveness_scale: 1.0 # onboard model mismatch knob (e.g. 0.8 or 1.2)
slow:                      # attitude loop, roll pitch beta -> p q r
  k_roll_1_s: 3.0
  k_pitch_1_s: 2.0
  k_beta_1_s: 2.0
  max_roll_rate_deg_s: 45.0   # full aileron gives ~52 deg/s at 3000 m / 200 m/s
  max_pitch_rate_deg_s: 15.0
  max_yaw_rate_deg_s: 20.0
  max_roll_deg: 75.0
  max_pitch_deg: 30.0
  max_alpha_deg: 18.0
  k_alpha_limit_1_s: 4.0
very_slow:                 # V gamma chi -> roll pitch thrust (AUTO, LOITER, RTL, failsafes)
  k_gamma_1_s: 1.0
  ki_gamma_1_s2: 0.2
  k_chi_1_s: 0.4
  max_bank_deg: 45.0
  max_gamma_deg: 10.0
  k_speed_1_s: 0.03
  ki_speed_1_s2: 0.005
  lift_scale: 1.0          # onboard lift model mismatch knob
slowest:                   # x y h -> V gamma chi
  altitude_time_constant_s: 12.0
  cross_track_gain_1_m: 0.002
  max_intercept_deg: 60.0
  loiter_radius_m: 5000.0
  loiter_gain_1_m: 0.002
