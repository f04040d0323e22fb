# Written for the formation-aware route (docs/turns.md, "Routes"); never tuned on: twelve
# aircraft in a vee 3.2 km wide at 4500 m / 210 m/s heading north, through a right and then a
# left 90-degree turn with no straight leg between them: the corners are 26.1 km apart, just over the
# length the two turns need at this formation's limits (each begins 13 km before its corner).
# Local frame: x north, y east, h up (m); slot offsets: dx forward, dy right, dh up (m).
name: double_turn_wide

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0, y_m: 0, h_m: 4500, speed_m_s: 210, heading_deg: 0}}
  - {sysid: 2, role: follower, initial: {x_m: -250, y_m: 320, h_m: 4500, speed_m_s: 210, heading_deg: 0}}
  - {sysid: 3, role: follower, initial: {x_m: -250, y_m: -320, h_m: 4500, speed_m_s: 210, heading_deg: 0}}
  - {sysid: 4, role: follower, initial: {x_m: -500, y_m: 640, h_m: 4500, speed_m_s: 210, heading_deg: 0}}
  - {sysid: 5, role: follower, initial: {x_m: -500, y_m: -640, h_m: 4500, speed_m_s: 210, heading_deg: 0}}
  - {sysid: 6, role: follower, initial: {x_m: -750, y_m: 960, h_m: 4500, speed_m_s: 210, heading_deg: 0}}
  - {sysid: 7, role: follower, initial: {x_m: -750, y_m: -960, h_m: 4500, speed_m_s: 210, heading_deg: 0}}
  - {sysid: 8, role: follower, initial: {x_m: -1000, y_m: 1280, h_m: 4500, speed_m_s: 210, heading_deg: 0}}
  - {sysid: 9, role: follower, initial: {x_m: -1000, y_m: -1280, h_m: 4500, speed_m_s: 210, heading_deg: 0}}
  - {sysid: 10, role: follower, initial: {x_m: -1250, y_m: 1600, h_m: 4500, speed_m_s: 210, heading_deg: 0}}
  - {sysid: 11, role: follower, initial: {x_m: -1250, y_m: -1600, h_m: 4500, speed_m_s: 210, heading_deg: 0}}
  - {sysid: 12, role: follower, initial: {x_m: -1500, y_m: 0, h_m: 4500, speed_m_s: 210, heading_deg: 0}}

formations:
  vee:
    slots:
      2: {dx_m: -250, dy_m: 320}
      3: {dx_m: -250, dy_m: -320}
      4: {dx_m: -500, dy_m: 640}
      5: {dx_m: -500, dy_m: -640}
      6: {dx_m: -750, dy_m: 960}
      7: {dx_m: -750, dy_m: -960}
      8: {dx_m: -1000, dy_m: 1280}
      9: {dx_m: -1000, dy_m: -1280}
      10: {dx_m: -1250, dy_m: 1600}
      11: {dx_m: -1250, dy_m: -1600}
      12: {dx_m: -1500, dy_m: 0}

initial_formation: vee

# North 20 km, right onto east for 26.1 km, left onto north for 40 km.
route:
  waypoints:
    - {x_m: 20000, y_m: 0, h_m: 4500, acceptance_radius_m: 500}
    - {x_m: 20000, y_m: 26100, h_m: 4500, acceptance_radius_m: 500}
    - {x_m: 60000, y_m: 26100, h_m: 4500, acceptance_radius_m: 1000}
  speed_m_s: 210
  target_radius_m: 1000
  time_limit_s: 520

guidance: {controller: affc, apf_mode: predictive}
