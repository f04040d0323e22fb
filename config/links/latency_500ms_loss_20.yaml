# Link profile: 500 ms one-way latency (+-20 ms uniform jitter, order kept) and 20 % Bernoulli loss
# in each direction, on every aircraft: the edge of the link envelope ("up to 500 ms latency and
# 20 % loss: no safety violation", docs/linktest.md). Schema: see clean.yaml.
description: 500 ms one-way latency, 20 ms jitter, 20 % Bernoulli loss, both directions
default:
  up: &d
    delay_s: 0.500
    jitter_s: 0.020
    loss_prob: 0.20
  down: *d
