# A vertical pass (docs/avoidance.md, "3-D"): the wedge at 3000 m / 200 m/s meets a cylinder on
# Follower 4's slot line whose top is 60 m below the formation; the predictive field lifts
# Follower 4's slot over it (ddh) instead of swerving. The same as the obstacles campaign's
# slot_line case (tools/campaign/obstacles.py) with formation wedge, pick 0.99, 9 km ahead,
# offset 0, radius 200 m, top -60 m. `formation sim config/missions/vertical_pass.yaml
# --duration 70`: report.md, fig07_trajectories_3d.png.
name: vertical_pass

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   name: leader,    initial: {x_m: 0,     y_m: 0,     h_m: 3000}}
  - {sysid: 2, role: follower, name: follower1, initial: {x_m: -500,  y_m: 500,   h_m: 3000}}
  - {sysid: 3, role: follower, name: follower2, initial: {x_m: -500,  y_m: -500,  h_m: 3000}}
  - {sysid: 4, role: follower, name: follower3, initial: {x_m: -1000, y_m: 1000,  h_m: 3000}}
  - {sysid: 5, role: follower, name: follower4, initial: {x_m: -1000, y_m: -1000, h_m: 3000}}

formations:
  wedge:                               # the paper's Table 4
    slots:
      2: {dx_m: -500,  dy_m: 500}
      3: {dx_m: -500,  dy_m: -500}
      4: {dx_m: -1000, dy_m: 1000}
      5: {dx_m: -1000, dy_m: -1000}

initial_formation: wedge

route:
  waypoints:
    - {x_m: 60000, y_m: 0, h_m: 3000, acceptance_radius_m: 1000}
  speed_m_s: 200
  target_radius_m: 1000
  time_limit_s: 300

static_obstacles:
  - {x_m: 8000, y_m: -1000, height_m: 2940, threat_radius_m: 200, safe_distance_m: 30}

guidance: {controller: affc, apf_mode: predictive}
