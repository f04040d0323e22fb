# The robustness study the README quotes: PID vs FC vs AFFC across link latency and loss on the
# paper's five-aircraft wedge scenario (full length, ~350 s of flight), light turbulence, a little
# wind and initial dispersion drawn per seed (the same draws for every controller and link
# setting: a paired comparison). 3 controllers x 4 latencies x 3 losses x 5 seeds = 180 runs, each
# ~30-60 s of CPU here: ~1.5 h on 2 cores, minutes on a cluster:
#   dask scheduler & dask worker tcp://HOST:8786 --nthreads 1 --nworkers auto   (on each node)
#   formation campaign config/campaigns/robustness.yaml --scheduler tcp://HOST:8786
#   formation campaign-report runs/campaigns/robustness
# campaign-report's headline table (docs/campaigns.md, "The report") reads success rate and Follower 2's e_ss from it.
name: robustness
description: PID / FC / AFFC x one-way latency x loss on paper_wedge, 5 seeds, light turbulence
scenario: paper_wedge
timeout_s: 900
seeds: [0, 1, 2, 3, 4]
fixed:
  turbulence: light
  jitter_s: 0.01
grid:
  controller: [pid, fc, affc]
  latency_s: [0.0, 0.1, 0.25, 0.5]
  loss_prob: [0.0, 0.05, 0.2]
random:
  draws: 1
  params:
    wind_east_m_s: {dist: normal, mean: 0.0, std: 3.0, low: -10.0, high: 10.0}
    wind_north_m_s: {dist: normal, mean: 0.0, std: 3.0, low: -10.0, high: 10.0}
    dispersion_pos_m: {dist: choice, values: [20.0]}
    dispersion_alt_m: {dist: choice, values: [10.0]}
