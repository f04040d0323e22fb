# The link test matrix of `formation linktest` (docs/linktest.md).
# Each case changes one thing from clean links; impairments apply to both directions.
#   latency: one-way delay (s) on every link
#   loss:    Bernoulli loss probability on every link
#   burst:   a Gilbert-Elliott profile file (config/links/) on every link
#   outage:  links of `who` (follower2 = sysid 3, leader, all) cut for `duration_s` starting
#            at `phase` (formation_change = the first formation change, obstacles = 20 s before
#            the leader's closest approach to the first static obstacle)
latency_s: [0.0, 0.05, 0.1, 0.25, 0.5, 1.0]
loss: [0.0, 0.05, 0.2, 0.5]
burst: [burst]
outages:
  durations_s: [2.0, 10.0, 30.0]
  who: [follower2, leader, all]
  phases: [formation_change, obstacles]
combined:   # "100 ms latency + 5 % loss" and "500 ms + 20 % loss"
  - {latency_s: 0.1, loss: 0.05}
  - {latency_s: 0.5, loss: 0.2}
