# Follower 2 (sysid 3) alone. Reduced paper scenario for controller tuning (tools/tuning/tune.py, docs/tuning.md): the paper's five
# aircraft, formations and t = 50 s column -> wedge change (config/missions/paper_wedge.yaml), but
# no obstacles and a 150 s limit (the formation-change metrics are judged on [50, 150] s, before
# the first obstacle). Local frame: x north, y east, h up (m); slot offsets dx fwd, dy right, dh up.
name: tune_f2

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   name: leader1,   initial: {x_m: 0,     y_m: 0, h_m: 3000, speed_m_s: 200, heading_deg: 0}}
  - {sysid: 3, role: follower, name: follower2, initial: {x_m: -1000, y_m: 0, h_m: 2960, speed_m_s: 200, heading_deg: 0}}

formations:
  column:
    slots:
      3: {dx_m: -1000, dy_m: 0, dh_m: 0}
  wedge:
    slots:
      3: {dx_m: -500,  dy_m: -500,  dh_m: 0}

initial_formation: column
formation_changes:
  - {t_s: 50.0, formation: wedge}

route:
  waypoints:
    - {x_m: 70000, y_m: 0, h_m: 3000, acceptance_radius_m: 1000}
  speed_m_s: 200
  target_radius_m: 1000
  time_limit_s: 150

world:
  wind_north_m_s: 0
  wind_east_m_s: 0
  wind_down_m_s: 0
  turbulence: none
  adsb_range_m: 20000

guidance: {controller: affc, apf_mode: predictive}   # no obstacles here; tools.tuning.tune flies with --apf off
