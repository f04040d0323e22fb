"""Telemetry: the message builders and the stream scheduler (rates in simulation time).

Rates are set per message id by MAV_CMD_SET_MESSAGE_INTERVAL (interval in us; 0 = default,
-1 = off) or per stream group by REQUEST_DATA_STREAM, as on ArduPilot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .config import StreamRates
from mission.framing import mavlink2

ID_HEARTBEAT = mavlink2.MAVLINK_MSG_ID_HEARTBEAT
ID_SYS_STATUS = mavlink2.MAVLINK_MSG_ID_SYS_STATUS
ID_ATTITUDE = mavlink2.MAVLINK_MSG_ID_ATTITUDE
ID_GLOBAL_POSITION_INT = mavlink2.MAVLINK_MSG_ID_GLOBAL_POSITION_INT
ID_LOCAL_POSITION_NED = mavlink2.MAVLINK_MSG_ID_LOCAL_POSITION_NED
ID_VFR_HUD = mavlink2.MAVLINK_MSG_ID_VFR_HUD
ID_MISSION_CURRENT = mavlink2.MAVLINK_MSG_ID_MISSION_CURRENT
ID_HOME_POSITION = mavlink2.MAVLINK_MSG_ID_HOME_POSITION
ID_AUTOPILOT_VERSION = mavlink2.MAVLINK_MSG_ID_AUTOPILOT_VERSION
ID_ADSB_VEHICLE = mavlink2.MAVLINK_MSG_ID_ADSB_VEHICLE
ID_EXTENDED_SYS_STATE = mavlink2.MAVLINK_MSG_ID_EXTENDED_SYS_STATE
ID_GPS_RAW_INT = mavlink2.MAVLINK_MSG_ID_GPS_RAW_INT
ID_NAV_CONTROLLER_OUTPUT = mavlink2.MAVLINK_MSG_ID_NAV_CONTROLLER_OUTPUT
ID_SERVO_OUTPUT_RAW = mavlink2.MAVLINK_MSG_ID_SERVO_OUTPUT_RAW
ID_EKF_STATUS_REPORT = mavlink2.MAVLINK_MSG_ID_EKF_STATUS_REPORT

# REQUEST_DATA_STREAM groups (ArduPlane's mapping of MAV_DATA_STREAM to messages, the ones
# this vehicle produces; docs/vehicle.md, "Telemetry")
STREAM_GROUPS = {
    mavlink2.MAV_DATA_STREAM_EXTENDED_STATUS: (ID_SYS_STATUS, ID_MISSION_CURRENT, ID_GPS_RAW_INT,
                                               ID_NAV_CONTROLLER_OUTPUT),
    mavlink2.MAV_DATA_STREAM_POSITION: (ID_GLOBAL_POSITION_INT, ID_LOCAL_POSITION_NED),
    mavlink2.MAV_DATA_STREAM_RC_CHANNELS: (ID_SERVO_OUTPUT_RAW,),
    mavlink2.MAV_DATA_STREAM_EXTRA1: (ID_ATTITUDE,),
    mavlink2.MAV_DATA_STREAM_EXTRA2: (ID_VFR_HUD,),
    mavlink2.MAV_DATA_STREAM_EXTRA3: (ID_ADSB_VEHICLE, ID_EKF_STATUS_REPORT),
}
MAX_RATE_HZ = 120.0


@dataclass
class _Stream:
    default_hz: float
    hz: float
    next_s: float = 0.0


class StreamScheduler:
    """Which periodic messages are due at simulation time ``t_s``."""

    def __init__(self, rates: StreamRates):
        defaults = {
            ID_HEARTBEAT: rates.heartbeat_hz,
            ID_SYS_STATUS: rates.sys_status_hz,
            ID_ATTITUDE: rates.attitude_hz,
            ID_GLOBAL_POSITION_INT: rates.global_position_int_hz,
            ID_LOCAL_POSITION_NED: rates.local_position_ned_hz,
            ID_VFR_HUD: rates.vfr_hud_hz,
            ID_MISSION_CURRENT: rates.mission_current_hz,
            ID_ADSB_VEHICLE: rates.adsb_vehicle_hz,
            ID_GPS_RAW_INT: rates.gps_raw_int_hz,
            ID_NAV_CONTROLLER_OUTPUT: rates.nav_controller_output_hz,
            ID_SERVO_OUTPUT_RAW: rates.servo_output_raw_hz,
            ID_EKF_STATUS_REPORT: rates.ekf_status_report_hz,
            ID_HOME_POSITION: rates.home_position_hz,
            ID_EXTENDED_SYS_STATE: 0.0,  # off unless a client asks (MAVSDK does)
        }
        self.streams = {mid: _Stream(hz, hz) for mid, hz in defaults.items()}
        self._next_any_s = 0.0  # earliest next_s of the running streams: nothing due before it

    def supports(self, msg_id: int) -> bool:
        return msg_id in self.streams

    def set_interval_us(self, msg_id: int, interval_us: float) -> bool:
        """MAV_CMD_SET_MESSAGE_INTERVAL semantics; False if the id is not a periodic stream."""
        st = self.streams.get(msg_id)
        if st is None or not math.isfinite(interval_us):
            return False
        if interval_us == 0:
            st.hz = st.default_hz
        elif interval_us < 0:
            st.hz = 0.0
        else:
            st.hz = min(1e6 / interval_us, MAX_RATE_HZ)
        st.next_s = self._next_any_s = 0.0
        return True

    def interval_us(self, msg_id: int) -> int:
        st = self.streams.get(msg_id)
        if st is None or st.hz <= 0:
            return -1
        return int(round(1e6 / st.hz))

    def set_group_rate(self, stream_id: int, rate_hz: float, start: bool) -> None:
        ids = (tuple(STREAM_GROUPS.get(stream_id, ())) if stream_id != mavlink2.MAV_DATA_STREAM_ALL
               else tuple(i for g in STREAM_GROUPS.values() for i in g))
        for mid in ids:
            st = self.streams[mid]
            st.hz = min(float(rate_hz), MAX_RATE_HZ) if start and rate_hz > 0 else (
                st.default_hz if start else 0.0)
            st.next_s = self._next_any_s = 0.0

    def due(self, t_s: float) -> list[int]:
        if t_s + 1e-9 < self._next_any_s:
            return []
        out = []
        next_any = math.inf
        for mid, st in self.streams.items():
            if st.hz > 0.0:
                if t_s + 1e-9 >= st.next_s:
                    out.append(mid)
                    period = 1.0 / st.hz
                    st.next_s = st.next_s + period if st.next_s + period > t_s else t_s + period
                if st.next_s < next_any:
                    next_any = st.next_s
        self._next_any_s = next_any
        return out

