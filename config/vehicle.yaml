# Vehicle (formation vehicle): plant rate, default start state, telemetry and endpoint limits.
rate_hz: 120.0              # JSBSim step rate, Hz (the NDI runs every step)
initial_speed_m_s: 200.0    # used when no scenario is given (scenario origin, heading north)
initial_alt_m: 3000.0
initial_heading_deg: 0.0
streams:                    # default rates, Hz; SET_MESSAGE_INTERVAL / REQUEST_DATA_STREAM change them
  attitude_hz: 50.0
  global_position_int_hz: 50.0
  local_position_ned_hz: 50.0
  vfr_hud_hz: 10.0
  sys_status_hz: 1.0
  heartbeat_hz: 1.0
  mission_current_hz: 1.0
  adsb_vehicle_hz: 2.0
  # ArduPlane's default set at its SRx_ defaults (EXT_STAT, RC_CHAN, EXTRA3: 1 Hz); docs/vehicle.md
  gps_raw_int_hz: 1.0
  nav_controller_output_hz: 1.0
  servo_output_raw_hz: 1.0
  ekf_status_report_hz: 1.0
  home_position_hz: 0.2       # ArduPilot sends it on request and on change; streamed slowly too
max_peers: 8                # distinct UDP peers answered at once (GCS, MAVProxy, QGC, ...)
peer_timeout_s: 10.0        # a peer silent this long stops receiving telemetry
max_mission_items: 700      # larger uploads get MAV_MISSION_NO_SPACE
wp_acceptance_radius_m: 500.0  # AUTO default when an item's param2 is 0
adsb_range_m: 20000.0       # ADS-B receiver range for ADSB_VEHICLE
