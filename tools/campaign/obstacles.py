"""Obstacles placed on a campaign run's path, and the formation it flies (`formation campaign`).

A campaign on ``config/missions/obstacle_field.yaml`` (``config/campaigns/obstacles.yaml``) draws
these run parameters (:class:`tools.campaign.spec.RunParams`) per run; this module turns them into
the run's scenario (docs/avoidance.md, "Random obstacles"):

``formation``
    The followers start in this formation's slots (from the leader's start, in its track frame)
    and keep it: ``initial_formation`` is set and the formation changes dropped.
``obstacle_case``
    ``none``; ``slot_line``: a static cylinder on the slot line of follower
    ``floor(obstacle_pick * n_followers)`` (the head-on trap), ``obstacle_ahead_m`` ahead of that
    follower's start, its axis ``obstacle_offset_m`` to the right of the line; ``gap_pair``: two
    cylinders about that point whose threat surfaces leave a gap of ``obstacle_gap_m`` (narrower
    than the formation); ``crossing``: a moving cylinder travelling at ``obstacle_speed_m_s`` on
    the bearing ``obstacle_bearing_deg`` (clockwise from the formation's track), timed to be at
    that point when the follower is (at the route speed); with ``obstacle_detect_s`` it is a
    pop-up threat, silent until that long before it gets there (``appears_at_s``; None: heard
    from the start).
``obstacle_radius_m``, ``obstacle_top_m``
    Threat radius of the static cylinders, and top height above the formation's altitude
    (negative: below it, a top the formation can pass over). Static obstacles keep a 30 m safe
    distance.
``obstacle_emitter``
    A mover's ADS-B emitter category (:mod:`mission.adsb_emitter`). Its radius and safe distance
    are those the GCS assumes for ADS-B traffic of that category (``config/gcs.yaml``
    ``adsb_emitter_radius_m``, else ``adsb_obstacle_radius_m``; ``adsb_obstacle_safe_distance_m``):
    ADS-B carries a size class, not a size, so a mover larger than its class's radius would be a
    knowledge error, not an avoidance one.
"""

from __future__ import annotations

import dataclasses
import math

from gcs.config import load_gcs_config
from mission.scenario import MovingObstacle, Scenario, StaticObstacle

SAFE_DISTANCE_M = 30.0


def _rotate(dx_m: float, dy_m: float, course_rad: float) -> tuple[float, float]:
    """A track-frame offset (forward, right; m) in the local north/east frame."""
    c, s = math.cos(course_rad), math.sin(course_rad)
    return dx_m * c - dy_m * s, dx_m * s + dy_m * c


def _fly_formation(base: Scenario, formation: str) -> Scenario:
    if formation not in base.formations:
        raise ValueError(f"formation {formation!r}: one of {', '.join(base.formations)}")
    lead = base.leader().initial
    course = math.radians(lead.heading_deg)
    slots = base.formations[formation].slots
    aircraft = []
    for ac in base.aircraft:
        if ac.role == "follower":
            sl = slots[ac.sysid]
            ox, oy = _rotate(sl.dx_m, sl.dy_m, course)
            ac = dataclasses.replace(ac, initial=dataclasses.replace(
                ac.initial, x_m=lead.x_m + ox, y_m=lead.y_m + oy, h_m=lead.h_m + sl.dh_m,
                speed_m_s=lead.speed_m_s, heading_deg=lead.heading_deg))
        aircraft.append(ac)
    return dataclasses.replace(base, aircraft=tuple(aircraft), initial_formation=formation,
                               formation_changes=())


def place_obstacles(base: Scenario, p) -> Scenario:
    """``base`` with the run's formation and obstacles (module doc); ``p``: the RunParams."""
    scen = base if p.formation is None else _fly_formation(base, p.formation)
    if p.obstacle_case == "none":
        return scen
    lead = scen.leader().initial
    course = math.radians(lead.heading_deg)
    slots = scen.formations[scen.initial_formation].slots
    fids = sorted(slots)
    k = fids[min(int(p.obstacle_pick * len(fids)), len(fids) - 1)]
    sl = slots[k]
    ox, oy = _rotate(sl.dx_m + p.obstacle_ahead_m, sl.dy_m + p.obstacle_offset_m, course)
    cx, cy = lead.x_m + ox, lead.y_m + oy
    top = lead.h_m + sl.dh_m + p.obstacle_top_m
    if top <= 0.0:
        raise ValueError(f"obstacle_top_m {p.obstacle_top_m}: the top must stay above the ground")
    r = p.obstacle_radius_m
    if p.obstacle_case == "slot_line":
        statics = (StaticObstacle(cx, cy, top, r, SAFE_DISTANCE_M),)
        return dataclasses.replace(scen, static_obstacles=scen.static_obstacles + statics)
    if p.obstacle_case == "gap_pair":
        half = 0.5 * p.obstacle_gap_m + r
        ex, ey = _rotate(0.0, half, course)
        statics = (StaticObstacle(cx - ex, cy - ey, top, r, SAFE_DISTANCE_M),
                   StaticObstacle(cx + ex, cy + ey, top, r, SAFE_DISTANCE_M))
        return dataclasses.replace(scen, static_obstacles=scen.static_obstacles + statics)
    # crossing: at (cx, cy) when the follower is, flying the route speed along its slot line
    t_meet = p.obstacle_ahead_m / scen.route.speed_m_s
    b = course + math.radians(p.obstacle_bearing_deg)
    vx, vy = p.obstacle_speed_m_s * math.cos(b), p.obstacle_speed_m_s * math.sin(b)
    gcs = load_gcs_config()
    appears = 0.0 if p.obstacle_detect_s is None else max(0.0, t_meet - p.obstacle_detect_s)
    mover = MovingObstacle(cx - vx * t_meet, cy - vy * t_meet, vx, vy,
                           gcs.traffic_radius_m(p.obstacle_emitter), top,
                           gcs.adsb_obstacle_safe_distance_m, appears_at_s=appears,
                           adsb_emitter=p.obstacle_emitter)
    return dataclasses.replace(scen, moving_obstacles=scen.moving_obstacles + (mover,))
