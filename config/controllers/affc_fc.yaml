# Nominal quantisation factors of the AFFC (same format as fc.yaml; referenced by
# affc.yaml): k_e0 = 3/e_max, k_ec0 = 3/ec_max, k_u0 = dk*_max/3, which Table 2
# adapts online (k_e = f k_e0, k_ec = f k_ec0, k_u = k_u0/f).
#
# TUNED by tools/tune.py (docs/tuning.md): python -m tools.tune --controller affc --budget 44 --step 1.3
# objective J = 119.31 on the tuning scenario; sysid 3 etc.:
#  2: dy tr 14.1 ts 18.9 os  0.4 ess 0.23 | dh ess 0.16
#  3: dx tr 15.8 ts 19.4 os  0.6 ess 0.20 | dy tr 11.5 ts 15.2 os  0.8 ess 0.11 | dh ess 0.20
#  4: dx tr 18.3 ts 23.6 os  0.7 ess 0.39 | dy tr 14.2 ts 18.4 os  0.4 ess 0.30 | dh ess 0.20
#  5: dx tr 21.4 ts 32.3 os  2.3 ess 0.52 | dy tr 13.1 ts 22.3 os  4.1 ess 0.49 | dh ess 0.31
# Units of the channel keys: see gcs/pid.py (PIDChannelConfig) and gcs/controllers.py.
description: "fuzzy PID over the pid.yaml base gains"
pid_config: "pid.yaml"
gain_table: "../fuzzy/table1_pid_gains.yaml"
error_sign: "magnitude"
channels:
  x:     {e_max: 58.441, ec_max: 50.0, dkp_max: 0.00950625, dki_max: 0.0002535, dkd_max: 0.015}
  v:     {e_max: 30.0, ec_max: 5.0, dkp_max: 0.00657462, dki_max: 0.0, dkd_max: 0.0}
  y:     {e_max: 500.0, ec_max: 90.0, dkp_max: 0.0046, dki_max: 3.84615e-05, dkd_max: 0.016}
  chi:   {e_max: 0.5, ec_max: 0.2, dkp_max: 2.44445, dki_max: 0.0, dkd_max: 0.0}
  mu:    {e_max: 1.0, ec_max: 1.0, dkp_max: 0.05, dki_max: 0.0, dkd_max: 0.0}
  z:     {e_max: 100.0, ec_max: 20.0, dkp_max: 0.000135, dki_max: 1.0e-05, dkd_max: 0.00065}
  gamma: {e_max: 0.1, ec_max: 0.1, dkp_max: 0.2, dki_max: 0.0, dkd_max: 0.0}
