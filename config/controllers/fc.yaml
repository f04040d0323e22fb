# Fuzzy PID (FC, SPEC section 2): pid.yaml base gains plus Table 1 corrections.
# Per channel: e* = k_e e, ec* = k_ec ec, k_e = 3/e_max, k_ec = 3/ec_max; Table 1 gives
# (dKp, dKi, dKd) in [-3, 3], times k_u = (dkp_max, dki_max, dkd_max)/3, added to the
# base gains (floored at 0). Units: e_max error units, ec_max error units/s, dk*_max
# gain units of pid.yaml.
#
# TUNED by tools/tune.py (docs/tuning.md): python -m tools.tune --controller fc --budget 40 --step 1.3
# objective J = 120.07 on the tuning scenario; sysid 3 etc.:
#  2: dy tr 13.7 ts 18.4 os  0.4 ess 0.22 | dh ess 0.17
#  3: dx tr 16.0 ts 19.8 os  0.6 ess 0.21 | dy tr 11.8 ts 15.5 os  0.7 ess 0.12 | dh ess 0.21
#  4: dx tr 17.7 ts 24.5 os  0.9 ess 0.51 | dy tr 15.4 ts 19.8 os  0.4 ess 0.30 | dh ess 0.22
#  5: dx tr 21.8 ts 33.8 os  2.4 ess 0.58 | dy tr 13.8 ts 16.9 os  0.9 ess 0.37 | dh ess 0.31
# Units of the channel keys: see gcs/pid.py (PIDChannelConfig) and gcs/controllers.py.
description: "fuzzy PID over the pid.yaml base gains"
pid_config: "pid.yaml"
gain_table: "../fuzzy/table1_pid_gains.yaml"
error_sign: "signed"
channels:
  x:     {e_max: 131.492, ec_max: 112.5, dkp_max: 0.00950625, dki_max: 0.000169, dkd_max: 0.015}
  v:     {e_max: 30.0, ec_max: 5.0, dkp_max: 0.0166667, dki_max: 0.0, dkd_max: 0.0}
  y:     {e_max: 333.333, ec_max: 90.0, dkp_max: 0.011661, dki_max: 5.76923e-05, dkd_max: 0.0208}
  chi:   {e_max: 0.5, ec_max: 0.2, dkp_max: 2.82052, dki_max: 0.0, dkd_max: 0.0}
  mu:    {e_max: 1.0, ec_max: 1.0, dkp_max: 0.05, dki_max: 0.0, dkd_max: 0.0}
  z:     {e_max: 100.0, ec_max: 20.0, dkp_max: 0.000135, dki_max: 1.0e-05, dkd_max: 0.00065}
  gamma: {e_max: 0.1, ec_max: 0.1, dkp_max: 0.2, dki_max: 0.0, dkd_max: 0.0}
