# Fuzzy PID (FC): the pid.yaml base gains plus Table 1 corrections. Per channel
# e* = k_e e, ec* = k_ec ec, k_e = 3/e_max, k_ec = 3/ec_max; Table 1's (dKp, dKi, dKd)
# in [-3, 3] times k_u = (dkp_max, dki_max, dkd_max)/3 are added to the base gains
# (floored at 0). Units: e_max error units, ec_max error units/s, dk*_max gain units.
#
# Tuned by `formation tune --controller fc` (docs/tuning.md, "Protocol"):
# training set default, budget 40, 40 evaluations from the neutral start, J 324.35 -> 285.63, commit 64723e5d6bdd.
# Units of the channel keys: gcs/pid.py (PIDChannelConfig), gcs/controllers.py.
description: "tuned by formation tune on the training set default"
pid_config: "pid.yaml"
gain_table: "../fuzzy/table1_pid_gains.yaml"
error_sign: "signed"
channels:
  x:     {e_max: 200.0, ec_max: 3.47161, dkp_max: 0.000506319, dki_max: 1.61259e-05, dkd_max: 0.00476921}
  v:     {e_max: 7.81112, ec_max: 2.25417, dkp_max: 0.00476921, dki_max: 0.0, dkd_max: 0.0}
  y:     {e_max: 487.5, ec_max: 12.9342, dkp_max: 0.00241662, dki_max: 5.22864e-05, dkd_max: 0.00661884}
  chi:   {e_max: 0.0994941, ec_max: 0.0438869, dkp_max: 1.93601, dki_max: 0.0, dkd_max: 0.0}
  mu:    {e_max: 1.0472, ec_max: 0.339862, dkp_max: 0.1, dki_max: 0.0, dkd_max: 0.0}
  z:     {e_max: 50.0, ec_max: 7.35759, dkp_max: 0.000275185, dki_max: 2.20148e-05, dkd_max: 0.000687963}
  gamma: {e_max: 0.0377312, ec_max: 0.0410256, dkp_max: 0.201229, dki_max: 0.0, dkd_max: 0.0}
