# Another flight condition: four aircraft at 1500 m and 170 m/s heading west (270 deg),
# a steady wind from the south-west, a column-to-echelon step at t = 40 s, no obstacles.
# Local frame: x north, y east, h up (m); slot offsets: dx forward, dy right, dh up (m).
name: low_slow

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0, y_m: 0,    h_m: 1500, speed_m_s: 170, heading_deg: 270}}
  - {sysid: 2, role: follower, initial: {x_m: 0, y_m: 400,  h_m: 1470, speed_m_s: 170, heading_deg: 270}}
  - {sysid: 3, role: follower, initial: {x_m: 0, y_m: 800,  h_m: 1530, speed_m_s: 170, heading_deg: 270}}
  - {sysid: 4, role: follower, initial: {x_m: 0, y_m: 1200, h_m: 1480, speed_m_s: 170, heading_deg: 270}}

formations:
  column:
    slots:
      2: {dx_m: -400,  dy_m: 0}
      3: {dx_m: -800,  dy_m: 0}
      4: {dx_m: -1200, dy_m: 0}
  echelon_left:
    slots:
      2: {dx_m: -300, dy_m: -400, dh_m: 30}
      3: {dx_m: -600, dy_m: -800, dh_m: 60}
      4: {dx_m: -900, dy_m: -1200, dh_m: 90}

initial_formation: column
formation_changes:
  - {t_s: 40.0, formation: echelon_left}

# 34 km west at 170 m/s: about 200 s.
route:
  waypoints:
    - {x_m: 0, y_m: -34000, h_m: 1500, acceptance_radius_m: 1000}
  speed_m_s: 170
  target_radius_m: 1000
  time_limit_s: 240

world: {wind_north_m_s: 6, wind_east_m_s: 8}

guidance: {controller: affc, apf_mode: predictive}
