"""The parameter protocol (PARAM_REQUEST_LIST / READ / SET -> PARAM_VALUE).

Parameters are views onto live settings: each has a getter, a setter, a range and a MAVLink
type. A PARAM_SET with NaN/inf, out of range, or naming an unknown or read-only parameter is
rejected: counted, and answered with a PARAM_VALUE carrying the unchanged value (as ArduPilot
does) so the client sees the set did not take.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from typing import Callable

from mission.framing import mavlink2

REAL32 = mavlink2.MAV_PARAM_TYPE_REAL32
INT32 = mavlink2.MAV_PARAM_TYPE_INT32
UINT8 = mavlink2.MAV_PARAM_TYPE_UINT8


@dataclass(frozen=True)
class ParamSpec:
    name: str  # <= 16 characters
    get: Callable[[], float]
    set: Callable[[float], None] | None  # None: read-only
    lo: float
    hi: float
    ptype: int = REAL32
    doc: str = ""

    def __post_init__(self):
        if len(self.name) > 16:
            raise ValueError(f"parameter name {self.name!r} longer than 16 characters")


class ParamTable:
    def __init__(self, specs: list[ParamSpec], send: Callable[[object], None]):
        self._specs = {s.name: s for s in specs}
        self._order = [s.name for s in specs]
        self._send = send
        self.counters: Counter[str] = Counter()
        self._pending_list: list[int] = []  # indices still to send for a PARAM_REQUEST_LIST

    def __contains__(self, name: str) -> bool:
        return name in self._specs

    def value(self, name: str) -> float:
        return float(self._specs[name].get())

    def _value_msg(self, idx: int):
        spec = self._specs[self._order[idx]]
        return mavlink2.MAVLink_param_value_message(
            spec.name.encode(), float(spec.get()), spec.ptype, len(self._order), idx)

    def handle(self, msg) -> bool:
        kind = msg.get_type()
        if kind == "PARAM_REQUEST_LIST":
            # sent a few per step by pump(), so a list request cannot stall the plant
            self._pending_list = list(range(len(self._order)))
            return True
        if kind == "PARAM_REQUEST_READ":
            name = _name(msg.param_id)
            if msg.param_index >= 0:
                if msg.param_index < len(self._order):
                    self._send(self._value_msg(msg.param_index))
                else:
                    self.counters["param_read_bad_index"] += 1
            elif name in self._specs:
                self._send(self._value_msg(self._order.index(name)))
            else:
                self.counters["param_read_unknown"] += 1
            return True
        if kind == "PARAM_SET":
            self._set(_name(msg.param_id), msg.param_value)
            return True
        return False

    def pump(self, max_msgs: int = 10) -> None:
        """Send up to ``max_msgs`` PARAM_VALUEs of a pending list request."""
        for _ in range(min(max_msgs, len(self._pending_list))):
            self._send(self._value_msg(self._pending_list.pop(0)))

    def _set(self, name: str, value: float) -> None:
        spec = self._specs.get(name)
        if spec is None:
            self.counters["param_set_unknown"] += 1
            return
        idx = self._order.index(name)
        ok = spec.set is not None and math.isfinite(value) and spec.lo <= value <= spec.hi
        if ok and spec.ptype != REAL32 and value != round(value):
            ok = False
        if ok:
            try:
                spec.set(float(value))
            except ValueError:  # a cross-parameter rule (e.g. long timeout > short timeout)
                ok = False
        if ok:
            self.counters["param_set_ok"] += 1
        else:
            self.counters["param_set_rejected"] += 1
        self._send(self._value_msg(idx))

    def set_local(self, name: str, value: float) -> bool:
        """Set from config/CLI with the same validation; True if it took."""
        before = self.counters["param_set_ok"]
        saved, self._send = self._send, (lambda m: None)
        try:
            self._set(name, value)
        finally:
            self._send = saved
        return self.counters["param_set_ok"] > before


def _name(raw) -> str:
    if isinstance(raw, bytes):
        raw = raw.decode("ascii", "replace")
    return raw.split("\x00", 1)[0]
