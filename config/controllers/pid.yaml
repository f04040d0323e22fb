# Base PID formation controller (SPEC section 2, Eq. 12), loaded by gcs/controllers.py;
# also the base gains of FC (fc.yaml) and so of the AFFC (affc.yaml -> fc.yaml).
#
# TUNED by tools/tune.py (docs/tuning.md): python -m tools.tune --controller pid --budget 28
# objective J = 330.59 on the tuning scenario; sysid 3 etc.:
#  2: dy tr 13.9 ts 18.5 os  0.5 ess 0.74 | dh ess 0.29
#  3: dx tr 27.5 ts 39.2 os  1.4 ess 1.11 | dy tr 12.1 ts 15.8 os  0.7 ess 1.03 | dh ess 0.14
#  4: dx tr 32.1 ts  -  os  1.4 ess 2.53 | dy tr 13.5 ts 21.3 os  3.3 ess 2.37 | dh ess 0.18
#  5: dx tr 31.6 ts 45.0 os  1.3 ess 3.58 | dy tr 12.3 ts 26.7 os 19.7 ess 1.83 | dh ess 0.09
# Units of the channel keys: see gcs/pid.py (PIDChannelConfig) and gcs/controllers.py.
description: "first-principles base gains, SPEC section 2 physical budget"
# Command limits; the trims the channels add to come from the aircraft each tick
# (docs/turns.md, "Trims"), not from this file.
commands:
  alpha_rad: {min: -0.0349, max: 0.1745}
  thrust:    {min: 0.0, max: 1.0}
  bank_rad:  {min: -1.0472, max: 1.0472}
channels:
  x:     {kp: 0.00333333, ki: 0.0002, kd: 0.0, out_min: -5.0, out_max: 5.0, i_limit: 0.3, d_filter_tau_s: 0.2, rate_limit: 100.0, handover_decay_s: 5.0}
  v:     {kp: 0.0333333, ki: 0.0, kd: 0.0, out_min: -2.0, out_max: 2.0, d_filter_tau_s: 0.2, rate_limit: 20.0, handover_decay_s: 5.0}
  y:     {kp: 0.0092, ki: 6.66667e-05, kd: 0.0, out_min: -6.0, out_max: 6.0, i_limit: 0.2, d_filter_tau_s: 0.2, rate_limit: 200.0, handover_decay_s: 5.0}
  chi:   {kp: 11.0, ki: 0.0, kd: 0.0, out_min: -6.0, out_max: 6.0, d_filter_tau_s: 0.2, rate_limit: 0.5, handover_decay_s: 5.0}
  mu:    {kp: 0.1, ki: 0.0, kd: 0.0, out_min: -0.3, out_max: 0.3, d_filter_tau_s: 0.2, rate_limit: 2.0, handover_decay_s: 5.0}
  z:     {kp: 0.000405, ki: 2.0e-05, kd: 0.0, out_min: -0.5, out_max: 0.5, i_limit: 0.05, d_filter_tau_s: 0.2, rate_limit: 50.0, handover_decay_s: 5.0}
  gamma: {kp: 0.4, ki: 0.0, kd: 0.0, out_min: -0.5, out_max: 0.5, d_filter_tau_s: 0.2, rate_limit: 0.5, handover_decay_s: 5.0}
