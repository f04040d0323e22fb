"""Predictive mode of the APF (``mode: predictive``, the default): the improved field of
:mod:`gcs.apf_field` for the formation, the leader first (docs/avoidance.md, "The formation:
the leader's shift and the slots").

The field's timing and attraction lengths follow from the aircraft (:meth:`PredictiveAvoider.reach`:
the leader's speed, its bank and climb-angle limits, the envelope's acceleration); each
aircraft's shift of the previous evaluation is the warm start of the next, and its world-frame
displacement moves it as a threat to the others. The leader's reference is its route line (and
the route's altitude), not where it flies now: its shift is the displacement of that line, which
the cross-track law settles on; the slots move with the leader's reference motion.

One evaluation:

1. the leader, on its own: its followers give way to it;
2. the followers, their slots where the leader's shift will put them: the part of that shift
   (lateral, up) the leader has not flown yet moves every slot now, so that a follower's own
   field, not the leader's progress along its shift, decides where its slot goes.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np

from mission.angles import G0_M_S2
from mission.clipping import clip_array as clip

from .apf_field import Reach, reach, solve_field
from .apf_kernel import AvoidanceCommand, nan_as, reference_paths
from .avoider import AvoidanceBias, Scene, StationScene
from .config import LeaderGuidanceConfig
from .formation_turns import Envelope
from .obstacles import KIND_AIRCRAFT, ObstacleSet, track_axes
from .leader_ride import in_slot_frame, leader_flown_m
from .shift_shaper import ShiftLimitSet
from .snapshot import FormationSnapshot

if TYPE_CHECKING:
    from .apf import ApfConfig


def predictive_commands(cfg: ApfConfig, rch: Reach, pos_m, vel_m_s, obstacles: ObstacleSet, *,
                        goal_m=None, path_pos_m=None, path_vel_m_s=None, ref_course_rad=None,
                        side_hint=None, warm_m=None, neighbour_shift_m=None, guided=None,
                        design_sep_m=None, gives_way=None,
                        aircraft_radius_m=None) -> AvoidanceCommand:
    """The field (:func:`gcs.apf_field.solve_field`) for N aircraft with reach ``rch``,
    arguments as :func:`gcs.apf_lookahead.lookahead_commands`; ``warm_m`` (N, 3) the previous
    shifts (along, lateral, up; m), ``neighbour_shift_m`` (N, 3) each aircraft's planned
    world-frame displacement (m), ``guided``, ``design_sep_m`` and ``gives_way`` as
    :func:`gcs.apf_field.solve_field`. The speed bias is the along-track shift over the time to
    go (at least ``min_time_to_go_s``).
    """
    p = reference_paths(pos_m, vel_m_s, path_pos_m, path_vel_m_s, ref_course_rad, side_hint,
                        cfg.lookahead.default_side)
    lim = cfg.limits
    res = solve_field(cfg, cfg.predictive, rch, p.pos_m, p.vel_m_s, obstacles,
                      path_pos_m=p.path_pos_m, path_vel_m_s=p.path_vel_m_s,
                      ref_course_rad=p.course_rad, goal_m=goal_m, side_n=p.side_n,
                      warm_m=warm_m, neighbour_shift_m=neighbour_shift_m, guided=guided,
                      design_sep_m=design_sep_m, gives_way=gives_way,
                      aircraft_radius_m=aircraft_radius_m, max_m=np.array([lim.max_along_m, lim.max_lateral_m, np.inf]))
    tgo = np.maximum(nan_as(res.t_star_s, cfg.predictive.min_time_to_go_s),
                     cfg.predictive.min_time_to_go_s)
    speed = clip(res.shift_m[:, 0] / tgo, -lim.max_speed_bias_m_s, lim.max_speed_bias_m_s)
    return AvoidanceCommand(res.shift_m[:, 1].copy(), res.shift_m[:, 0].copy(), speed,
                            res.kind, res.ident, res.t_star_s, res.rho_m,
                            up_m=res.shift_m[:, 2].copy())


class PredictiveAvoider:
    """The predictive mode as the station's :class:`gcs.avoider.Avoider` (module doc).

    ``leader_cfg``: the leader's bank and climb-angle limits; ``envelope``: its accelerations;
    ``stale_s``: a state predicted further than this (s) is no longer guided (as a threat it
    flies on its own velocity).
    """

    def __init__(self, cfg: ApfConfig, scene: StationScene, leader_cfg: LeaderGuidanceConfig,
                 envelope: Envelope, stale_s: float, roll_rate_rad_s: float = math.inf):
        self.cfg, self.scene = cfg, scene
        self.leader_cfg, self.envelope, self.stale_s = leader_cfg, envelope, stale_s
        self.roll_rate_rad_s = roll_rate_rad_s
        self._shift: dict[int, np.ndarray] = {}  # sysid -> last (along, lateral, up) shift, m

    def _reference(self, snap: FormationSnapshot, sc: Scene) -> Scene:
        """``sc`` with the leader's path on its route line (and altitude), the slots moving
        with the leader's reference motion (while it flies a shift its track is off its
        reference course by up to the intercept angle, and slots extrapolated along that
        transient track would sweep sideways by V t sin(angle))."""
        path, pvel = sc.path_pos_m.copy(), sc.path_vel_m_s.copy()
        _, n_l = track_axes(sc.leader_course_rad)
        path[0, :2] -= n_l[0] * snap.reference.cross_track_m
        if snap.reference.h_m is not None:
            path[0, 2] = snap.reference.h_m
        pvel[1:, :2] = pvel[0, :2]
        return dataclasses.replace(sc, path_pos_m=path, path_vel_m_s=pvel)

    def update(self, snap: FormationSnapshot) -> AvoidanceBias:
        sc = self._reference(snap, self.scene.scene(snap))
        pos, vel, path, pvel = sc.pos_m, sc.vel_m_s, sc.path_pos_m, sc.path_vel_m_s
        course, hint, obstacles, goal_m = sc.course_rad, sc.side_hint, sc.obstacles, sc.goal_m
        rch = self.reach(snap.leader, obstacles)
        held = getattr(snap, "nav_held", frozenset())
        warm = np.array([self._shift.get(s, np.zeros(3)) for s in sc.sys_ids])
        # 1. the leader, on its own: its followers give way to it
        lead = predictive_commands(self.cfg, rch, pos[:1], vel[:1], obstacles, goal_m=goal_m,
                                   path_pos_m=path[:1], path_vel_m_s=pvel[:1],
                                   ref_course_rad=course[:1], side_hint=hint[:1],
                                   warm_m=warm[:1])
        plan = np.array([lead.along_m[0], lead.lateral_m[0], lead.up_m[0]])
        warm[0] = plan
        # 2. the followers' slots where that shift will put them (module doc)
        rest = plan[1:] - leader_flown_m(plan[1:], snap.reference.cross_track_m,
                                         pos[0, 2] - path[0, 2])
        comp_xy, comp = in_slot_frame(rest, sc.leader_course_rad, snap.slot_frame.course_rad)
        slot_path = path.copy()
        slot_path[1:, :2] += comp_xy
        slot_path[1:, 2] += rest[1]
        th, nh = track_axes(course)
        planned = np.column_stack([th * warm[:, :1] + nh * warm[:, 1:2], warm[:, 2]])
        # the formation's designed geometry: the leader at the origin, the slots
        offs = np.vstack([np.zeros((1, 3)), sc.slot_m])
        design = np.linalg.norm(offs[:, None, :] - offs[None, :, :], axis=2)
        cmd = predictive_commands(
            self.cfg, rch, pos, vel, obstacles, goal_m=goal_m, path_pos_m=slot_path,
            path_vel_m_s=pvel, ref_course_rad=course, side_hint=hint, warm_m=warm,
            neighbour_shift_m=planned, design_sep_m=design,
            gives_way=np.r_[False, np.ones(len(sc.sys_ids) - 1, dtype=bool)],
            guided=np.array([getattr(s, "age_s", 0.0) <= self.stale_s
                             and getattr(s, "sysid", None) not in held for s in sc.states]),
            aircraft_radius_m=sc.aircraft_radius_m)
        cmd = cmd.with_first_row(lead)  # the leader's row is stage 1's
        self._shift = {s: np.array([cmd.along_m[n], cmd.lateral_m[n], cmd.up_m[n]])
                       for n, s in enumerate(sc.sys_ids)}
        return self.scene.bias(snap, sc, cmd, comp, float(self.cfg.predictive.tolerance_m))

    def shift_limits(self, leader, max_bank_rad: float, max_alpha_rad: float,
                     alpha_1g_rad: float | None, accel_share: float) -> ShiftLimitSet:
        """What a follower can fly of its slot's shift (:mod:`gcs.shift_shaper`), from the
        followers' command limits of bank and alpha (rad) and the formation's 1-g alpha (rad;
        None: unknown), with the reach's speed, along-track acceleration and climb rate at the
        leader's speed and altitude, the leader's intercept-angle limit, the avoidance's largest
        speed bias and the formation's roll rate; outward and inward, the inward ones with
        ``accel_share`` (0..1], the share of the along-track acceleration a shift's sideways
        speed change may use coming back."""
        rch = self.reach(leader, ObstacleSet.empty())
        return ShiftLimitSet.of(rch, math.radians(self.leader_cfg.max_intercept_deg),
                              float(self.cfg.limits.max_speed_bias_m_s), max_bank_rad,
                              max_alpha_rad, alpha_1g_rad, self.roll_rate_rad_s, accel_share)

    def reach(self, leader, obstacles: ObstacleSet) -> Reach:
        """The formation's :class:`gcs.apf_field.Reach` at the leader's speed and altitude: bank
        limit ``max_bank_deg``, climb angle the smaller of ``max_gamma_deg`` and the one the
        envelope's full-power acceleration sustains (sin gamma = a / g), along-track acceleration
        the smaller of full power and idle; the sideways shift that clears the widest threat in
        the set, ``radius + d0`` (docs/avoidance.md)."""
        lc, cfg = self.leader_cfg, self.cfg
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
                     else 0.0, shift, cfg.predictive.manoeuvre_margin, self.roll_rate_rad_s)
