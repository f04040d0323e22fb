# Fuzzy PID (FC, SPEC section 2): pid.yaml base gains plus Table 1 corrections.
# Per channel: e* = k_e e, ec* = k_ec ec, k_e = 3/e_max, k_ec = 3/ec_max; Table 1 gives
# (dKp, dKi, dKd) in [-3, 3], times k_u = (dkp_max, dki_max, dkd_max)/3, added to the
# base gains (floored at 0). Units: e_max error units, ec_max error units/s, dk*_max
# gain units of pid.yaml.
#
# TUNED by tools/tune.py (docs/tuning.md): python -m tools.tune --controller fc --budget 40
# objective J = 101.67 on the tuning scenario; sysid 3 etc.:
#  3: dx tr 21.6 ts 25.9 os  0.8 ess 0.02 | dy tr 10.9 ts 14.7 os  0.5 ess 0.15 | dh ess 0.42
#  5: dx tr 39.6 ts 44.8 os  0.3 ess 0.20 | dy tr 14.2 ts 16.0 os  1.7 ess 0.67 | dh ess 0.67
# Units of the channel keys: see gcs/pid.py (PIDChannelConfig) and gcs/controllers.py.
description: "fuzzy PID over the pid.yaml base gains"
pid_config: "pid.yaml"
gain_table: "../fuzzy/table1_pid_gains.yaml"
channels:
  x:     {e_max: 1125.0, ec_max: 33.33, dkp_max: 0.00375, dki_max: 0.000225, dkd_max: 0.015}
  v:     {e_max: 30.0, ec_max: 5.0, dkp_max: 0.025, dki_max: 0.0, dkd_max: 0.0}
  y:     {e_max: 333.3, ec_max: 60.0, dkp_max: 0.0069, dki_max: 5.0e-05, dkd_max: 0.016}
  chi:   {e_max: 0.5, ec_max: 0.2, dkp_max: 3.667, dki_max: 0.0, dkd_max: 0.0}
  mu:    {e_max: 1.0, ec_max: 1.0, dkp_max: 0.05, dki_max: 0.0, dkd_max: 0.0}
  z:     {e_max: 100.0, ec_max: 20.0, dkp_max: 0.000135, dki_max: 1.0e-05, dkd_max: 0.00065}
  gamma: {e_max: 0.1, ec_max: 0.1, dkp_max: 0.2, dki_max: 0.0, dkd_max: 0.0}
