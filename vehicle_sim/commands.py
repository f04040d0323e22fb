"""COMMAND_LONG / COMMAND_INT / SET_MODE handling, each answered with a COMMAND_ACK.

Unknown commands get MAV_RESULT_UNSUPPORTED; a required parameter that is NaN, inf or out of
range gets MAV_RESULT_DENIED; NaN is accepted where MAVLink means "unset" (e.g. DO_CHANGE_SPEED
throttle, DO_REPOSITION yaw).
"""

from __future__ import annotations

import math
from collections import Counter
from typing import Callable, Protocol

from mission.framing import mavlink2
from mission.modes import Mode
from mission.protocol import MissionServer

from .autopilot import Autopilot
from .guided import fly_to_point
from .home import Home
from .navigation import Navigation
from .telemetry import ID_AUTOPILOT_VERSION, ID_HOME_POSITION, StreamScheduler
from .telemetry_msgs import TelemetryBuilder

ACCEPTED = mavlink2.MAV_RESULT_ACCEPTED
DENIED = mavlink2.MAV_RESULT_DENIED
UNSUPPORTED = mavlink2.MAV_RESULT_UNSUPPORTED
FAILED = mavlink2.MAV_RESULT_FAILED
TEMPORARILY_REJECTED = mavlink2.MAV_RESULT_TEMPORARILY_REJECTED
FORCE_DISARM_MAGIC = 21196
MODES = {m.value for m in Mode}
# a position in COMMAND_LONG has no frame field: taken as above home, as ArduPilot converts it
COMMAND_LONG_FRAME = mavlink2.MAV_FRAME_GLOBAL_RELATIVE_ALT


def _finite(*vals: float) -> bool:
    return all(math.isfinite(v) for v in vals)


def _msg_id(value: float) -> int | None:
    """A message id from a float param (integral, 0..65535 as MESSAGE_INTERVAL carries), or None."""
    if not math.isfinite(value) or value != int(value) or not 0 <= value <= 0xFFFF:
        return None
    return int(value)


class CommandedVehicle(Protocol):
    """What a command asks of the vehicle as a whole (a mode change ends a failsafe and may
    load the mission; a fly-to yields to fresh attitude setpoints)."""

    armed: bool

    @property
    def mode(self) -> Mode: ...

    def set_mode(self, mode: Mode) -> None: ...

    def fly_to(self, lat_deg: float, lon_deg: float, alt_m: float) -> bool: ...

    def setpoints_have_priority(self) -> bool: ...

    def statustext(self, severity: int, text: str) -> None: ...


class CommandHandler:
    """Commands to ``vehicle``, answered through ``send``; each outcome counted in
    ``counters``. The other collaborators are what the commands read or change: the telemetry
    ``streams`` and ``messages`` (intervals, requested messages), the ``mission`` server, the
    ``home``, the ``nav`` state (home here), the ``autopilot``'s cruise speed."""

    def __init__(self, vehicle: CommandedVehicle, send: Callable[[object], None],
                 counters: Counter, streams: StreamScheduler, messages: TelemetryBuilder,
                 mission: MissionServer, home: Home, nav: Navigation, autopilot: Autopilot):
        self.v = vehicle
        self.send = send
        self.counters = counters
        self.streams = streams
        self.messages = messages
        self.mission = mission
        self.home = home
        self.nav = nav
        self.autopilot = autopilot
        self.frame = COMMAND_LONG_FRAME  # MAV_FRAME of the position of the command being handled
        self._after_ack: list = []  # replies ArduPilot defers to its next send slot

    def handle(self, msg) -> None:
        kind = msg.get_type()
        if kind == "SET_MODE":
            result = self._set_mode(msg.custom_mode, msg.base_mode)
            self._ack(mavlink2.MAVLINK_MSG_ID_SET_MODE, result, msg)
            return
        cmd = msg.command
        p = (msg.param1, msg.param2, msg.param3, msg.param4)
        if kind == "COMMAND_INT":
            pos = (msg.x * 1e-7, msg.y * 1e-7, msg.z)
            pos_ok = _finite(msg.z)
            self.frame = msg.frame
        else:
            pos = (msg.param5, msg.param6, msg.param7)
            pos_ok = _finite(*pos)
            self.frame = COMMAND_LONG_FRAME
        self._after_ack = []  # nothing left from a command whose handler raised
        handler = _HANDLERS.get(cmd)
        if handler is None:
            self.counters["command_unsupported"] += 1
            result = UNSUPPORTED
        else:
            result = handler(self, p, pos, pos_ok)
        self.counters[f"command_result_{result}"] += 1
        self._ack(cmd, result, msg)
        replies, self._after_ack = self._after_ack, []
        for reply in replies:
            self.send(reply)

    def _ack(self, command: int, result: int, msg) -> None:
        self.send(mavlink2.MAVLink_command_ack_message(
            command, result, 0, 0, msg.get_srcSystem(), msg.get_srcComponent()))

    def _send_after_ack(self, msg) -> None:
        """A requested message goes out after the command's ACK, as ArduPilot queues it
        (``send_message``) and sends it in its next slot: a client that has the message has
        its acknowledgement too."""
        self._after_ack.append(msg)

    # -- individual commands ------------------------------------------------------------------
    def _set_mode(self, custom_mode: float, base_mode: float) -> int:
        if not _finite(custom_mode, base_mode) or custom_mode != int(custom_mode):
            return DENIED
        if not int(base_mode) & mavlink2.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
            return DENIED
        if int(custom_mode) not in MODES:
            return DENIED
        self.v.set_mode(Mode(int(custom_mode)))
        return ACCEPTED

    def do_set_mode(self, p, pos, pos_ok) -> int:
        return self._set_mode(p[1], p[0])

    def arm_disarm(self, p, pos, pos_ok) -> int:
        if not _finite(p[0]) or p[0] not in (0.0, 1.0):
            return DENIED
        if p[0] == 1.0:
            self.v.armed = True
            return ACCEPTED
        if p[1] != FORCE_DISARM_MAGIC:  # refuse to disarm in flight, as ArduPlane does
            return DENIED
        self.v.armed = False
        self.v.statustext(mavlink2.MAV_SEVERITY_WARNING, "Disarmed in flight (forced)")
        return ACCEPTED

    def set_message_interval(self, p, pos, pos_ok) -> int:
        mid = _msg_id(p[0])
        if mid is None or not _finite(p[1]):
            return DENIED
        return ACCEPTED if self.streams.set_interval_us(mid, p[1]) else UNSUPPORTED

    def get_message_interval(self, p, pos, pos_ok) -> int:
        mid = _msg_id(p[0])
        if mid is None:
            return DENIED
        self.send(mavlink2.MAVLink_message_interval_message(
            mid, self.streams.interval_us(mid) if self.streams.supports(mid) else 0))
        return ACCEPTED

    def request_message(self, p, pos, pos_ok) -> int:
        mid = _msg_id(p[0])
        if mid is None:
            return DENIED
        msg = self.messages.build(mid)
        if msg is None:
            return UNSUPPORTED
        self._send_after_ack(msg)
        return ACCEPTED

    def request_autopilot_version(self, p, pos, pos_ok) -> int:
        self._send_after_ack(self.messages.build(ID_AUTOPILOT_VERSION))
        return ACCEPTED

    def get_home_position(self, p, pos, pos_ok) -> int:
        self._send_after_ack(self.messages.build(ID_HOME_POSITION))
        return ACCEPTED

    def mission_start(self, p, pos, pos_ok) -> int:
        if len(self.mission.items(0)) <= 1:  # home alone (seq 0): nothing to fly
            return DENIED
        if _finite(p[0]) and p[0] > 0:
            self.mission.set_current(int(p[0]))
        self.v.set_mode(Mode.AUTO)
        return ACCEPTED

    def set_home(self, p, pos, pos_ok) -> int:
        if _finite(p[0]) and p[0] == 1.0:
            s = self.nav.state  # where the aircraft believes it is, as ArduPlane
            self.home.move(s.lat_deg, s.lon_deg, self.home.origin.alt_m)
        else:
            lat, lon, alt = pos
            if not pos_ok or not (-90 <= lat <= 90 and -180 <= lon <= 180) or (lat == 0 and lon == 0):
                return DENIED
            self.home.move(lat, lon, alt)
        self._send_after_ack(self.messages.build(ID_HOME_POSITION))
        return ACCEPTED

    def return_to_launch(self, p, pos, pos_ok) -> int:
        self.v.set_mode(Mode.RTL)
        return ACCEPTED

    def loiter_unlimited(self, p, pos, pos_ok) -> int:
        self.v.set_mode(Mode.LOITER)
        return ACCEPTED

    def reposition(self, p, pos, pos_ok) -> int:
        """DO_REPOSITION: fly to the point and loiter (ArduPlane). In GUIDED, or with the
        CHANGE_MODE flag (param2 bit 0), which switches to GUIDED first; FAILED otherwise. The
        ground speed (param1), loiter radius and direction (params 3, 4) are not used: the
        cruise speed and the configured loiter radius fly it."""
        v = self.v
        point = fly_to_point(self.frame, pos[0], pos[1], pos[2], self.home.alt_m)
        if isinstance(point, str):
            self.counters[f"fly_to_rejected:{point}"] += 1
            self.counters["fly_to_rejected"] += 1
            return DENIED
        change_mode = _finite(p[1]) and int(p[1]) & mavlink2.MAV_DO_REPOSITION_FLAGS_CHANGE_MODE
        if v.mode != Mode.GUIDED and not change_mode:
            return FAILED
        if v.setpoints_have_priority():
            self.counters["fly_to_behind_setpoints"] += 1
            return TEMPORARILY_REJECTED
        if v.mode != Mode.GUIDED:
            v.set_mode(Mode.GUIDED)
        v.fly_to(*point)
        return ACCEPTED

    def change_speed(self, p, pos, pos_ok) -> int:
        speed = p[1]
        if not _finite(speed) or not 80.0 <= speed <= 450.0:  # speed is required; throttle may be NaN
            return DENIED
        self.autopilot.set_cruise_speed(speed)
        return ACCEPTED


_HANDLERS = {
    mavlink2.MAV_CMD_DO_SET_MODE: CommandHandler.do_set_mode,
    mavlink2.MAV_CMD_COMPONENT_ARM_DISARM: CommandHandler.arm_disarm,
    mavlink2.MAV_CMD_SET_MESSAGE_INTERVAL: CommandHandler.set_message_interval,
    mavlink2.MAV_CMD_GET_MESSAGE_INTERVAL: CommandHandler.get_message_interval,
    mavlink2.MAV_CMD_REQUEST_MESSAGE: CommandHandler.request_message,
    mavlink2.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES: CommandHandler.request_autopilot_version,
    mavlink2.MAV_CMD_GET_HOME_POSITION: CommandHandler.get_home_position,
    mavlink2.MAV_CMD_MISSION_START: CommandHandler.mission_start,
    mavlink2.MAV_CMD_DO_SET_HOME: CommandHandler.set_home,
    mavlink2.MAV_CMD_NAV_RETURN_TO_LAUNCH: CommandHandler.return_to_launch,
    mavlink2.MAV_CMD_NAV_LOITER_UNLIM: CommandHandler.loiter_unlimited,
    mavlink2.MAV_CMD_DO_CHANGE_SPEED: CommandHandler.change_speed,
    mavlink2.MAV_CMD_DO_REPOSITION: CommandHandler.reposition,
}
