# Fuzzy PID (FC, SPEC section 2): base gains from pid_config plus Table 1 corrections.
# Per channel: e* = k_e e, ec* = k_ec ec with k_e = n / e_max, k_ec = n / ec_max (n = 3, the
# half-width of the Table 1 universe); Table 1 gives (dKp, dKi, dKd) in [-3, 3], scaled by
# k_u = u_max / n with u_max = (dkp_max, dki_max, dkd_max), added to the base gains (floored at 0).
# Units: e_max in error units (m, m/s, rad), ec_max in error units/s; dk*_max in the gain units
# of pid.yaml. ec is the error rate (caller-supplied or filtered difference).
# First values: e_max ~ the largest error expected in normal operation (a 500 m formation
# change, 100 m altitude), ec_max ~ the largest rate (closure speeds); corrections up to 50 % of
# the base kp/ki; dkd adds up to ~30 % of the e_V / e_chi / e_gamma damping on the position
# channels (ec of e_x equals e_V, of e_y ~ V e_chi, of e_z ~ V e_gamma).
description: "fuzzy PID over the pid.yaml base gains"
pid_config: pid.yaml
gain_table: ../fuzzy/table1_pid_gains.yaml
channels:
  x:     {e_max: 500.0, ec_max: 50.0,  dkp_max: 0.0025,  dki_max: 0.0001,  dkd_max: 0.015}
  v:     {e_max: 30.0,  ec_max: 5.0,   dkp_max: 0.025,   dki_max: 0.0,     dkd_max: 0.0}
  y:     {e_max: 500.0, ec_max: 60.0,  dkp_max: 0.0046,  dki_max: 0.00005, dkd_max: 0.016}
  chi:   {e_max: 0.5,   ec_max: 0.2,   dkp_max: 5.5,     dki_max: 0.0,     dkd_max: 0.0}
  mu:    {e_max: 1.0,   ec_max: 1.0,   dkp_max: 0.05,    dki_max: 0.0,     dkd_max: 0.0}
  z:     {e_max: 100.0, ec_max: 20.0,  dkp_max: 0.000135, dki_max: 0.00001, dkd_max: 0.00065}
  gamma: {e_max: 0.1,   ec_max: 0.1,   dkp_max: 0.2,     dki_max: 0.0,     dkd_max: 0.0}
