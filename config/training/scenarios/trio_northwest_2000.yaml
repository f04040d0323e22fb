# Training scenario (config/training/training.yaml; docs/tuning.md, "Protocol"): never flown in an evaluation.
# Local frame: x north, y east, h up (m); slot offsets dx forward, dy right, dh up (m).
name: trio_northwest_2000

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0, y_m: 0, h_m: 2000, speed_m_s: 180, heading_deg: 300}}
  - {sysid: 2, role: follower, initial: {x_m: -250.000, y_m: 433.013, h_m: 2030, speed_m_s: 180, heading_deg: 300}}
  - {sysid: 3, role: follower, initial: {x_m: -500.000, y_m: 866.025, h_m: 1970, speed_m_s: 180, heading_deg: 300}}

formations:
  column:
    slots:
      2: {dx_m: -500, dy_m: 0}
      3: {dx_m: -1000, dy_m: 0}
  echelon_left:
    slots:
      2: {dx_m: -350, dy_m: -350}
      3: {dx_m: -700, dy_m: -700}

initial_formation: column
formation_changes:
  - {t_s: 25.0, formation: echelon_left}

route:
  waypoints:
    - {x_m: 16700.000, y_m: -28925.248, h_m: 2000, acceptance_radius_m: 1000}
  speed_m_s: 180
  target_radius_m: 1000
  time_limit_s: 130.0

guidance: {controller: affc, apf_mode: predictive}   # no obstacles; the training set flies with apf off
