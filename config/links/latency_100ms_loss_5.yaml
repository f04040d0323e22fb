# Link profile: 100 ms one-way latency (+-10 ms uniform jitter, order kept) and 5 % independent
# (Bernoulli) loss in each direction, on every aircraft: the link test's case "100 ms latency + 5 %
# loss" (AFFC's Follower 2 must keep e_ss <= 1 m and t_s within 20 % of the clean link).
# Schema: see clean.yaml. The `&d` anchor / `*d` alias gives both directions the same settings.
description: 100 ms one-way latency, 10 ms jitter, 5 % Bernoulli loss, both directions
default:
  up: &d
    delay_s: 0.100
    jitter_s: 0.010
    loss_prob: 0.05
  down: *d
