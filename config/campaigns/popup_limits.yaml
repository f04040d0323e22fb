# The avoidance's operating limits against pop-up crossing threats (docs/avoidance.md,
# "Operating limits"): 540 runs of 50 s on obstacle_field (5 aircraft, 3000 m, 200 m/s), a mover
# crossing a random follower's slot line, first heard obstacle_detect_s before it gets there,
# of one of three ADS-B emitter categories drawn per draw (threat radius 100, 150 or 300 m,
# config/gcs.yaml). ~47 min on 2 workers.
#   formation campaign config/campaigns/popup_limits.yaml --workers 2
#   formation campaign config/campaigns/popup_limits.yaml --workers 2 --apf paper --draws 3
#   formation campaign-report runs/campaigns/popup_limits
# The report draws the runs over (threat speed, warning) with the analytic boundary
# (tools/campaign/limits.py). Not tuned on: written for the map.
name: popup_limits
description: pop-up movers of 100-300 m threat radius at 0.5-2x the formation's speed from crossing angles 30-330 deg, heard 4-24 s before they meet a random follower's slot; 3 formations of 0-2 km width, 9 draws
scenario: obstacle_field
duration_s: 50
timeout_s: 600
apf: predictive
seeds: [0]
fixed:
  controller: affc
  obstacle_case: crossing
  obstacle_ahead_m: 8000.0       # met 40 s into the run
  obstacle_top_m: 1500.0         # far above the formation: no vertical escape
grid:
  obstacle_speed_m_s: [100.0, 200.0, 300.0, 400.0]
  obstacle_detect_s: [4.0, 8.0, 12.0, 16.0, 24.0]
  formation: [column, wedge, abreast]
random:
  draws: 9
  params:
    obstacle_pick: {dist: uniform, low: 0.0, high: 1.0}
    obstacle_offset_m: {dist: normal, mean: 0.0, std: 60.0, low: -150.0, high: 150.0}
    obstacle_bearing_deg: {dist: uniform, low: 30.0, high: 330.0}
    obstacle_emitter: {dist: choice, values: [LIGHT, POINT_OBSTACLE, HEAVY]}   # 100 / 150 / 300 m
