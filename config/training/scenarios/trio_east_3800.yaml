# Training scenario (config/training/training.yaml; docs/tuning.md, "Protocol"): never flown in an evaluation.
# Local frame: x north, y east, h up (m); slot offsets dx forward, dy right, dh up (m).
name: trio_east_3800

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0, y_m: 0, h_m: 3800, speed_m_s: 205, heading_deg: 90}}
  - {sysid: 2, role: follower, initial: {x_m: -0.000, y_m: -600.000, h_m: 3770, speed_m_s: 205, heading_deg: 90}}
  - {sysid: 3, role: follower, initial: {x_m: -0.000, y_m: -1200.000, h_m: 3820, speed_m_s: 205, heading_deg: 90}}

formations:
  column:
    slots:
      2: {dx_m: -600, dy_m: 0}
      3: {dx_m: -1200, dy_m: 0}
  echelon_right:
    slots:
      2: {dx_m: -400, dy_m: 400}
      3: {dx_m: -800, dy_m: 800}

initial_formation: column
formation_changes:
  - {t_s: 25.0, formation: echelon_right}

route:
  waypoints:
    - {x_m: 0.000, y_m: 36650.000, h_m: 3800, acceptance_radius_m: 1000}
  speed_m_s: 205
  target_radius_m: 1000
  time_limit_s: 130.0

guidance: {controller: affc, apf_mode: predictive}   # no obstacles; the training set flies with apf off
