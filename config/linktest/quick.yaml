# A small matrix for tests and a first look (formation linktest --matrix quick).
latency_s: [0.0, 0.25]
loss: [0.2]
burst: []
outages:
  durations_s: [10.0]
  who: [follower2, leader]
  phases: [formation_change]
combined: []
