"""The station's obstacle avoidance: the APF of :mod:`gcs.apf` fed with what the GCS knows.

Static obstacles come from the downloaded FENCE (``knowledge.static_obstacles``), moving ones
from ADS-B traffic ``{icao: (t_s, x, y, h, vn, ve)}`` (a ground-to-reported-altitude cylinder of
``traffic_radius_m``, advanced to the tick time), the other aircraft from their states. Each
tick gives the leader a course bias and every follower a slot displacement.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mission.angles import G0_M_S2

from .apf import Apf
from .apf_field import Reach, reach
from .config import load_gcs_config
from .formation_turns import Envelope, load_envelope
from .obstacles import KIND_AIRCRAFT, ObstacleSet, moving_obstacles, static_obstacles, track_axes
from .snapshot import FormationSnapshot
from .state import turn_rate_rad_s


@dataclass(frozen=True)
class AvoidanceBias:
    """Leader course bias (rad) and altitude bias (m); follower slot shifts (m, track frame)."""

    leader_course_rad: float
    leader_h_m: float
    ddx_m: np.ndarray
    ddy_m: np.ndarray
    ddh_m: np.ndarray


class StationAvoidance:
    """Avoidance for :class:`gcs.station.GroundStation`: one :meth:`update` per guidance tick.

    Static obstacles from the downloaded FENCE (``knowledge.static_obstacles``), moving ones from
    ADS-B traffic ``{icao: (t_s, x, y, h, vn, ve)}`` (a ground-to-reported-altitude cylinder of
    ``traffic_radius_m``, advanced to the tick time), the other aircraft from their states.
    Followers' paths are their slot references moving with the leader; the leader's path is its
    position moving along its reference course (the route leg or planned turn it flies, from
    the leader guidance; else the course to the next route point). The other aircraft, as
    obstacles, move with their velocities relative to the leader's turning track frame
    (``v - omega x r``, omega the leader's turn rate from its bank, r from the leader): a
    formation turning as a rigid body keeps its geometry in the straight-line prediction, so
    a turn is no threat, while any real closing motion is (docs/turns.md, "Avoidance in turns").

    In the predictive mode the field's timing and attraction lengths follow from the aircraft
    (:meth:`reach`: the leader's speed, its bank and climb-angle limits, the envelope's
    acceleration; docs/avoidance.md), each aircraft's shift of the previous evaluation is the
    warm start of the next, and its world-frame displacement moves it as a threat to the others.
    """

    def __init__(self, apf: Apf, knowledge, mode: str, leader_cfg=None,
                 traffic_radius_m: float = 150.0, traffic_safe_m: float = 30.0,
                 envelope: Envelope | None = None, stale_s: float | None = None,
                 lost_obstacle_s: float | None = None):
        self.apf, self.knowledge, self.mode = apf, knowledge, mode
        gcs_cfg = load_gcs_config() if leader_cfg is None or stale_s is None else None
        self.leader_cfg = gcs_cfg.leader if leader_cfg is None else leader_cfg
        # a state predicted further than the link's heartbeat timeout is no longer guided
        self.stale_s = gcs_cfg.heartbeat_timeout_s if stale_s is None else stale_s
        # a lost aircraft stays an obstacle at its dead-reckoned position this long (s)
        self.lost_obstacle_s = (load_gcs_config().lost_obstacle_s if lost_obstacle_s is None
                                else lost_obstacle_s)
        self.envelope = load_envelope() if envelope is None else envelope
        self._shift: dict[int, np.ndarray] = {}  # sysid -> last (along, lateral, up) shift, m
        self.static = ObstacleSet.concat(*(
            static_obstacles(o.x_m, o.y_m, o.threat_radius_m, o.height_m, o.safe_distance_m,
                             ident=[k + 1]) for k, o in enumerate(knowledge.static_obstacles)))
        self.traffic_radius_m, self.traffic_safe_m = traffic_radius_m, traffic_safe_m

    def _evaluate(self, leader, states: dict, ids, slots, traffic: tuple, t: float,
                  leader_course_rad: float | None, cross_track_m: float = 0.0,
                  leader_h_ref_m: float | None = None):
        sys_ids = [leader.sysid] + [s for s in ids if states.get(s) is not None]
        st = [leader] + [states[s] for s in sys_ids[1:]]
        pos = np.array([(s.x_m, s.y_m, s.h_m) for s in st])
        vel = np.array([(s.vn_m_s, s.ve_m_s, -s.vd_m_s) for s in st])
        omega = turn_rate_rad_s(leader)
        rel = pos[:, :2] - pos[0, :2]
        vel[:, 0] += omega * rel[:, 1]  # v - omega x r, omega about the down axis
        vel[:, 1] -= omega * rel[:, 0]
        chi_l = leader.chi_rad if leader_course_rad is None else leader_course_rad
        for wp in self.knowledge.route if leader_course_rad is None else ():
            dxy = np.array([wp.x_m - leader.x_m, wp.y_m - leader.y_m])
            if np.hypot(*dxy) > wp.acceptance_radius_m and dxy @ vel[0, :2] > 0:
                chi_l = math.atan2(dxy[1], dxy[0])
                break
        t_hat, n_hat = track_axes(leader.chi_rad)
        dx, dy, dh = (np.asarray(a, dtype=float) for a in slots)
        where = {s: n for n, s in enumerate(ids)}
        k = np.array([where[s] for s in sys_ids[1:]], dtype=int)
        path = pos.copy()
        path[1:, :2] = pos[0, :2] + t_hat * dx[k, None] + n_hat * dy[k, None]
        path[1:, 2] = pos[0, 2] + dh[k]
        comp = np.zeros(3)  # the leader's planned, not yet flown shift (follower track frame, m)
        if self.mode == "predictive":
            # the leader's reference is its route line (altitude), not where it flies now: its
            # shift is then the displacement of that line, which the cross-track law settles on
            _, n_l = track_axes(chi_l)
            path[0, :2] -= n_l[0] * cross_track_m
            if leader_h_ref_m is not None:
                path[0, 2] = leader_h_ref_m
        v_l = math.hypot(vel[0, 0], vel[0, 1])
        pvel = np.tile(vel[0], (len(st), 1))
        pvel[0, :2] = v_l * np.array([math.cos(chi_l), math.sin(chi_l)])
        if self.mode == "predictive":
            # the slots move with the leader's reference motion: while it flies a shift its
            # track is off its reference course (by up to the intercept angle), and slots
            # extrapolated along that transient track sweep sideways by V t sin(angle)
            pvel[1:, :2] = pvel[0, :2]
        course = np.r_[chi_l, np.full(len(st) - 1, leader.chi_rad)]
        hint = np.r_[0.0, np.sign(dy[k])]
        movers = traffic
        mov = ObstacleSet.empty() if not movers else moving_obstacles(
            [m.position_at(t)[0] for m in movers], [m.position_at(t)[1] for m in movers],
            [m.vn_m_s for m in movers], [m.ve_m_s for m in movers], self.traffic_radius_m,
            [m.h_m for m in movers], self.traffic_safe_m, ident=np.arange(100, 100 + len(movers)))
        goal = self.knowledge.route[-1] if self.knowledge.route else None
        goal_m = None if goal is None else np.array([goal.x_m, goal.y_m, goal.h_m])
        obstacles = ObstacleSet.concat(self.static, mov)
        if self.mode != "predictive":
            cmd = self.apf.commands(pos, vel, obstacles, goal_m=goal_m, path_pos_m=path,
                                    path_vel_m_s=pvel, ref_course_rad=course, side_hint=hint,
                                    mode=self.mode)
            return cmd, {s: n for n, s in enumerate(sys_ids)}, comp
        rch = self.reach(leader, obstacles)
        warm = np.array([self._shift.get(s, np.zeros(3)) for s in sys_ids])
        # 1. the leader, on its own: its followers give way to it (docs/avoidance.md, "The
        # formation: the leader's shift and the slots")
        lead = self.apf.commands(pos[:1], vel[:1], obstacles, goal_m=goal_m,
                                 path_pos_m=path[:1], path_vel_m_s=pvel[:1],
                                 ref_course_rad=course[:1], side_hint=hint[:1], mode=self.mode,
                                 reach=rch, warm_m=warm[:1])
        plan = np.array([lead.along_m[0], lead.lateral_m[0], lead.up_m[0]])
        warm[0] = plan
        # 2. the followers' slots where that shift will put them: the part of it (lateral, up)
        # the leader has not flown yet moves every slot now, so that a follower's own field,
        # not the leader's progress along its shift, decides where its slot goes
        flown = np.array([cross_track_m, pos[0, 2] - path[0, 2]])
        rest = plan[1:] - np.clip(flown, np.minimum(plan[1:], 0.0), np.maximum(plan[1:], 0.0))
        _, n_l = track_axes(chi_l)
        comp_xy = n_l[0] * rest[0]
        path[1:, :2] += comp_xy
        path[1:, 2] += rest[1]
        comp = np.array([comp_xy @ t_hat[0], comp_xy @ n_hat[0], rest[1]])
        th, nh = track_axes(course)
        planned = np.column_stack([th * warm[:, :1] + nh * warm[:, 1:2], warm[:, 2]])
        # the formation's designed geometry: the leader at the origin, the slots
        offs = np.column_stack([np.r_[0.0, dx[k]], np.r_[0.0, dy[k]], np.r_[0.0, dh[k]]])
        design = np.linalg.norm(offs[:, None, :] - offs[None, :, :], axis=2)
        cmd = self.apf.commands(pos, vel, obstacles, goal_m=goal_m, path_pos_m=path,
                                path_vel_m_s=pvel, ref_course_rad=course, side_hint=hint,
                                mode=self.mode, reach=rch, warm_m=warm,
                                neighbour_shift_m=planned, design_sep_m=design,
                                gives_way=np.r_[False, np.ones(len(k), dtype=bool)],
                                guided=np.array([getattr(s, "age_s", 0.0) <= self.stale_s
                                                 for s in st]))
        for f in ("lateral_m", "along_m", "speed_bias_m_s", "threat_kind", "threat_ident",
                  "time_to_go_s", "predicted_rho_m", "up_m"):
            getattr(cmd, f)[0] = getattr(lead, f)[0]  # the leader's row is stage 1's
        self._shift = {s: np.array([cmd.along_m[n], cmd.lateral_m[n], cmd.up_m[n]])
                       for n, s in enumerate(sys_ids)}
        return cmd, {s: n for n, s in enumerate(sys_ids)}, comp

    def reach(self, leader, obstacles: ObstacleSet) -> Reach:
        """The formation's :class:`gcs.apf_field.Reach` at the leader's speed and altitude: bank
        limit ``max_bank_deg``, climb angle the smaller of ``max_gamma_deg`` and the one the
        envelope's full-power acceleration sustains (sin gamma = a / g), along-track acceleration
        the smaller of full power and idle; the sideways shift that clears the widest threat in
        the set, ``radius + d0`` (docs/avoidance.md)."""
        lc, cfg = self.leader_cfg, self.apf.cfg
        v = max(leader.speed_m_s, 1.0)
        a_up, a_down = self.envelope.accelerations(leader.h_m, v)
        a_up = a_up if math.isfinite(a_up) else 0.0
        a_down = a_down if math.isfinite(a_down) else 0.0
        gamma = min(math.radians(lc.max_gamma_deg), math.asin(min(1.0, max(a_up, 0.0) / G0_M_S2)))
        keep = obstacles.kind != KIND_AIRCRAFT
        d0 = cfg.d0_by_kind()
        shift = (float(np.max(obstacles.radius_m[keep] + d0[obstacles.kind[keep]]))
                 if keep.any() else float(d0[KIND_AIRCRAFT]))
        return reach(v, math.radians(lc.max_bank_deg), gamma, min(a_up, -a_down) if a_down < 0
                     else 0.0, shift, cfg.predictive.manoeuvre_margin)

    def update(self, snap: FormationSnapshot) -> AvoidanceBias:
        """One evaluation for the leader and every follower of the tick ``snap``: the leader's
        reference course (None: towards the next route point), its cross-track error from the
        route line (m, right) and the route's altitude (m; the predictive mode shifts that
        line)."""
        # a lost aircraft stays an obstacle at its dead-reckoned position for a while
        seen = snap.seen(self.lost_obstacle_s)
        ref = snap.reference
        slots = (snap.slots.dx_m, snap.slots.dy_m, snap.slots.dh_m)
        ids = snap.follower_ids
        cmd, index, comp = self._evaluate(snap.leader, seen, ids, slots, snap.traffic, snap.t_s,
                                          ref.course_rad, ref.cross_track_m, ref.h_m)
        lat = float(cmd.lateral_m[0])
        lc = self.leader_cfg
        # inverse of the leader's cross-track law: it settles on the displaced line
        course = (math.radians(lc.max_intercept_deg) * (2 / math.pi)
                  * math.atan(lc.cross_track_gain_1_m * lat))
        up = np.zeros(len(index)) if cmd.up_m is None else cmd.up_m
        ddx, ddy, ddh = np.zeros(len(ids)), np.zeros(len(ids)), np.zeros(len(ids))
        for n, s in enumerate(ids):
            if s in index:
                k = index[s]
                ddx[n], ddy[n], ddh[n] = (cmd.along_m[k] + comp[0], cmd.lateral_m[k] + comp[1],
                                          up[k] + comp[2])
        return AvoidanceBias(course, float(up[0]), ddx, ddy, ddh)


def make_avoidance(mode: str, knowledge, gcs_cfg=None) -> StationAvoidance | None:
    """The station's avoidance for ``mode`` (``predictive`` | ``lookahead`` | ``paper`` |
    ``off`` -> None)."""
    if mode == "off":
        return None
    if gcs_cfg is None:
        return StationAvoidance(Apf(), knowledge, mode)
    return StationAvoidance(Apf(), knowledge, mode, gcs_cfg.leader, gcs_cfg.adsb_obstacle_radius_m,
                            gcs_cfg.adsb_obstacle_safe_distance_m,
                            stale_s=gcs_cfg.heartbeat_timeout_s,
                            lost_obstacle_s=gcs_cfg.lost_obstacle_s)
