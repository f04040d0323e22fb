# A small campaign (36 runs) on quick_trio, cut at t = 60 s (30 s after its formation change),
# for a laptop: ~1-2 min on 2 cores. `formation campaign config/campaigns/small.yaml`, then
# `formation campaign-report runs/campaigns/small`. Schema: docs/campaigns.md.
name: small
description: PID / FC / AFFC x latency x loss on quick_trio (60 s), random wind, turbulence, mismatch, dispersion, burst loss
scenario: quick_trio
duration_s: 60
timeout_s: 180
seeds: [0]
grid:
  controller: [pid, fc, affc]
  latency_s: [0.0, 0.25]
  loss_prob: [0.0, 0.05, 0.2]
random:
  draws: 2                      # two random draws per grid point
  params:
    wind_east_m_s: {dist: normal, mean: 0.0, std: 5.0, low: -20.0, high: 20.0}
    turbulence: {dist: choice, values: [none, light, moderate]}
    effectiveness_scale: {dist: uniform, low: 0.8, high: 1.2}
    dispersion_pos_m: {dist: choice, values: [0.0, 20.0]}
    burst: {dist: choice, values: [none, bursty]}
bursts:                         # Gilbert-Elliott: ~5 % mean loss in bursts of ~4 datagrams
  bursty: {p_good_to_bad: 0.0132, p_bad_to_good: 0.25}
