# Link profile: Gilbert-Elliott burst loss with about 5 % mean loss, in bursts, plus 50 ms latency.
# The chain steps once per datagram: good -> bad with p = 0.0132, bad -> good with r = 0.25, all
# datagrams lost in the bad state and none in the good one. Mean loss = p / (p + r) = 5.0 %;
# loss bursts are geometric with mean length 1 / r = 4 datagrams (80 ms of 50 Hz telemetry);
# a bad spell starts on average every (1 / p) = 76 datagrams.
# (Same as `formation linkem --delay 50ms --burst 1.32%,25%`.) Schema: see clean.yaml.
description: Gilbert-Elliott bursts, 5 % mean loss, mean burst 4 datagrams, 50 ms latency
default:
  up: &d
    delay_s: 0.050
    burst:
      p_good_to_bad: 0.0132
      p_bad_to_good: 0.25
      loss_good: 0.0
      loss_bad: 1.0
  down: *d
