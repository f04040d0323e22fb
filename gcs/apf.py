"""Improved artificial potential field (APF) obstacle avoidance (paper Eq. 23; docs/avoidance.md).

Three modes, selected by ``config/apf.yaml`` ``mode`` (or per call):

``predictive`` (default)
    The improved field along each aircraft's predicted path, summed over every threat and
    minimised over a 3-D shift of its reference: :mod:`gcs.apf_field`,
    :func:`predictive_commands`.

``paper``
    Eq. 23 literally, at the aircraft's *current* position::

        E_rep = 0.5 K_rep (1/rho - 1/d0)^2 rho_g^n exp(-zeta rho / L)   rho < d0, else 0
        E_att = 0.5 K_att rho_g^2,        F = -grad(E_att + sum E_rep)

    with rho the distance to the threat surface (:mod:`gcs.obstacles`, 3-D), rho_g the 3-D distance
    to the goal and the exact analytic gradient with respect to the aircraft position (x, y, h).
    ``L`` is ``exponent_distance``: ``metres`` (L = 1 m, the paper's literal text: e^-40 at 100 m,
    docs/avoidance.md) or ``d0`` (L = d0, default). rho is floored at ``min_rho_m``; below the floor
    the force is held at its value at the floor (no longer a gradient: the aircraft is inside).
    The force is a direction of travel: its deflection ``dchi`` from the pure attraction direction
    is the command, mapped to a lateral displacement ``L_c tan(dchi)`` (see below). This mode is
    kept to show that a 200 m influence radius at 200 m/s leaves about a second
    (docs/avoidance.md, "Gains from the aircraft").

``lookahead``
    A geometric closest-approach shift to a clearance target, Eq. 23 ranking the threats:
    :mod:`gcs.apf_lookahead`.

Output (:class:`AvoidanceCommand`), one representation for all modes: a displacement of the
aircraft's reference in its horizontal track frame (``lateral_m`` right-positive, ``along_m``
forward; ``up_m`` in predictive mode) plus ``speed_bias_m_s``. :func:`slot_reference` turns it into a modified slot reference for
a follower, :func:`leader_course` into a modified course (and speed) for the leader.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

from gcs.apf_field import FieldConfig, Reach, solve_field
from gcs.apf_lookahead import drop_self, nan_as, side_sign, threats
from mission.clipping import clip_array as clip
from gcs.obstacles import (ObstacleSet, aircraft_obstacles, angle_from, moving_obstacles,
                           pairs_within, static_obstacles, surface_distance, track_axes)
from mission.configio import config_path, load_yaml, rng

_POS = rng(0.0, None, lo_open=True)


@dataclass(frozen=True)
class ApfGains:
    """Table 6: K_att, K_rep, influence radii d01 (static) / d02 (moving) in m, n, zeta."""

    k_att: float = field(default=0.8, metadata=rng(0.0, None))
    k_rep: float = field(default=1.2, metadata=rng(0.0, None))
    d0_static_m: float = field(default=200.0, metadata=_POS)
    d0_dynamic_m: float = field(default=150.0, metadata=_POS)
    n: float = field(default=1.6, metadata=rng(0.0, 10.0))
    zeta: float = field(default=0.4, metadata=rng(0.0, None))


@dataclass(frozen=True)
class LookaheadConfig:
    """Look-ahead mode: horizon and ramps (s), samples, clearances (m), side rule, sharing."""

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
    min_time_to_go_s: float = field(default=5.0, metadata=_POS)

    def __post_init__(self):
        if self.full_weight_s >= self.horizon_s:
            raise ValueError("full_weight_s < horizon_s")


@dataclass(frozen=True)
class AircraftRepulsion:
    """Other aircraft as moving points: influence radius, clearance aimed for, required minimum (m)."""

    influence_m: float = field(default=300.0, metadata=_POS)
    clearance_m: float = field(default=200.0, metadata=rng(0.0, None))
    min_separation_m: float = field(default=100.0, metadata=rng(0.0, None))
    head_on_side: Literal["left", "right"] = "right"


@dataclass(frozen=True)
class OutputLimits:
    """Command limits (m, m/s, rad) and the displacement <-> course conversion length L_c (m)."""

    max_lateral_m: float = field(default=1500.0, metadata=rng(0.0, None))
    max_along_m: float = field(default=500.0, metadata=rng(0.0, None))
    max_speed_bias_m_s: float = field(default=20.0, metadata=rng(0.0, None))
    max_course_bias_rad: float = field(default=1.0, metadata=rng(0.0, 1.5))
    course_lookahead_m: float = field(default=1500.0, metadata=_POS)


@dataclass(frozen=True)
class ApfConfig:
    """``config/apf.yaml``: mode, Eq. 23 exponent normalisation, gains and the look-ahead knobs."""

    mode: Literal["predictive", "lookahead", "paper"] = "predictive"
    exponent_distance: Literal["d0", "metres"] = "d0"
    min_rho_m: float = field(default=1.0, metadata=_POS)
    gains: ApfGains = ApfGains()
    lookahead: LookaheadConfig = LookaheadConfig()
    aircraft: AircraftRepulsion = AircraftRepulsion()
    limits: OutputLimits = OutputLimits()
    predictive: FieldConfig = FieldConfig()

    def d0_by_kind(self) -> np.ndarray:
        """Influence radius d0 (m) indexed by obstacle kind (static, moving, aircraft)."""
        g = self.gains
        return np.array([g.d0_static_m, g.d0_dynamic_m, self.aircraft.influence_m])

    def clearance_by_kind(self) -> np.ndarray:
        """Look-ahead clearance target (m) indexed by obstacle kind."""
        la = self.lookahead
        return np.array([la.clearance_static_m, la.clearance_dynamic_m, self.aircraft.clearance_m])


def load_apf_config(path: str | Path | None = None) -> ApfConfig:
    """Load ``config/apf.yaml`` (or ``path``); raises :class:`mission.configio.ConfigError`."""
    return load_yaml(ApfConfig, config_path("apf.yaml") if path is None else path)


@dataclass(frozen=True, eq=False)
class AvoidanceCommand:
    """Per aircraft (arrays of N): displacement of its reference in its track frame and speed bias.

    ``lateral_m`` (right of track positive), ``along_m`` (forward), ``speed_bias_m_s``;
    diagnostics: ``threat_kind`` (-1 none, else obstacle kind), ``threat_ident``,
    ``time_to_go_s`` and ``predicted_rho_m`` of the acting obstacle threat (NaN if none), and in
    paper mode the total APF ``force`` (N, 3); in predictive mode ``up_m`` (N,), the vertical
    displacement (m, up).
    """

    lateral_m: np.ndarray
    along_m: np.ndarray
    speed_bias_m_s: np.ndarray
    threat_kind: np.ndarray
    threat_ident: np.ndarray
    time_to_go_s: np.ndarray
    predicted_rho_m: np.ndarray
    force: np.ndarray | None = None
    up_m: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class PaperField:
    """Eq. 23 at N points: total potential ``energy`` (N,), force -grad (N, 3), repulsive part."""

    energy: np.ndarray
    force: np.ndarray
    force_rep: np.ndarray
    force_att: np.ndarray


def _as3(a, n: int | None = None) -> np.ndarray:
    arr = np.asarray(a, dtype=float)
    arr = arr.reshape(-1, 3) if arr.ndim <= 2 else arr
    if n is not None and arr.shape[0] == 1 and n != 1:
        arr = np.broadcast_to(arr, (n, 3))
    return arr


def _exp_length(cfg: ApfConfig, d0: np.ndarray) -> np.ndarray:
    return d0 if cfg.exponent_distance == "d0" else np.ones_like(d0)


# --------------------------------------------------------------------------- paper mode (Eq. 23)

def paper_field(cfg: ApfConfig, pos_m, goal_m, obstacles: ObstacleSet) -> PaperField:
    """Eq. 23 potential and its exact gradient at N points (x, y, h; m), vectorised over pairs.

    ``goal_m`` is (3,) or (N, 3). Aircraft entries of ``obstacles`` whose ``ident`` equals the
    point's index are skipped (an aircraft does not repel itself).
    """
    p = _as3(pos_m)
    n_pts = p.shape[0]
    g = _as3(goal_m, n_pts)
    gn = cfg.gains
    dg = p - g
    rho_g = np.linalg.norm(dg, axis=1)
    e_att = 0.5 * gn.k_att * rho_g ** 2
    f_att = -gn.k_att * dg
    f_rep = np.zeros((n_pts, 3))
    e_rep = np.zeros(n_pts)
    obs = obstacles
    if len(obs) and n_pts:
        d0_all = cfg.d0_by_kind()[obs.kind]
        i, j = pairs_within(p[:, :2], obs.xy_m, float(np.max(obs.radius_m + d0_all)))
        keep = drop_self(obs.kind[j], obs.ident[j], i)
        i, j = i[keep], j[keep]
        rho, (gx, gy, gh) = surface_distance(p[i, 0], p[i, 1], p[i, 2], obs.x_m[j], obs.y_m[j],
                                             obs.radius_m[j], obs.bottom_m[j], obs.top_m[j],
                                             with_grad=True)
        d0 = d0_all[j]
        act = rho < d0
        i, rho, d0, gx, gy, gh = i[act], rho[act], d0[act], gx[act], gy[act], gh[act]
        rr = np.maximum(rho, cfg.min_rho_m)
        length = _exp_length(cfg, d0)
        u = 1.0 / rr - 1.0 / d0
        ex = np.exp(-gn.zeta * rr / length)
        rg = rho_g[i]
        big_g = rg ** gn.n
        e = 0.5 * gn.k_rep * u * u * big_g * ex
        de_drho = 0.5 * gn.k_rep * big_g * ex * (-2.0 * u / rr ** 2 - gn.zeta / length * u * u)
        rg_safe = np.maximum(rg, 1e-12)
        de_drg = np.where(rg > 1e-12, 0.5 * gn.k_rep * u * u * ex * gn.n * rg ** (gn.n - 1.0), 0.0)
        grad = (de_drho[:, None] * np.stack([gx, gy, gh], axis=1)
                + (de_drg / rg_safe)[:, None] * dg[i])
        e_rep = np.bincount(i, weights=e, minlength=n_pts)
        for k in range(3):
            f_rep[:, k] = -np.bincount(i, weights=grad[:, k], minlength=n_pts)
    return PaperField(e_att + e_rep, f_att + f_rep, f_rep, f_att)


def paper_commands(cfg: ApfConfig, pos_m, obstacles: ObstacleSet, goal_m, *,
                   ref_course_rad=None) -> AvoidanceCommand:
    """Paper mode as guidance: deflection of F from the attraction direction -> lateral displacement.

    dchi = angle(F_att -> F_att + F_rep) clipped to ``max_course_bias_rad``;
    ``lateral_m = course_lookahead_m * tan(dchi)`` (a line-following guidance with that look-ahead
    length turns it back into a course bias of dchi). No along-track or speed command.
    """
    p = _as3(pos_m)
    n_pts = p.shape[0]
    fld = paper_field(cfg, p, goal_m, obstacles)
    ref = fld.force_att[:, :2].copy()
    if ref_course_rad is not None:
        chi = np.broadcast_to(np.asarray(ref_course_rad, dtype=float), (n_pts,))
        no_att = np.hypot(ref[:, 0], ref[:, 1]) < 1e-12
        ref[no_att] = np.stack([np.cos(chi), np.sin(chi)], axis=1)[no_att]
    dchi = angle_from(ref, fld.force[:, :2])
    lim = cfg.limits
    dchi = np.clip(dchi, -lim.max_course_bias_rad, lim.max_course_bias_rad)
    lateral = np.clip(lim.course_lookahead_m * np.tan(dchi), -lim.max_lateral_m, lim.max_lateral_m)
    rep = np.linalg.norm(fld.force_rep, axis=1) > 0
    nan = np.full(n_pts, np.nan)
    return AvoidanceCommand(lateral, np.zeros(n_pts), np.zeros(n_pts),
                            np.where(rep, 0, -1).astype(np.int8), np.full(n_pts, -1), nan,
                            nan.copy(), fld.force)


# --------------------------------------------------------------------------- look-ahead mode

def lookahead_commands(cfg: ApfConfig, pos_m, vel_m_s, obstacles: ObstacleSet, *,
                       path_pos_m=None, path_vel_m_s=None, ref_course_rad=None, side_hint=None,
                       include_aircraft: bool = True) -> AvoidanceCommand:
    """Look-ahead mode (module doc) for N aircraft.

    ``pos_m``, ``vel_m_s``: (N, 3) actual states (x, y, h in m; m/s): the other aircraft, as
    obstacles, are always there. ``path_pos_m``, ``path_vel_m_s``: (N, 3) the predicted paths of the
    aircraft themselves, evaluated against ``obstacles`` and the other aircraft (default: the
    actual states). ``ref_course_rad`` (N,): track frame of the output
    (default: the path velocity's track). ``side_hint`` (N,): preferred side on axis, +1 right,
    -1 left, 0 -> ``default_side``.
    """
    pos = _as3(pos_m)
    n_ac = pos.shape[0]
    vel = _as3(vel_m_s, n_ac)
    path_pos = pos if path_pos_m is None else _as3(path_pos_m, n_ac)
    path_vel = vel if path_vel_m_s is None else _as3(path_vel_m_s, n_ac)
    if ref_course_rad is None:
        chi = np.arctan2(path_vel[:, 1], path_vel[:, 0])
    else:
        chi = np.broadcast_to(np.asarray(ref_course_rad, dtype=float), (n_ac,))
    t_hat, n_hat = track_axes(chi)
    la, lim = cfg.lookahead, cfg.limits
    hint = (np.zeros(n_ac) if side_hint is None
            else np.broadcast_to(np.sign(np.asarray(side_hint, dtype=float)), (n_ac,)))
    side_n = np.where(hint == 0, side_sign(la.default_side), hint)
    obs_best = threats(cfg, path_pos, path_vel, t_hat, n_hat, side_n, obstacles, same=False)
    lateral, along = obs_best.lateral_m.copy(), obs_best.along_m.copy()
    tgo_min = la.min_time_to_go_s
    speed = obs_best.along_m / np.maximum(nan_as(obs_best.t_star_s, tgo_min), tgo_min)
    if include_aircraft and n_ac > 1:
        ac_obs = aircraft_obstacles(pos, vel, cfg.aircraft.min_separation_m, ident=np.arange(n_ac))
        ac_best = threats(cfg, path_pos, path_vel, t_hat, n_hat, side_n, ac_obs,
                           same=path_pos_m is None and path_vel_m_s is None)
        lateral += ac_best.lateral_m
        along += ac_best.along_m
        speed += ac_best.along_m / np.maximum(nan_as(ac_best.t_star_s, tgo_min), tgo_min)
    return AvoidanceCommand(clip(lateral, -lim.max_lateral_m, lim.max_lateral_m),
                            clip(along, -lim.max_along_m, lim.max_along_m),
                            clip(speed, -lim.max_speed_bias_m_s, lim.max_speed_bias_m_s),
                            obs_best.kind, obs_best.ident, obs_best.t_star_s, obs_best.rho_m)


# --------------------------------------------------------------------------- predictive mode

def predictive_commands(cfg: ApfConfig, reach: Reach, pos_m, vel_m_s, obstacles: ObstacleSet, *,
                        goal_m=None, path_pos_m=None, path_vel_m_s=None, ref_course_rad=None,
                        side_hint=None, warm_m=None, neighbour_shift_m=None, guided=None,
                        design_sep_m=None, gives_way=None) -> AvoidanceCommand:
    """Predictive mode (:mod:`gcs.apf_field`) for N aircraft, arguments as
    :func:`lookahead_commands`; ``warm_m`` (N, 3) the previous shifts (along, lateral, up; m),
    ``neighbour_shift_m`` (N, 3) each aircraft's planned world-frame displacement (m),
    ``guided``, ``design_sep_m`` and ``gives_way`` as :func:`gcs.apf_field.solve_field`. The
    speed bias is the along-track shift over the time to go (at least ``min_time_to_go_s``).
    """
    pos = _as3(pos_m)
    n_ac = pos.shape[0]
    vel = _as3(vel_m_s, n_ac)
    path_pos = pos if path_pos_m is None else _as3(path_pos_m, n_ac)
    path_vel = vel if path_vel_m_s is None else _as3(path_vel_m_s, n_ac)
    chi = (np.arctan2(path_vel[:, 1], path_vel[:, 0]) if ref_course_rad is None
           else np.broadcast_to(np.asarray(ref_course_rad, dtype=float), (n_ac,)))
    hint = (np.zeros(n_ac) if side_hint is None
            else np.broadcast_to(np.sign(np.asarray(side_hint, dtype=float)), (n_ac,)))
    side_n = np.where(hint == 0, side_sign(cfg.lookahead.default_side), hint)
    lim = cfg.limits
    res = solve_field(cfg, cfg.predictive, reach, pos, vel, obstacles, path_pos_m=path_pos,
                      path_vel_m_s=path_vel, ref_course_rad=chi, goal_m=goal_m, side_n=side_n,
                      warm_m=warm_m, neighbour_shift_m=neighbour_shift_m, guided=guided,
                      design_sep_m=design_sep_m, gives_way=gives_way,
                      max_m=np.array([lim.max_along_m, lim.max_lateral_m, np.inf]))
    tgo = np.maximum(nan_as(res.t_star_s, cfg.predictive.min_time_to_go_s),
                     cfg.predictive.min_time_to_go_s)
    speed = clip(res.shift_m[:, 0] / tgo, -lim.max_speed_bias_m_s, lim.max_speed_bias_m_s)
    return AvoidanceCommand(res.shift_m[:, 1].copy(), res.shift_m[:, 0].copy(), speed,
                            res.kind, res.ident, res.t_star_s, res.rho_m,
                            up_m=res.shift_m[:, 2].copy())


# --------------------------------------------------------------------------- front end and outputs

class Apf:
    """The GCS's APF: holds the config, dispatches on the mode (config or per call)."""

    def __init__(self, cfg: ApfConfig | None = None):
        self.cfg = load_apf_config() if cfg is None else cfg

    def commands(self, pos_m, vel_m_s, obstacles: ObstacleSet, *, goal_m=None, path_pos_m=None,
                 path_vel_m_s=None, ref_course_rad=None, side_hint=None,
                 mode: str | None = None, reach: Reach | None = None, warm_m=None,
                 neighbour_shift_m=None, **field_inputs) -> AvoidanceCommand:
        """Avoidance commands for N aircraft (see :func:`lookahead_commands`, :func:`paper_commands`,
        :func:`predictive_commands`; ``reach``, ``warm_m``, ``neighbour_shift_m`` and the
        ``field_inputs`` (``guided``, ``design_sep_m``, ``gives_way``) are the predictive
        mode's).

        Paper mode needs ``goal_m`` ((3,) or (N, 3), m), adds the other aircraft (at their
        current positions) to ``obstacles`` and ignores the path and side arguments (Eq. 23 acts
        at the current position and has no side rule).
        """
        mode = self.cfg.mode if mode is None else mode
        if mode == "predictive":
            if reach is None:
                raise ValueError("predictive mode needs the aircraft's reach")
            return predictive_commands(self.cfg, reach, pos_m, vel_m_s, obstacles, goal_m=goal_m,
                                       path_pos_m=path_pos_m, path_vel_m_s=path_vel_m_s,
                                       ref_course_rad=ref_course_rad, side_hint=side_hint,
                                       warm_m=warm_m, neighbour_shift_m=neighbour_shift_m,
                                       **field_inputs)
        if mode == "lookahead":
            return lookahead_commands(self.cfg, pos_m, vel_m_s, obstacles, path_pos_m=path_pos_m,
                                      path_vel_m_s=path_vel_m_s, ref_course_rad=ref_course_rad,
                                      side_hint=side_hint)
        if mode != "paper":
            raise ValueError(f"unknown APF mode {mode!r}")
        if goal_m is None:
            raise ValueError("paper mode needs goal_m")
        pos = _as3(pos_m)
        vel = _as3(vel_m_s, pos.shape[0])
        ac = aircraft_obstacles(pos, vel, self.cfg.aircraft.min_separation_m,
                                ident=np.arange(pos.shape[0]))
        return paper_commands(self.cfg, pos, ObstacleSet.concat(obstacles, ac), goal_m,
                              ref_course_rad=ref_course_rad)


def slot_reference(ref_pos_m, course_rad, cmd: AvoidanceCommand) -> np.ndarray:
    """Follower slot references (N, 3; m) displaced by ``cmd`` in the track frame ``course_rad``
    (the leader's track angle, rad): ``ref + along_m t + lateral_m n``."""
    ref = _as3(ref_pos_m).copy()
    t_hat, n_hat = track_axes(np.broadcast_to(np.asarray(course_rad, dtype=float), (ref.shape[0],)))
    ref[:, :2] += t_hat * cmd.along_m[:, None] + n_hat * cmd.lateral_m[:, None]
    return ref


def leader_course(pos_m, line_point_m, course_rad, cmd: AvoidanceCommand,
                  lookahead_m: float = 1500.0) -> tuple[np.ndarray, np.ndarray]:
    """Leader course (rad) and speed bias (m/s) to fly the route line displaced by ``cmd``.

    The route segment passes through ``line_point_m`` with track ``course_rad``; with ``e`` the
    aircraft's cross-track offset (m, right positive), the command is
    ``course_rad + atan2(lateral_m - e, lookahead_m)``.
    """
    p = _as3(pos_m)
    lp = _as3(line_point_m, p.shape[0])
    chi = np.broadcast_to(np.asarray(course_rad, dtype=float), (p.shape[0],))
    _, n_hat = track_axes(chi)
    e = np.einsum("ij,ij->i", p[:, :2] - lp[:, :2], n_hat)
    return chi + np.arctan2(cmd.lateral_m - e, lookahead_m), cmd.speed_bias_m_s.copy()


def benchmark_apf(n_aircraft: int = 1000, n_obstacles: int = 50, repeats: int = 20,
                  seed: int = 0, area_m: float = 100_000.0) -> dict[str, float]:
    """Median wall time (ms) of one evaluation of each mode for random aircraft and obstacles.

    Aircraft uniform over an ``area_m`` square at 2500-3500 m, 200 m/s on random tracks; half the
    obstacles static, half moving at 50 m/s. Returns ``{"lookahead_ms", "paper_ms", ...}``.
    """
    rng_ = np.random.default_rng(seed)
    cfg = load_apf_config()
    pos = np.column_stack([rng_.uniform(0, area_m, (n_aircraft, 2)),
                           rng_.uniform(2500, 3500, n_aircraft)])
    chi = rng_.uniform(-np.pi, np.pi, n_aircraft)
    vel = np.column_stack([200 * np.cos(chi), 200 * np.sin(chi), np.zeros(n_aircraft)])
    ns = n_obstacles // 2
    xy = rng_.uniform(0, area_m, (n_obstacles, 2))
    obs = ObstacleSet.concat(
        static_obstacles(xy[:ns, 0], xy[:ns, 1], 200.0, 4000.0),
        moving_obstacles(xy[ns:, 0], xy[ns:, 1], 50.0 * np.cos(chi[: n_obstacles - ns]),
                         50.0 * np.sin(chi[: n_obstacles - ns]), 150.0, 5000.0))
    apf = Apf(cfg)
    goal = np.array([area_m, area_m / 2, 3000.0])
    out = {"n_aircraft": float(n_aircraft), "n_obstacles": float(n_obstacles)}
    for mode in ("lookahead", "paper"):
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            apf.commands(pos, vel, obs, goal_m=goal, mode=mode, side_hint=np.sign(pos[:, 1]))
            times.append(time.perf_counter() - t0)
        out[f"{mode}_ms"] = 1e3 * float(np.median(times))
    return out
