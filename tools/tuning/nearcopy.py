"""Whether a training scenario is a near-copy of an evaluation one (docs/tuning.md, "Protocol").

Two scenarios are compared in the **leader's initial frame**: positions relative to the
leader's start, rotated by its initial heading (along-track forward, cross-track right), so a
shift or a rotation of the whole scenario changes nothing; a left-right mirror (cross-track
and dy negated) is the same flight too. Formation offsets (dx, dy, dh) are already in the
leader's track frame. Every comparison is relative, within :data:`TOLERANCE` (10 %).

A training scenario T is a near-copy of an evaluation scenario E when T starts at E's
**flight condition** (the leader's start altitude above sea level and speed, each within 10 %
of E's) and at least one of:

- **formation step**: a follower of T flies the slots of a follower of E across one change
  (its offset before and after, each within 10 % of the larger of E's two offsets), the
  change being any of E's (or, for an E without a change, the slot E's follower holds and a T
  without a change). T's other followers, its change times, its route and its obstacles do
  not matter: fewer followers, another time, obstacles dropped or added leave the step E
  measures in the training set;
- **obstacle course**: E has obstacles and every one of them is in T (same kind; position in
  the leader's frame within 10 % of its distance from the leader's start; radius within 10 %;
  top above the leader's start within 10 % of the leader's altitude; a moving obstacle's
  velocity within 10 % of its speed, at least 1 m/s), whatever T's formations.

:func:`near_copy` returns why T copies E (which test matched, with the numbers), or None.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mission.scenario import FlightCondition, Scenario

TOLERANCE = 0.10          # relative: offsets, flight condition, obstacles
MIN_SPEED_SCALE_M_S = 1.0  # a moving obstacle's velocity is compared at least on this scale


@dataclass(frozen=True)
class SlotStep:
    """One follower's slots across one change: offsets (dx, dy, dh) m before and after
    (equal for a scenario without a change, where the follower holds its slot)."""

    sysid: int
    formation: str
    before_m: tuple[float, float, float]
    after_m: tuple[float, float, float]


@dataclass(frozen=True)
class Obstacle:
    """An obstacle in the leader's initial frame: position (along, cross) m from the leader's
    start, velocity (along, cross) m/s (0 for a static one), radius m, top above the leader's
    start altitude m."""

    kind: str
    position_m: tuple[float, float]
    velocity_m_s: tuple[float, float]
    radius_m: float
    top_above_leader_m: float


def _formation_sequence(sc: Scenario) -> list[str]:
    changes = sorted(sc.formation_changes, key=lambda c: c.t_s)
    return [sc.initial_formation, *(c.formation for c in changes)]


def _offset(sc: Scenario, formation: str, sysid: int) -> tuple[float, float, float]:
    s = sc.formations[formation].slots[sysid]
    return (float(s.dx_m), float(s.dy_m), float(s.dh_m))


def slot_steps(sc: Scenario) -> list[SlotStep]:
    """Every follower's slots across every change (or the slot it holds, without a change)."""
    seq = _formation_sequence(sc)
    pairs = list(zip(seq, seq[1:])) or [(seq[0], seq[0])]
    followers = [a.sysid for a in sc.aircraft if a.role == "follower"]
    return [SlotStep(k, b, _offset(sc, a, k), _offset(sc, b, k))
            for a, b in pairs for k in followers]


def _to_leader_frame(sc: Scenario, x_m: float, y_m: float) -> tuple[float, float]:
    init = sc.leader().initial
    psi = math.radians(init.heading_deg)
    dx, dy = x_m - init.x_m, y_m - init.y_m
    return (math.cos(psi) * dx + math.sin(psi) * dy, -math.sin(psi) * dx + math.cos(psi) * dy)


def _rotate(sc: Scenario, vn: float, ve: float) -> tuple[float, float]:
    psi = math.radians(sc.leader().initial.heading_deg)
    return (math.cos(psi) * vn + math.sin(psi) * ve, -math.sin(psi) * vn + math.cos(psi) * ve)


def obstacles(sc: Scenario) -> list[Obstacle]:
    """The static and moving obstacles in the leader's initial frame."""
    h0 = sc.leader().initial.h_m
    out = [Obstacle("static", _to_leader_frame(sc, o.x_m, o.y_m), (0.0, 0.0),
                    o.threat_radius_m, o.height_m - h0) for o in sc.static_obstacles]
    out += [Obstacle("moving", _to_leader_frame(sc, o.x_m, o.y_m), _rotate(sc, o.vx_m_s, o.vy_m_s),
                     o.radius_m, o.height_m - h0) for o in sc.moving_obstacles]
    return out


def _near(a, b, scale: float) -> bool:
    """|a - b| <= TOLERANCE * scale (vectors or numbers)."""
    return float(np.linalg.norm(np.subtract(a, b))) <= TOLERANCE * scale + 1e-9


def _mirror(v: tuple, sign: float) -> tuple:
    """Vector ``v`` with its second (cross-track, dy) component times ``sign``."""
    return (v[0], sign * v[1], *v[2:])


def same_condition(t: FlightCondition, e: FlightCondition) -> bool:
    """Altitude and speed of ``t`` each within TOLERANCE of ``e``'s."""
    return (abs(t.alt_m - e.alt_m) <= TOLERANCE * e.alt_m
            and abs(t.speed_m_s - e.speed_m_s) <= TOLERANCE * e.speed_m_s)


def step_matches(t: SlotStep, e: SlotStep, sign: float) -> bool:
    """Whether ``t`` (mirrored by ``sign``) flies ``e``'s slots: before and after each within
    TOLERANCE of the larger of ``e``'s two offsets."""
    scale = max(np.linalg.norm(e.before_m), np.linalg.norm(e.after_m))
    return (_near(_mirror(t.before_m, sign), e.before_m, scale)
            and _near(_mirror(t.after_m, sign), e.after_m, scale))


def obstacle_matches(t: Obstacle, e: Obstacle, sign: float, leader_alt_m: float) -> bool:
    """Whether ``t`` (mirrored by ``sign``) is ``e``; ``leader_alt_m``: the scale of the top."""
    return (t.kind == e.kind
            and _near(_mirror(t.position_m, sign), e.position_m, np.linalg.norm(e.position_m))
            and _near(_mirror(t.velocity_m_s, sign), e.velocity_m_s,
                      max(np.linalg.norm(e.velocity_m_s), MIN_SPEED_SCALE_M_S))
            and _near(t.radius_m, e.radius_m, e.radius_m)
            and _near(t.top_above_leader_m, e.top_above_leader_m, leader_alt_m))


def _vec(v) -> str:
    return "(" + ", ".join(f"{x:g}" for x in v) + ") m"


def _steps_copied(t: Scenario, e: Scenario) -> str | None:
    e_steps = slot_steps(e)
    t_steps = slot_steps(t)
    t_holds, e_holds = not t.formation_changes, not e.formation_changes
    if t_holds != e_holds:
        return None
    for sign in (1.0, -1.0):
        hits = [(a, b) for a in t_steps for b in e_steps if step_matches(a, b, sign)]
        if hits:
            a, b = hits[0]
            n = len({h[0].sysid for h in hits})
            what = "holds" if e_holds else f"flies across the change to {b.formation!r}"
            return (f"formation step: follower {a.sysid}'s slots {_vec(a.before_m)} -> "
                    f"{_vec(a.after_m)} are within {TOLERANCE:.0%} of follower {b.sysid}'s, "
                    f"which {e.name!r} {what} ({_vec(b.before_m)} -> {_vec(b.after_m)}"
                    f"{', mirrored' if sign < 0 else ''}); followers copying a step of {e.name!r}: "
                    f"{n} of {len({s.sysid for s in t_steps})}")
    return None


def _course_copied(t: Scenario, e: Scenario, e_alt_m: float) -> str | None:
    e_obs, t_obs = obstacles(e), obstacles(t)
    if not e_obs:
        return None
    for sign in (1.0, -1.0):
        if all(any(obstacle_matches(a, b, sign, e_alt_m) for a in t_obs) for b in e_obs):
            return (f"obstacle course: all {len(e_obs)} obstacles of {e.name!r} are in it, "
                    f"in the leader's initial frame within {TOLERANCE:.0%}"
                    f"{' (mirrored)' if sign < 0 else ''}")
    return None


def _obstacle_note(t: Scenario, e: Scenario, e_alt_m: float) -> str:
    e_obs, t_obs = obstacles(e), obstacles(t)
    if not e_obs:
        return f"{e.name!r} has no obstacle"
    kept = sum(any(obstacle_matches(a, b, s, e_alt_m) for a in t_obs for s in (1.0, -1.0))
               for b in e_obs)
    return (f"it keeps {kept} of the {len(e_obs)} obstacles of {e.name!r}"
            + (" (dropping obstacles does not make a copy clean)" if kept < len(e_obs) else ""))


def near_copy(t: Scenario, e: Scenario) -> str | None:
    """Why training scenario ``t`` is a near-copy of evaluation scenario ``e`` (the module
    doc's rule), or None."""
    ct, ce = t.leader_condition(), e.leader_condition()
    if not same_condition(ct, ce):
        return None
    cond = (f"flight condition {ct.alt_m:g} m / {ct.speed_m_s:g} m/s within {TOLERANCE:.0%} of "
            f"{ce.alt_m:g} m / {ce.speed_m_s:g} m/s")
    step = _steps_copied(t, e)
    if step:
        return f"{step}; {cond}; {_obstacle_note(t, e, ce.alt_m)}"
    course = _course_copied(t, e, ce.alt_m)
    if course:
        return f"{course}; {cond}"
    return None


__all__ = ["Obstacle", "SlotStep", "TOLERANCE", "near_copy",
           "obstacle_matches", "obstacles", "same_condition", "slot_steps", "step_matches"]
