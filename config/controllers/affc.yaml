# Adaptive-factor fuzzy controller (AFFC, SPEC section 2): the FC of fc_config whose
# quantisation factors adapt online, per follower and channel, through Table 2:
#   f = Table2(k_e0 e, k_ec0 ec);  k_e = f k_e0;  k_ec = f k_ec0;  k_u = k_u0 / f
# (k_e0, k_ec0, k_u0 are the FC's fixed factors). f ~ 1.53 at zero error (fine gain
# scheduling near the set point), ~0.47 for large |e| and |ec| (see the factor table).
description: "AFFC over fc.yaml"
fc_config: fc.yaml
factor_table: ../fuzzy/table2_factor.yaml
adapt_k_u: true
