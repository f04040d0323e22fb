"""The ground side of the MAVLink mission protocol: blocking upload, download, clear, set current.

:class:`MissionClient` is transport agnostic: ``send(msg)`` transmits a pymavlink message,
``recv(timeout_s)`` returns the next parsed incoming message or None once ``timeout_s``
seconds have passed without one (it must block or advance the injected clock, or the client
spins), and ``clock()`` returns seconds. Messages not from ``target_system`` (and, unless
``target_component`` is 0, its component) are skipped, so a link carrying telemetry is fine.

Timing (mavlink.io "Timeouts and Retries": timeout 1500 ms, mission-item timeout 250 ms,
5 retries). Every step of a transfer waits for one reply; it gives up after ``retries`` retries
of ``timeout_s``, i.e. after ``(retries + 1) * timeout_s`` (9 s) without the reply. What differs
is how often the last message is resent while waiting:

- handshake steps (MISSION_COUNT -> first request, MISSION_REQUEST_LIST -> MISSION_COUNT,
  MISSION_CLEAR_ALL -> MISSION_ACK, MISSION_SET_CURRENT -> MISSION_CURRENT) resend every
  ``timeout_s`` (1.5 s): exactly 5 retries;
- item steps (an item sent -> the next request or the final ACK, MISSION_REQUEST_INT ->
  MISSION_ITEM_INT) resend every ``item_timeout_s`` (0.25 s), as QGroundControl re-requests
  items, so a lossy link costs 0.25 s per lost datagram, not 1.5 s, while a dead link is still
  declared after 5 retries of the 1.5 s timeout. (Five resends at 0.25 s alone would make a
  200-item download over a link losing 20 % each way fail about one time in three.)

The budget restarts at every step that makes progress. On exhaustion
:class:`MissionProtocolError` is raised naming the operation, the item, the retries and the
timeout; an error MISSION_ACK raises it at once, with the MAV_MISSION_RESULT name. Requests
are MISSION_REQUEST_INT; in an upload, the vehicle's MISSION_REQUEST (ArduPilot asks with it)
and MISSION_REQUEST_INT are both answered with MISSION_ITEM_INT, as QGroundControl and MAVSDK
answer a MISSION_INT-capable vehicle (degE7 exact: a legacy float32 MISSION_ITEM would move a
point by up to ~0.8 m); legacy MISSION_ITEM replies are accepted in downloads.
No sockets, threads or wall clock here.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Callable, Iterable

from pymavlink.dialects.v20 import ardupilotmega as mavlink2

from mission.items import MISSION_TYPE_MISSION, MissionItem
from mission.protocol_server import (ACCEPTED, DEFAULT_ITEM_TIMEOUT_S, DEFAULT_RETRIES,
                                     DEFAULT_TIMEOUT_S, mission_type_name, result_name)

Progress = Callable[[int, int], None]  # (items done, items total)

_REQUESTS = ("MISSION_REQUEST_INT", "MISSION_REQUEST")
_ITEMS = ("MISSION_ITEM_INT", "MISSION_ITEM")


class MissionProtocolError(RuntimeError):
    """A mission transfer failed: no reply after its retries, or refused by the vehicle.

    ``result`` is the MAV_MISSION_RESULT code of a refusal (None for a timeout); ``seq`` the
    item concerned, if any.
    """

    def __init__(self, message: str, *, result: int | None = None, seq: int | None = None):
        super().__init__(message)
        self.result = result
        self.seq = seq


class MissionClient:
    """Mission protocol client for one vehicle (``target_system``/``target_component``).

    Times in seconds. ``own_sysid``, if given, also drops messages addressed to another system.
    """

    def __init__(self, send: Callable[[object], None], recv: Callable[[float], object | None],
                 clock: Callable[[], float], *, target_system: int, target_component: int = 1,
                 timeout_s: float = DEFAULT_TIMEOUT_S, item_timeout_s: float = DEFAULT_ITEM_TIMEOUT_S,
                 retries: int = DEFAULT_RETRIES, own_sysid: int | None = None):
        self._send = send
        self._recv = recv
        self._clock = clock
        self.target_system = target_system
        self.target_component = target_component
        self.timeout_s = timeout_s
        self.item_timeout_s = item_timeout_s
        self.retries = retries
        self.own_sysid = own_sysid

    # --- public API ------------------------------------------------------------------------

    def upload(self, items: Iterable[MissionItem], mission_type: int = MISSION_TYPE_MISSION,
               progress: Progress | None = None) -> None:
        """Replace the vehicle's ``mission_type`` list with ``items`` (renumbered 0..n-1 and
        stamped with ``mission_type``); an empty list clears it. Returns on MISSION_ACK
        ACCEPTED; ``progress(done, total)`` is called as items are requested."""
        items = [replace(it, seq=i, mission_type=mission_type) for i, it in enumerate(items)]
        n = len(items)
        op = self._op("upload", mission_type, "to")
        ts, tc = self.target_system, self.target_component
        highest = -1  # highest item requested so far

        def expecting() -> str:
            if highest < 0:
                return "MISSION_REQUEST for item 0" if n else "MISSION_ACK"
            if highest == n - 1:
                return f"MISSION_ACK after item {highest}"
            return f"MISSION_REQUEST for item {highest + 1}"

        step = _Step(self, op, mavlink2.MAVLink_mission_count_message(ts, tc, n, mission_type),
                     self.timeout_s)
        while True:
            msg = step.wait(expecting)
            if getattr(msg, "mission_type", MISSION_TYPE_MISSION) != mission_type:
                continue
            kind = msg.get_type()
            if kind in _REQUESTS:
                seq = msg.seq
                if seq >= n:
                    raise MissionProtocolError(
                        f"{op}: vehicle requested item {seq} of a {n}-item list", seq=seq)
                out = items[seq].to_msg(ts, tc)
                if seq > highest:  # progress: a new step
                    highest = seq
                    step = _Step(self, op, out, self.item_timeout_s)
                    if progress is not None:
                        progress(seq, n)
                else:  # a re-request: answer it, keep the step's budget
                    step.last = out
                    self._send(out)
            elif kind == "MISSION_ACK":
                if msg.type != ACCEPTED:
                    at = f"item {highest}" if highest >= 0 else f"MISSION_COUNT ({n} items)"
                    raise MissionProtocolError(
                        f"{op}: vehicle refused {at}: {result_name(msg.type)}",
                        result=msg.type, seq=max(highest, 0))
                if n == 0 or highest == n - 1:
                    if progress is not None:
                        progress(n, n)
                    return
                # an ACCEPTED before our last item is stale (an earlier transfer): ignore

    def download(self, mission_type: int = MISSION_TYPE_MISSION,
                 progress: Progress | None = None) -> tuple[MissionItem, ...]:
        """Read the vehicle's ``mission_type`` list; ``progress(done, total)`` per item."""
        op = self._op("download", mission_type, "from")
        ts, tc = self.target_system, self.target_component
        count = self._transact(
            op, mavlink2.MAVLink_mission_request_list_message(ts, tc, mission_type),
            self.timeout_s, mission_type, "MISSION_COUNT",
            lambda msg: msg.count if msg.get_type() == "MISSION_COUNT" else None)
        items: list[MissionItem] = []
        for seq in range(count):
            items.append(self._transact(
                op, mavlink2.MAVLink_mission_request_int_message(ts, tc, seq, mission_type),
                self.item_timeout_s, mission_type, f"MISSION_ITEM_INT for item {seq}",
                lambda msg, seq=seq: MissionItem.from_msg(msg)
                if msg.get_type() in _ITEMS and msg.seq == seq else None))
            if progress is not None:
                progress(seq + 1, count)
        self._send(mavlink2.MAVLink_mission_ack_message(ts, tc, ACCEPTED, mission_type))
        return tuple(items)

    def clear(self, mission_type: int = MISSION_TYPE_MISSION) -> None:
        """Clear the vehicle's ``mission_type`` list (MISSION_CLEAR_ALL -> MISSION_ACK)."""
        ts, tc = self.target_system, self.target_component
        self._transact(self._op("clear", mission_type, "on"),
                       mavlink2.MAVLink_mission_clear_all_message(ts, tc, mission_type),
                       self.timeout_s, mission_type, "MISSION_ACK", lambda msg: None,
                       accept_ack=True)

    def set_current(self, seq: int) -> None:
        """Make mission item ``seq`` current (MISSION_SET_CURRENT, confirmed by MISSION_CURRENT)."""
        ts, tc = self.target_system, self.target_component
        self._transact(f"set current item {seq} on system {ts}",
                       mavlink2.MAVLink_mission_set_current_message(ts, tc, seq),
                       self.timeout_s, None, f"MISSION_CURRENT with seq {seq}",
                       lambda msg: True if msg.get_type() == "MISSION_CURRENT" and msg.seq == seq
                       else None)

    # --- internals -------------------------------------------------------------------------

    def _op(self, verb: str, mission_type: int, preposition: str) -> str:
        kind = "" if mission_type == MISSION_TYPE_MISSION else f" ({mission_type_name(mission_type)})"
        return f"{verb}{kind} {preposition} system {self.target_system}"

    def _transact(self, op: str, out, interval_s: float, mission_type: int | None,
                  expecting: str, match, accept_ack: bool = False):
        """Send ``out`` and return ``match(msg)`` for the first reply it accepts (not None).

        An error MISSION_ACK of ``mission_type`` raises; an ACCEPTED one ends the wait only
        with ``accept_ack``. ``mission_type`` None: no mission_type filtering, no ACK handling.
        """
        step = _Step(self, op, out, interval_s)
        while True:
            msg = step.wait(lambda: expecting)
            if mission_type is None:
                result = match(msg)
                if result is not None:
                    return result
                continue
            if getattr(msg, "mission_type", MISSION_TYPE_MISSION) != mission_type:
                continue
            if msg.get_type() == "MISSION_ACK":
                if msg.type != ACCEPTED:
                    raise MissionProtocolError(f"{op}: vehicle answered {result_name(msg.type)}",
                                               result=msg.type)
                if accept_ack:
                    return True
                continue
            result = match(msg)
            if result is not None:
                return result

    def _accept(self, msg) -> bool:
        """Is ``msg`` from our vehicle (and, with ``own_sysid``, for us)?"""
        if msg.get_type() == "BAD_DATA" or msg.get_srcSystem() != self.target_system:
            return False
        if self.target_component and msg.get_srcComponent() != self.target_component:
            return False
        return self.own_sysid is None or getattr(msg, "target_system", 0) in (0, self.own_sysid)


class _Step:
    """One request/reply step: sends ``last`` now and again every ``interval_s`` until a reply,
    giving up after ``retries`` retries of ``timeout_s`` ((retries + 1) * timeout_s seconds)."""

    def __init__(self, client: MissionClient, op: str, last, interval_s: float):
        self.client = client
        self.op = op
        self.last = last
        self.interval_s = interval_s
        now = client._clock()
        self.give_up_at = now + (client.retries + 1) * client.timeout_s
        client._send(last)
        self.resend_at = now + interval_s

    def wait(self, expecting: Callable[[], str]):
        """The next message from the vehicle; resends on schedule; raises when out of budget."""
        c = self.client
        while True:
            now = c._clock()
            if now >= self.give_up_at - 1e-9:
                every = "" if self.interval_s >= c.timeout_s else \
                    f", re-sent every {self.interval_s:g} s"
                raise MissionProtocolError(
                    f"{self.op}: no {expecting()} after {c.retries} retries "
                    f"({c.timeout_s:g} s timeout{every})")
            if now >= self.resend_at - 1e-9:
                c._send(self.last)
                self.resend_at = now + self.interval_s
                continue
            msg = c._recv(min(self.resend_at, self.give_up_at) - now)
            if msg is not None and c._accept(msg):
                return msg
