# The held-out evaluation of `formation compare --family` (docs/tuning.md, "Protocol"): the
# paper scenario and four others none of which `formation tune` may train on (it refuses a
# training set holding any of them, by name, as the same flight under another name, or as a
# near-copy: one of its formation steps or its obstacles, shifted, rotated or mirrored, at its
# flight condition within 10 %): another formation at 6000 m / 230 m/s (high_diamond),
# 1500 m / 170 m/s in wind (low_slow), a 60-degree turn of seven aircraft (echelon_turn), a step
# then a 90-degree turn of three (trio_turn).
# Each flown with pid, fc, affc and affc_t2 (Table 2 as written over the installed FC) over the
# same seeds; per seed the same random wind,
# turbulence and initial dispersion for every controller (a paired comparison), in two
# conditions flown with those same seeds and draws: clean (ideal sensors, the onboard NDI model
# as the plant) and robust (config/sensors.yaml's default sensors, and the NDI model's control
# effectiveness and lift each 10 % off: per scenario and seed one of 0.9 and 1.1 drawn for each,
# independently, the same for every controller).
name: heldout
description: "paper scenario + four held-out scenarios, 20 seeds, wind, turbulence, dispersion"
seeds: 20
timeout_s: 900
scenarios: [paper_wedge, high_diamond, low_slow, echelon_turn, trio_turn]
controllers: [pid, fc, affc, affc_t2]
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
  robust: {sensors: default, effectiveness_scale: [0.9, 1.1], lift_scale: [0.9, 1.1]}
