"""Builders for the vehicle's outgoing messages, from what the aircraft knows of itself (the
plant's truth with ideal sensors, else its sensors and navigation estimate:
:mod:`vehicle_sim.navigation`), SI -> MAVLink units."""

from __future__ import annotations

import math
from collections import Counter
from typing import Callable, Protocol

from mission.framing import mavlink2
from mission.items import MISSION_TYPE_MISSION
from mission.modes import Mode
from mission.protocol import MissionServer

from .adsb import AdsbReceiver
from .autopilot import Autopilot
from .failsafe import LinkFailsafe
from .home import Home
from .msgfields import i16, i32, time_boot_ms
from .navfilter import ekf_status_report_fields
from .navigation import Navigation
from .sensors import gps_raw_int_fields
from .telemetry import (ID_ADSB_VEHICLE, ID_ATTITUDE, ID_AUTOPILOT_VERSION, ID_EKF_STATUS_REPORT,
                        ID_EXTENDED_SYS_STATE, ID_GLOBAL_POSITION_INT, ID_GPS_RAW_INT,
                        ID_HEARTBEAT, ID_HOME_POSITION, ID_LOCAL_POSITION_NED, ID_MISSION_CURRENT,
                        ID_NAV_CONTROLLER_OUTPUT, ID_SERVO_OUTPUT_RAW, ID_SYS_STATUS, ID_VFR_HUD)

FLIGHT_SW_VERSION = (0 << 24) | (1 << 16) | (0 << 8) | 255  # 0.1.0 official
CAPABILITIES = (mavlink2.MAV_PROTOCOL_CAPABILITY_MISSION_INT
                | mavlink2.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT
                | mavlink2.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
                | mavlink2.MAV_PROTOCOL_CAPABILITY_SET_ATTITUDE_TARGET
                | mavlink2.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_GLOBAL_INT
                | mavlink2.MAV_PROTOCOL_CAPABILITY_MAVLINK2
                | mavlink2.MAV_PROTOCOL_CAPABILITY_MISSION_FENCE)
_MODE_FLAGS = {
    Mode.MANUAL: mavlink2.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED,
    Mode.FBWA: mavlink2.MAV_MODE_FLAG_STABILIZE_ENABLED,
    Mode.CRUISE: mavlink2.MAV_MODE_FLAG_STABILIZE_ENABLED,
    Mode.AUTO: mavlink2.MAV_MODE_FLAG_STABILIZE_ENABLED | mavlink2.MAV_MODE_FLAG_AUTO_ENABLED
    | mavlink2.MAV_MODE_FLAG_GUIDED_ENABLED,
    Mode.GUIDED: mavlink2.MAV_MODE_FLAG_STABILIZE_ENABLED | mavlink2.MAV_MODE_FLAG_GUIDED_ENABLED,
}
_DEFAULT_FLAGS = mavlink2.MAV_MODE_FLAG_STABILIZE_ENABLED | mavlink2.MAV_MODE_FLAG_AUTO_ENABLED \
    | mavlink2.MAV_MODE_FLAG_GUIDED_ENABLED
SENSORS = (mavlink2.MAV_SYS_STATUS_SENSOR_3D_GYRO | mavlink2.MAV_SYS_STATUS_SENSOR_3D_ACCEL
           | mavlink2.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE
           | mavlink2.MAV_SYS_STATUS_SENSOR_DIFFERENTIAL_PRESSURE | mavlink2.MAV_SYS_STATUS_SENSOR_GPS
           | mavlink2.MAV_SYS_STATUS_SENSOR_ANGULAR_RATE_CONTROL
           | mavlink2.MAV_SYS_STATUS_SENSOR_ATTITUDE_STABILIZATION
           | mavlink2.MAV_SYS_STATUS_SENSOR_XY_POSITION_CONTROL
           | mavlink2.MAV_SYS_STATUS_SENSOR_Z_ALTITUDE_CONTROL
           | mavlink2.MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS
           | mavlink2.MAV_SYS_STATUS_AHRS
           | mavlink2.MAV_SYS_STATUS_PREARM_CHECK
           | mavlink2.MAV_SYS_STATUS_GEOFENCE)  # healthy fence: MAVProxy warns "breach" otherwise
# GPS_RAW_INT with ideal sensors, from the plant's (exact) position: a 3-D fix
GPS_SATELLITES = 12
GPS_DOP_CM = 100  # HDOP/VDOP 1.0, in the message's units (x100)
# EKF_STATUS_REPORT with ideal sensors: the estimate is the plant's state, every solution good
EKF_FLAGS = (mavlink2.EKF_ATTITUDE | mavlink2.EKF_VELOCITY_HORIZ | mavlink2.EKF_VELOCITY_VERT
             | mavlink2.EKF_POS_HORIZ_REL | mavlink2.EKF_POS_HORIZ_ABS | mavlink2.EKF_POS_VERT_ABS
             | mavlink2.EKF_PRED_POS_HORIZ_REL | mavlink2.EKF_PRED_POS_HORIZ_ABS)
# SERVO_OUTPUT_RAW: ArduPlane's channel order (1 aileron, 2 elevator, 3 throttle, 4 rudder) and
# PWM range; throttle 0..2 (afterburner above 1) maps onto the full travel
PWM_MID_US, PWM_HALF_US, PWM_MIN_US = 1500, 500, 1000


class Actuation(Protocol):
    """Whether the vehicle is armed, and the controls it last commanded (aileron, elevator,
    rudder -1..1, throttle 0..2)."""

    armed: bool
    controls: tuple[float, float, float, float]


class TelemetryBuilder:
    """The vehicle's outgoing messages, each built from the collaborators that hold its
    fields: the ``nav`` state and sensors, the local ``position()`` (m), the ``autopilot`` (mode, outer
    loops' commands), ``home``, the ``mission`` server, the ``actuation``, the ``failsafe``, the
    receive ``rx_counters`` (SYS_STATUS), the ``adsb`` traffic; ``sysid`` for
    AUTOPILOT_VERSION."""

    def __init__(self, sysid: int, nav: Navigation, position: Callable[[], tuple[float, float, float]],
                 autopilot: Autopilot, home: Home, mission: MissionServer, actuation: Actuation,
                 failsafe: LinkFailsafe, rx_counters: Counter, adsb: AdsbReceiver):
        self.sysid = sysid
        self.nav = nav
        self.position = position
        self.autopilot = autopilot
        self.home = home
        self.mission = mission
        self.actuation = actuation
        self.failsafe = failsafe
        self.rx_counters = rx_counters
        self.adsb = adsb
        self._builders = {
            ID_HEARTBEAT: self.heartbeat, ID_SYS_STATUS: self.sys_status,
            ID_ATTITUDE: self.attitude, ID_GLOBAL_POSITION_INT: self.global_position_int,
            ID_LOCAL_POSITION_NED: self.local_position_ned, ID_VFR_HUD: self.vfr_hud,
            ID_MISSION_CURRENT: self.mission_current, ID_HOME_POSITION: self.home_position,
            ID_AUTOPILOT_VERSION: self.autopilot_version,
            ID_EXTENDED_SYS_STATE: self.extended_sys_state,
            ID_GPS_RAW_INT: self.gps_raw_int, ID_NAV_CONTROLLER_OUTPUT: self.nav_controller_output,
            ID_SERVO_OUTPUT_RAW: self.servo_output_raw, ID_EKF_STATUS_REPORT: self.ekf_status_report,
        }

    # Each builder returns (message class, constructor arguments): the periodic streams are
    # framed from the arguments (Framing.send_args: no message object, the same bytes).
    def build(self, msg_id: int):
        """One message of id ``msg_id``, or None if this vehicle cannot produce it."""
        b = self._builders.get(msg_id)
        if b is None:
            return None
        cls, args = b()
        return cls(*args)

    def stream(self, msg_id: int) -> list[tuple]:
        """Every (class, arguments) a periodic stream of ``msg_id`` sends now (ADS-B: one per
        target)."""
        if msg_id == ID_ADSB_VEHICLE:
            return self.adsb.messages(self.nav.state.t_s, self.position())
        b = self._builders.get(msg_id)
        return [b()] if b is not None else []

    def heartbeat(self):
        mode = self.autopilot.mode
        base = mavlink2.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | _MODE_FLAGS.get(mode, _DEFAULT_FLAGS)
        if self.actuation.armed:
            base |= mavlink2.MAV_MODE_FLAG_SAFETY_ARMED
        status = mavlink2.MAV_STATE_CRITICAL if self.failsafe.active else mavlink2.MAV_STATE_ACTIVE
        return mavlink2.MAVLink_heartbeat_message, (
            mavlink2.MAV_TYPE_FIXED_WING, mavlink2.MAV_AUTOPILOT_ARDUPILOTMEGA, base, int(mode),
            status, 3)

    def extended_sys_state(self):
        return mavlink2.MAVLink_extended_sys_state_message, (
            mavlink2.MAV_VTOL_STATE_FW, mavlink2.MAV_LANDED_STATE_IN_AIR)

    def sys_status(self):
        c = self.rx_counters
        errors = c["rx_bad_crc"] + c["rx_bad_data"] + c["rx_malformed"]
        ok = c["rx_ok"]
        drop = int(10000 * errors / max(ok + errors, 1))
        return mavlink2.MAVLink_sys_status_message, (
            SENSORS, SENSORS, SENSORS, 100, 0xFFFF, -1, -1, min(drop, 10000), min(errors, 65535),
            0, 0, 0, 0)

    def attitude(self):
        s = self.nav.state
        return mavlink2.MAVLink_attitude_message, (time_boot_ms(s.t_s), s.roll_rad, s.pitch_rad,
                                                 s.yaw_rad, s.p_rad_s, s.q_rad_s, s.r_rad_s)

    def global_position_int(self):
        s = self.nav.state
        hdg = math.degrees(s.yaw_rad) % 360.0
        return mavlink2.MAVLink_global_position_int_message, (
            time_boot_ms(s.t_s), i32(s.lat_deg * 1e7), i32(s.lon_deg * 1e7), i32(s.alt_m * 1000),
            i32((s.alt_m - self.home.alt_m) * 1000), i16(s.vn_m_s * 100), i16(s.ve_m_s * 100),
            i16(s.vd_m_s * 100), int(hdg * 100) % 36000)

    def local_position_ned(self):
        s = self.nav.state
        x, y, h = self.position()
        return mavlink2.MAVLink_local_position_ned_message, (time_boot_ms(s.t_s), x, y, -h,
                                                           s.vn_m_s, s.ve_m_s, s.vd_m_s)

    def vfr_hud(self):
        s = self.nav.state
        return mavlink2.MAVLink_vfr_hud_message, (
            s.cas_m_s, s.ground_speed_m_s, int(math.degrees(s.yaw_rad) % 360.0),
            int(round(100 * self.autopilot.last_thrust)), s.alt_m, -s.vd_m_s)

    def gps_raw_int(self):
        fix = self.nav.last_fix
        if fix is not None:  # the receiver model's latest fix
            g = gps_raw_int_fields(fix)
            return mavlink2.MAVLink_gps_raw_int_message, (
                g["time_usec"], g["fix_type"], g["lat"], g["lon"], g["alt"], g["eph"], g["epv"],
                g["vel"], g["cog"], g["satellites_visible"], g["alt"], g["h_acc"], g["v_acc"],
                g["vel_acc"], 0, 0)
        s = self.nav.state
        cog = int(round(math.degrees(s.course_rad) * 100)) % 36000
        alt_mm = i32(s.alt_m * 1000)
        return mavlink2.MAVLink_gps_raw_int_message, (
            int(s.t_s * 1e6), mavlink2.GPS_FIX_TYPE_3D_FIX, i32(s.lat_deg * 1e7),
            i32(s.lon_deg * 1e7), alt_mm, GPS_DOP_CM, GPS_DOP_CM,
            min(int(round(s.ground_speed_m_s * 100)), 65534), cog, GPS_SATELLITES,
            alt_mm, 0, 0, 0, 0, 0)  # no geoid model: ellipsoid alt = AMSL; ideal: exact

    def nav_controller_output(self):
        """What the outer loops command (deg), the bearing and distance to the point flown to
        or around, altitude / airspeed errors (m, m/s) and the AUTO leg's cross-track (m)."""
        ap, s = self.autopilot, self.nav.state
        x, y, h = self.position()
        cmd = ap.last_command
        nav_bearing = math.degrees(cmd.course_rad if cmd is not None else s.course_rad)
        target = ap.target_xyh()
        dist = bearing = alt_err = xtrack = 0.0
        if target is not None:
            tx, ty, th = target
            dist = math.hypot(tx - x, ty - y)
            bearing = math.degrees(math.atan2(ty - y, tx - x))
            alt_err = th - h
            if ap.mode == Mode.AUTO and ap.wp_index < len(ap.waypoints):
                x0, y0 = ap.leg_start_xy
                track = math.atan2(ty - y0, tx - x0)
                xtrack = -(x - x0) * math.sin(track) + (y - y0) * math.cos(track)
        aspd_err = (cmd.speed_m_s - s.tas_m_s) if cmd is not None else 0.0
        return mavlink2.MAVLink_nav_controller_output_message, (
            math.degrees(ap.nav_roll_rad), math.degrees(ap.nav_pitch_rad),
            i16(nav_bearing % 360.0), i16(bearing % 360.0), min(int(round(dist)), 65535),
            alt_err, aspd_err, xtrack)

    def servo_output_raw(self):
        ail, ele, rud, thr = self.actuation.controls

        def surface(u: float) -> int:
            return PWM_MID_US + int(round(PWM_HALF_US * max(-1.0, min(1.0, u))))
        throttle = PWM_MIN_US + int(round(PWM_HALF_US * max(0.0, min(2.0, thr))))
        return mavlink2.MAVLink_servo_output_raw_message, (
            int(self.nav.state.t_s * 1e6) & 0xFFFFFFFF, 0, surface(ail), surface(ele), throttle,
            surface(rud), 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)

    def ekf_status_report(self):
        est = self.nav.estimate
        if est is None:  # ideal sensors: the truth, every solution good
            return mavlink2.MAVLink_ekf_status_report_message, (EKF_FLAGS, 0.0, 0.0, 0.0, 0.0,
                                                                0.0, 0.0)
        e = ekf_status_report_fields(est)
        return mavlink2.MAVLink_ekf_status_report_message, (
            e["flags"], e["velocity_variance"], e["pos_horiz_variance"], e["pos_vert_variance"],
            e["compass_variance"], e["terrain_alt_variance"], e["airspeed_variance"])

    def mission_current(self):
        total = len(self.mission.items(MISSION_TYPE_MISSION))
        return mavlink2.MAVLink_mission_current_message, (self.mission.current_seq, total, 0, 0)

    def home_position(self):
        lat, lon, alt = self.home.position
        hx, hy, hh = self.home.xyh()
        return mavlink2.MAVLink_home_position_message, (
            i32(lat * 1e7), i32(lon * 1e7), i32(alt * 1000), hx, hy, -hh, [1.0, 0.0, 0.0, 0.0],
            0.0, 0.0, 0.0, int(self.nav.state.t_s * 1e6))

    def autopilot_version(self):
        return mavlink2.MAVLink_autopilot_version_message, (
            CAPABILITIES, FLIGHT_SW_VERSION, 0, 0, 0, b"\x00" * 8, b"\x00" * 8,
            b"\x00" * 8, 0x1209, 0x5741, self.sysid, b"\x00" * 18)
