# AFFC (SPEC section 2): the FC of fc_config with Table 2 adaptive factors.
description: "AFFC over its own nominal scalings (affc_fc.yaml, tuned by tools/tune.py)"
fc_config: "affc_fc.yaml"
factor_table: "../fuzzy/table2_factor.yaml"
adapt_k_u: True
