# Fuzzy PID (FC, SPEC section 2): pid.yaml base gains plus Table 1 corrections.
# Per channel: e* = k_e e, ec* = k_ec ec, k_e = 3/e_max, k_ec = 3/ec_max; Table 1 gives
# (dKp, dKi, dKd) in [-3, 3], times k_u = (dkp_max, dki_max, dkd_max)/3, added to the
# base gains (floored at 0). Units: e_max error units, ec_max error units/s, dk*_max
# gain units of pid.yaml.
#
# TUNED by tools/tune.py (docs/tuning.md): python -m tools.tune --controller fc --budget 28
# objective J = 217.07 on the tuning scenario; sysid 3 etc.:
#  2: dy tr 14.1 ts 18.7 os  0.4 ess 0.75 | dh ess 0.22
#  3: dx tr 19.2 ts 28.8 os  1.2 ess 1.16 | dy tr 12.4 ts 15.9 os  0.9 ess 0.72 | dh ess 0.23
#  4: dx tr 22.7 ts  -  os  1.3 ess 2.36 | dy tr 15.9 ts 20.2 os  0.5 ess 1.85 | dh ess 0.24
#  5: dx tr 22.1 ts 28.2 os  1.2 ess 2.24 | dy tr 14.7 ts 18.0 os  1.3 ess 1.94 | dh ess 0.29
# Units of the channel keys: see gcs/pid.py (PIDChannelConfig) and gcs/controllers.py.
description: "fuzzy PID over the pid.yaml base gains"
pid_config: "pid.yaml"
gain_table: "../fuzzy/table1_pid_gains.yaml"
error_sign: "magnitude"
channels:
  x:     {e_max: 222.222, ec_max: 112.5, dkp_max: 0.005625, dki_max: 0.0001, dkd_max: 0.015}
  v:     {e_max: 30.0, ec_max: 5.0, dkp_max: 0.0166667, dki_max: 0.0, dkd_max: 0.0}
  y:     {e_max: 333.333, ec_max: 90.0, dkp_max: 0.0069, dki_max: 7.5e-05, dkd_max: 0.016}
  chi:   {e_max: 0.5, ec_max: 0.2, dkp_max: 3.66667, dki_max: 0.0, dkd_max: 0.0}
  mu:    {e_max: 1.0, ec_max: 1.0, dkp_max: 0.05, dki_max: 0.0, dkd_max: 0.0}
  z:     {e_max: 100.0, ec_max: 20.0, dkp_max: 0.000135, dki_max: 1.0e-05, dkd_max: 0.00065}
  gamma: {e_max: 0.1, ec_max: 0.1, dkp_max: 0.2, dki_max: 0.0, dkd_max: 0.0}
