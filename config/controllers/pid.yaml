# Base PID formation controller (Eq. 12; gcs/controllers.py), the base gains of FC
# (fc.yaml) and so of the AFFC (affc.yaml -> fc.yaml). The trims the channels add
# to come from the aircraft each tick (docs/turns.md, "Trims"), not from this file.
#
# Tuned by `formation tune --controller pid` (docs/tuning.md, "Protocol"):
# training set default, budget 40, 40 evaluations from the neutral start, J 754.54 -> 253.83, commit e5f0ce104857.
# Units of the channel keys: gcs/pid.py (PIDChannelConfig), gcs/controllers.py.
description: "tuned by formation tune on the training set default"
commands:
  alpha_rad: {min: -0.0349, max: 0.1745}
  thrust:    {min: 0.0, max: 1.0}
  bank_rad:  {min: -1.0472, max: 1.0472}
channels:
  x:     {kp: 0.00341766, ki: 1.43341e-05, kd: 0.00953842, out_min: -0.444444, out_max: 0.444444, i_limit: 0.3, d_filter_tau_s: 0.2, rate_limit: 100.0, handover_decay_s: 5.0}
  v:     {kp: 0.00953842, ki: 0.0, kd: 0.0, out_min: -2.0, out_max: 2.0, d_filter_tau_s: 0.2, rate_limit: 20.0, handover_decay_s: 5.0}
  y:     {kp: 0.00483323, ki: 6.97153e-05, kd: 0.0198565, out_min: -2.0944, out_max: 2.0944, i_limit: 0.2, d_filter_tau_s: 0.2, rate_limit: 200.0, handover_decay_s: 5.0}
  chi:   {kp: 3.87202, ki: 0.0, kd: 0.0, out_min: -6.0, out_max: 6.0, d_filter_tau_s: 0.2, rate_limit: 0.5, handover_decay_s: 5.0}
  mu:    {kp: 0.133333, ki: 0.0, kd: 0.0, out_min: -0.3, out_max: 0.3, d_filter_tau_s: 0.2, rate_limit: 2.0, handover_decay_s: 5.0}
  z:     {kp: 0.00055037, ki: 6.60444e-05, kd: 0.00206389, out_min: -0.5, out_max: 0.5, i_limit: 0.05, d_filter_tau_s: 0.2, rate_limit: 50.0, handover_decay_s: 5.0}
  gamma: {kp: 0.402458, ki: 0.0, kd: 0.0, out_min: -0.5, out_max: 0.5, d_filter_tau_s: 0.2, rate_limit: 0.5, handover_decay_s: 5.0}
