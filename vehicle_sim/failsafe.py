"""GCS-link failsafe for GUIDED flight (ArduPlane-like short / long actions).

It arms with the first valid setpoint received in GUIDED. In GUIDED, no valid setpoint for
``short_timeout_s`` -> short action (hold course, reported as CRUISE); still none after
``long_timeout_s`` -> long action (RTL at an altitude stacked by sysid, or LOITER). Fresh
setpoints alone do not end a failsafe: an explicit mode change does (the GCS sends GUIDED when
the link recovers). Times are simulation seconds; this class never reads a clock.

The failsafe owns its :class:`FailsafeConfig`: the FS_* / RTL_* parameters change it through
:meth:`LinkFailsafe.configure` (the long timeout must stay above the short one), and the
vehicle reads the live values from ``cfg``.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from .config import Configured, FailsafeConfig

MAX_HISTORY = 64


class FailsafeState(enum.Enum):
    OK = "ok"
    SHORT = "short"
    LONG = "long"


# the trigger of each escalation, as mission.failsafe_event names it
TRIGGERS = {FailsafeState.SHORT: "gcs_link_short", FailsafeState.LONG: "gcs_link_long"}


@dataclass(frozen=True)
class Escalation:
    """The failsafe went to ``state`` at simulation time ``t_s`` (s), ``silent_s`` (s) after
    the last valid setpoint, with the configured ``action``."""

    t_s: float
    state: FailsafeState
    action: str  # "hold_course" | "rtl" | "loiter" | "none"
    silent_s: float = 0.0

    @property
    def trigger(self) -> str:
        """``gcs_link_short`` or ``gcs_link_long`` (:mod:`mission.failsafe_event`)."""
        return TRIGGERS[self.state]


class LinkFailsafe(Configured):
    def __init__(self, cfg: FailsafeConfig):
        self.cfg = cfg
        self.armed = False
        self.state = FailsafeState.OK
        self.last_setpoint_s = 0.0
        self.history: list[Escalation] = []  # the latest MAX_HISTORY escalations

    @property
    def active(self) -> bool:
        """A short or long action is in force."""
        return self.state != FailsafeState.OK

    def on_setpoint(self, t_s: float, in_guided: bool) -> None:
        self.last_setpoint_s = t_s
        if in_guided and self.state == FailsafeState.OK:
            self.armed = True

    def on_standing_order(self, t_s: float) -> None:
        """A position target in GUIDED: the vehicle flies to it on its own outer loops, so a
        silent GCS is not a lost one (as ArduPlane's guided waypoint); disarms until the next
        attitude setpoint."""
        self.last_setpoint_s = t_s
        if self.state == FailsafeState.OK:
            self.armed = False

    def on_mode_command(self, t_s: float) -> None:
        """An explicit mode change ends any failsafe; re-arms with the next setpoint."""
        self.state = FailsafeState.OK
        self.armed = False
        self.last_setpoint_s = t_s

    def check(self, t_s: float, in_guided: bool) -> Escalation | None:
        """Call every step; returns an event when the failsafe escalates."""
        if not self.armed:
            return None
        silent = t_s - self.last_setpoint_s
        cfg = self.cfg
        if self.state == FailsafeState.OK and in_guided and silent >= cfg.short_timeout_s:
            self.state = FailsafeState.SHORT
            return self._record(Escalation(t_s, self.state, cfg.short_action, silent))
        if self.state == FailsafeState.SHORT and silent >= cfg.long_timeout_s:
            self.state = FailsafeState.LONG
            return self._record(Escalation(t_s, self.state, cfg.long_action, silent))
        return None

    def _record(self, ev: Escalation) -> Escalation:
        self.history.append(ev)
        del self.history[:-MAX_HISTORY]
        return ev
