# The paper's scenario with navigation faults on Follower 2 (sysid 3): a 50 m GNSS glitch for 5 s
# and its GNSS lost for 30 s (docs/vehicle.md, "Faults"); otherwise paper_wedge.yaml.
# The paper's scenario (Gong et al., Drones 2024, 8(8), 344), as decoded in docs/model.md.
# Local frame: x north, y east, h up (m) about the geodetic origin below.
# Formation offsets: dx forward along the leader's ground track, dy right, dh up (m).
name: paper_nav_faults

# The paper's experiment: every aircraft reports its true state (no sensor models).
sensors: ideal

origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}   # 31.2 N, 121.5 E, 0 m (WGS-84)

# Table 3, initial states: all at 200 m/s, heading 0 (north), level, trimmed.
aircraft:
  - {sysid: 1, role: leader,   name: leader1,   initial: {x_m: 0,     y_m: 0, h_m: 3000, speed_m_s: 200, heading_deg: 0}}
  - {sysid: 2, role: follower, name: follower1, initial: {x_m: -500,  y_m: 0, h_m: 2950, speed_m_s: 200, heading_deg: 0}}
  - {sysid: 3, role: follower, name: follower2, initial: {x_m: -1000, y_m: 0, h_m: 2960, speed_m_s: 200, heading_deg: 0}}
  - {sysid: 4, role: follower, name: follower3, initial: {x_m: -1500, y_m: 0, h_m: 2970, speed_m_s: 200, heading_deg: 0}}
  - {sysid: 5, role: follower, name: follower4, initial: {x_m: -2000, y_m: 0, h_m: 2950, speed_m_s: 200, heading_deg: 0}}

formations:
  # Initial formation: follower k holds dx = -500 k, dy = 0, dh = 0 (they climb to the leader's altitude).
  column:
    slots:
      2: {dx_m: -500,  dy_m: 0, dh_m: 0}
      3: {dx_m: -1000, dy_m: 0, dh_m: 0}
      4: {dx_m: -1500, dy_m: 0, dh_m: 0}
      5: {dx_m: -2000, dy_m: 0, dh_m: 0}
  # Table 4 (signs reconstructed, docs/model.md): F1/F3 to the right (+y), F2/F4 to the left.
  wedge:
    slots:
      2: {dx_m: -500,  dy_m: 500,   dh_m: 0}
      3: {dx_m: -500,  dy_m: -500,  dh_m: 0}
      4: {dx_m: -1000, dy_m: 1000,  dh_m: 0}
      5: {dx_m: -1000, dy_m: -1000, dh_m: 0}

initial_formation: column
formation_changes:
  - {t_s: 50.0, formation: wedge}     # column -> wedge at t = 50 s (Table 7 measures this step)

# Leader route: from its start (0, 0, 3000) to the target (70000, 0, 3000); the run ends when the
# leader is within 1 km of the target or at t = 420 s.
route:
  waypoints:
    - {x_m: 70000, y_m: 0, h_m: 3000, acceptance_radius_m: 1000}
  speed_m_s: 200
  target_radius_m: 1000
  time_limit_s: 420

# Table 5: vertical cylinders from the ground to their height; distances are to the threat surface.
static_obstacles:
  - {x_m: 35000, y_m: 250,   height_m: 4000, threat_radius_m: 200, safe_distance_m: 30}   # obstacle 1
  - {x_m: 38000, y_m: -1000, height_m: 4500, threat_radius_m: 200, safe_distance_m: 30}   # obstacle 2
moving_obstacles:
  # obstacle 3: 50 m/s towards +y, reaches y = 0 at t = 308 s (crosses the track near x = 60 km).
  - {x_m: 60000, y_m: -15400, vx_m_s: 0, vy_m_s: 50, radius_m: 150, height_m: 5000, safe_distance_m: 30}

world:
  wind_north_m_s: 0
  wind_east_m_s: 0
  wind_down_m_s: 0
  turbulence: none
  adsb_range_m: 20000       # ADS-B receiver range of every aircraft

guidance: {controller: affc, apf_mode: predictive}
links: null                 # no link impairment profile
min_separation_m: 100       # every pair of aircraft keeps >= 100 m for the whole run

faults:
  - {t_s: 100.0, sysid: 3, kind: gnss_glitch, duration_s: 5.0, north_m: 50.0}
  - {t_s: 180.0, sysid: 3, kind: gnss_lost, duration_s: 30.0}
