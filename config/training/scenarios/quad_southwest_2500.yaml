# Training scenario (config/training/training.yaml; docs/tuning.md, "Protocol"): never flown in an evaluation.
# Local frame: x north, y east, h up (m); slot offsets dx forward, dy right, dh up (m).
name: quad_southwest_2500

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0, y_m: 0, h_m: 2500, speed_m_s: 185, heading_deg: 225}}
  - {sysid: 2, role: follower, initial: {x_m: 141.421, y_m: 565.685, h_m: 2520, speed_m_s: 185, heading_deg: 225}}
  - {sysid: 3, role: follower, initial: {x_m: 565.685, y_m: 141.421, h_m: 2475, speed_m_s: 185, heading_deg: 225}}
  - {sysid: 4, role: follower, initial: {x_m: 707.107, y_m: 707.107, h_m: 2530, speed_m_s: 185, heading_deg: 225}}

formations:
  line:
    slots:
      2: {dx_m: -500, dy_m: -300}
      3: {dx_m: -500, dy_m: 300}
      4: {dx_m: -1000, dy_m: 0}
  trail:
    slots:
      2: {dx_m: -400, dy_m: 0}
      3: {dx_m: -800, dy_m: 0}
      4: {dx_m: -1200, dy_m: 0, dh_m: 40}

initial_formation: line
formation_changes:
  - {t_s: 25.0, formation: trail}

route:
  waypoints:
    - {x_m: -24076.986, y_m: -24076.986, h_m: 2500, acceptance_radius_m: 1000}
  speed_m_s: 185
  target_radius_m: 1000
  time_limit_s: 130.0

guidance: {controller: affc, apf_mode: predictive}   # no obstacles; the training set flies with apf off
