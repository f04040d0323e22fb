# A quicker held-out evaluation for a small machine (docs/tuning.md, "Protocol"): heldout.yaml's
# scenarios but echelon_turn (seven aircraft: the costliest), 10 seeds instead of 20, and every
# run stopped at 185 s: the formation change and its 100 s window, high_diamond's and
# low_slow's last 50 s, trio_turn's step and the start of its turn, the paper scenario's
# obstacles 1 and 2 but not 3; the clean condition only. About 1/4 of the CPU time of
# heldout.yaml's clean condition. The full family, config/evaluation/heldout.yaml, is the one
# the protocol's verdict rests on.
name: heldout_quick
description: "paper scenario + three held-out scenarios, 10 seeds, 185 s, wind, turbulence, dispersion"
seeds: 10
duration_s: 185
timeout_s: 900
scenarios: [paper_wedge, high_diamond, low_slow, trio_turn]
random:
  draws: 1
  params:
    wind_north_m_s: {dist: normal, mean: 0.0, std: 4.0, low: -12.0, high: 12.0}
    wind_east_m_s: {dist: normal, mean: 0.0, std: 4.0, low: -12.0, high: 12.0}
    turbulence: {dist: choice, values: [none, light]}
    dispersion_pos_m: {dist: choice, values: [20.0]}
    dispersion_alt_m: {dist: choice, values: [10.0]}
conditions:
  clean: {sensors: ideal}
