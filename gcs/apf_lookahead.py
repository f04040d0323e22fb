"""Look-ahead mode of the APF (``mode: lookahead``, kept for comparison; docs/avoidance.md).

For every aircraft and every obstacle (KD-tree pairs, :func:`gcs.obstacles.pairs_within`) the
straight-line predicted path of the aircraft (``path_pos_m`` + ``path_vel_m_s`` t, defaulting
to its current position and velocity) is compared with the obstacle's predicted position over
t in [-hold_after_s, horizon_s] (velocity-aware: relative motion). The exact horizontal closest
approach (time ``t*``, miss vector ``b``) and the field's distance ``rho`` sampled along the path
(3-D, so passing above a top counts) give, per pair:

- the threat: the pair acts if min rho < d0; its rank is the Eq. 23 field shape
  ``(1/rho - 1/d0)^2 exp(-zeta rho / d0)`` at that minimum times the time weight below; per
  aircraft the most threatening obstacle and the most threatening other aircraft act;
- the side: ``m = b . p`` is the signed lateral miss (``p`` the unit normal to the relative
  velocity). If ``|m| >= on_axis_band_m`` the aircraft passes on the side it is already on
  (the radial push). Inside the band -- the head-on trap, where a radial field only pushes
  backwards -- the push is made *tangential* on a preferred side: other aircraft: both to
  their right (``aircraft.head_on_side``, rules of the air); a moving obstacle crossing faster
  than ``behind_speed_m_s``: behind it (against its lateral velocity); otherwise the side
  ``side_hint`` gives, which the GCS sets to the side of the leader's track the aircraft's slot
  is on (sign of the slot's dy: away from the formation centre), else ``default_side``;
- the magnitude: the shift of the predicted path that puts the closest approach at
  ``clearance_*_m`` from the threat surface: ``dm = s (R + clearance) - m``, shared between a
  lateral shift ``d_lat`` and an along-track shift ``d_al`` by least squares
  (``g d_lat + a d_al = dm``, g and a the effectiveness of each, cost d_lat^2 + d_al^2 / w,
  w = ``along_track_weight``), times the time weight: 0 at ``horizon_s`` to go, 1 from
  ``full_weight_s``, back to 0 ``hold_after_s`` after the closest approach.

The aircraft's own predicted path is the *reference* path the GCS passes (slot reference moving
with the leader for followers, route line for the leader), so the command -- a displacement of
that reference -- does not chase the aircraft's own avoidance manoeuvre (evaluated from the
actual state, the miss would grow as the aircraft turns away and the command would shrink).
Other aircraft are obstacles at their *actual* positions and velocities.

Here: the mode's section of ``config/apf.yaml`` (:class:`LookaheadConfig`), the evaluation
(:func:`threats`, :func:`lookahead_commands`) and the station's avoider (:class:`LookaheadAvoider`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np

from mission.clipping import clip_array as clip
from mission.configio import rng

from .apf_kernel import (AvoidanceCommand, eq23, nan_as, not_self, reference_paths, side_sign,
                         time_weight, worst_per_aircraft)
from .avoider import AvoidanceBias, StationScene
from .obstacles import (KIND_AIRCRAFT, KIND_MOVING, ObstacleSet, aircraft_obstacles,
                        candidate_pairs, closest_approach, surface_distance, track_axes)
from .snapshot import FormationSnapshot

if TYPE_CHECKING:
    from .apf import ApfConfig


@dataclass(frozen=True)
class LookaheadConfig:
    """``config/apf.yaml`` ``lookahead``: horizon and ramps (s), samples, clearances (m), side
    rule, sharing."""

    horizon_s: float = field(default=30.0, metadata=rng(1.0, 600.0))
    full_weight_s: float = field(default=20.0, metadata=rng(0.0, 600.0))
    hold_after_s: float = field(default=10.0, metadata=rng(0.0, 600.0, lo_open=True))
    samples: int = field(default=41, metadata=rng(2, 2000))
    clearance_static_m: float = field(default=120.0, metadata=rng(0.0, None))
    clearance_dynamic_m: float = field(default=120.0, metadata=rng(0.0, None))
    on_axis_band_m: float = field(default=100.0, metadata=rng(0.0, None))
    default_side: Literal["left", "right"] = "left"
    behind_speed_m_s: float = field(default=5.0, metadata=rng(0.0, None))
    along_track_weight: float = field(default=0.25, metadata=rng(0.0, 100.0))
    min_time_to_go_s: float = field(default=5.0, metadata=rng(0.0, None, lo_open=True))

    def __post_init__(self):
        if self.full_weight_s >= self.horizon_s:
            raise ValueError("full_weight_s < horizon_s")


@dataclass(frozen=True, eq=False)
class _Best:
    """Per aircraft: command of its most threatening pair (zeros / NaN where none)."""

    lateral_m: np.ndarray
    along_m: np.ndarray
    t_star_s: np.ndarray
    rho_m: np.ndarray
    kind: np.ndarray
    ident: np.ndarray

    @staticmethod
    def of(n_ac: int, sel=(), ac=(), **pairs) -> "_Best":
        """Of ``n_ac`` aircraft, the aircraft ``ac`` given the pairs ``sel`` of the (P,)
        arrays ``pairs`` (the fields' names); zeros / NaN / -1 for the others."""
        fill = {"lateral_m": 0.0, "along_m": 0.0, "t_star_s": np.nan, "rho_m": np.nan,
                "kind": -1, "ident": -1}
        types = {"kind": np.int8, "ident": np.int64}
        out = {}
        for f, v in fill.items():
            a = np.full(n_ac, v, dtype=types.get(f, float))
            if f in pairs:
                a[ac] = pairs[f][sel]
            out[f] = a
        return _Best(**out)


def threats(cfg: ApfConfig, path_pos: np.ndarray, path_vel: np.ndarray, t_hat: np.ndarray,
            n_hat: np.ndarray, side_n: np.ndarray, obs: ObstacleSet, same: bool) -> _Best:
    """Look-ahead evaluation of N predicted paths against ``obs`` (module doc); the best pair
    of each aircraft."""
    la = cfg.lookahead
    n_ac = path_pos.shape[0]
    if n_ac == 0 or len(obs) == 0:
        return _Best.of(n_ac)
    t_lo, t_hi = -la.hold_after_s, la.horizon_s
    d0_all = cfg.d0_by_kind()[obs.kind]
    ext = obs.radius_m + d0_all
    ovel = obs.vxy_m_s
    i, j = candidate_pairs(path_pos[:, :2], path_vel[:, :2], obs, ext, t_lo, t_hi, same=same)
    if not same:
        keep = not_self(obs.kind[j], obs.ident[j], i)
        i, j = i[keep], j[keep]
    if i.size == 0:
        return _Best.of(n_ac)
    t_star, b, p_hat = closest_approach(path_pos[i, :2] - obs.xy_m[j], path_vel[i, :2] - ovel[j],
                                        t_lo, t_hi, n_hat[i])
    bn = np.hypot(b[:, 0], b[:, 1])
    m = np.einsum("ij,ij->i", b, p_hat)
    # |b| is the minimum horizontal distance over the window, a lower bound of the 3-D rho: pairs
    # that stay beyond d0 horizontally cannot threaten (this prunes before the sampling)
    d0 = d0_all[j]
    near = bn - obs.radius_m[j] < d0
    if not near.any():
        return _Best.of(n_ac)
    i, j, t_star, b, p_hat, m, d0 = (x[near] for x in (i, j, t_star, b, p_hat, m, d0))
    # the field's distance sampled along the predicted paths (3-D), plus t*
    grid = np.broadcast_to(np.linspace(t_lo, t_hi, la.samples), (i.size, la.samples))
    times = np.concatenate([grid, t_star[:, None]], axis=1)
    obs_vh = obs.vh_m_s[j, None] * times
    rho = surface_distance(path_pos[i, 0, None] + path_vel[i, 0, None] * times,
                           path_pos[i, 1, None] + path_vel[i, 1, None] * times,
                           path_pos[i, 2, None] + path_vel[i, 2, None] * times,
                           obs.x_m[j, None] + ovel[j, 0, None] * times,
                           obs.y_m[j, None] + ovel[j, 1, None] * times,
                           obs.radius_m[j, None], obs.bottom_m[j, None] + obs_vh,
                           obs.top_m[j, None] + obs_vh)
    rho_min = rho.min(axis=1)
    kind = obs.kind[j]
    # side: natural (already on that side) outside the band, preferred inside it
    g = np.einsum("ij,ij->i", n_hat[i], p_hat)
    a = np.einsum("ij,ij->i", t_hat[i], p_hat)
    w_lat = np.einsum("ij,ij->i", n_hat[i], ovel[j])
    pref_n = side_n[i].copy()
    behind = (kind == KIND_MOVING) & (np.abs(w_lat) >= la.behind_speed_m_s)
    pref_n = np.where(behind, -np.sign(w_lat), pref_n)
    pref_n = np.where(kind == KIND_AIRCRAFT, side_sign(cfg.aircraft.head_on_side), pref_n)
    pref_p = pref_n * np.where(np.abs(g) > 1e-6, np.sign(g), 1.0)
    natural = np.sign(m)
    s = np.where((np.abs(m) < la.on_axis_band_m) | (natural == 0), pref_p, natural)
    target = obs.radius_m[j] + cfg.clearance_by_kind()[kind]
    dm = np.where(s * m < target, s * target - m, 0.0)
    wa = la.along_track_weight
    den = np.maximum(g * g + wa * a * a, 1e-2)
    d_lat = g * dm / den
    d_al = wa * a * dm / den
    # time weight: ramp in over [horizon, full_weight], out over hold_after after closest approach
    w = time_weight(t_star, t_hi, la.full_weight_s, la.hold_after_s) * (rho_min < d0)
    # the rank: Eq. 23's shape (0.5 K_rep = 1, no goal factor, L = d0) times the weight
    shape, _, _ = eq23(np.maximum(rho_min, cfg.min_rho_m), d0, 2.0, cfg.gains.zeta, d0,
                       with_grad=False)
    score = shape * w
    act = score > 0
    if not act.any():
        return _Best.of(n_ac)
    idx = np.flatnonzero(act)
    sel = idx[worst_per_aircraft(i[idx], score[idx])]
    return _Best.of(n_ac, sel, i[sel], lateral_m=d_lat * w, along_m=d_al * w, t_star_s=t_star,
                    rho_m=rho_min, kind=kind, ident=obs.ident[j])


def lookahead_commands(cfg: ApfConfig, pos_m, vel_m_s, obstacles: ObstacleSet, *,
                       path_pos_m=None, path_vel_m_s=None, ref_course_rad=None, side_hint=None,
                       include_aircraft: bool = True, aircraft_radius_m=None) -> AvoidanceCommand:
    """Look-ahead mode (module doc) for N aircraft.

    ``pos_m``, ``vel_m_s``: (N, 3) actual states (x, y, h in m; m/s): the other aircraft, as
    obstacles, are always there. ``path_pos_m``, ``path_vel_m_s``: (N, 3) the predicted paths of the
    aircraft themselves, evaluated against ``obstacles`` and the other aircraft (default: the
    actual states). ``ref_course_rad`` (N,): track frame of the output
    (default: the path velocity's track). ``side_hint`` (N,): preferred side on axis, +1 right,
    -1 left, 0 -> ``default_side``.
    """
    la, lim = cfg.lookahead, cfg.limits
    p = reference_paths(pos_m, vel_m_s, path_pos_m, path_vel_m_s, ref_course_rad, side_hint,
                        la.default_side)
    pos, vel, path_pos, path_vel = p.pos_m, p.vel_m_s, p.path_pos_m, p.path_vel_m_s
    n_ac = pos.shape[0]
    t_hat, n_hat = track_axes(p.course_rad)
    obs_best = threats(cfg, path_pos, path_vel, t_hat, n_hat, p.side_n, obstacles, same=False)
    lateral, along = obs_best.lateral_m.copy(), obs_best.along_m.copy()
    tgo_min = la.min_time_to_go_s
    speed = obs_best.along_m / np.maximum(nan_as(obs_best.t_star_s, tgo_min), tgo_min)
    if include_aircraft and n_ac > 1:
        ac_obs = aircraft_obstacles(pos, vel, cfg.aircraft.min_separation_m, ident=np.arange(n_ac),
                                    radius_m=aircraft_radius_m)
        ac_best = threats(cfg, path_pos, path_vel, t_hat, n_hat, p.side_n, ac_obs,
                          same=path_pos_m is None and path_vel_m_s is None)
        lateral += ac_best.lateral_m
        along += ac_best.along_m
        speed += ac_best.along_m / np.maximum(nan_as(ac_best.t_star_s, tgo_min), tgo_min)
    return AvoidanceCommand(clip(lateral, -lim.max_lateral_m, lim.max_lateral_m),
                            clip(along, -lim.max_along_m, lim.max_along_m),
                            clip(speed, -lim.max_speed_bias_m_s, lim.max_speed_bias_m_s),
                            obs_best.kind, obs_best.ident, obs_best.t_star_s, obs_best.rho_m)


class LookaheadAvoider:
    """The look-ahead mode as the station's :class:`gcs.avoider.Avoider`: every aircraft's
    reference path of ``scene`` against the obstacles and the other aircraft."""

    def __init__(self, cfg: ApfConfig, scene: StationScene):
        self.cfg, self.scene = cfg, scene

    def update(self, snap: FormationSnapshot) -> AvoidanceBias:
        sc = self.scene.scene(snap)
        cmd = lookahead_commands(self.cfg, sc.pos_m, sc.vel_m_s, sc.obstacles,
                                 path_pos_m=sc.path_pos_m, path_vel_m_s=sc.path_vel_m_s,
                                 ref_course_rad=sc.course_rad, side_hint=sc.side_hint,
                                 aircraft_radius_m=sc.aircraft_radius_m)
        return self.scene.bias(snap, sc, cmd)
