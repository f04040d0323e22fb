"""A vehicle's failsafe as one record, and its one codec to and from STATUSTEXT.

The vehicle keeps these records (``vehicle_sim.vehicle.Vehicle.failsafe_events``) and sends each
as a STATUSTEXT when its failsafe fires (and once more when the failsafe ends, for a ground
station that was cut off when it fired); a ground station turns the STATUSTEXTs it receives back
into the same records (``gcs.link_policy.LinkSupervisor.on_statustext``), a repeated one counted
once. metrics.json's ``failsafe_events`` is :func:`failsafe_records` of them, in `formation sim`
(from the vehicle objects) and `formation run` (from the ground station) alike.

The text is ArduPlane-like and carries the vehicle's own simulation time to the millisecond:
``Failsafe short at 12.345s: no GCS, hold_course`` (at most 50 characters, STATUSTEXT's limit).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Iterable

from mission.framing import mavlink2

# trigger -> the word the text names it by
TRIGGER_WORDS = {"gcs_link_short": "short", "gcs_link_long": "long"}
ACTIONS = ("none", "hold_course", "rtl", "loiter")
# trigger -> the STATUSTEXT severity it is sent with
SEVERITIES = {"gcs_link_short": mavlink2.MAV_SEVERITY_WARNING,
              "gcs_link_long": mavlink2.MAV_SEVERITY_CRITICAL}
STATUSTEXT_MAX_CHARS = 50
MAX_EVENTS = 1000  # a list of these records keeps the latest this many
_WORD_TRIGGERS = {word: trigger for trigger, word in TRIGGER_WORDS.items()}
_CAUSE = " no GCS,"  # left out where the text would not fit (t_s of 10^6 s and more)
_TEXT = re.compile(r"Failsafe (short|long) at (\d+\.\d{3})s:(?: no GCS,)? ([a-z_]+)")


@dataclass(frozen=True)
class FailsafeEvent:
    """A failsafe that fired on vehicle ``sysid`` at its simulation time ``t_s`` (s, rounded to
    the millisecond: what the text carries). ``trigger``: a key of :data:`TRIGGER_WORDS`
    (``gcs_link_short``: no GCS setpoint for FS_SHORT_TIMEOUT; ``gcs_link_long``: for
    FS_LONG_TIMEOUT); ``action``: one of :data:`ACTIONS`."""

    t_s: float
    sysid: int
    trigger: str
    action: str

    def __post_init__(self):
        if self.trigger not in TRIGGER_WORDS:
            raise ValueError(f"unknown failsafe trigger {self.trigger!r}")
        if self.action not in ACTIONS:
            raise ValueError(f"unknown failsafe action {self.action!r}")
        if not self.t_s >= 0.0:
            raise ValueError(f"failsafe time {self.t_s!r} s is not a time of flight")
        object.__setattr__(self, "t_s", round(self.t_s, 3))

    def record(self) -> dict:
        """The entry of metrics.json's ``failsafe_events``."""
        return {"sysid": self.sysid, "t_s": self.t_s, "trigger": self.trigger,
                "action": self.action}


def to_statustext(event: FailsafeEvent) -> str:
    """The STATUSTEXT text of ``event`` (its sysid is the message's source system)."""
    head = f"Failsafe {TRIGGER_WORDS[event.trigger]} at {event.t_s:.3f}s:"
    text = f"{head}{_CAUSE} {event.action}"
    return text if len(text) <= STATUSTEXT_MAX_CHARS else f"{head} {event.action}"


def severity(event: FailsafeEvent) -> int:
    """The MAV_SEVERITY the STATUSTEXT of ``event`` is sent with."""
    return SEVERITIES[event.trigger]


def from_statustext(sysid: int, text: str | bytes) -> FailsafeEvent | None:
    """The event a STATUSTEXT of ``sysid`` reports, or None when it is not a failsafe's text."""
    if isinstance(text, bytes):
        text = text.decode("ascii", "replace")
    m = _TEXT.fullmatch(text.split("\x00", 1)[0])
    if m is None or m.group(3) not in ACTIONS:
        return None
    return FailsafeEvent(float(m.group(2)), sysid, _WORD_TRIGGERS[m.group(1)], m.group(3))


def failsafe_records(events: Iterable[FailsafeEvent]) -> list[dict]:
    """metrics.json's ``failsafe_events``: the records sorted by (t_s, sysid)."""
    return [e.record() for e in sorted(events, key=lambda e: (e.t_s, e.sysid))]


def keep_latest(events: list[FailsafeEvent], event: FailsafeEvent) -> None:
    """Append ``event`` to ``events``, dropping the oldest beyond :data:`MAX_EVENTS`."""
    events.append(event)
    del events[:-MAX_EVENTS]
