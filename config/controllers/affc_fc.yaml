# Nominal quantisation factors of the AFFC (same format as fc.yaml; referenced by
# affc.yaml): k_e0 = 3/e_max, k_ec0 = 3/ec_max, k_u0 = dk*_max/3, which Table 2
# adapts online (k_e = f k_e0, k_ec = f k_ec0, k_u = k_u0/f).
#
# TUNED by tools/tune.py (docs/tuning.md): python -m tools.tune --controller affc --budget 28
# objective J = 199.85 on the tuning scenario; sysid 3 etc.:
#  2: dy tr 14.2 ts 19.0 os  0.4 ess 0.75 | dh ess 0.21
#  3: dx tr 18.7 ts 26.5 os  1.2 ess 1.14 | dy tr 12.1 ts 15.9 os  0.8 ess 0.73 | dh ess 0.23
#  4: dx tr 21.8 ts  -  os  1.0 ess 2.29 | dy tr 14.5 ts 19.0 os  0.5 ess 1.85 | dh ess 0.25
#  5: dx tr 22.8 ts 29.0 os  1.2 ess 2.21 | dy tr 13.1 ts 22.2 os  3.9 ess 1.96 | dh ess 0.26
# Units of the channel keys: see gcs/pid.py (PIDChannelConfig) and gcs/controllers.py.
description: "fuzzy PID over the pid.yaml base gains"
pid_config: "pid.yaml"
gain_table: "../fuzzy/table1_pid_gains.yaml"
error_sign: "magnitude"
channels:
  x:     {e_max: 98.7653, ec_max: 50.0, dkp_max: 0.005625, dki_max: 0.00015, dkd_max: 0.015}
  v:     {e_max: 30.0, ec_max: 5.0, dkp_max: 0.0111111, dki_max: 0.0, dkd_max: 0.0}
  y:     {e_max: 500.0, ec_max: 90.0, dkp_max: 0.0046, dki_max: 5.0e-05, dkd_max: 0.016}
  chi:   {e_max: 0.5, ec_max: 0.2, dkp_max: 2.44445, dki_max: 0.0, dkd_max: 0.0}
  mu:    {e_max: 1.0, ec_max: 1.0, dkp_max: 0.05, dki_max: 0.0, dkd_max: 0.0}
  z:     {e_max: 100.0, ec_max: 20.0, dkp_max: 0.000135, dki_max: 1.0e-05, dkd_max: 0.00065}
  gamma: {e_max: 0.1, ec_max: 0.1, dkp_max: 0.2, dki_max: 0.0, dkd_max: 0.0}
