# Base PID formation controller (SPEC section 2, Eq. 12), loaded by gcs/controllers.py;
# also the base gains of FC (fc.yaml) and AFFC (affc_fc.yaml).
#
# TUNED by tools/tune.py (docs/tuning.md): python -m tools.tune --controller pid --budget 40
# objective J = 107.51 on the tuning scenario; sysid 3 etc.:
#  3: dx tr 19.7 ts 26.6 os  0.7 ess 0.25 | dy tr 11.7 ts 15.1 os  0.9 ess 0.01 | dh ess 0.20
#  5: dx tr 29.0 ts 33.5 os  0.4 ess 0.17 | dy tr 15.4 ts 18.4 os  2.0 ess 0.79 | dh ess 0.37
# Units of the channel keys: see gcs/pid.py (PIDChannelConfig) and gcs/controllers.py.
description: "first-principles base gains, SPEC section 2 physical budget"
commands:
  alpha_rad: {trim: 0.032, min: -0.0349, max: 0.1745}
  thrust:    {trim: 0.3, min: 0.0, max: 1.0}
  bank_rad:  {trim: 0.0, min: -1.047, max: 1.047}
channels:
  x:     {kp: 0.005, ki: 0.0002, kd: 0.0, out_min: -1.5, out_max: 1.5, i_limit: 0.3, i_zone: 30.0, d_filter_tau_s: 0.2, rate_limit: 100.0}
  v:     {kp: 0.0333, ki: 0.0, kd: 0.0, out_min: -2.0, out_max: 2.0, d_filter_tau_s: 0.2, rate_limit: 20.0}
  y:     {kp: 0.0092, ki: 6.667e-05, kd: 0.0, out_min: -4.0, out_max: 4.0, i_limit: 0.2, i_zone: 30.0, d_filter_tau_s: 0.2, rate_limit: 200.0}
  chi:   {kp: 11.0, ki: 0.0, kd: 0.0, out_min: -6.0, out_max: 6.0, d_filter_tau_s: 0.2, rate_limit: 0.5}
  mu:    {kp: 0.1, ki: 0.0, kd: 0.0, out_min: -0.3, out_max: 0.3, d_filter_tau_s: 0.2, rate_limit: 2.0}
  z:     {kp: 0.000405, ki: 2.0e-05, kd: 0.0, out_min: -0.5, out_max: 0.5, i_limit: 0.05, i_zone: 100.0, d_filter_tau_s: 0.2, rate_limit: 50.0}
  gamma: {kp: 0.4, ki: 0.0, kd: 0.0, out_min: -0.5, out_max: 0.5, d_filter_tau_s: 0.2, rate_limit: 0.5}
