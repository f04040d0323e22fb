"""Each vehicle's navigation health as the ground station judges it (docs/architecture.md,
"Navigation health").

A vehicle's navigation is **degraded** while any of these holds (the reasons, as logged):

- ``no_fix``: GPS_RAW_INT reports no 3-D fix (fix_type < 3);
- ``ekf_uninitialized``: EKF_STATUS_REPORT has EKF_UNINITIALIZED set;
- ``ekf_no_pos_abs``: EKF_STATUS_REPORT lacks EKF_POS_HORIZ_ABS;
- ``gps_glitch``: EKF_STATUS_REPORT has EKF_GPS_GLITCHING set;
- ``test_ratio``: a velocity / horizontal / vertical position test ratio above 1 (the
  "variance" fields, sqrt of the ratios, as ArduPilot fills them);
- ``position_jump``: a GLOBAL_POSITION_INT jumped from the tracker's prediction by more than
  the gate (:class:`gcs.state.StateTracker`; a one-off: it counts at its sample only);
- ``reports_stale``: GPS_RAW_INT / EKF_STATUS_REPORT were heard and then none for
  ``report_timeout_s`` while the link itself is alive.

Every report is judged when it arrives (degraded at once: within one report, 0.2 s at the 5 Hz
the station asks for); it recovers only after ``recovery_s`` with no fault (hysteresis). Each
transition is an event (``"<sysid>: navigation degraded (<reasons>)"`` and ``"<sysid>:
navigation recovered"``) and :attr:`NavHealth.intervals` keeps the degraded intervals for
metrics.json's ``nav_events``. Before any report a vehicle counts as healthy (the station flies
as before). GPS_RAW_INT's accuracies also give the tracker its measurement noise
(:func:`noise_of`): h_acc is taken as the RMS horizontal radius (per axis h_acc / sqrt 2);
h_acc = v_acc = 0 (unknown, or ideal sensors) leaves the tracker a pass-through.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

from mission.framing import mavlink2
from mission.pathlaw import altitude_gamma_rad

from .config import LeaderGuidanceConfig, NavConfig
from .leader import WindCommand
from .state import AircraftState, Jump, MeasurementNoise

MIN_VEL_NOISE_M_S = 0.1  # velocity 1-sigma when a fix reports h_acc but no vel_acc
_REPORTS = ("GPS_RAW_INT", "EKF_STATUS_REPORT")


def noise_of(msg) -> MeasurementNoise | None:
    """The measurement noise of a vehicle's samples from its GPS_RAW_INT ``msg``; None when it
    reports no accuracy (h_acc = v_acc = 0) or no 3-D fix."""
    h_acc, v_acc = getattr(msg, "h_acc", 0) * 1e-3, getattr(msg, "v_acc", 0) * 1e-3
    vel_acc = getattr(msg, "vel_acc", 0) * 1e-3
    if (h_acc <= 0.0 and v_acc <= 0.0) or msg.fix_type < mavlink2.GPS_FIX_TYPE_3D_FIX:
        return None
    h_acc = h_acc if h_acc > 0.0 else v_acc
    v_acc = v_acc if v_acc > 0.0 else h_acc
    return MeasurementNoise(h_acc / math.sqrt(2.0), v_acc,
                            vel_acc if vel_acc > 0.0 else MIN_VEL_NOISE_M_S, h_acc, v_acc)


@dataclass
class DegradedInterval:
    """One degraded spell: start and end (s, GCS simulation time; end None while it lasts) and
    every reason seen during it."""

    start_s: float
    end_s: float | None = None
    reasons: list[str] = field(default_factory=list)

    def record(self) -> dict:
        return {"start_s": self.start_s, "end_s": self.end_s, "reasons": list(self.reasons)}


class NavHealth:
    """One vehicle's navigation health (module doc). ``event(t_s, text)`` logs a transition."""

    def __init__(self, sysid: int, cfg: NavConfig, event: Callable[[float, str], None]):
        self.sysid = sysid
        self.cfg = cfg
        self._event = event
        self.degraded = False
        self.faults: dict[str, set[str]] = {k: set() for k in _REPORTS + ("stale",)}  # by source
        self.last_report_s: dict[str, float] = {}
        self.healthy_since_s: float | None = None  # no fault since (while degraded)
        self.intervals: list[DegradedInterval] = []
        self.h_acc_m = 0.0  # the last reported horizontal accuracy (m; 0: unknown / ideal)
        self.last_fix_type: int | None = None

    @property
    def reasons(self) -> set[str]:
        """The faults standing now."""
        return set().union(*self.faults.values())

    # -- reports ------------------------------------------------------------------------------
    def on_gps_raw(self, msg, now_s: float) -> None:
        self.last_report_s["GPS_RAW_INT"] = now_s
        self.last_fix_type = msg.fix_type
        fix3d = msg.fix_type >= mavlink2.GPS_FIX_TYPE_3D_FIX
        self.h_acc_m = getattr(msg, "h_acc", 0) * 1e-3 if fix3d else 0.0
        self._set("GPS_RAW_INT", set() if fix3d else {"no_fix"}, now_s)

    def on_ekf_status(self, msg, now_s: float) -> None:
        self.last_report_s["EKF_STATUS_REPORT"] = now_s
        f = msg.flags
        faults = set()
        if f & mavlink2.EKF_UNINITIALIZED:
            faults.add("ekf_uninitialized")
        if not f & mavlink2.EKF_POS_HORIZ_ABS:
            faults.add("ekf_no_pos_abs")
        if f & mavlink2.EKF_GPS_GLITCHING:
            faults.add("gps_glitch")
        ratios = (msg.velocity_variance, msg.pos_horiz_variance, msg.pos_vert_variance)
        if any(not (r <= 1.0) for r in ratios):  # NaN counts as a fault too
            faults.add("test_ratio")
        self._set("EKF_STATUS_REPORT", faults, now_s)

    def on_jump(self, jump: Jump, now_s: float) -> None:
        """A position jump the tracker saw (a one-off fault: healthy counts from now)."""
        self._fault_now(now_s, {"position_jump"},
                        f"jump {jump.distance_m:.1f} m > gate {jump.gate_m:.1f} m"
                        f"{' (vertical)' if jump.vertical else ''}")

    # -- state --------------------------------------------------------------------------------
    def update(self, now_s: float, link_alive: bool = True) -> bool:
        """Stale reports and recovery at ``now_s`` (s; every guidance tick); degraded?
        ``link_alive``: the vehicle's other telemetry is still arriving (reports missing while
        it does are late, not a lost link's)."""
        stale = link_alive and any(now_s - t > self.cfg.report_timeout_s
                                   for t in self.last_report_s.values())
        if stale and not self.faults["stale"]:
            self.faults["stale"] = {"reports_stale"}
            self._fault_now(now_s, {"reports_stale"})
        elif not stale and self.faults["stale"]:
            self.faults["stale"] = set()
            self._healthy_from(now_s)
        if (self.degraded and not self.reasons and self.healthy_since_s is not None
                and now_s - self.healthy_since_s >= self.cfg.recovery_s):
            self.degraded = False
            self.intervals[-1].end_s = now_s
            self._event(now_s, f"{self.sysid}: navigation recovered")
        return self.degraded

    def _healthy_from(self, now_s: float) -> None:
        if self.degraded and not self.reasons and self.healthy_since_s is None:
            self.healthy_since_s = now_s

    def _set(self, source: str, faults: set[str], now_s: float) -> None:
        new = faults - self.faults[source]
        self.faults[source] = faults
        if new:
            self._fault_now(now_s, new)
        else:
            self._healthy_from(now_s)

    def _fault_now(self, now_s: float, reasons: set[str], detail: str = "") -> None:
        self.healthy_since_s = None
        if not self.degraded:
            self.degraded = True
            self.intervals.append(DegradedInterval(now_s))
            self._event(now_s, f"{self.sysid}: navigation degraded ({', '.join(sorted(reasons))})"
                        + (f": {detail}" if detail else ""))
        elif detail:
            self._event(now_s, f"{self.sysid}: navigation {', '.join(sorted(reasons))}: {detail}")
        seen = self.intervals[-1].reasons
        seen.extend(r for r in sorted(reasons) if r not in seen)
        self._healthy_from(now_s)  # a one-off (a jump) leaves no standing fault: wait from now


class NavMonitor:
    """Every vehicle's :class:`NavHealth`, fed by the station; its records for metrics.json."""

    def __init__(self, sysids, cfg: NavConfig, event: Callable[[float, str], None],
                 leader_sysid: int | None = None):
        self.cfg = cfg
        self.leader_sysid = leader_sysid
        self.vehicles = {s: NavHealth(s, cfg, event) for s in sysids}

    def degraded(self, sysid: int) -> bool:
        return self.vehicles[sysid].degraded

    def margin_m(self, sysid: int) -> float:
        """The vehicle's threat radius widening in the avoidance (m): ``accuracy_margin_sigmas``
        reported h_acc, plus ``degraded_margin_m`` while a follower is degraded (not the
        leader, on whose estimate the formation keeps flying); 0 with ideal sensors."""
        v = self.vehicles[sysid]
        held = v.degraded and sysid != self.leader_sysid
        return (self.cfg.accuracy_margin_sigmas * v.h_acc_m
                + (self.cfg.degraded_margin_m if held else 0.0))

    def records(self) -> dict:
        """metrics.json's ``nav_events``: sysid -> its degraded intervals (vehicles that had
        one only: {} for a flight on ideal sensors)."""
        return {str(s): [i.record() for i in v.intervals]
                for s, v in self.vehicles.items() if v.intervals}


@dataclass(frozen=True)
class SafeHold:
    """A follower held on a safe course: the altitude (m) and thrust (0..1) it had when its
    navigation was found degraded."""

    h_m: float
    thrust: float


def safe_course_command(f: AircraftState, hold: SafeHold, alpha_1g_rad: float | None,
                        leader_speed_m_s: float, lcfg: LeaderGuidanceConfig) -> WindCommand:
    """The safe-course setpoint of a held follower flying ``f``: wings level (mu_c = 0; the
    setpoint keeps its yaw, so it flies on along its track), the flight path that brings it
    back to ``hold.h_m`` with the leader's altitude law
    (:func:`mission.pathlaw.altitude_gamma_rad` at ``altitude_time_constant_s``, at most
    ``max_gamma_deg``, ``k_gamma``) about the formation's 1-g alpha trim scaled to its speed
    (its own alpha before the trim is known), alpha within the leader's limits, the thrust it
    had."""
    max_gamma = math.radians(lcfg.max_gamma_deg)
    gamma_c = altitude_gamma_rad(hold.h_m - f.h_m, max(f.speed_m_s, 50.0),
                                 lcfg.altitude_time_constant_s)
    gamma_c = max(-max_gamma, min(max_gamma, gamma_c))
    if alpha_1g_rad is not None and math.isfinite(alpha_1g_rad):
        trim = alpha_1g_rad * (max(leader_speed_m_s, 50.0) / max(f.speed_m_s, 50.0)) ** 2
    else:
        trim = f.alpha_rad
    alpha = trim + lcfg.k_gamma * (gamma_c - f.gamma_rad)
    alpha = max(math.radians(lcfg.min_alpha_deg), min(math.radians(lcfg.max_alpha_deg), alpha))
    return WindCommand(alpha, 0.0, hold.thrust)
