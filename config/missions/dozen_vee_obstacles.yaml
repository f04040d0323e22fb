# Held out for the avoidance (never tuned on): dozen_vee_right's twelve aircraft in a vee 4 km
# wide at 5000 m / 190 m/s heading east, then a 45-degree right turn at 20 km, with a tall
# cylinder on Follower 7's slot line and a pop-up mover crossing the first leg.
name: dozen_vee_obstacles

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0, y_m: 0, h_m: 5000, speed_m_s: 190, heading_deg: 90}}
  - {sysid: 2, role: follower, initial: {x_m: 400, y_m: -400, h_m: 5000, speed_m_s: 190, heading_deg: 90}}
  - {sysid: 3, role: follower, initial: {x_m: -400, y_m: -400, h_m: 5000, speed_m_s: 190, heading_deg: 90}}
  - {sysid: 4, role: follower, initial: {x_m: 800, y_m: -800, h_m: 5000, speed_m_s: 190, heading_deg: 90}}
  - {sysid: 5, role: follower, initial: {x_m: -800, y_m: -800, h_m: 5000, speed_m_s: 190, heading_deg: 90}}
  - {sysid: 6, role: follower, initial: {x_m: 1200, y_m: -1200, h_m: 5000, speed_m_s: 190, heading_deg: 90}}
  - {sysid: 7, role: follower, initial: {x_m: -1200, y_m: -1200, h_m: 5000, speed_m_s: 190, heading_deg: 90}}
  - {sysid: 8, role: follower, initial: {x_m: 1600, y_m: -1600, h_m: 5000, speed_m_s: 190, heading_deg: 90}}
  - {sysid: 9, role: follower, initial: {x_m: -1600, y_m: -1600, h_m: 5000, speed_m_s: 190, heading_deg: 90}}
  - {sysid: 10, role: follower, initial: {x_m: 2000, y_m: -2000, h_m: 5000, speed_m_s: 190, heading_deg: 90}}
  - {sysid: 11, role: follower, initial: {x_m: -2000, y_m: -2000, h_m: 5000, speed_m_s: 190, heading_deg: 90}}
  - {sysid: 12, role: follower, initial: {x_m: -0, y_m: -2400, h_m: 5000, speed_m_s: 190, heading_deg: 90}}

formations:
  vee:
    slots:
      2: {dx_m: -400, dy_m: -400}
      3: {dx_m: -400, dy_m: 400}
      4: {dx_m: -800, dy_m: -800}
      5: {dx_m: -800, dy_m: 800}
      6: {dx_m: -1200, dy_m: -1200}
      7: {dx_m: -1200, dy_m: 1200}
      8: {dx_m: -1600, dy_m: -1600}
      9: {dx_m: -1600, dy_m: 1600}
      10: {dx_m: -2000, dy_m: -2000}
      11: {dx_m: -2000, dy_m: 2000}
      12: {dx_m: -2400, dy_m: 0}

initial_formation: vee

# East 20 km, then 45 degrees right (course 135 deg) for 20 km.
route:
  waypoints:
    - {x_m: 0, y_m: 20000, h_m: 5000, acceptance_radius_m: 500}
    - {x_m: -14142.136, y_m: 34142.136, h_m: 5000, acceptance_radius_m: 1000}
  speed_m_s: 190
  target_radius_m: 1000
  time_limit_s: 260

static_obstacles:
  # on follower 7's slot line (1200 m right of the leader's track), too tall to climb over
  - {x_m: -1230, y_m: 12000, height_m: 8000, threat_radius_m: 220, safe_distance_m: 30}
moving_obstacles:
  # 250 m/s north across the first leg at y = 16 km, at the leader at t = 84 s, heard 16 s before
  - {x_m: -21000, y_m: 16000, vx_m_s: 250, vy_m_s: 0, radius_m: 150, height_m: 7000,
     safe_distance_m: 30, appears_at_s: 68.0}

guidance: {controller: affc, apf_mode: predictive}
