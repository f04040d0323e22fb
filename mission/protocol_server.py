"""The vehicle side of the MAVLink mission protocol (https://mavlink.io/en/services/mission.html).

:class:`MissionServer` holds one list of :class:`~mission.items.MissionItem` per mission type
(MAV_MISSION_TYPE_MISSION and MAV_MISSION_TYPE_FENCE; RALLY and anything else is answered with
MAV_MISSION_UNSUPPORTED) and answers uploads, downloads, clear and set-current. It is transport
agnostic: incoming pymavlink messages go into :meth:`MissionServer.handle`, outgoing ones leave
through the injected ``send`` callable, and all timing comes from the injected ``clock``
(seconds); :meth:`MissionServer.tick` must be called regularly (the vehicle's loop, >= 20 Hz) to
drive the upload timeouts. No sockets, threads or wall clock here.

Upload (client -> vehicle) is atomic: items are staged and replace the stored list only when
the last one is accepted (then MISSION_ACK ACCEPTED and ``on_change(mission_type)``). A
rejected item, a timed-out or a cancelled upload leaves the stored list untouched (ArduPilot's
does not; ours does). The server drives the upload: it requests each item with
MISSION_REQUEST, as ArduPilot does (every client answers it: DroneKit answers nothing else),
accepts MISSION_ITEM_INT or legacy MISSION_ITEM in reply whatever it asked with (QGroundControl,
MAVSDK, MAVProxy and :mod:`mission.protocol_client` answer with MISSION_ITEM_INT, degE7 exact),
and re-requests it every ``item_timeout_s`` (0.25 s, the spec's item
timeout); after ``retries`` (5) retries of ``timeout_s`` (1.5 s), i.e. 9 s without the item, it
gives up with MISSION_ACK MAV_MISSION_OPERATION_CANCELLED (the same budget as the client, see
:mod:`mission.protocol_client` for why the retries count in 1.5 s units). A resent (duplicate)
earlier item is tolerated: the server re-requests the item it expects. A repeated MISSION_COUNT
(same count and type) from the uploader re-requests the awaited item instead of restarting; a
different count restarts the upload. If the final ACK is lost and the client resends the last
item, the ACK is repeated. An item beyond the awaited one is refused with
MAV_MISSION_INVALID_SEQUENCE and ends the upload (mavlink.io would silently re-request; the
project wants the error visible, as ArduPilot reports it).

Download is stateless on this side: MISSION_REQUEST_LIST -> MISSION_COUNT, MISSION_REQUEST_INT ->
MISSION_ITEM_INT, legacy MISSION_REQUEST -> legacy MISSION_ITEM (lat/lon in degrees, float32).

Home at seq 0 (ArduPilot's convention): with a ``home_item`` provider, the MISSION list is
never empty. A list stored empty (at boot, after a 0-item upload or a clear) is listed as the
one item ``home_item()`` (so MISSION_COUNT >= 1, and DroneKit's download, which always asks
for seq 0, completes); an uploaded list is kept as sent, its item 0 being the uploader's home
item (ArduPlane reports its own home there instead; keeping it makes every upload download
back equal). Without a provider (a bare server) an empty list has count 0.

Item validation, in order (the first failure is the MISSION_ACK code):
sequence (MAV_MISSION_INVALID_SEQUENCE), frame (MAV_MISSION_UNSUPPORTED_FRAME), command
(MAV_MISSION_UNSUPPORTED: unknown MAV_CMD, fence commands in a mission, non-fence commands in a
fence), params 1-4 (INVALID_PARAMn: inf anywhere; NaN only where the command needs the value,
NaN elsewhere means "unset" as MAVLink says), x/y in global frames (INVALID_PARAM5_X /
INVALID_PARAM6_Y: NaN, inf, |lat| > 90 deg, |lon| > 180 deg), z (INVALID_PARAM7: inf, or NaN
where an altitude/offset is required), then the vehicle's own ``validate_item`` hook.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass, field, replace
from typing import Callable

from pymavlink.dialects.v20 import ardupilotmega as mavlink2

from mission.items import (CMD_FORMATION_CHANGE, CMD_FORMATION_SLOT, MISSION_TYPE_FENCE,
                           MISSION_TYPE_MISSION, MissionItem)

# --- protocol constants shared with the client -------------------------------------------------

DEFAULT_TIMEOUT_S = 1.5  # handshake steps (COUNT, REQUEST_LIST, CLEAR_ALL, SET_CURRENT)
DEFAULT_ITEM_TIMEOUT_S = 0.25  # per item, both directions
DEFAULT_RETRIES = 5
# a client that cannot go on without the transfer (the GCS's mission download at start-up) keeps
# asking, as QGroundControl does: with 50 % loss each way a round trip succeeds 1 time in 4
PATIENT_RETRIES = 20

SUPPORTED_MISSION_TYPES = (MISSION_TYPE_MISSION, MISSION_TYPE_FENCE)
MISSION_TYPE_ALL = mavlink2.MAV_MISSION_TYPE_ALL  # 255, only meaningful for MISSION_CLEAR_ALL

ACCEPTED = mavlink2.MAV_MISSION_ACCEPTED
ERROR = mavlink2.MAV_MISSION_ERROR
UNSUPPORTED_FRAME = mavlink2.MAV_MISSION_UNSUPPORTED_FRAME
UNSUPPORTED = mavlink2.MAV_MISSION_UNSUPPORTED
NO_SPACE = mavlink2.MAV_MISSION_NO_SPACE
INVALID_PARAM1 = mavlink2.MAV_MISSION_INVALID_PARAM1  # PARAM2..4 follow consecutively
INVALID_PARAM5_X = mavlink2.MAV_MISSION_INVALID_PARAM5_X
INVALID_PARAM6_Y = mavlink2.MAV_MISSION_INVALID_PARAM6_Y
INVALID_PARAM7 = mavlink2.MAV_MISSION_INVALID_PARAM7
INVALID_SEQUENCE = mavlink2.MAV_MISSION_INVALID_SEQUENCE
DENIED = mavlink2.MAV_MISSION_DENIED
OPERATION_CANCELLED = mavlink2.MAV_MISSION_OPERATION_CANCELLED

# Frames whose x/y are latitude/longitude (legacy float degrees or _INT degE7).
GLOBAL_FRAMES = frozenset({
    mavlink2.MAV_FRAME_GLOBAL, mavlink2.MAV_FRAME_GLOBAL_RELATIVE_ALT,
    mavlink2.MAV_FRAME_GLOBAL_INT, mavlink2.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
    mavlink2.MAV_FRAME_GLOBAL_TERRAIN_ALT, mavlink2.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT})
SUPPORTED_FRAMES = GLOBAL_FRAMES | {mavlink2.MAV_FRAME_MISSION}

FENCE_COMMANDS = frozenset({
    mavlink2.MAV_CMD_NAV_FENCE_RETURN_POINT, mavlink2.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION,
    mavlink2.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION, mavlink2.MAV_CMD_NAV_FENCE_CIRCLE_INCLUSION,
    mavlink2.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION})
_NOT_MISSION_COMMANDS = FENCE_COMMANDS | {mavlink2.MAV_CMD_NAV_RALLY_POINT}

# Commands that fly to / describe a position: need a global frame and an altitude in z.
POSITION_COMMANDS = frozenset({
    mavlink2.MAV_CMD_NAV_WAYPOINT, mavlink2.MAV_CMD_NAV_LOITER_UNLIM,
    mavlink2.MAV_CMD_NAV_LOITER_TURNS, mavlink2.MAV_CMD_NAV_LOITER_TIME,
    mavlink2.MAV_CMD_NAV_TAKEOFF, mavlink2.MAV_CMD_NAV_LOITER_TO_ALT,
    mavlink2.MAV_CMD_NAV_SPLINE_WAYPOINT, mavlink2.MAV_CMD_NAV_FENCE_RETURN_POINT,
    mavlink2.MAV_CMD_NAV_FENCE_CIRCLE_INCLUSION, mavlink2.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION})
# z is required (NaN rejected) for these; elsewhere NaN z means "unset".
Z_REQUIRED_COMMANDS = POSITION_COMMANDS | {CMD_FORMATION_SLOT}
# params (1-based) that must be finite; every other param may be NaN ("unset").
REQUIRED_PARAMS: dict[int, tuple[int, ...]] = {
    CMD_FORMATION_SLOT: (1, 2, 3, 4),  # formation id, follower sysid, dx m, dy m
    CMD_FORMATION_CHANGE: (1,),  # formation id
    mavlink2.MAV_CMD_CONDITION_DELAY: (1,),  # delay s
    mavlink2.MAV_CMD_NAV_LOITER_TURNS: (1,),  # turns
    mavlink2.MAV_CMD_NAV_LOITER_TIME: (1,),  # time s
    mavlink2.MAV_CMD_DO_JUMP: (1, 2),  # target seq, repeat count
    mavlink2.MAV_CMD_NAV_FENCE_CIRCLE_INCLUSION: (1,),  # radius m
    mavlink2.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION: (1,),  # radius m
    mavlink2.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION: (1,),  # vertex count
    mavlink2.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION: (1,),
}

_KNOWN_COMMANDS = frozenset(mavlink2.enums["MAV_CMD"]) - {mavlink2.MAV_CMD_ENUM_END}
_ITEM_TYPES = ("MISSION_ITEM_INT", "MISSION_ITEM")


def result_name(code: int) -> str:
    """MAV_MISSION_RESULT code -> its enum name (``'MAV_MISSION_NO_SPACE'``), or ``'code N'``."""
    entry = mavlink2.enums["MAV_MISSION_RESULT"].get(code)
    return entry.name if entry is not None else f"MAV_MISSION_RESULT code {code}"


def mission_type_name(mission_type: int) -> str:
    """MAV_MISSION_TYPE value -> short name (``'MISSION'``, ``'FENCE'``, ...)."""
    entry = mavlink2.enums["MAV_MISSION_TYPE"].get(mission_type)
    return entry.name.removeprefix("MAV_MISSION_TYPE_") if entry is not None else str(mission_type)


def legacy_item_msg(item: MissionItem, target_system: int,
                    target_component: int) -> mavlink2.MAVLink_mission_item_message:
    """Legacy float MISSION_ITEM for ``item``: x/y = stored value * 1e-7 (degrees in global
    frames), the inverse of :meth:`MissionItem.from_msg`."""
    x, y = item.x * 1e-7, item.y * 1e-7
    return mavlink2.MAVLink_mission_item_message(
        target_system, target_component, item.seq, item.frame, item.command, item.current,
        item.autocontinue, item.param1, item.param2, item.param3, item.param4, x, y, item.z,
        item.mission_type)


def check_item_msg(msg, mission_type: int) -> int | None:
    """Validate one MISSION_ITEM(_INT) message's fields: a MAV_MISSION_RESULT error or None.

    Works on the raw message so that NaN lat/lon in a legacy MISSION_ITEM is still visible.
    The sequence number is the caller's to check.
    """
    command = msg.command
    if msg.frame not in SUPPORTED_FRAMES:
        return UNSUPPORTED_FRAME
    if command not in _KNOWN_COMMANDS:
        return UNSUPPORTED
    if mission_type == MISSION_TYPE_FENCE:
        if command not in FENCE_COMMANDS:
            return UNSUPPORTED
    elif command in _NOT_MISSION_COMMANDS:
        return UNSUPPORTED
    if (command in POSITION_COMMANDS or mission_type == MISSION_TYPE_FENCE) \
            and msg.frame not in GLOBAL_FRAMES:
        return UNSUPPORTED_FRAME
    required = REQUIRED_PARAMS.get(command, ())
    for i, value in enumerate((msg.param1, msg.param2, msg.param3, msg.param4), start=1):
        if math.isinf(value) or (math.isnan(value) and i in required):
            return INVALID_PARAM1 + i - 1
    if msg.frame in GLOBAL_FRAMES:
        scale = 1e-7 if msg.get_type() == "MISSION_ITEM_INT" else 1.0
        if not math.isfinite(msg.x) or abs(msg.x * scale) > 90.0:
            return INVALID_PARAM5_X
        if not math.isfinite(msg.y) or abs(msg.y * scale) > 180.0:
            return INVALID_PARAM6_Y
    else:  # not a position: NaN means "unset"; legacy floats must still fit the degE7 int32
        limit = 2**31 - 1 if msg.get_type() == "MISSION_ITEM_INT" else (2**31 - 1) * 1e-7
        if math.isinf(msg.x) or abs(msg.x) > limit:
            return INVALID_PARAM5_X
        if math.isinf(msg.y) or abs(msg.y) > limit:
            return INVALID_PARAM6_Y
    if math.isinf(msg.z) or (math.isnan(msg.z) and command in Z_REQUIRED_COMMANDS):
        return INVALID_PARAM7
    return None


@dataclass
class _Upload:
    """Mutable state of the one upload in progress."""

    mission_type: int
    count: int
    peer: tuple[int, int]  # (system, component) of the uploading client
    give_up_s: float  # clock time at which the upload is abandoned without progress
    staged: list[MissionItem] = field(default_factory=list)
    resend_s: float = 0.0  # clock time of the next re-request

    @property
    def next_seq(self) -> int:
        return len(self.staged)


class MissionServer:
    """Mission protocol server (vehicle side) for MISSION and FENCE lists.

    ``send(msg)`` transmits a pymavlink message; ``clock()`` returns seconds (simulation time
    on the vehicle). ``validate_item(item) -> MAV_MISSION_RESULT | None`` adds vehicle rules to
    the built-in ones; ``on_change(mission_type)`` is called after an accepted upload or a clear.
    ``rejected`` counts dropped or refused input by reason and ``stats`` the recoveries from
    loss (both :class:`collections.Counter`). ``home_item()`` returns the home item listed at
    seq 0 of an empty MISSION list (see the module docstring). Times in seconds of ``clock``.
    """

    def __init__(self, send: Callable[[object], None], clock: Callable[[], float], *,
                 own_sysid: int, own_compid: int = 1, max_items: int = 500,
                 validate_item: Callable[[MissionItem], int | None] | None = None,
                 on_change: Callable[[int], None] | None = None,
                 home_item: Callable[[], MissionItem] | None = None,
                 timeout_s: float = DEFAULT_TIMEOUT_S, item_timeout_s: float = DEFAULT_ITEM_TIMEOUT_S,
                 retries: int = DEFAULT_RETRIES):
        self._send = send
        self._clock = clock
        self.own_sysid = own_sysid
        self.own_compid = own_compid
        self.max_items = max_items
        self.timeout_s = timeout_s
        self.item_timeout_s = item_timeout_s
        self.retries = retries
        self._validate_item = validate_item
        self._on_change = on_change
        self._home_item = home_item
        self._stored: dict[int, tuple[MissionItem, ...]] = {t: () for t in SUPPORTED_MISSION_TYPES}
        self._upload: _Upload | None = None
        self._last_commit: tuple[tuple[int, int], int, int] | None = None  # peer, type, count
        self._current_seq = 0
        self.rejected: Counter[str] = Counter()  # refused or dropped input, by reason
        self.stats: Counter[str] = Counter()  # duplicate_item, re_request, repeated_ack, cancelled_by_client
        self._handlers = {
            "MISSION_COUNT": self._on_count,
            "MISSION_ITEM_INT": self._on_item,
            "MISSION_ITEM": self._on_item,
            "MISSION_REQUEST_LIST": self._on_request_list,
            "MISSION_REQUEST_INT": self._on_request,
            "MISSION_REQUEST": self._on_request,
            "MISSION_ACK": self._on_ack,
            "MISSION_CLEAR_ALL": self._on_clear_all,
            "MISSION_SET_CURRENT": self._on_set_current,
        }

    # --- public API ------------------------------------------------------------------------

    def items(self, mission_type: int = MISSION_TYPE_MISSION) -> tuple[MissionItem, ...]:
        """The list of ``mission_type`` as a client downloads it (empty for unsupported
        types; home alone at seq 0 for an empty MISSION list when a home provider is set)."""
        stored = self._stored.get(mission_type, ())
        if not stored and mission_type == MISSION_TYPE_MISSION and self._home_item is not None:
            return (replace(self._home_item(), seq=0, current=0,
                            mission_type=MISSION_TYPE_MISSION),)
        return stored

    @property
    def current_seq(self) -> int:
        """Current mission item (MISSION type), as reported in MISSION_CURRENT."""
        return self._current_seq

    @property
    def upload_in_progress(self) -> bool:
        return self._upload is not None

    def set_current(self, seq: int) -> bool:
        """Make ``seq`` the current mission item and announce it; False if out of range."""
        if not 0 <= seq < len(self.items(MISSION_TYPE_MISSION)):
            self.rejected["set_current_out_of_range"] += 1
            return False
        self._current_seq = seq
        self._send(self.mission_current_msg())
        return True

    def item_reached(self, seq: int) -> None:
        """Announce that mission item ``seq`` was reached (MISSION_ITEM_REACHED)."""
        self._send(mavlink2.MAVLink_mission_item_reached_message(seq))

    def mission_current_msg(self, mission_state: int = 0,
                            mission_mode: int = 0) -> mavlink2.MAVLink_mission_current_message:
        """MISSION_CURRENT for the vehicle's periodic stream (state/mode are the vehicle's)."""
        return mavlink2.MAVLink_mission_current_message(
            self._current_seq, len(self.items(MISSION_TYPE_MISSION)), mission_state, mission_mode)

    def handle(self, msg) -> bool:
        """Process one incoming message; True if it was a mission-protocol message for us."""
        handler = self._handlers.get(msg.get_type())
        if handler is None:
            return False
        target_system = getattr(msg, "target_system", 0)
        if target_system not in (0, self.own_sysid):
            self.rejected["other_target_system"] += 1
            return False
        if getattr(msg, "target_component", 0) not in (0, self.own_compid):
            self.rejected["other_target_component"] += 1
            return False
        handler(msg, (msg.get_srcSystem(), msg.get_srcComponent()))
        return True

    def tick(self) -> None:
        """Drive timeouts: re-request the awaited upload item, or give the upload up."""
        up = self._upload
        if up is None:
            return
        now = self._clock()
        if now >= up.give_up_s:
            self._fail(up, OPERATION_CANCELLED, "upload_timeout")
        elif now >= up.resend_s:
            self.stats["re_request"] += 1
            self._request(up)

    # --- upload ----------------------------------------------------------------------------

    def _on_count(self, msg, peer) -> None:
        mission_type = msg.mission_type
        if mission_type not in SUPPORTED_MISSION_TYPES:
            self._nack(peer, UNSUPPORTED, mission_type, "unsupported_mission_type")
            return
        if self._upload is not None and self._upload.peer != peer:
            self._nack(peer, DENIED, mission_type, "busy")  # someone else is uploading
            return
        up = self._upload
        if up is not None and (up.count, up.mission_type) == (msg.count, mission_type):
            self._request(up)  # a resent COUNT: ask again for the item we await
            return
        self._upload = None  # another COUNT from the uploader restarts its upload
        if msg.count > self.max_items:
            self._nack(peer, NO_SPACE, mission_type, "no_space")
            return
        if msg.count == 0:
            self._commit(peer, mission_type, ())
            return
        self._upload = _Upload(mission_type, msg.count, peer, give_up_s=self._give_up_time())
        self._request(self._upload)

    def _on_item(self, msg, peer) -> None:
        up = self._upload
        if up is None or up.peer != peer or msg.mission_type != up.mission_type:
            if self._last_commit == (peer, msg.mission_type, msg.seq + 1):
                self.stats["repeated_ack"] += 1
                self._ack(peer, ACCEPTED, msg.mission_type)  # our final ACK was lost
            else:
                self.rejected["stray_item"] += 1
            return
        if msg.seq < up.next_seq:  # a resend of an item we have: ask again for the next one
            self.stats["duplicate_item"] += 1
            self._request(up)
            return
        if msg.seq > up.next_seq:
            self._fail(up, INVALID_SEQUENCE, "invalid_sequence")
            return
        code = check_item_msg(msg, up.mission_type)
        item = MissionItem.from_msg(msg) if code is None else None
        if item is not None and self._validate_item is not None:
            code = self._validate_item(item)
        if code is not None and code != ACCEPTED:
            self._fail(up, code, result_name(code).removeprefix("MAV_MISSION_").lower())
            return
        up.staged.append(item)
        up.give_up_s = self._give_up_time()
        if up.next_seq == up.count:
            self._commit(peer, up.mission_type, tuple(up.staged))
        else:
            self._request(up)

    def _give_up_time(self) -> float:
        return self._clock() + (self.retries + 1) * self.timeout_s

    def _request(self, up: _Upload) -> None:
        self._send(mavlink2.MAVLink_mission_request_message(
            up.peer[0], up.peer[1], up.next_seq, up.mission_type))
        up.resend_s = self._clock() + self.item_timeout_s

    def _commit(self, peer, mission_type: int, items: tuple[MissionItem, ...]) -> None:
        self._upload = None
        self._store(mission_type, items)
        self._last_commit = (peer, mission_type, len(items))
        self._ack(peer, ACCEPTED, mission_type)
        if self._on_change is not None:
            self._on_change(mission_type)

    def _store(self, mission_type: int, items: tuple[MissionItem, ...]) -> None:
        self._stored[mission_type] = items
        if mission_type == MISSION_TYPE_MISSION:
            self._current_seq = 0

    def _fail(self, up: _Upload, code: int, reason: str) -> None:
        self._upload = None
        self._nack(up.peer, code, up.mission_type, reason)

    def _nack(self, peer, code: int, mission_type: int, reason: str) -> None:
        self.rejected[reason] += 1
        self._ack(peer, code, mission_type)

    def _ack(self, peer, code: int, mission_type: int) -> None:
        self._send(mavlink2.MAVLink_mission_ack_message(peer[0], peer[1], code, mission_type))

    def _on_ack(self, msg, peer) -> None:
        up = self._upload
        if up is not None and up.peer == peer and msg.mission_type == up.mission_type \
                and msg.type != ACCEPTED:
            self._upload = None  # the client cancelled (or failed) its upload
            self.stats["cancelled_by_client"] += 1
        # otherwise: the client's end-of-download ACK; nothing to do

    # --- download, clear, set current ------------------------------------------------------

    def _on_request_list(self, msg, peer) -> None:
        if msg.mission_type not in SUPPORTED_MISSION_TYPES:
            self._nack(peer, UNSUPPORTED, msg.mission_type, "unsupported_mission_type")
            return
        self._send(mavlink2.MAVLink_mission_count_message(
            peer[0], peer[1], len(self.items(msg.mission_type)), msg.mission_type))

    def _on_request(self, msg, peer) -> None:
        if msg.mission_type not in SUPPORTED_MISSION_TYPES:
            self._nack(peer, UNSUPPORTED, msg.mission_type, "unsupported_mission_type")
            return
        stored = self.items(msg.mission_type)
        if msg.seq >= len(stored):
            self._nack(peer, INVALID_SEQUENCE, msg.mission_type, "request_out_of_range")
            return
        item = stored[msg.seq]
        if msg.mission_type == MISSION_TYPE_MISSION:
            item = replace(item, current=int(msg.seq == self._current_seq))
        if msg.get_type() == "MISSION_REQUEST":
            self._send(legacy_item_msg(item, peer[0], peer[1]))
        else:
            self._send(item.to_msg(peer[0], peer[1]))

    def _on_clear_all(self, msg, peer) -> None:
        if msg.mission_type == MISSION_TYPE_ALL:
            types = SUPPORTED_MISSION_TYPES
        elif msg.mission_type in SUPPORTED_MISSION_TYPES:
            types = (msg.mission_type,)
        else:
            self._nack(peer, UNSUPPORTED, msg.mission_type, "unsupported_mission_type")
            return
        if self._upload is not None and self._upload.mission_type in types:
            self._upload = None
        for mission_type in types:
            self._store(mission_type, ())
        self._last_commit = None
        self._ack(peer, ACCEPTED, msg.mission_type)
        if self._on_change is not None:
            for mission_type in types:
                self._on_change(mission_type)

    def _on_set_current(self, msg, peer) -> None:
        if not self.set_current(msg.seq):
            self._send(self.mission_current_msg())  # unchanged: tell the truth
