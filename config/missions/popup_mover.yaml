# A pop-up threat (docs/avoidance.md, "Pop-up threats"): a mover at 1.5 times the formation's
# speed crosses the leader's track, silent until 15 s before its closest approach to the leader.
# Written to check the reaction from the moment the GCS knows; not tuned on.
# Local frame: x north, y east, h up (m); slot offsets: dx forward, dy right, dh up (m).
name: popup_mover

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0,     y_m: 0,    h_m: 3000}}
  - {sysid: 2, role: follower, initial: {x_m: -500,  y_m: -500, h_m: 3000}}
  - {sysid: 3, role: follower, initial: {x_m: -500,  y_m: 500,  h_m: 3000}}
  - {sysid: 4, role: follower, initial: {x_m: -1000, y_m: -1000, h_m: 3000}}
  - {sysid: 5, role: follower, initial: {x_m: -1000, y_m: 1000, h_m: 3000}}

formations:
  wedge:
    slots:
      2: {dx_m: -500,  dy_m: -500}
      3: {dx_m: -500,  dy_m: 500}
      4: {dx_m: -1000, dy_m: -1000}
      5: {dx_m: -1000, dy_m: 1000}

initial_formation: wedge

route:
  waypoints:
    - {x_m: 40000, y_m: 0, h_m: 3000, acceptance_radius_m: 1000}
  speed_m_s: 200
  target_radius_m: 1000
  time_limit_s: 230

moving_obstacles:
  # 300 m/s east (1.5 x 200 m/s), on the leader's track at x = 20 km at t = 100 s, when the
  # leader gets there: first heard at t = 85 s, 15 s before that closest approach.
  - {x_m: 20000, y_m: -30000, vx_m_s: 0, vy_m_s: 300, radius_m: 150, height_m: 5000,
     safe_distance_m: 30, appears_at_s: 85.0}

guidance: {controller: affc, apf_mode: predictive}
