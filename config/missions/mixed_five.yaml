# Written for the mixed-type formation (docs/turns.md, "Mixed types"); never tuned on: an f15
# leading two A-4s and two F-4Ns at 2500 m / 190 m/s heading 060, inside every type's envelope.
# A vee opens to an echelon left at t = 40 s, then a 60-degree left turn onto 000.
# Local frame: x north, y east, h up (m); slot offsets: dx forward, dy right, dh up (m).
name: mixed_five

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

# the vee along the initial track (060): slot (dx, dy) at x = dx cos 60 - dy sin 60,
# y = dx sin 60 + dy cos 60
aircraft:
  - {sysid: 1, role: leader,   model: f15, initial: {x_m: 0,       y_m: 0,       h_m: 2500, speed_m_s: 190, heading_deg: 60}}
  - {sysid: 2, role: follower, model: A4,  initial: {x_m: -409.8,  y_m: -109.8,  h_m: 2500, speed_m_s: 190, heading_deg: 60}}
  - {sysid: 3, role: follower, model: F4N, initial: {x_m: 109.8,   y_m: -409.8,  h_m: 2500, speed_m_s: 190, heading_deg: 60}}
  - {sysid: 4, role: follower, model: A4,  initial: {x_m: -819.6,  y_m: -219.6,  h_m: 2500, speed_m_s: 190, heading_deg: 60}}
  - {sysid: 5, role: follower, model: F4N, initial: {x_m: 219.6,   y_m: -819.6,  h_m: 2500, speed_m_s: 190, heading_deg: 60}}

formations:
  vee:
    slots:
      2: {dx_m: -300, dy_m: 300}
      3: {dx_m: -300, dy_m: -300}
      4: {dx_m: -600, dy_m: 600}
      5: {dx_m: -600, dy_m: -600}
  echelon_left:
    slots:
      2: {dx_m: -300, dy_m: -300}
      3: {dx_m: -600, dy_m: -600}
      4: {dx_m: -900, dy_m: -900}
      5: {dx_m: -1200, dy_m: -1200}

initial_formation: vee
formation_changes:
  - {t_s: 40.0, formation: echelon_left}

# 30 km on 060, then 60 degrees left onto 000 for 35 km: about 340 s.
route:
  waypoints:
    - {x_m: 15000, y_m: 25980.762, h_m: 2500, acceptance_radius_m: 500}
    - {x_m: 50000, y_m: 25980.762, h_m: 2500, acceptance_radius_m: 1000}
  speed_m_s: 190
  target_radius_m: 1000
  time_limit_s: 400

guidance: {controller: affc, apf_mode: predictive}
