# Training scenario (config/training/training.yaml; docs/tuning.md, "Protocol"): never flown in an evaluation.
# Local frame: x north, y east, h up (m); slot offsets dx forward, dy right, dh up (m).
name: pair_northwest_5200

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0, y_m: 0, h_m: 5200, speed_m_s: 225, heading_deg: 340}}
  - {sysid: 2, role: follower, initial: {x_m: -427.353, y_m: -589.381, h_m: 5225, speed_m_s: 225, heading_deg: 340}}
  - {sysid: 3, role: follower, initial: {x_m: 51.476, y_m: 726.189, h_m: 5180, speed_m_s: 225, heading_deg: 340}}

formations:
  abreast:
    slots:
      2: {dx_m: -200, dy_m: -700}
      3: {dx_m: -200, dy_m: 700}
  staggered:
    slots:
      2: {dx_m: -700, dy_m: -300, dh_m: -50}
      3: {dx_m: -1100, dy_m: 300, dh_m: 50}

initial_formation: abreast
formation_changes:
  - {t_s: 25.0, formation: staggered}

route:
  waypoints:
    - {x_m: 36882.935, y_m: -13424.291, h_m: 5200, acceptance_radius_m: 1000}
  speed_m_s: 225
  target_radius_m: 1000
  time_limit_s: 130.0

guidance: {controller: affc, apf_mode: predictive}   # no obstacles; the training set flies with apf off
