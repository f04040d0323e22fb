# AFFC: the FC of fc_config (its nominal scalings k_e0, k_ec0, k_u0) with Table 2's
# adaptive factor f: k_e = f k_e0, k_ec = f k_ec0, k_u = k_u0 / f, where
# f = factor_center + factor_spread (f_table - 1) (docs/tuning.md, "AFFC").
#
# Tuned by `formation tune --controller affc` (docs/tuning.md, "Protocol"):
# training set default, budget 40, 40 evaluations from the neutral start, J 285.63 -> 252.21, commit 398a6b771b13.
# In sample: J(FC point) 285.63, J(Table 2 as written) 304.78, J(best) 252.21.
# Units of the channel keys: gcs/pid.py (PIDChannelConfig), gcs/controllers.py.
description: "tuned by formation tune on the training set default"
fc_config: "fc.yaml"
factor_table: "../fuzzy/table2_factor.yaml"
adapt_k_u: True
factor_center: 5.0625
factor_spread: 0.0
