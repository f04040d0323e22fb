# Link profile with per-aircraft settings: every aircraft gets a mildly impaired link (20 ms,
# 1 % loss), except Follower 2 (sysid 3), whose link is bad: 250 ms latency, 10 % loss, a 64 kbit/s
# radio with a 50-datagram queue, and a 30 s outage at t = 100 s. An `aircraft` entry REPLACES the
# default for that sysid (it is not merged); YAML merge keys (`<<: *base`) share settings.
# Schema: see clean.yaml.
description: default 20 ms / 1 % loss; sysid 3 degraded (250 ms, 10 %, 64 kbit/s, 30 s outage)
default:
  up: &base
    delay_s: 0.020
    loss_prob: 0.01
  down: *base
aircraft:
  3:
    up: &f2
      <<: *base
      delay_s: 0.250
      jitter_s: 0.020
      loss_prob: 0.10
      rate_bps: 64000
      overhead_bytes: 8
      queue_packets: 50
      outages_s: [[100.0, 30.0]]
    down: *f2
