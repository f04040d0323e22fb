# Link profile "clean": no impairment at all (the reference for every link test).
#
# A link profile file is read by `formation linkem --profile`, `formation run --link-profile` and
# `formation sim --link-profile` (tools/runtime/impairment.py, load_link_profiles). Schema, every key
# optional, unknown keys rejected:
#   description: text
#   default:              # the link of every aircraft not listed under `aircraft`
#     up:   {...}         # GCS -> vehicle (commands, setpoints, mission upload)
#     down: {...}         # vehicle -> GCS (telemetry)
#   aircraft:             # sysid -> {up, down}: REPLACES the default for that aircraft
#     3: {up: {...}, down: {...}}
# Direction keys (SI units; probabilities are fractions 0..1, not percent):
#   delay_s, jitter_s, jitter_dist (uniform | normal), jitter_reorders (false: order kept),
#   loss_prob, burst {p_good_to_bad, p_bad_to_good, loss_good, loss_bad},
#   duplicate_prob, reorder_prob, reorder_extra_s, rate_bps (null = unlimited), overhead_bytes,
#   queue_packets, outages_s [[start_s, duration_s], ...] (from the start of the run / proxy).
description: no impairment
default:
  up: {}
  down: {}
