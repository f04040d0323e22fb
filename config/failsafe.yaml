# GCS-link failsafe (parameters FS_SHORT_TIMEOUT, FS_LONG_TIMEOUT, FS_SHORT_ACTN, FS_LONG_ACTN).
short_timeout_s: 1.5       # no valid setpoint in GUIDED this long -> short action
long_timeout_s: 20.0       # still none -> long action
short_action: hold_course  # wings level, current heading/altitude/speed; reported as CRUISE (7)
long_action: rtl           # RTL at rtl_alt_m + sysid * rtl_alt_stack_m
rtl_alt_m: 3000.0
rtl_alt_stack_m: 150.0
rtl_level_until_m: 30.0   # RTL climbs to its stacked altitude on its course before turning home (0: turn at once)
