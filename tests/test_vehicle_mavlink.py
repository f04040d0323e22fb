"""The vehicle's MAVLink endpoint (docs/vehicle.md), in lockstep over encoded bytes."""

import math

import numpy as np
from pymavlink import mavutil

from tests.lockstep import Lockstep, mavlink2
from mission.modes import Mode

M = mavlink2


def acks(ls, command):
    return [a for a in ls.client.of_type("COMMAND_ACK") if a.command == command]


def test_heartbeat_names_modes_like_arduplane():
    ls = Lockstep()
    ls.run(1.1)
    hb = ls.client.of_type("HEARTBEAT")[-1]
    assert hb.type == M.MAV_TYPE_FIXED_WING and hb.autopilot == M.MAV_AUTOPILOT_ARDUPILOTMEGA
    assert hb.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED
    assert hb.base_mode & M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
    assert mavutil.mode_mapping_bynumber(M.MAV_TYPE_FIXED_WING)[hb.custom_mode] == "GUIDED"
    for name in ("LOITER", "CIRCLE", "RTL", "AUTO", "CRUISE", "FBWA", "GUIDED"):
        number = mavutil.mode_mapping_byname(M.MAV_TYPE_FIXED_WING)[name]
        ls.set_mode(number)
        ls.run(1.05)
        if name == "AUTO":  # no mission stored: MISSION-less AUTO still flies (loiters)
            pass
        assert ls.client.of_type("HEARTBEAT")[-1].custom_mode == number, name


def test_set_mode_message_and_bad_mode():
    ls = Lockstep()
    ls.send(M.MAVLink_set_mode_message(1, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, Mode.LOITER))
    assert ls.vehicle.mode == Mode.LOITER
    ls.set_mode(99)
    assert acks(ls, M.MAV_CMD_DO_SET_MODE)[-1].result == M.MAV_RESULT_DENIED
    ls.send(ls.command_long(M.MAV_CMD_DO_SET_MODE, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, math.nan))
    assert acks(ls, M.MAV_CMD_DO_SET_MODE)[-1].result == M.MAV_RESULT_DENIED
    assert ls.vehicle.mode == Mode.LOITER


def test_unknown_command_unsupported_and_wrong_target_dropped():
    ls = Lockstep()
    ls.send(ls.command_long(M.MAV_CMD_DO_DIGICAM_CONTROL))
    assert acks(ls, M.MAV_CMD_DO_DIGICAM_CONTROL)[-1].result == M.MAV_RESULT_UNSUPPORTED
    n = len(ls.client.of_type("COMMAND_ACK"))
    ls.send(ls.command_long(M.MAV_CMD_DO_SET_MODE, 1, Mode.RTL, target=7))
    assert len(ls.client.of_type("COMMAND_ACK")) == n and ls.vehicle.mode == Mode.GUIDED
    assert ls.vehicle.counters["rx_wrong_target"] == 1


def test_command_int_and_arm_disarm():
    ls = Lockstep()
    ls.send(M.MAVLink_command_int_message(1, 1, 0, M.MAV_CMD_DO_SET_MODE, 0, 0,
                                          M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, Mode.CIRCLE, 0, 0,
                                          0, 0, 0))
    assert ls.vehicle.mode == Mode.CIRCLE
    ls.send(ls.command_long(M.MAV_CMD_COMPONENT_ARM_DISARM, 1))
    assert acks(ls, 400)[-1].result == M.MAV_RESULT_ACCEPTED
    ls.send(ls.command_long(M.MAV_CMD_COMPONENT_ARM_DISARM, 0))
    assert acks(ls, 400)[-1].result == M.MAV_RESULT_DENIED and ls.vehicle.armed


def test_request_message_autopilot_version_and_home():
    ls = Lockstep()
    ls.send(ls.command_long(M.MAV_CMD_REQUEST_MESSAGE, M.MAVLINK_MSG_ID_AUTOPILOT_VERSION))
    av = ls.client.of_type("AUTOPILOT_VERSION")[-1]
    assert av.capabilities & M.MAV_PROTOCOL_CAPABILITY_MAVLINK2
    assert av.capabilities & M.MAV_PROTOCOL_CAPABILITY_MISSION_INT
    ls.send(ls.command_long(M.MAV_CMD_REQUEST_MESSAGE, M.MAVLINK_MSG_ID_HOME_POSITION))
    ls.send(ls.command_long(M.MAV_CMD_GET_HOME_POSITION))
    homes = ls.client.of_type("HOME_POSITION")
    assert len(homes) == 2 and abs(homes[0].latitude * 1e-7 - 31.2) < 1e-6
    ls.send(ls.command_long(M.MAV_CMD_REQUEST_MESSAGE, 9999))
    assert acks(ls, M.MAV_CMD_REQUEST_MESSAGE)[-1].result == M.MAV_RESULT_UNSUPPORTED


def test_a_requested_message_follows_its_ack_as_ardupilot_sends_it():
    ls = Lockstep()
    for cmd, param1, reply in ((M.MAV_CMD_REQUEST_MESSAGE, M.MAVLINK_MSG_ID_AUTOPILOT_VERSION,
                                "AUTOPILOT_VERSION"),
                               (M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, 1, "AUTOPILOT_VERSION"),
                               (M.MAV_CMD_GET_HOME_POSITION, 0, "HOME_POSITION")):
        n = len(ls.client.received)
        ls.send(ls.command_long(cmd, param1))
        kinds = [(m.get_type(), getattr(m, "command", None)) for m in ls.client.received[n:]
                 if m.get_type() in ("COMMAND_ACK", reply)]
        assert kinds == [("COMMAND_ACK", cmd), (reply, None)], kinds


def test_set_message_interval_and_request_data_stream():
    ls = Lockstep()
    ls.send(ls.command_long(M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_ATTITUDE, 100000))
    assert acks(ls, M.MAV_CMD_SET_MESSAGE_INTERVAL)[-1].result == M.MAV_RESULT_ACCEPTED
    n0 = len(ls.client.of_type("ATTITUDE"))
    ls.run(2.0)
    assert abs(len(ls.client.of_type("ATTITUDE")) - n0 - 20) <= 1
    ls.send(ls.command_long(M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_ATTITUDE, -1))
    n1 = len(ls.client.of_type("ATTITUDE"))
    ls.run(1.0)
    assert len(ls.client.of_type("ATTITUDE")) == n1
    ls.send(M.MAVLink_request_data_stream_message(1, 1, M.MAV_DATA_STREAM_EXTRA2, 2, 1))
    n2 = len(ls.client.of_type("VFR_HUD"))
    ls.run(2.0)
    assert abs(len(ls.client.of_type("VFR_HUD")) - n2 - 4) <= 1
    ls.send(ls.command_long(M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_ATTITUDE, math.nan))
    assert acks(ls, M.MAV_CMD_SET_MESSAGE_INTERVAL)[-1].result == M.MAV_RESULT_DENIED


def test_default_stream_rates_and_time_boot_is_sim_time():
    ls = Lockstep()
    ls.run(2.0)
    att = ls.client.of_type("ATTITUDE")
    assert 99 <= len(att) <= 101
    assert abs(att[-1].time_boot_ms / 1000.0 - ls.t) < 0.03
    assert 99 <= len(ls.client.of_type("GLOBAL_POSITION_INT")) <= 101
    assert 99 <= len(ls.client.of_type("LOCAL_POSITION_NED")) <= 101
    assert 19 <= len(ls.client.of_type("VFR_HUD")) <= 21
    lp = ls.client.of_type("LOCAL_POSITION_NED")[-1]
    assert abs(lp.z + 3000.0) < 5 and abs(lp.vx - 200.0) < 3


def test_parameter_protocol():
    ls = Lockstep()
    ls.send(M.MAVLink_param_request_list_message(1, 1))
    ls.run(1.0)
    values = ls.client.of_type("PARAM_VALUE")
    names = {v.param_id for v in values}
    assert {"FS_SHORT_TIMEOUT", "FS_LONG_TIMEOUT", "FS_SHORT_ACTN", "FS_LONG_ACTN",
            "NDI_P_BW", "SR_ATTITUDE_HZ"} <= names
    assert len(names) == values[0].param_count
    ls.send(M.MAVLink_param_set_message(1, 1, b"FS_SHORT_TIMEOUT", 2.5, M.MAV_PARAM_TYPE_REAL32))
    assert ls.client.of_type("PARAM_VALUE")[-1].param_value == 2.5
    assert ls.vehicle.failsafe.cfg.short_timeout_s == 2.5
    for bad in (math.nan, math.inf, -1.0, 1e9):
        ls.send(M.MAVLink_param_set_message(1, 1, b"FS_SHORT_TIMEOUT", bad, 9))
        assert ls.client.of_type("PARAM_VALUE")[-1].param_value == 2.5
    # short timeout above the long one violates a cross-parameter rule
    ls.send(M.MAVLink_param_set_message(1, 1, b"FS_SHORT_TIMEOUT", 30.0, 9))
    assert ls.vehicle.failsafe.cfg.short_timeout_s == 2.5
    ls.send(M.MAVLink_param_set_message(1, 1, b"SYSID_THISMAV", 9, 6))
    assert ls.vehicle.params.value("SYSID_THISMAV") == 1
    assert ls.vehicle.params.counters["param_set_rejected"] == 6
    ls.send(M.MAVLink_param_request_read_message(1, 1, b"NDI_ROLL_BW", -1))
    assert ls.client.of_type("PARAM_VALUE")[-1].param_id == "NDI_ROLL_BW"


def test_ftp_is_answered_with_nak():
    ls = Lockstep()
    payload = [0] * 251
    payload[0], payload[3] = 7, 4  # seq 7, opcode OpenFileRO
    ls.send(M.MAVLink_file_transfer_protocol_message(0, 1, 1, payload))
    reply = ls.client.of_type("FILE_TRANSFER_PROTOCOL")[-1]
    p = bytes(reply.payload)
    assert p[3] == 129 and p[5] == 4 and int.from_bytes(p[0:2], "little") == 8


def test_attitude_target_validation():
    ls = Lockstep()
    good = ls.attitude_target(0.2, 0.05, 0.4)
    ls.send(good)
    assert ls.vehicle.counters["setpoint_ok"] == 1
    bad_q = ls.attitude_target(0.2, 0.05, 0.4)
    bad_q.q = [1.1, 0.0, 0.0, 0.0]
    nan_q = ls.attitude_target(0.2, 0.05, 0.4)
    nan_q.q = [math.nan, 0.0, 0.0, 0.0]
    nan_thrust = ls.attitude_target(0.2, 0.05, math.nan)
    big_thrust = ls.attitude_target(0.2, 0.05, 1.5)
    other = ls.attitude_target(0.2, 0.05, 0.4)
    other.target_system = 9
    for m in (bad_q, nan_q, nan_thrust, big_thrust, other):
        ls.send(m)
    assert ls.vehicle.counters["setpoint_rejected"] == 4
    assert ls.vehicle.counters["rx_wrong_target"] == 1
    assert abs(ls.vehicle.autopilot.attitude_target.thrust - 0.4) < 1e-6
    # MAVSDK-style NaN body rates with the rate bits clear mean "unset": accepted
    unset = ls.attitude_target(0.1, 0.05, 0.5, type_mask=0)
    unset.body_roll_rate = unset.body_pitch_rate = unset.body_yaw_rate = math.nan
    ls.send(unset)
    assert ls.vehicle.counters["setpoint_ok"] == 2
    assert ls.vehicle.autopilot.attitude_target.roll_rate_rad_s == 0.0


def test_position_target_flies_to_point():
    ls = Lockstep()
    lat, lon, _ = ls.vehicle.origin.to_geodetic(0.0, 20000.0, 0.0)
    ls.send(M.MAVLink_set_position_target_global_int_message(
        0, 1, 1, M.MAV_FRAME_GLOBAL_INT, 0b110111111000, int(lat * 1e7), int(lon * 1e7), 3200.0,
        0, 0, 0, 0, 0, 0, 0, 0))
    ls.run(40.0)
    x, y, h = ls.vehicle.xyh()
    assert y > 2000.0 and abs(h - 3200.0) < 150.0  # turned east and climbing to 3200
    # a position target is a standing order: no setpoint stream, no failsafe
    assert ls.vehicle.mode == Mode.GUIDED and ls.vehicle.failsafe.state.value == "ok"
    bad = M.MAVLink_set_position_target_global_int_message(
        0, 1, 1, M.MAV_FRAME_GLOBAL_INT, 0, 2_000_000_000, 0, 3000.0, 0, 0, 0, 0, 0, 0, 0, 0)
    ls.send(bad)
    assert ls.vehicle.counters["setpoint_rejected:lat_lon_out_of_range"] == 1


def _mutations(rng, frames):
    """Random junk and mutated valid frames: truncated, flipped bits, bad lengths, bad CRCs."""
    for i in range(10000):
        kind = i % 5
        f = bytearray(frames[rng.integers(len(frames))])
        if kind == 0:
            yield bytes(rng.integers(0, 256, rng.integers(1, 300), dtype=np.uint8))
        elif kind == 1:
            yield bytes(f[: rng.integers(1, len(f))])
        elif kind == 2:
            j = rng.integers(len(f))
            f[j] ^= 1 << int(rng.integers(8))
            yield bytes(f)
        elif kind == 3:
            f[1] = (f[1] + int(rng.integers(1, 256))) % 256  # wrong payload length
            yield bytes(f)
        else:
            f[9] = (f[9] + int(rng.integers(1, 256))) % 256  # msgid >= 65536: unknown
            yield bytes(f)


def test_ten_thousand_bad_datagrams_change_nothing():
    ls = Lockstep()
    ls.send(ls.attitude_target(0.0, ls.vehicle.trim.alpha_rad, ls.vehicle.trim.thrust))
    target = ls.vehicle.autopilot.attitude_target
    frames = [ls.client.pack(m) for m in (
        ls.attitude_target(1.0, 0.3, 1.0), ls.command_long(M.MAV_CMD_DO_SET_MODE, 1, Mode.RTL),
        M.MAVLink_param_set_message(1, 1, b"FS_SHORT_TIMEOUT", 9.0, 9),
        M.MAVLink_mission_count_message(1, 1, 3, 0))]
    rng = np.random.default_rng(1)
    roll0 = ls.state().roll_rad
    n = 0
    for data in _mutations(rng, frames):
        ls.vehicle.receive(data, ("10.0.0.1", 5000 + n % 7))
        n += 1
        if n % 50 == 0:
            ls.vehicle.step()
            ls.send(ls.attitude_target(0.0, ls.vehicle.trim.alpha_rad, ls.vehicle.trim.thrust))
    assert ls.vehicle.mode == Mode.GUIDED
    assert ls.vehicle.autopilot.attitude_target == target
    assert abs(ls.state().roll_rad - roll0) < math.radians(0.5)
    assert ls.vehicle.failsafe.cfg.short_timeout_s == 1.5
    c = ls.vehicle.framing.counters
    assert c["rx_bad_crc"] + c["rx_bad_data"] + c["rx_unknown_id"] + c["rx_malformed"] > 5000


def test_timesync_is_answered_with_sim_time():
    ls = Lockstep()
    ls.run(2.0)
    ls.send(M.MAVLink_timesync_message(0, 123456789))
    reply = ls.client.of_type("TIMESYNC")[-1]
    assert reply.ts1 == 123456789 and abs(reply.tc1 * 1e-9 - ls.t) < 0.01


def test_timesync_answers_with_the_runners_clock_between_steps():
    """Over UDP the real-time runner sets ``clock_s`` (the simulation clock between plant
    steps): TIMESYNC answers with it, not with the last step's time, and never before that."""
    ls = Lockstep()
    ls.run(2.0)
    v = ls.vehicle
    for ahead_s, expect_s in ((0.005, v.t_s + 0.005), (-0.005, v.t_s)):
        v.clock_s = lambda a=ahead_s: v.t_s + a
        ls.send(M.MAVLink_timesync_message(0, 1000 + len(ls.client.of_type("TIMESYNC"))))
        reply = ls.client.of_type("TIMESYNC")[-1]
        assert reply.tc1 == max(1, int(expect_s * 1e9))


def test_arduplane_default_telemetry_set():
    """GPS_RAW_INT, NAV_CONTROLLER_OUTPUT, SERVO_OUTPUT_RAW, EKF_STATUS_REPORT and HOME_POSITION
    stream at their defaults (docs/vehicle.md, "Telemetry"), from the plant's state, and the
    stream-group and per-message rate requests reach them."""
    ls = Lockstep()
    ls.run(10.0)
    c = ls.client
    gps = c.of_type("GPS_RAW_INT")
    assert 9 <= len(gps) <= 11
    g, pos = gps[-1], c.of_type("GLOBAL_POSITION_INT")[-1]
    assert g.fix_type == M.GPS_FIX_TYPE_3D_FIX and g.satellites_visible >= 6
    assert abs(g.lat - pos.lat) < 2000 and abs(g.lon - pos.lon) < 2000  # 1 step apart at most
    assert abs(g.vel / 100.0 - 200.0) < 5.0
    assert 9 <= len(c.of_type("NAV_CONTROLLER_OUTPUT")) <= 11
    servo = c.of_type("SERVO_OUTPUT_RAW")[-1]
    assert all(1000 <= getattr(servo, f"servo{i}_raw") <= 2000 for i in (1, 2, 3, 4))
    ekf = c.of_type("EKF_STATUS_REPORT")[-1]
    assert ekf.flags & M.EKF_POS_HORIZ_ABS and not ekf.flags & M.EKF_CONST_POS_MODE
    assert 1 <= len(c.of_type("HOME_POSITION")) <= 3
    st = c.of_type("SYS_STATUS")[-1]
    for bit in (M.MAV_SYS_STATUS_SENSOR_GPS, M.MAV_SYS_STATUS_AHRS,
                M.MAV_SYS_STATUS_SENSOR_3D_GYRO):
        assert st.onboard_control_sensors_present & bit
        assert st.onboard_control_sensors_enabled & bit
        assert st.onboard_control_sensors_health & bit
    # EXTENDED_STATUS at 5 Hz carries GPS_RAW_INT; SET_MESSAGE_INTERVAL turns SERVO_OUTPUT_RAW off
    ls.send(M.MAVLink_request_data_stream_message(1, 1, M.MAV_DATA_STREAM_EXTENDED_STATUS, 5, 1))
    ls.send(ls.command_long(M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_SERVO_OUTPUT_RAW, -1))
    assert acks(ls, M.MAV_CMD_SET_MESSAGE_INTERVAL)[-1].result == M.MAV_RESULT_ACCEPTED
    n_gps, n_servo = len(c.of_type("GPS_RAW_INT")), len(c.of_type("SERVO_OUTPUT_RAW"))
    ls.run(2.0)
    assert abs(len(c.of_type("GPS_RAW_INT")) - n_gps - 10) <= 1
    assert len(c.of_type("SERVO_OUTPUT_RAW")) == n_servo

