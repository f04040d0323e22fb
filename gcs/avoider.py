"""The station's avoidance interface: an :class:`Avoider` turns a tick's
:class:`gcs.snapshot.FormationSnapshot` into an :class:`AvoidanceBias`.

One class per mode implements it (:class:`gcs.apf_paper.PaperAvoider`,
:class:`gcs.apf_lookahead.LookaheadAvoider`, :class:`gcs.apf_predictive.PredictiveAvoider`),
:func:`gcs.avoidance.make_avoider` picks one by name; any other object with the same
``update`` is an avoider too. The modes share what the station knows (:class:`StationScene`):

- static obstacles from the downloaded FENCE, moving ones from ADS-B traffic (a
  ground-to-reported-altitude cylinder of the radius its emitter category is given, advanced to
  the tick time), the other aircraft from their states;
- the followers' paths are their slot references (laid out on the formation's frame) moving
  with the leader; the leader's path is
  its position moving along its reference course (the route leg or planned turn it flies, from
  the leader guidance; else the course to the next route point);
- an aircraft whose navigation is inaccurate or degraded is a wider threat: a disc of its
  ``nav_margin_m`` (:mod:`gcs.nav_health`) instead of a point;
- the other aircraft, as obstacles, move with their velocities relative to the formation's
  turning frame (``v - omega x r``, omega the frame's turn rate, :mod:`gcs.formation_frame`; r
  from the leader): a formation
  turning as a rigid body keeps its geometry in the straight-line prediction, so a turn is no
  threat, while any real closing motion is (docs/turns.md, "Avoidance in turns");
- the leader's lateral shift becomes a course bias by the inverse of its cross-track law
  (:func:`mission.pathlaw.intercept_offset_rad`): it settles on the displaced line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from mission.pathlaw import intercept_offset_rad

from .apf_kernel import AvoidanceCommand
from .obstacles import KIND_AIRCRAFT, ObstacleSet, moving_obstacles, static_obstacles, track_axes
from .snapshot import FormationSnapshot
from .state import AircraftState


@dataclass(frozen=True)
class AvoidanceBias:
    """Leader course bias (rad) and altitude bias (m); follower slot shifts (m, track frame),
    one per follower in the snapshot's ``follower_ids`` order; whether an obstacle, rather than
    another aircraft, is what some aircraft avoids."""

    leader_course_rad: float
    leader_h_m: float
    ddx_m: np.ndarray
    ddy_m: np.ndarray
    ddh_m: np.ndarray
    obstacle_acting: bool = False  # an obstacle (not another aircraft) is some row's threat
    leader_speed_m_s: float = 0.0  # leader speed bias (m/s): its along-track shift over time to go
    leader_lateral_m: float = 0.0  # the leader's lateral shift (m, right): 0 once released
    resolution_m: float = 0.0  # what the shifts resolve (m): a smaller change is no step


@runtime_checkable
class Avoider(Protocol):
    """What the station calls once per avoidance evaluation (``avoidance_rate_hz``)."""

    def update(self, snap: FormationSnapshot) -> AvoidanceBias:
        """The bias of the tick ``snap`` (held by the station until the next evaluation)."""
        ...


@dataclass(frozen=True, eq=False)
class Scene:
    """One evaluation's inputs, the leader first, then the followers with a state.

    ``states``, ``sys_ids``: the aircraft; ``pos_m``, ``vel_m_s`` (N, 3): positions and
    velocities relative to the leader's turning frame; ``path_pos_m``, ``path_vel_m_s``: the
    reference paths (slots moving with the leader); ``course_rad`` (N,): the output's track
    frame; ``side_hint`` (N,): away from the formation's centre (0 for the leader);
    ``leader_course_rad``: the leader's reference course; ``slot_m`` (N - 1, 3): the followers'
    designed slots (forward, right, up); ``obstacles``: static and traffic; ``goal_m``: the
    last route point (None: no route); ``aircraft_radius_m`` (N,): each aircraft's threat
    radius as an obstacle to the others (m; None: all points, the ideal-sensor case).
    """

    states: tuple[AircraftState, ...]
    sys_ids: tuple[int, ...]
    pos_m: np.ndarray
    vel_m_s: np.ndarray
    path_pos_m: np.ndarray
    path_vel_m_s: np.ndarray
    course_rad: np.ndarray
    side_hint: np.ndarray
    leader_course_rad: float
    slot_m: np.ndarray
    obstacles: ObstacleSet
    goal_m: np.ndarray | None
    aircraft_radius_m: np.ndarray | None = None


class StationScene:
    """What the station knows besides the tick (module doc): its :meth:`scene` of a snapshot
    and the :meth:`bias` of a command for it.

    ``knowledge``: the downloaded mission (``static_obstacles``, ``route``); ``traffic_safe_m``:
    an ADS-B target's safe distance (m; its threat radius comes with it,
    :class:`gcs.snapshot.Traffic`);
    ``lost_obstacle_s``: a lost aircraft stays an obstacle at its dead-reckoned position this
    long (s); ``max_intercept_rad``, ``cross_track_gain_1_m``: the leader's cross-track law.
    """

    def __init__(self, knowledge, traffic_safe_m: float,
                 lost_obstacle_s: float, max_intercept_rad: float, cross_track_gain_1_m: float):
        self.route = tuple(knowledge.route)
        self.static = ObstacleSet.concat(*(
            static_obstacles(o.x_m, o.y_m, o.threat_radius_m, o.height_m, o.safe_distance_m,
                             ident=[k + 1]) for k, o in enumerate(knowledge.static_obstacles)))
        self.traffic_safe_m = traffic_safe_m
        self.lost_obstacle_s = lost_obstacle_s
        self.max_intercept_rad, self.cross_track_gain_1_m = max_intercept_rad, cross_track_gain_1_m

    def scene(self, snap: FormationSnapshot) -> Scene:
        """The :class:`Scene` of ``snap`` (module doc)."""
        states = snap.seen(self.lost_obstacle_s)
        leader = snap.leader
        sys_ids = (leader.sysid,) + tuple(s for s in snap.follower_ids
                                          if states.get(s) is not None)
        st = (leader,) + tuple(states[s] for s in sys_ids[1:])
        pos = np.array([(s.x_m, s.y_m, s.h_m) for s in st])
        vel = np.array([(s.vn_m_s, s.ve_m_s, -s.vd_m_s) for s in st])
        frame = snap.slot_frame
        omega = frame.rate_rad_s
        rel = pos[:, :2] - pos[0, :2]
        vel[:, 0] += omega * rel[:, 1]  # v - omega x r, omega about the down axis
        vel[:, 1] -= omega * rel[:, 0]
        ref_course = snap.reference.course_rad
        chi_l = leader.chi_rad if ref_course is None else ref_course
        for wp in self.route if ref_course is None else ():
            dxy = np.array([wp.x_m - leader.x_m, wp.y_m - leader.y_m])
            if np.hypot(*dxy) > wp.acceptance_radius_m and dxy @ vel[0, :2] > 0:
                chi_l = math.atan2(dxy[1], dxy[0])
                break
        t_hat, n_hat = track_axes(frame.course_rad)
        slots = snap.slots
        where = {s: n for n, s in enumerate(snap.follower_ids)}
        k = np.array([where[s] for s in sys_ids[1:]], dtype=int)
        dx, dy, dh = slots.dx_m[k], slots.dy_m[k], slots.dh_m[k]
        path = pos.copy()
        path[1:, :2] = pos[0, :2] + t_hat * dx[:, None] + n_hat * dy[:, None]
        path[1:, 2] = pos[0, 2] + dh
        v_l = math.hypot(vel[0, 0], vel[0, 1])
        pvel = np.tile(vel[0], (len(st), 1))
        pvel[0, :2] = v_l * np.array([math.cos(chi_l), math.sin(chi_l)])
        course = np.r_[chi_l, np.full(len(st) - 1, frame.course_rad)]
        hint = np.r_[0.0, np.sign(dy)]
        movers = snap.traffic
        xy = [m.position_at(snap.t_s) for m in movers]
        mov = ObstacleSet.empty() if not movers else moving_obstacles(
            [p[0] for p in xy], [p[1] for p in xy], [m.vn_m_s for m in movers],
            [m.ve_m_s for m in movers], [m.radius_m for m in movers], [m.h_m for m in movers],
            self.traffic_safe_m, ident=np.arange(100, 100 + len(movers)))
        goal = self.route[-1] if self.route else None
        goal_m = None if goal is None else np.array([goal.x_m, goal.y_m, goal.h_m])
        margin = getattr(snap, "nav_margin_m", None)
        radius = (np.array([margin.get(s, 0.0) for s in sys_ids]) if margin else None)
        return Scene(st, sys_ids, pos, vel, path, pvel, course, hint, chi_l,
                     np.column_stack([dx, dy, dh]), ObstacleSet.concat(self.static, mov), goal_m,
                     radius)

    def bias(self, snap: FormationSnapshot, sc: Scene, cmd: AvoidanceCommand,
             slot_shift_m=(0.0, 0.0, 0.0), resolution_m: float = 0.0) -> AvoidanceBias:
        """The bias of ``cmd`` (rows of ``sc``): the leader's lateral shift as a course bias,
        its vertical shift as an altitude bias, the followers' shifts plus ``slot_shift_m``
        (forward, right, up; m) as slot shifts (0 for a follower without a state). A leader's
        lateral shift smaller than ``resolution_m`` (m: the solver's tolerance) is 0: the
        station resumes the leg when it returns to 0 (docs/avoidance.md, "Re-forming")."""
        lat = float(cmd.lateral_m[0])
        lat = lat if math.isfinite(lat) and abs(lat) >= resolution_m else 0.0
        course = intercept_offset_rad(lat, self.max_intercept_rad, self.cross_track_gain_1_m)
        index = {s: n for n, s in enumerate(sc.sys_ids)}
        up = np.zeros(len(index)) if cmd.up_m is None else cmd.up_m
        ids = snap.follower_ids
        ddx, ddy, ddh = np.zeros(len(ids)), np.zeros(len(ids)), np.zeros(len(ids))
        for n, s in enumerate(ids):
            if s in index:
                k = index[s]
                ddx[n], ddy[n], ddh[n] = (cmd.along_m[k] + slot_shift_m[0],
                                          cmd.lateral_m[k] + slot_shift_m[1],
                                          up[k] + slot_shift_m[2])
        kind = np.asarray(cmd.threat_kind)
        obstacle = bool(np.any((kind >= 0) & (kind != KIND_AIRCRAFT)))
        speed = 0.0 if cmd.speed_bias_m_s is None else float(cmd.speed_bias_m_s[0])
        speed = speed if math.isfinite(speed) else 0.0
        return AvoidanceBias(course, float(up[0]), ddx, ddy, ddh, obstacle, speed, lat,
                             resolution_m)
