"""Scheduled sensor faults, set as ArduPilot SITL sets them: by their SIM_* parameters
(docs/vehicle.md, "Faults").

A scenario's ``faults`` (:class:`mission.scenario.Fault`) become, for each aircraft, windows of
parameter changes: at the window's start the sensor settings take the changes, at its end the
values they had before come back (a PARAM_SET of the same parameter meanwhile is overwritten
at the end, as it would be by a script setting it back). The same change can be made live over
MAVLink (``param set SIM_GPS1_ENABLE 0``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .sensors import SensorSettings
from .sensors.truth import offset_deg


@dataclass(frozen=True)
class FaultWindow:
    """``changes`` (SensorParams fields -> values) in force over [t_s, t_s + duration_s)."""

    t_s: float
    duration_s: float
    changes: tuple[tuple[str, float], ...]
    label: str


def fault_window(fault, lat_deg: float, alt_m: float) -> FaultWindow:
    """The parameter changes of a :class:`mission.scenario.Fault` on an aircraft near
    (``lat_deg``, ``alt_m``) (a glitch in metres becomes degrees there)."""
    kind = fault.kind
    if kind == "gnss_glitch":
        dlat, dlon = offset_deg(lat_deg, alt_m, fault.north_m, fault.east_m)
        changes = (("gps1_glitch_lat_deg", dlat), ("gps1_glitch_lon_deg", dlon),
                   ("gps1_glitch_alt_m", fault.up_m))
    elif kind == "gnss_lost":
        changes = (("gps1_enable", 0),)
    elif kind == "airspeed_frozen":
        changes = (("arspd_freeze", 1),)
    elif kind == "baro_glitch":
        changes = (("baro_glitch_m", fault.up_m),)
    else:
        raise ValueError(f"unknown fault kind {kind!r}")
    h = math.hypot(fault.north_m, fault.east_m)
    label = kind + (f" {h:.0f} m" if kind == "gnss_glitch" else "")
    return FaultWindow(fault.t_s, fault.duration_s, changes, label)


class FaultSchedule:
    """Applies the windows to ``settings`` as simulation time passes (:meth:`step`)."""

    def __init__(self, settings: SensorSettings, windows: tuple[FaultWindow, ...]):
        self.settings = settings
        self._pending = sorted(windows, key=lambda w: w.t_s)
        self._active: list[tuple[float, FaultWindow, dict]] = []  # (end, window, saved)

    def step(self, t_s: float) -> list[str]:
        """Start and end the windows due at ``t_s``; the labels of what changed."""
        news = []
        for end, w, saved in list(self._active):
            if t_s >= end:
                self.settings.configure(**saved)
                self._active.remove((end, w, saved))
                news.append(f"{w.label} ended")
        while self._pending and t_s >= self._pending[0].t_s:
            w = self._pending.pop(0)
            saved = {k: getattr(self.settings.cfg, k) for k, _ in w.changes}
            self.settings.configure(**dict(w.changes))
            self._active.append((w.t_s + w.duration_s, w, saved))
            news.append(w.label)
        return news
