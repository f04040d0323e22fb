# AFFC: the FC of fc_config (its tuned nominal scalings k_e0, k_ec0, k_u0) with Table 2's
# adaptive factor f: k_e = f k_e0, k_ec = f k_ec0, k_u = k_u0 / f (docs/tuning.md, "AFFC").
# Tuning the AFFC (formation tune --controller affc) moves only its adaptive layer: Table 2's
# output range, f = factor_center + factor_spread (f_table - 1); never the FC's scalings.
description: "FC (fc.yaml) with the Table 2 adaptive factor"
fc_config: "fc.yaml"
factor_table: "../fuzzy/table2_factor.yaml"
adapt_k_u: True
factor_center: 1.0
factor_spread: 1.0
