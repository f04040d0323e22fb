# A small scenario for quick runs and tests: leader + 2 followers, one static obstacle, ~120 s.
# Local frame: x north, y east, h up (m); slot offsets: dx forward, dy right, dh up (m).
name: quick_trio

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   name: leader,  initial: {x_m: 0,    y_m: 0, h_m: 3000}}
  - {sysid: 2, role: follower, name: left,    initial: {x_m: -500, y_m: 0, h_m: 2950}}
  - {sysid: 3, role: follower, name: right,   initial: {x_m: -1000, y_m: 0, h_m: 2970}}
  # speed_m_s defaults to 200, heading_deg to 0 (north), mode to GUIDED

formations:
  column:
    slots:
      2: {dx_m: -500,  dy_m: 0}      # dh_m defaults to 0
      3: {dx_m: -1000, dy_m: 0}
  vee:
    slots:
      2: {dx_m: -500, dy_m: -500}
      3: {dx_m: -500, dy_m: 500}

initial_formation: column
formation_changes:
  - {t_s: 30.0, formation: vee}

# 24 km north at 200 m/s: about 115 s until the leader is within 1 km of the target.
route:
  waypoints:
    - {x_m: 24000, y_m: 0, h_m: 3000, acceptance_radius_m: 1000}
  speed_m_s: 200
  target_radius_m: 1000
  time_limit_s: 150

static_obstacles:
  # Right of the track at x = 15 km: its threat surface (y 500..900 m) touches the vee's right
  # slot (dy +500 m), so follower 3 has to avoid it while the leader passes 500 m clear.
  - {x_m: 15000, y_m: 700, height_m: 4000, threat_radius_m: 200, safe_distance_m: 30}

guidance: {controller: affc, apf_mode: predictive}
