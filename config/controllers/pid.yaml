# Base PID formation controller (SPEC section 2, Eq. 12), loaded by gcs/controllers.py.
# Channels (error units): x, y, z in m (leader track frame, x forward, y right, z up),
# v in m/s, gamma, chi, mu in rad. Commands: alpha_rad (rad), thrust (0..1 MAVLink thrust:
# 0.5 military power, 1.0 full afterburner), bank_rad (rad).
# Gain units: kp = command unit per error unit, ki = per (error unit * s), kd = per (error
# unit / s); out_min/out_max/i_limit in command units; i_zone in error units; rate_limit in error units/s (clip of
# the raw error-rate estimate); d_filter_tau_s = derivative filter time constant.
#
# First values (to be re-tuned against the JSBSim f15 by the tools/ tuning script), from the
# linearised point-mass budget at 3000 m / 200 m/s (SPEC "Physical budget"):
#   along track: x'' ~ k_T (T - T_trim), k_T ~ 8 m/s^2 per unit thrust (4-5 m/s^2 both ways);
#     d(e_x)/dt = e_V, so T = kp_x e_x + kp_v e_V gives e'' + k_T kp_v e' + k_T kp_x e = 0:
#     kp_x 0.005, kp_v 0.05 -> w_n 0.2 rad/s, zeta 1.0; large steps ride the thrust limits
#     along e_V = -(kp_x/kp_v) e_x (10 s time constant): no overshoot, ~20 s rise for 500 m.
#   lateral: y'' ~ g tan(mu), d(e_y)/dt ~ V e_chi, so mu = kp_y e_y + kp_chi e_chi gives
#     e'' + g kp_chi / V e' + g kp_y e = 0: kp_y 0.0092, kp_chi 11 -> w_n 0.3, zeta 0.9;
#     saturated at 60 deg bank it slides on e_chi = -(kp_y/kp_chi) e_y (6 s time constant).
#   vertical: h'' ~ k_alpha (alpha - alpha_trim), k_alpha = g CL_alpha q S / W ~ 230 m/s^2/rad,
#     d(e_z)/dt = V e_gamma: kp_z 2.7e-4, kp_gamma 0.6 -> w_n 0.25, zeta 1.4 (margin for the alpha lag).
#   ki on the position channels removes trim errors (thrust, alpha); it integrates only inside
#   i_zone (m) of the slot, so a 500 m step does not charge it on the way (no slow tail).
#   Channel limits are wide on purpose: the sum of a position channel and its damping channel
#   must be able to saturate the command (sliding along the switching line); clipping the
#   position channel alone would cap the closure speed. i_limit bounds the trim integrators.
#   kp_mu (leader-bank term) is small: mu_c = ... + kp_mu (mu_L - mu_W) feeds back the own bank.
description: "first-principles base gains, SPEC section 2 physical budget"
commands:
  alpha_rad: {trim: 0.032, min: -0.0349, max: 0.1745}   # trim 1.8 deg; limits -2 .. +10 deg
  thrust:    {trim: 0.30, min: 0.0, max: 1.0}           # trim ~0.30 at 3000 m / 200 m/s
  bank_rad:  {trim: 0.0, min: -1.0472, max: 1.0472}     # +-60 deg
channels:
  x:     {kp: 0.005,  ki: 0.0002, kd: 0.0, out_min: -5.0, out_max: 5.0, i_limit: 0.3, i_zone: 30.0,  d_filter_tau_s: 0.2, rate_limit: 100.0, handover_decay_s: 5.0}
  v:     {kp: 0.05,   ki: 0.0,    kd: 0.0, out_min: -2.0,  out_max: 2.0,  d_filter_tau_s: 0.2, rate_limit: 20.0, handover_decay_s: 5.0}
  y:     {kp: 0.0092, ki: 0.0001, kd: 0.0, out_min: -6.0, out_max: 6.0, i_limit: 0.2, i_zone: 30.0, d_filter_tau_s: 0.2, rate_limit: 200.0, handover_decay_s: 5.0}
  chi:   {kp: 11.0,   ki: 0.0,    kd: 0.0, out_min: -6.0, out_max: 6.0, d_filter_tau_s: 0.2, rate_limit: 0.5, handover_decay_s: 5.0}
  mu:    {kp: 0.1,    ki: 0.0,    kd: 0.0, out_min: -0.3,  out_max: 0.3,  d_filter_tau_s: 0.2, rate_limit: 2.0, handover_decay_s: 5.0}
  z:     {kp: 0.00027, ki: 0.00002, kd: 0.0, out_min: -0.5, out_max: 0.5, i_limit: 0.05, i_zone: 10.0, d_filter_tau_s: 0.2, rate_limit: 50.0, handover_decay_s: 5.0}
  gamma: {kp: 0.6,    ki: 0.0,    kd: 0.0, out_min: -0.5,  out_max: 0.5,  d_filter_tau_s: 0.2, rate_limit: 0.5, handover_decay_s: 5.0}
