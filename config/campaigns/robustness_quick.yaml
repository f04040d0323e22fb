# A quick look at the robustness study (config/campaigns/robustness.yaml) that fits a 2-core
# laptop in a few minutes: paper_wedge cut at t = 155 s (just after Follower 2's e_ss window,
# [140, 150] s, with margin for the telemetry latency), one seed, the corner latencies and
# losses. 3 x 2 x 2 = 12 runs.
# Not the study itself: no obstacle is reached before 155 s, so "success" here means
# separation kept through the formation change under the link impairment.
name: robustness_quick
description: PID / FC / AFFC x {0, 250 ms} x {0, 20 %} on paper_wedge to t = 155 s, one seed
scenario: paper_wedge
duration_s: 155
timeout_s: 900
seeds: [0]
fixed:
  turbulence: light
grid:
  controller: [pid, fc, affc]
  latency_s: [0.0, 0.25]
  loss_prob: [0.0, 0.2]
