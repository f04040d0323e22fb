# AFFC of Table 2 as the paper wrote it (f = f_table: factor_center 1, factor_spread 1) over the
# installed FC (fc.yaml): the controller `affc_t2` (mission/cliargs.py CONTROLLER_VARIANTS), flown
# beside the tuned AFFC (affc.yaml) by `formation compare` (docs/tuning.md, "AFFC"). Not tuned:
# it follows whatever fc.yaml `formation tune --install` wrote.
description: "Table 2 as written over the installed FC"
fc_config: "fc.yaml"
factor_table: "../fuzzy/table2_factor.yaml"
adapt_k_u: True
factor_center: 1.0
factor_spread: 1.0
