"""Whether a formation can fly a route as written (docs/turns.md, "Routes").

The leader flies each corner as a planned turn (:func:`gcs.leader.plan_turn`) at the limits the
formation allows there (:func:`gcs.formation_turns.turn_limits_basis`): the turn begins
``lead_in_m`` before the corner on the leg into it and ends ``lead_out_m`` after it on the leg
out. The whole route is planned ahead, corner by corner, and it can be flown as written when

- the first turn begins after the leader's start: ``lead_in(first) <= |start -> wp_1|``;
- two consecutive turns do not overlap: ``lead_out(k) + lead_in(k+1) <= |wp_k -> wp_k+1|``
  (equality is two turns with no straight leg between them; an S of two opposite turns then
  reverses its turn rate at the turn-rate acceleration both were planned with, so every slot's
  speed and acceleration stay inside the envelope through the reversal as through each turn);
- the last turn ends before the last waypoint: ``lead_out(last) <= |wp_n-1 -> wp_n|``.

Otherwise a turn would begin late, on the wrong leg, or never end: the route is refused, with
the corner, the slot whose envelope sets the turn's size, and the limit it would break. Every
formation the mission defines is checked at every corner (which one is in force there depends on
the flight's timing); the most demanding sets the turn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

from mission.angles import wrap_pi
from mission.scenario import Formation, Waypoint

from .formation_turns import Envelope, FormationTurnConfig, TurnLimitsBasis, turn_limits_basis
from .leader import MIN_TURN_DEG, plan_turn, planned_turn_rate_rad_s


@dataclass(frozen=True)
class CornerTurn:
    """The planned turn at route waypoint ``index`` (0-based) for ``formation``: it begins
    ``lead_in_m`` before the corner and ends ``lead_out_m`` after it (m, along the legs)."""

    index: int
    formation: str
    lead_in_m: float
    lead_out_m: float
    course_change_deg: float
    basis: TurnLimitsBasis
    slots: tuple[tuple[int, float, float], ...]  # (sysid, dx_m, dy_m) in the basis's order


@dataclass(frozen=True)
class RouteProblem:
    """Why the route cannot be flown as written at waypoint ``index`` (0-based)."""

    index: int
    text: str


def corner_turns(route: tuple[Waypoint, ...], speed_m_s: float,
                 formations: Mapping[str, Formation], cfg: FormationTurnConfig,
                 envelope: Envelope, max_bank_rad: float, bank_reserve: float
                 ) -> list[CornerTurn]:
    """The most demanding planned turn (largest ``lead_in + lead_out``) over ``formations`` at
    every corner of ``route`` whose course changes by at least the leader's smallest planned
    turn, flown at ``speed_m_s``."""
    turns = (_corner(k, route[k - 1], route[k], route[k + 1], speed_m_s, formations, cfg,
                     envelope, max_bank_rad, bank_reserve) for k in range(1, len(route) - 1))
    return [t for t in turns if t is not None]


def _corner(k, prev, wp, nxt, speed_m_s, formations, cfg, envelope, max_bank_rad,
            bank_reserve) -> CornerTurn | None:
    """:func:`corner_turns` at ``route[k]`` = ``wp``; None where it is no planned turn."""
    c0 = math.atan2(wp.y_m - prev.y_m, wp.x_m - prev.x_m)
    c1 = math.atan2(nxt.y_m - wp.y_m, nxt.x_m - wp.x_m)
    dchi = wrap_pi(c1 - c0)
    if abs(dchi) < math.radians(MIN_TURN_DEG):
        return None
    best = None
    for name, formation in formations.items():
        slots = tuple((sid, s.dx_m, s.dy_m) for sid, s in sorted(formation.slots.items()))
        basis = turn_limits_basis(cfg, envelope, max_bank_rad,
                                  [(dx, dy) for _, dx, dy in slots], speed_m_s, wp.h_m)
        if basis.limits.max_bank_rad <= 0.0:
            lead_in = lead_out = math.inf
        else:
            plan = plan_turn(wp.x_m, wp.y_m, c0, c1, speed_m_s,
                             planned_turn_rate_rad_s(speed_m_s, basis.limits, bank_reserve),
                             basis.limits.max_turn_accel_rad_s2)
            lead_in = math.hypot(wp.x_m - plan.x_m[0], wp.y_m - plan.y_m[0])
            lead_out = math.hypot(plan.x_m[-1] - wp.x_m, plan.y_m[-1] - wp.y_m)
        turn = CornerTurn(k, name, lead_in, lead_out, math.degrees(dchi), basis, slots)
        if best is None or lead_in + lead_out > best.lead_in_m + best.lead_out_m:
            best = turn
    return best


def route_problems(start_xy_m: tuple[float, float], route: tuple[Waypoint, ...],
                   speed_m_s: float, formations: Mapping[str, Formation],
                   cfg: FormationTurnConfig, envelope: Envelope, max_bank_rad: float,
                   bank_reserve: float) -> list[RouteProblem]:
    """Every reason (module doc) the formation cannot fly ``route`` from ``start_xy_m`` as
    written; empty if it can."""
    if not route:
        return []
    points = [start_xy_m] + [(w.x_m, w.y_m) for w in route]
    legs = [math.dist(a, b) for a, b in zip(points, points[1:])]  # legs[k]: into route[k]
    full = (Waypoint(x_m=start_xy_m[0], y_m=start_xy_m[1], h_m=route[0].h_m),) + tuple(route)
    turns = {t.index - 1: t for t in corner_turns(full, speed_m_s, formations, cfg, envelope,
                                                  max_bank_rad, bank_reserve)}
    problems = []
    for k, leg in enumerate(legs):
        before = turns.get(k - 1)   # the turn at the start of leg k (at route[k - 1])
        after = turns.get(k)        # the turn at its end (at route[k])
        need_out = before.lead_out_m if before is not None else 0.0
        need_in = after.lead_in_m if after is not None else 0.0
        if need_out + need_in <= leg:
            continue
        if after is not None and (before is None or after.lead_in_m >= before.lead_out_m):
            at, turn = k, after
        else:
            at, turn = k - 1, before
        src = "the start" if k == 0 else f"waypoint {k}"
        parts = []
        if before is not None:
            parts.append(f"{_km(need_out)} after waypoint {k}")
        if after is not None:
            parts.append(f"{_km(need_in)} before waypoint {k + 1}")
        problems.append(RouteProblem(at, (
            f"waypoint {at + 1} (x {route[at].x_m:.0f} m, y {route[at].y_m:.0f} m, a "
            f"{abs(turn.course_change_deg):.0f} deg turn): the leg from {src} to waypoint "
            f"{k + 1} is {_km(leg)}, but its turns need {_km(need_out + need_in)} "
            f"({' and '.join(parts)}). {_limit_text(turn, speed_m_s, route[at].h_m)} "
            f"Lengthen the leg to {_km(need_out + need_in)} or more, or fly a narrower "
            f"formation.")))
    return problems


def _km(m: float) -> str:
    return "an unbounded length" if not math.isfinite(m) else f"{m / 1000.0:.2f} km"


def _limit_text(turn: CornerTurn, speed_m_s: float, h_m: float) -> str:
    """Which slot and which limit set the size of ``turn``."""
    b = turn.basis
    head = f"Formation {turn.formation!r} at {speed_m_s:.0f} m/s and {h_m:.0f} m"
    if b.limits.max_bank_rad <= 0.0:
        return (f"{head} may not turn at all: its speed is at the edge of the envelope "
                f"({b.k_min * speed_m_s:.0f}-{b.k_max * speed_m_s:.0f} m/s with margins).")
    bank = math.degrees(b.limits.max_bank_rad)
    if b.bank_by_aircraft or b.binding.slot is None:
        why = f"banks at most {bank:.1f} deg, the leader's own limit"
    else:
        sid, dx, dy = turn.slots[b.binding.slot]
        side = (f"exceed {b.k_max * speed_m_s:.0f} m/s" if b.binding.side == "fast"
                else f"fall below {b.k_min * speed_m_s:.0f} m/s")
        way = "right" if b.binding.turn > 0 else "left"
        why = (f"banks at most {bank:.1f} deg (radius {b.binding.radius_m / 1000.0:.2f} km): "
               f"tighter, the slot of sysid {sid} (dx {dx:.0f} m, dy {dy:.0f} m) would {side} "
               f"turning {way}, outside its envelope less the speed margin")
    text = f"{head} {why}"
    if b.far_slot is not None and math.isfinite(b.accel_m_s2):
        sid, dx, dy = turn.slots[b.far_slot]
        text += (f"; it rolls in at {math.degrees(b.limits.max_turn_accel_rad_s2):.3f} deg/s^2, "
                 f"the {b.accel_m_s2:.2f} m/s^2 the slot of sysid {sid}, "
                 f"{math.hypot(dx, dy) / 1000.0:.2f} km from the leader, may be asked for")
    return text + "."


def scenario_route_problems(scenario, config=None) -> list[RouteProblem]:
    """:func:`route_problems` of ``scenario`` (a :class:`mission.scenario.Scenario`): its
    leader's start, route and formations, the envelope of its aircraft types and the GCS
    configuration ``config`` (default config/gcs.yaml)."""
    from .config import load_gcs_config
    from .formation_turns import load_envelope

    cfg = config or load_gcs_config()
    models = tuple(sorted({a.model for a in scenario.aircraft}))
    leader = scenario.leader().initial
    return route_problems((leader.x_m, leader.y_m), scenario.route.waypoints,
                          scenario.route.speed_m_s, scenario.formations, cfg.formation_turns,
                          load_envelope(models=models), math.radians(cfg.leader.max_bank_deg),
                          cfg.leader.turn_bank_reserve)


def refusal_text(path, problems: list[RouteProblem]) -> str:
    """The message a command prints when it refuses ``path``'s route (one line per problem)."""
    lines = [f"{path}: this formation cannot fly the route as written (docs/turns.md, "
             f"\"Routes\"):"]
    lines += [f"  - {p.text}" for p in problems]
    return "\n".join(lines)


def mission_route_problems(mission_set, config=None) -> list[RouteProblem]:
    """:func:`route_problems` of a mission list as a vehicle would hold it (a
    :class:`mission.encoding.MissionSet`, e.g. read from a WPL or .plan file): the route and
    formations it encodes, from its home item, at its DO_CHANGE_SPEED speed, for the default
    aircraft type. Empty when the list encodes no formation or route, or cannot be decoded
    (the vehicle's own checks answer for that)."""
    from mission.encoding import MissionDecodeError, decode_mission
    from mission.geodesy import GeoOrigin
    from mission.scenario import Route

    from .config import load_gcs_config
    from .formation_turns import load_envelope

    items = sorted(mission_set.mission, key=lambda it: it.seq)
    if not items:
        return []
    home = items[0]
    origin = GeoOrigin(lat_deg=home.x * 1e-7, lon_deg=home.y * 1e-7)  # heights stay MSL
    try:
        d = decode_mission(items, mission_set.fence, origin)
    except MissionDecodeError:
        return []
    if not d.formations or not d.route:
        return []
    cfg = config or load_gcs_config()
    start = d.home_m[:2] if d.home_m is not None else (0.0, 0.0)
    return route_problems(start, d.route, d.speed_m_s or Route.speed_m_s, d.formations,
                          cfg.formation_turns, load_envelope(),
                          math.radians(cfg.leader.max_bank_deg), cfg.leader.turn_bank_reserve)
