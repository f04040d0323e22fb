# Link profile: every link fully dead from t = 60 s to t = 70 s (both directions, all aircraft),
# otherwise clean. Times are from the start of the run (`formation sim`: simulation time;
# `formation run` / `formation linkem`: from the proxy's start). A datagram sent during the window,
# or still in flight when it starts, is lost. Schema: see clean.yaml.
description: all links cut for 10 s at t = 60 s
default:
  up: &d
    outages_s: [[60.0, 10.0]]
  down: *d
