# Three aircraft at 4500 m and 190 m/s heading north-east: column -> vee at t = 30 s, then a 90-degree right turn
# about 28 km out (a held-out evaluation scenario of `formation compare --family`, docs/tuning.md).
# Local frame: x north, y east, h up (m); slot offsets dx forward, dy right, dh up (m).
name: trio_turn

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0, y_m: 0, h_m: 4500, speed_m_s: 190, heading_deg: 45}}
  - {sysid: 2, role: follower, initial: {x_m: -353.553, y_m: -353.553, h_m: 4475, speed_m_s: 190, heading_deg: 45}}
  - {sysid: 3, role: follower, initial: {x_m: -707.107, y_m: -707.107, h_m: 4525, speed_m_s: 190, heading_deg: 45}}

formations:
  column:
    slots:
      2: {dx_m: -500, dy_m: 0}
      3: {dx_m: -1000, dy_m: 0}
  vee:
    slots:
      2: {dx_m: -450, dy_m: -450}
      3: {dx_m: -450, dy_m: 450}

initial_formation: column
formation_changes:
  - {t_s: 30.0, formation: vee}

route:
  waypoints:
    - {x_m: 19798.990, y_m: 19798.990, h_m: 4500, acceptance_radius_m: 1000}
    - {x_m: 8485.281, y_m: 31112.698, h_m: 4500, acceptance_radius_m: 1000}
  speed_m_s: 190
  target_radius_m: 1000
  time_limit_s: 260.0

guidance: {controller: affc, apf_mode: predictive}
