# Large vertical steps at another flight condition: five aircraft at 9000 m and 250 m/s heading
# 200 deg, light turbulence and a crosswind, a wedge-to-stacked-column change at t = 40 s
# (slots 120-200 m up or down) and back to the wedge at t = 150 s. Not in the training set;
# written to check that a formation change's step does not wind up the integrators
# (docs/turns.md, "Integral action"). No obstacles.
# Local frame: x north, y east, h up (m); slot offsets: dx forward, dy right, dh up (m).
name: stack_9000

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}

aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0,    y_m: 0,    h_m: 9000, speed_m_s: 250, heading_deg: 200}}
  - {sysid: 2, role: follower, initial: {x_m: 299,  y_m: 641,  h_m: 8980, speed_m_s: 250, heading_deg: 200}}
  - {sysid: 3, role: follower, initial: {x_m: 641,  y_m: -299, h_m: 9020, speed_m_s: 250, heading_deg: 200}}
  - {sysid: 4, role: follower, initial: {x_m: 598,  y_m: 1282, h_m: 9015, speed_m_s: 250, heading_deg: 200}}
  - {sysid: 5, role: follower, initial: {x_m: 1282, y_m: -598, h_m: 8985, speed_m_s: 250, heading_deg: 200}}

formations:
  wedge:
    slots:
      2: {dx_m: -500,  dy_m: -500}
      3: {dx_m: -500,  dy_m: 500}
      4: {dx_m: -1000, dy_m: -1000}
      5: {dx_m: -1000, dy_m: 1000}
  stack:
    slots:
      2: {dx_m: -400,  dy_m: 0, dh_m: 150}
      3: {dx_m: -800,  dy_m: 0, dh_m: -120}
      4: {dx_m: -1200, dy_m: 0, dh_m: 200}
      5: {dx_m: -1600, dy_m: 0, dh_m: -180}

initial_formation: wedge
formation_changes:
  - {t_s: 40.0, formation: stack}
  - {t_s: 150.0, formation: wedge}

# 70 km on 200 deg at 250 m/s: about 280 s.
route:
  waypoints:
    - {x_m: -65779, y_m: -23941, h_m: 9000, acceptance_radius_m: 1000}
  speed_m_s: 250
  target_radius_m: 1000
  time_limit_s: 300

world: {turbulence: light, wind_north_m_s: -4, wind_east_m_s: 9}

guidance: {controller: affc, apf_mode: predictive}
