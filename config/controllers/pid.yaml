# Base PID formation controller (Eq. 12; gcs/controllers.py), the base gains of FC
# (fc.yaml) and so of the AFFC (affc.yaml -> fc.yaml). The trims the channels add
# to come from the aircraft each tick (docs/turns.md, "Trims"), not from this file.
#
# Tuned by `formation tune --controller pid` (docs/tuning.md, "Protocol"):
# training set default, budget 40, 40 evaluations, J 236.32 -> 218.11, commit a8769b30e7a7.
# Units of the channel keys: gcs/pid.py (PIDChannelConfig), gcs/controllers.py.
description: "tuned by formation tune on the training set default"
commands:
  alpha_rad: {min: -0.0349, max: 0.1745}
  thrust:    {min: 0.0, max: 1.0}
  bank_rad:  {min: -1.0472, max: 1.0472}
channels:
  x:     {kp: 0.00749999, ki: 1.75583e-05, kd: 0.0, out_min: -5.0, out_max: 5.0, i_limit: 0.3, d_filter_tau_s: 0.2, rate_limit: 100.0, handover_decay_s: 5.0}
  v:     {kp: 0.0333333, ki: 0.0, kd: 0.0, out_min: -2.0, out_max: 2.0, d_filter_tau_s: 0.2, rate_limit: 20.0, handover_decay_s: 5.0}
  y:     {kp: 0.0092, ki: 2.96297e-05, kd: 0.0, out_min: -2.66667, out_max: 2.66667, i_limit: 0.2, d_filter_tau_s: 0.2, rate_limit: 200.0, handover_decay_s: 5.0}
  chi:   {kp: 11.0, ki: 0.0, kd: 0.0, out_min: -6.0, out_max: 6.0, d_filter_tau_s: 0.2, rate_limit: 0.5, handover_decay_s: 5.0}
  mu:    {kp: 0.15, ki: 0.0, kd: 0.0, out_min: -0.3, out_max: 0.3, d_filter_tau_s: 0.2, rate_limit: 2.0, handover_decay_s: 5.0}
  z:     {kp: 0.00091125, ki: 8.88887e-06, kd: 0.0046132, out_min: -0.5, out_max: 0.5, i_limit: 0.05, d_filter_tau_s: 0.2, rate_limit: 50.0, handover_decay_s: 5.0}
  gamma: {kp: 0.6, ki: 0.0, kd: 0.0, out_min: -0.5, out_max: 0.5, d_filter_tau_s: 0.2, rate_limit: 0.5, handover_decay_s: 5.0}
