"""The avoidance's operating limits against a crossing pop-up threat (docs/avoidance.md,
"Operating limits"): the analytic boundary, and which side of it each campaign run lies.

An aircraft flying straight at ``V`` meets a cylinder of radius ``r`` (plus its safe distance)
moving at ``v``; it first hears of it ``T`` before its unshifted path's closest approach, which
misses the axis by ``m``. After a reaction time ``tau`` (one avoidance period, and the roll-in
to the bank limit at the roll rate) it can displace its path, in ``t = T - tau``, sideways by
the S-turn's ``s(t)`` at the bank limit and along track by ``a t^2 / 4`` (its along-track
acceleration, speeding up then back). Only the part of a displacement across the relative
velocity ``w = v - V`` moves the closest approach: with ``u`` the unit vector of ``w`` in the
aircraft's track frame (forward ``u_x``, right ``u_y``), the largest new miss is
``M(t) = hypot(s(t) u_x, a t^2 / 4 u_y)`` more than ``m`` (the support of that displacement
ellipse across ``w``). The threat is escapable when ``m + M(T - tau) >= r + safe``: inside the
boundary. Climbing is left out: the map's movers reach far above the formation.

A run is inside the boundary when every aircraft of it is (the leader and each follower on its
slot, all at the route speed on the leader's track; :func:`run_inside`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gcs.config import load_gcs_config
from gcs.formation_turns import load_envelope
from mission.flightmech import s_turn_shift_m, turn_radius_m


@dataclass(frozen=True)
class Capability:
    """What an aircraft can do against a threat: ``speed_m_s``, the bank limit's
    ``turn_radius_m``, ``along_accel_m_s2`` (the smaller of full power and idle) and
    ``reaction_s``."""

    speed_m_s: float
    turn_radius_m: float
    along_accel_m_s2: float
    reaction_s: float

    @classmethod
    def of_formation(cls, speed_m_s: float, alt_m: float) -> Capability:
        """The formation's at ``speed_m_s`` and ``alt_m``, from config/gcs.yaml (bank limit,
        avoidance rate, roll rate) and the measured envelope."""
        cfg = load_gcs_config()
        bank = math.radians(cfg.leader.max_bank_deg)
        a_up, a_down = load_envelope().accelerations(alt_m, speed_m_s)
        along = min(a_up, -a_down) if math.isfinite(a_up) and math.isfinite(a_down) else 0.0
        reaction = (1.0 / cfg.avoidance_rate_hz
                    + cfg.leader.max_bank_deg / cfg.formation_turns.max_roll_rate_deg_s)
        return cls(speed_m_s, turn_radius_m(speed_m_s, bank), max(along, 0.0), reaction)

    def miss_gain_m(self, t_s: float, ux: float, uy: float) -> float:
        """``M(t - tau)``: the largest change of the closest approach (m) it can make in
        ``t_s`` (s) of warning against a relative velocity of unit vector (``ux``, ``uy``)."""
        t = max(0.0, t_s - self.reaction_s)
        lateral = s_turn_shift_m(t, self.speed_m_s, self.turn_radius_m)
        along = 0.25 * self.along_accel_m_s2 * t * t
        return math.hypot(lateral * ux, along * uy)


def relative_unit(speed_ratio: float, bearing_rad: float) -> tuple[float, float]:
    """Unit vector of the threat's velocity relative to the aircraft, in its track frame, for a
    threat at ``speed_ratio`` times its speed on ``bearing_rad`` from its track."""
    return _unit(speed_ratio * math.cos(bearing_rad) - 1.0, speed_ratio * math.sin(bearing_rad))


def _unit(wx: float, wy: float) -> tuple[float, float]:
    n = math.hypot(wx, wy)
    return (wx / n, wy / n) if n > 0.0 else (0.0, 0.0)


def warning_needed_s(cap: Capability, ux: float, uy: float, need_m: float,
                     t_max_s: float = 120.0) -> float:
    """The least warning (s) that moves a closest approach by ``need_m`` (m) against a relative
    velocity of unit vector (``ux``, ``uy``; :func:`relative_unit`); inf beyond ``t_max_s``."""
    if need_m <= 0.0:
        return 0.0
    if cap.miss_gain_m(t_max_s, ux, uy) < need_m:
        return math.inf
    lo, hi = 0.0, t_max_s
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if cap.miss_gain_m(mid, ux, uy) >= need_m else (mid, hi)
    return hi


def run_inside(scenario, cap: Capability) -> tuple[bool, float]:
    """(inside, slack_s) of a run's scenario with one mover: inside when every aircraft whose
    unshifted path comes within the mover's radius plus safe distance hears it early enough to
    move out (module doc); slack_s, the smallest warning less the warning needed (s)."""
    (mover,) = scenario.moving_obstacles
    lead = scenario.leader().initial
    course = math.radians(lead.heading_deg)
    v = scenario.route.speed_m_s
    t_hat = np.array([math.cos(course), math.sin(course)])
    n_hat = np.array([-t_hat[1], t_hat[0]])
    vel = np.array([mover.vx_m_s, mover.vy_m_s])
    w = vel - v * t_hat
    w2 = float(w @ w)
    ux, uy = _unit(float(w @ t_hat), float(w @ n_hat))
    need_r = mover.radius_m + mover.safe_distance_m
    slack = math.inf
    for ac in scenario.aircraft:
        r0 = np.array([mover.x_m - ac.initial.x_m, mover.y_m - ac.initial.y_m])
        t_ca = -float(r0 @ w) / w2 if w2 > 0.0 else 0.0
        miss = float(np.hypot(*(r0 + w * t_ca)))
        need = need_r - miss
        if need <= 0.0:
            continue
        slack = min(slack, t_ca - mover.appears_at_s - warning_needed_s(cap, ux, uy, need))
    return slack >= 0.0, slack
