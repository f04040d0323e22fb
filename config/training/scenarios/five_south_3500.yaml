# Training scenario (config/training/training.yaml; docs/tuning.md, "Protocol"): never flown in an evaluation.
# Local frame: x north, y east, h up (m); slot offsets dx forward, dy right, dh up (m).
name: five_south_3500

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0, y_m: 0, h_m: 3500, speed_m_s: 195, heading_deg: 170}}
  - {sysid: 2, role: follower, initial: {x_m: 463.382, y_m: 324.464, h_m: 3480, speed_m_s: 195, heading_deg: 170}}
  - {sysid: 3, role: follower, initial: {x_m: 324.464, y_m: -463.382, h_m: 3515, speed_m_s: 195, heading_deg: 170}}
  - {sysid: 4, role: follower, initial: {x_m: 926.765, y_m: 648.928, h_m: 3490, speed_m_s: 195, heading_deg: 170}}
  - {sysid: 5, role: follower, initial: {x_m: 648.928, y_m: -926.765, h_m: 3525, speed_m_s: 195, heading_deg: 170}}

formations:
  wide_wedge:
    slots:
      2: {dx_m: -400, dy_m: -400}
      3: {dx_m: -400, dy_m: 400}
      4: {dx_m: -800, dy_m: -800}
      5: {dx_m: -800, dy_m: 800}
  tight_wedge:
    slots:
      2: {dx_m: -350, dy_m: -250}
      3: {dx_m: -350, dy_m: 250}
      4: {dx_m: -700, dy_m: -500}
      5: {dx_m: -700, dy_m: 500}

initial_formation: wide_wedge
formation_changes:
  - {t_s: 25.0, formation: tight_wedge}

route:
  waypoints:
    - {x_m: -34812.954, y_m: 6138.463, h_m: 3500, acceptance_radius_m: 1000}
  speed_m_s: 195
  target_radius_m: 1000
  time_limit_s: 130.0

guidance: {controller: affc, apf_mode: predictive}   # no obstacles; the training set flies with apf off
