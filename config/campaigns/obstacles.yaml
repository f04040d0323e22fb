# Random obstacles on the formation's path (docs/avoidance.md, "Random obstacles"): 210 runs of
# 110 s on obstacle_field (5 aircraft, 3000 m, 200 m/s), ~50 min on 2 workers: the last threat is
# passed 40-62 s in, then 30 s to re-form and the 10 s that re-forming must hold (docs/avoidance.md,
# "Deviation metrics").
#   formation campaign config/campaigns/obstacles.yaml --workers 2             # predictive field
#   formation campaign config/campaigns/obstacles.yaml --workers 2 --apf paper # same draws, Eq. 23 literally
#   formation campaign-report runs/campaigns/obstacles
# Placement: tools/campaign/obstacles.py. Schema: docs/campaigns.md.
name: obstacles
description: static cylinders on a random follower's slot line, pairs with a gap narrower than the formation, movers crossing at 30-100 m/s from random bearings; 5 formations, 2 seeds x 7 draws
scenario: obstacle_field
duration_s: 110
timeout_s: 600
apf: predictive
seeds: [0, 1]
fixed:
  controller: affc
grid:
  obstacle_case: [slot_line, gap_pair, crossing]
  formation: [column, wedge, echelon, diamond, abreast]
random:
  draws: 7
  params:
    obstacle_pick: {dist: uniform, low: 0.0, high: 1.0}           # which follower's slot line
    obstacle_ahead_m: {dist: uniform, low: 8000.0, high: 11000.0} # met 40-55 s into the run
    obstacle_offset_m: {dist: normal, mean: 0.0, std: 60.0, low: -150.0, high: 150.0}
    obstacle_radius_m: {dist: uniform, low: 100.0, high: 300.0}
    obstacle_top_m: {dist: uniform, low: -200.0, high: 1500.0}    # below 0: a top under the formation
    obstacle_gap_m: {dist: uniform, low: 150.0, high: 600.0}      # formations are >= 1000 m wide
    obstacle_speed_m_s: {dist: uniform, low: 30.0, high: 100.0}
    obstacle_bearing_deg: {dist: uniform, low: 0.0, high: 360.0}
