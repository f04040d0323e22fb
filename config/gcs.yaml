# Ground station (formation gcs): loop rates, link health, leader route guidance.
guidance_rate_hz: 50.0        # guidance loop, in simulation time
avoidance_rate_hz: 10.0       # APF re-evaluated (30 s look-ahead); its output held in between
telemetry_rate_hz: 50.0       # ATTITUDE and GLOBAL_POSITION_INT requested from every vehicle
nav_report_rate_hz: 5.0       # GPS_RAW_INT and EKF_STATUS_REPORT requested from every vehicle
unused_streams: [LOCAL_POSITION_NED]  # turned off on every vehicle (the GCS does not use them)
heartbeat_timeout_s: 3.0      # no heartbeat this long (simulation time) -> link lost
leader_dead_reckon_s: 10.0    # leader lost: dead-reckon it this long, then command a safe hold
lost_obstacle_s: 60.0         # a lost aircraft stays an obstacle (dead-reckoned) this long
trim_filter_s: 5.0            # followers' alpha trim: the leader's 1-g alpha, low-passed this long
bumpless_max_error_m: 30.0    # take-over within this of the slot is bumpless; farther: fresh start
adsb_obstacle_radius_m: 150.0 # threat radius assumed for ADS-B traffic of a category not below
adsb_emitter_radius_m:        # by ADSB_VEHICLE emitter category (a weight class): an operator's
  LIGHT: 100.0                #   choice, docs/avoidance.md "Pop-up threats"
  SMALL: 100.0
  HIGH_VORTEX_LARGE: 300.0
  HEAVY: 300.0
adsb_obstacle_safe_distance_m: 30.0
adsb_obstacle_height_m: 5000.0
leader:
  k_chi_1_s: 0.3
  max_bank_deg: 45.0
  cross_track_gain_1_m: 0.002
  max_intercept_deg: 45.0
  altitude_time_constant_s: 12.0
  max_gamma_deg: 8.0
  k_gamma: 1.0
  ki_gamma_1_s: 0.3
  k_speed_1_m_s: 0.03
  ki_speed: 0.005
  turn_bank_reserve: 0.2      # route turns fly at 80 % of tan(allowed bank): room to correct
  max_alpha_deg: 12.0
  min_alpha_deg: -3.0         # the alpha the leader may be commanded down to
  alpha_i_limit_deg: 6.0      # the flight-path loop's integral (alpha trim error) at most +-6 deg
  thrust_i_limit: 0.5         # the speed loop's integral (thrust trim error) at most +-0.5
formation_turns:              # leader bank and roll rate the formation allows (docs/turns.md)
  speed_margin: 0.1           # each slot's speed stays 10 % inside the measured envelope
  accel_share: 0.5            # a roll-in may use half a follower's acceleration / deceleration
  max_roll_rate_deg_s: 20.0   # the leader alone (no followers)
nav:                          # navigation health and the tracker's filter (docs/architecture.md)
  recovery_s: 3.0             # a degraded vehicle is healthy again after this long with no fault
  report_timeout_s: 3.0       # no GPS_RAW_INT / EKF_STATUS_REPORT this long (link alive): degraded
  jump_gate_m: 20.0           # a position this far from the tracker's prediction is a jump, at least;
  jump_gate_sigmas: 5.0       #   plus this many reported 1-sigma accuracies (GPS_RAW_INT h_acc / v_acc)
  jump_accel_m_s2: 100.0      #   plus a 10-g manoeuvre over the gap since the last sample (a dt^2 / 2)
  degraded_margin_m: 150.0    # a degraded follower's threat radius in the avoidance (m)
  accuracy_margin_sigmas: 3.0 # any aircraft's threat radius: this many reported h_acc (0 when ideal)
  accel_noise_m_s2: 3.0       # tracker filter: 1-sigma unmodelled acceleration (process noise)
  manoeuvre_noise: 0.5        #   plus this share of the aircraft's turn acceleration (V x turn rate)
  yaw_rate_filter_s: 0.2      # tracker filter: ATTITUDE's turn rate low-passed this long (gyro noise)
