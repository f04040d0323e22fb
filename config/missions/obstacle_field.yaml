# The random-obstacle campaign's base flight (config/campaigns/obstacles.yaml, docs/avoidance.md):
# leader + 4 followers at 3000 m / 200 m/s flying north, no obstacles of its own. A campaign run
# picks one formation (run parameter `formation`: the followers start in its slots and keep it)
# and places obstacles on the formation's path (tools/campaign/obstacles.py).
# Local frame: x north, y east, h up (m); slot offsets: dx forward, dy right, dh up (m).
name: obstacle_field

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   name: leader,    initial: {x_m: 0,     y_m: 0, h_m: 3000}}
  - {sysid: 2, role: follower, name: follower1, initial: {x_m: -500,  y_m: 0, h_m: 3000}}
  - {sysid: 3, role: follower, name: follower2, initial: {x_m: -1000, y_m: 0, h_m: 3000}}
  - {sysid: 4, role: follower, name: follower3, initial: {x_m: -1500, y_m: 0, h_m: 3000}}
  - {sysid: 5, role: follower, name: follower4, initial: {x_m: -2000, y_m: 0, h_m: 3000}}

formations:
  column:
    slots:
      2: {dx_m: -500,  dy_m: 0}
      3: {dx_m: -1000, dy_m: 0}
      4: {dx_m: -1500, dy_m: 0}
      5: {dx_m: -2000, dy_m: 0}
  wedge:                               # the paper's Table 4
    slots:
      2: {dx_m: -500,  dy_m: 500}
      3: {dx_m: -500,  dy_m: -500}
      4: {dx_m: -1000, dy_m: 1000}
      5: {dx_m: -1000, dy_m: -1000}
  echelon:                             # echelon right, 400 m steps
    slots:
      2: {dx_m: -400,  dy_m: 400}
      3: {dx_m: -800,  dy_m: 800}
      4: {dx_m: -1200, dy_m: 1200}
      5: {dx_m: -1600, dy_m: 1600}
  diamond:                             # stacked diamond: the trail one 150 m below
    slots:
      2: {dx_m: -500,  dy_m: -500}
      3: {dx_m: -500,  dy_m: 500}
      4: {dx_m: -1000, dy_m: 0, dh_m: -150}
      5: {dx_m: -1500, dy_m: 0}
  abreast:                             # line abreast, 500 m apart
    slots:
      2: {dx_m: 0, dy_m: -1000}
      3: {dx_m: 0, dy_m: -500}
      4: {dx_m: 0, dy_m: 500}
      5: {dx_m: 0, dy_m: 1000}

initial_formation: column

route:
  waypoints:
    - {x_m: 60000, y_m: 0, h_m: 3000, acceptance_radius_m: 1000}
  speed_m_s: 200
  target_radius_m: 1000
  time_limit_s: 300

guidance: {controller: affc, apf_mode: predictive}
