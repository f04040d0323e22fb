# Another flight condition: five aircraft at 6000 m and 230 m/s heading south-east (135 deg),
# light turbulence, a column-to-diamond step at t = 40 s, no obstacles.
# Local frame: x north, y east, h up (m); slot offsets: dx forward, dy right, dh up (m).
name: high_diamond

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

# Column along the initial track (135 deg): follower k sits 500 k m behind the leader.
aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0,        y_m: 0,       h_m: 6000, speed_m_s: 230, heading_deg: 135}}
  - {sysid: 2, role: follower, initial: {x_m: 353.553,  y_m: -353.553,  h_m: 5960, speed_m_s: 230, heading_deg: 135}}
  - {sysid: 3, role: follower, initial: {x_m: 707.107,  y_m: -707.107,  h_m: 5970, speed_m_s: 230, heading_deg: 135}}
  - {sysid: 4, role: follower, initial: {x_m: 1060.660, y_m: -1060.660, h_m: 5950, speed_m_s: 230, heading_deg: 135}}
  - {sysid: 5, role: follower, initial: {x_m: 1414.214, y_m: -1414.214, h_m: 5980, speed_m_s: 230, heading_deg: 135}}

formations:
  column:
    slots:
      2: {dx_m: -500,  dy_m: 0}
      3: {dx_m: -1000, dy_m: 0}
      4: {dx_m: -1500, dy_m: 0}
      5: {dx_m: -2000, dy_m: 0}
  diamond:
    slots:
      2: {dx_m: -600,  dy_m: 600}
      3: {dx_m: -600,  dy_m: -600}
      4: {dx_m: -1200, dy_m: 0, dh_m: -60}
      5: {dx_m: -1800, dy_m: 0, dh_m: 0}

initial_formation: column
formation_changes:
  - {t_s: 40.0, formation: diamond}

# 50 km south-east at 230 m/s: about 215 s.
route:
  waypoints:
    - {x_m: -35355.339, y_m: 35355.339, h_m: 6000, acceptance_radius_m: 1000}
  speed_m_s: 230
  target_radius_m: 1000
  time_limit_s: 240

world: {turbulence: light}

guidance: {controller: affc, apf_mode: predictive}
