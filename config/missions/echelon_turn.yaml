# A turn: seven aircraft in a right echelon 1.8 km wide at 4000 m / 210 m/s, north, then a
# 60-degree left turn at x = 25 km onto a north-west leg.
# Local frame: x north, y east, h up (m); slot offsets: dx forward, dy right, dh up (m).
name: echelon_turn

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0,     y_m: 0,    h_m: 4000, speed_m_s: 210}}
  - {sysid: 2, role: follower, initial: {x_m: -300,  y_m: 300,  h_m: 4000, speed_m_s: 210}}
  - {sysid: 3, role: follower, initial: {x_m: -600,  y_m: 600,  h_m: 4000, speed_m_s: 210}}
  - {sysid: 4, role: follower, initial: {x_m: -900,  y_m: 900,  h_m: 4000, speed_m_s: 210}}
  - {sysid: 5, role: follower, initial: {x_m: -1200, y_m: 1200, h_m: 4000, speed_m_s: 210}}
  - {sysid: 6, role: follower, initial: {x_m: -1500, y_m: 1500, h_m: 4000, speed_m_s: 210}}
  - {sysid: 7, role: follower, initial: {x_m: -1800, y_m: 1800, h_m: 4000, speed_m_s: 210}}

formations:
  echelon:
    slots:
      2: {dx_m: -300,  dy_m: 300}
      3: {dx_m: -600,  dy_m: 600}
      4: {dx_m: -900,  dy_m: 900}
      5: {dx_m: -1200, dy_m: 1200}
      6: {dx_m: -1500, dy_m: 1500}
      7: {dx_m: -1800, dy_m: 1800}

initial_formation: echelon

# North 25 km, then 60 degrees left (course 300 deg) for 25 km.
route:
  waypoints:
    - {x_m: 25000, y_m: 0, h_m: 4000, acceptance_radius_m: 500}
    - {x_m: 37500, y_m: -21650.635, h_m: 4000, acceptance_radius_m: 1000}
  speed_m_s: 210
  target_radius_m: 1000
  time_limit_s: 260

guidance: {controller: affc, apf_mode: predictive}
