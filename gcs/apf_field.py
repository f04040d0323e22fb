"""The predictive improved potential field: Eq. 23 along predicted paths, minimised over a 3-D shift.

The field of mode ``predictive`` (:mod:`gcs.apf_predictive`; docs/avoidance.md has the
derivation and the numbers).

Each aircraft ``i`` has a reference path ``p_i(t) = path_pos_i + path_vel_i t`` (its slot moving
with the leader; the leader's own position moving along its reference course) and looks for the
shift ``d = (a, l, u)`` of that path (``a`` along its track, ``l`` to the right, ``u`` up; m)
that minimises the field::

    E_i(d) = E_att(d) + sum_j w(t*_ij) max_t E_rep(rho_ij(t; d))                     (1)
    E_att  = 0.5 K_att [(a / L_a)^2 + (l / L_l)^2 + (u / L_u)^2]
    E_rep  = 0.5 K_rep (d0/rho - 1)^2 G exp(-zeta rho / d0)     0 < rho < d0, else 0
    G      = min(rho_g / D_r, 1)^n

``E_rep`` is Eq. 23 with distances in units of the influence radius d0 (the exponent normalised
as in the ``d0`` choice of ``exponent_distance``, the goal factor normalised by the reaction
distance ``D_r``, saturating at 1 so that it only acts, as in the paper, near the goal).
``rho_ij(t; d)`` is the 3-D distance from the shifted path point at ``t`` to threat ``j``'s
surface at ``t`` (moving obstacles and other aircraft on their predicted straight paths), sampled
over ``t in [-hold_s, horizon_s]`` and at the closest approach of the unshifted paths; the
pair's term is the largest sample (the worst point of the
predicted encounter). Below ``floor * d0`` the repulsion continues linearly with its slope at the
floor, so that E is C1 everywhere, also inside an obstacle, and its gradient points out.
``w(t*)`` weights a pair by the time to go to its closest approach on the *unshifted* reference
path (so that shifting along track cannot buy a lower weight): 0 at ``horizon_s``, 1 from
``t_full_s`` down to 0 s, back to 0 at ``-hold_s``. The attraction's lengths ``L`` are what the
aircraft can do in ``t_full_s`` (:class:`Reach`): a metre of climb costs what a metre of S-turn
does in proportion to the aircraft's capability in each axis.

The gradient of (1) is exact (the argmax sample's, a.e.; tests compare with finite differences).
E is minimised by preconditioned gradient descent with backtracking (step ``L^2 / K_att`` times
the gradient: one step solves the attraction alone; no step longer than half the smallest d0,
so that no step jumps over a threat; until no row's step moves it by more than
``tolerance_m``) from several starts:

- the previous tick's shift (hysteresis: a side once chosen is kept),
- a lateral shift to each side by the largest ``radius + d0`` in range,
- a climb to ``d0`` above the highest top in range (when within ``L_u``).

This is the symmetry breaking of the head-on trap: on a slot line through an obstacle's axis the
gradient at ``d = 0`` has no lateral component (a radial field pushes only backwards), but the two
lateral starts and the climb start reach the minima on either side and above. The lowest energy
wins; candidates within ``tie_fraction`` of it are a tie, and a tie goes to the previous shift,
then to the preferred side (``side_hint``: away from the formation's centre for followers, the
config's ``default_side`` otherwise), then to the lower energy.

The descent is projected on what the aircraft can still fly: before its next obstacle
encounter (time to go ``t_go``, until the obstacle's extent plus d0 is passed) a shift moves from
the previous one by no more than :meth:`Reach.within_m` of ``t_go`` (the S-turn, the climb and
the along-track manoeuvre of the attraction lengths, flown in ``t_go``), so a side chosen late
is kept.

Other aircraft are point threats flying, from where they are, to their reference path plus
their own planned shift of the previous evaluation (``neighbour_shift_m``) within
``t_manoeuvre_s`` (unguided ones, a lost link, on their own velocity): a follower whose shift
would bring it near a neighbour is pushed away by that neighbour's field. A pair's influence
radius is at most its designed separation (``design_sep_m``), and an aircraft that does not
give way (``gives_way``: the leader) ignores the others. Their
encounters are looked at over the next ``t_manoeuvre_s`` only, at full weight: a controlled
aircraft changes its velocity in about that time (a follower in a formation change turns back
to its slot), so a straight line extrapolated further, or backwards, is fiction (a first run of
the paper scenario, extrapolating Follower 1's S-turn 11 s backwards, put it on Follower 2's slot
and shifted that slot 380 m).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from mission.configio import rng
from mission.flightmech import turn_radius_m

from .apf_kernel import eq23, not_self, time_weight, worst_per_aircraft
from .obstacles import (KIND_AIRCRAFT, ObstacleSet, aircraft_obstacles, closest_approach,
                        candidate_pairs, surface_distance, track_axes)

if TYPE_CHECKING:
    from .apf import ApfConfig


@dataclass(frozen=True)
class FieldConfig:
    """``config/apf.yaml`` ``predictive``: timing margin, sampling, floor, solver, tie rule."""

    manoeuvre_margin: float = field(default=2.0, metadata=rng(1.0, 10.0))
    samples: int = field(default=41, metadata=rng(2, 2000))
    floor: float = field(default=0.05, metadata=rng(0.0, 1.0, lo_open=True))
    iterations: int = field(default=25, metadata=rng(1, 1000))
    tolerance_m: float = field(default=1.0, metadata=rng(0.0, None, lo_open=True))
    tie_fraction: float = field(default=0.05, metadata=rng(0.0, 1.0))
    min_time_to_go_s: float = field(default=5.0, metadata=rng(0.0, None, lo_open=True))


@dataclass(frozen=True)
class Reach:
    """What the aircraft can do, and the field's timing derived from it (docs/avoidance.md).

    ``t_manoeuvre_s``: an S-turn that moves the track sideways by ``shift_m`` at the bank limit;
    full weight from ``t_full_s`` = margin x that to go, ramped in from ``horizon_s`` = t_full +
    t_manoeuvre, out over ``hold_s`` = t_manoeuvre after the closest approach. ``along_m``,
    ``lateral_m``, ``up_m``: the displacement the aircraft can make in ``t_full_s`` along track
    (accelerate then decelerate), sideways (S-turn at the bank limit) and up (at the climb
    angle limit). ``reaction_m``: the distance flown over the horizon.
    """

    t_manoeuvre_s: float
    t_full_s: float
    horizon_s: float
    hold_s: float
    along_m: float
    lateral_m: float
    up_m: float
    reaction_m: float
    speed_m_s: float = math.inf
    turn_radius_m: float = math.inf
    accel_m_s2: float = math.inf
    climb_m_s: float = math.inf

    @property
    def lengths_m(self) -> np.ndarray:
        """(3,) attraction lengths (along, lateral, up; m)."""
        return np.array([self.along_m, self.lateral_m, self.up_m])

    def within_m(self, t_s: np.ndarray) -> np.ndarray:
        """(n, 3) displacement (along, lateral, up; m) the aircraft can still make in ``t_s``
        (n,) seconds, by the same manoeuvres as the lengths (capped by them; unbounded when
        the aircraft's speed is not given)."""
        t = np.maximum(np.asarray(t_s, dtype=float), 0.0)
        if not math.isfinite(self.speed_m_s):
            return np.broadcast_to(self.lengths_m, (t.size, 3)).copy()
        lat = np.array([s_turn_shift_m(float(x), self.speed_m_s, self.turn_radius_m) for x in t])
        out = np.column_stack([0.25 * self.accel_m_s2 * t * t, lat, self.climb_m_s * t])
        return np.minimum(out, self.lengths_m)


def s_turn_time_s(shift_m: float, speed_m_s: float, radius_m: float) -> float:
    """Time (s) of two opposite arcs of ``radius_m`` that move the track sideways by ``shift_m``
    (beyond 2 R: two quarter turns and a straight cross leg)."""
    if shift_m <= 2.0 * radius_m:
        return 2.0 * radius_m * math.acos(1.0 - shift_m / (2.0 * radius_m)) / speed_m_s
    return (math.pi * radius_m + shift_m - 2.0 * radius_m) / speed_m_s


def s_turn_shift_m(t_s: float, speed_m_s: float, radius_m: float) -> float:
    """Sideways displacement (m) an S-turn of ``t_s`` at ``radius_m`` makes (inverse of the above)."""
    theta = speed_m_s * t_s / (2.0 * radius_m)
    if theta <= math.pi / 2:
        return 2.0 * radius_m * (1.0 - math.cos(theta))
    return 2.0 * radius_m + speed_m_s * t_s - math.pi * radius_m


def reach(speed_m_s: float, bank_rad: float, gamma_rad: float, accel_m_s2: float,
          shift_m: float, margin: float) -> Reach:
    """:class:`Reach` of an aircraft at ``speed_m_s`` with its bank, climb-angle and along-track
    acceleration limits (rad, rad, m/s^2), for a sideways shift ``shift_m`` (m)."""
    v = max(speed_m_s, 1.0)
    radius = turn_radius_m(v, bank_rad)
    t_m = s_turn_time_s(shift_m, v, radius)
    t_full = margin * t_m
    return Reach(t_m, t_full, t_full + t_m, t_m, 0.25 * accel_m_s2 * t_full ** 2,
                 s_turn_shift_m(t_full, v, radius), v * math.sin(gamma_rad) * t_full,
                 v * (t_full + t_m), v, radius, accel_m_s2, v * math.sin(gamma_rad))


@dataclass(frozen=True, eq=False)
class _Pairs:
    """Per (aircraft, threat) pair: the sampled unshifted geometry and the pair's constants."""

    i: np.ndarray          # aircraft index (P,)
    j: np.ndarray          # threat index (P,)
    rx: np.ndarray         # (P, S) horizontal offsets aircraft - threat axis (m), unshifted
    ry: np.ndarray
    h: np.ndarray          # (P, S) aircraft altitude (m), unshifted
    bottom: np.ndarray     # (P, S) threat extent (m)
    top: np.ndarray
    gx: np.ndarray         # (P, S) aircraft - goal, unshifted (m)
    gy: np.ndarray
    gh: np.ndarray
    radius: np.ndarray     # (P,)
    d0: np.ndarray
    w: np.ndarray          # time weight
    t_star: np.ndarray
    valid: np.ndarray      # (P, S) samples inside the pair's window


def _pairs(cfg: ApfConfig, fc: FieldConfig, r: Reach, path_pos, path_vel, obs: ObstacleSet,
           goal) -> _Pairs:
    t_lo, t_hi = -r.hold_s, r.horizon_s
    d0_all = cfg.d0_by_kind()[obs.kind]
    ext = obs.radius_m + d0_all + r.lateral_m
    i, j = candidate_pairs(path_pos[:, :2], path_vel[:, :2], obs, ext, t_lo, t_hi)
    keep = not_self(obs.kind[j], obs.ident[j], i)
    i, j = i[keep], j[keep]
    rel0 = path_pos[i, :2] - obs.xy_m[j]
    vrel = path_vel[i, :2] - obs.vxy_m_s[j]
    # another aircraft: only its next t_manoeuvre (module doc), at full weight
    ac = obs.kind[j] == KIND_AIRCRAFT
    lo = np.where(ac, 0.0, t_lo)
    hi = np.where(ac, r.t_manoeuvre_s, t_hi)
    t_star, b, _ = closest_approach(rel0, vrel, lo, hi, np.zeros((i.size, 2)))
    w = np.where(ac, 1.0, time_weight(t_star, r.horizon_s, r.t_full_s, r.hold_s))
    near = (w > 0) & (np.hypot(b[:, 0], b[:, 1]) < ext[j])
    i, j, t_star, w, rel0, vrel, lo, hi = (x[near] for x in (i, j, t_star, w, rel0, vrel, lo, hi))
    # the grid plus the closest approach of the unshifted paths (a grid alone can straddle it)
    t = np.concatenate([np.broadcast_to(np.linspace(t_lo, t_hi, fc.samples), (i.size, fc.samples)),
                        t_star[:, None]], axis=1)
    vh = obs.vh_m_s[j, None] * t
    h = path_pos[i, 2, None] + path_vel[i, 2, None] * t
    ax = path_pos[i, 0, None] + path_vel[i, 0, None] * t
    ay = path_pos[i, 1, None] + path_vel[i, 1, None] * t
    return _Pairs(i, j, rel0[:, 0, None] + vrel[:, 0, None] * t,
                  rel0[:, 1, None] + vrel[:, 1, None] * t, h,
                  obs.bottom_m[j, None] + vh, obs.top_m[j, None] + vh,
                  ax - goal[0], ay - goal[1], h - goal[2], obs.radius_m[j], d0_all[j], w, t_star,
                  (t >= lo[:, None] - 1e-9) & (t <= hi[:, None] + 1e-9))


def _rep(cfg: ApfConfig, rho: np.ndarray, d0: np.ndarray, floor_m: np.ndarray):
    """Eq. 23 in units of d0 without the goal factor, and its derivative d/d rho (1/m); C1 below
    the floor ``floor_m`` (= floor x d0, m; linear extension), 0 from d0 on."""
    g = cfg.gains
    e, de_q, _ = eq23(np.maximum(rho, floor_m) / d0, 1.0, g.k_rep, g.zeta, 1.0)
    de = de_q / d0
    below = rho < floor_m
    e = np.where(below, e + de * (rho - floor_m), e)
    act = rho < d0
    return np.where(act, e, 0.0), np.where(act, de, 0.0)


@dataclass(frozen=True, eq=False)
class _Samples:
    """The pairs' samples that can set a pair's term, flattened, with what stays fixed while the
    shift changes (one per :func:`_descend`; only ``d`` moves).

    A pair's term is its largest sample inside its window (outside it the term is 0): the kept
    samples are those and the first of each row (argmax's pick for a row whose terms are all 0).
    """

    i: np.ndarray          # (P,) aircraft index
    w: np.ndarray          # (P,) time weight
    axes: np.ndarray       # (4, P) the aircraft's track axes: forward (x, y), right (x, y)
    start: np.ndarray      # (P,) flat index of the pair's first sample in (P, S)
    keep: np.ndarray       # (P, S) the kept samples
    pos: np.ndarray        # (P * S,) index of a kept sample in the (n,) arrays
    row: np.ndarray        # (n,) pair of each kept sample
    geo: np.ndarray        # (8, n) rx, ry, h, bottom, top, gx, gy, gh of _Pairs (m)
    const: np.ndarray      # (3, n) the pair's radius, d0 and floor x d0 (m)
    valid: np.ndarray      # (n,) inside the pair's window


def _samples(fc: FieldConfig, pr: _Pairs, t_hat, n_hat) -> _Samples:
    p, s = pr.valid.shape
    keep = pr.valid.copy()
    keep[:, 0] = True
    flat = np.flatnonzero(keep)
    pos = np.full(p * s, -1, dtype=np.intp)
    pos[flat] = np.arange(flat.size)
    row = flat // s
    th, nh = t_hat[pr.i], n_hat[pr.i]
    d0 = pr.d0[row]
    geo = np.stack([getattr(pr, f).ravel()[flat]
                    for f in ("rx", "ry", "h", "bottom", "top", "gx", "gy", "gh")])
    return _Samples(pr.i, pr.w, np.stack([th[:, 0], th[:, 1], nh[:, 0], nh[:, 1]]),
                    np.arange(p) * s, keep, pos, row, geo,
                    np.stack([pr.radius[row], d0, fc.floor * d0]), pr.valid.ravel()[flat])


def _repeat_samples(sm: _Samples, n_ac: int, k: int) -> _Samples:
    """The samples once per start: aircraft index ``i + s n_ac`` for start ``s``."""
    def rep(a, offset=0):
        return np.concatenate([a + s * offset for s in range(k)] if offset else [a] * k, axis=-1)
    return _Samples(rep(sm.i, n_ac), rep(sm.w), rep(sm.axes), rep(sm.start, sm.keep.size),
                    np.concatenate([sm.keep] * k), rep(sm.pos, sm.row.size),
                    rep(sm.row, sm.i.size), rep(sm.geo), rep(sm.const), rep(sm.valid))


def _pair_energy(cfg: ApfConfig, sm: _Samples, d: np.ndarray, reach_m: float,
                 with_grad: bool = True):
    """Per pair: w max_t E_rep at the shift ``d`` (P, 3; track frame), its gradient (three (P,)
    columns: along, lateral, up; None without ``with_grad``) and rho (m) at the worst sample."""
    tx, ty, nx, ny = sm.axes
    rx, ry, h, bottom, top, gx0, gy0, gh0 = sm.geo
    radius, d0, floor_m = sm.const
    sx = tx * d[:, 0] + nx * d[:, 1]
    sy = ty * d[:, 0] + ny * d[:, 1]
    sx, sy, su = sx[sm.row], sy[sm.row], d[:, 2][sm.row]
    ph = h + su
    rho, (drx, dry, drh) = surface_distance(rx + sx, ry + sy, ph, 0.0, 0.0, radius, bottom, top,
                                            with_grad=True)
    e_r, de_r = _rep(cfg, rho, d0, floor_m)
    gx, gy, gh = gx0 + sx, gy0 + sy, gh0 + su
    rho_g = np.sqrt(gx * gx + gy * gy + gh * gh)
    n = cfg.gains.n
    ratio = np.minimum(rho_g / reach_m, 1.0)
    big_g = ratio ** n
    e = np.where(sm.valid, e_r * big_g, 0.0)
    e_ps = np.zeros(sm.keep.shape)
    e_ps[sm.keep] = e
    sel = sm.pos[sm.start + np.argmax(e_ps, axis=1)]
    w = sm.w
    energy = w * e[sel]
    if not with_grad:
        return energy, None, rho[sel]
    ratio_s, de_s, bg_s, e_s = ratio[sel], de_r[sel], big_g[sel], e_r[sel]
    # d big_g / d p = n ratio^(n-1) / reach * (p - goal) / rho_g, inside the reach
    dg = np.where(ratio_s < 1.0, n * ratio_s ** (n - 1.0) / reach_m
                  / np.maximum(rho_g[sel], 1e-9), 0.0)
    wx = de_s * bg_s * drx[sel] + e_s * dg * gx[sel]
    wy = de_s * bg_s * dry[sel] + e_s * dg * gy[sel]
    wh = de_s * bg_s * drh[sel] + e_s * dg * gh[sel]
    grad = (w * (wx * tx + wy * ty), w * (wx * nx + wy * ny), w * wh)
    return energy, grad, rho[sel]


def field_energy(cfg: ApfConfig, fc: FieldConfig, pr: _Pairs, t_hat, n_hat, d: np.ndarray,
                 r: Reach, n_ac: int, with_grad: bool = True):
    """E_i(d_i) of (1) for every aircraft (``d``: (N, 3) shifts, track frame) and dE/dd (N, 3)."""
    return _field_energy(cfg, _samples(fc, pr, t_hat, n_hat) if pr.i.size else None, d, r, n_ac,
                         with_grad)


def _field_energy(cfg: ApfConfig, sm: _Samples, d: np.ndarray, r: Reach, n_ac: int,
                  with_grad: bool = True):
    """:func:`field_energy` of the pairs' :func:`_samples` (None: no pairs)."""
    lengths = r.lengths_m
    k_att = cfg.gains.k_att
    e = 0.5 * k_att * np.sum((d / lengths) ** 2, axis=1)
    grad = k_att * d / lengths ** 2
    if sm is not None:
        ep, gp, _ = _pair_energy(cfg, sm, d[sm.i], r.reaction_m, with_grad)
        e = e + np.bincount(sm.i, weights=ep, minlength=n_ac)
        if with_grad:
            for c in range(3):
                grad[:, c] += np.bincount(sm.i, weights=gp[c], minlength=n_ac)
    return e, grad


def _descend(cfg: ApfConfig, fc, sm: _Samples, d, r: Reach, box_lo, box_hi):
    """Projected, preconditioned gradient descent with per-row backtracking from shifts ``d``."""
    n = d.shape[0]
    precond = r.lengths_m ** 2 / max(cfg.gains.k_att, 1e-9)
    # no step longer than half the smallest influence radius: a step must not jump over a
    # threat (another aircraft is a point: one long step could cross it to the far side)
    max_step = 0.5 * float(np.min(cfg.d0_by_kind()))
    step = np.ones(n)
    e, g = _field_energy(cfg, sm, d, r, n)
    for _ in range(fc.iterations):
        delta = step[:, None] * precond * g
        norm = np.linalg.norm(delta, axis=1)
        delta *= np.minimum(1.0, max_step / np.maximum(norm, 1e-12))[:, None]
        trial = np.clip(d - delta, box_lo, box_hi)
        moved = np.abs(trial - d).max(axis=1)
        if moved.max() < fc.tolerance_m:
            break  # every row has converged (or is pinned to the box)
        e_t, g_t = _field_energy(cfg, sm, trial, r, n)
        ok = e_t < e
        d = np.where(ok[:, None], trial, d)
        e = np.where(ok, e_t, e)
        g = np.where(ok[:, None], g_t, g)
        step = np.where(ok, np.minimum(step * 2.0, 1.0), step * 0.25)
    return d, e


@dataclass(frozen=True, eq=False)
class FieldResult:
    """Per aircraft: the chosen shift (N, 3; along, lateral, up; m), its energy, and the acting
    threat (largest pair term: kind, ident, time to go s, rho m at the shifted path; -1 / NaN)."""

    shift_m: np.ndarray
    energy: np.ndarray
    kind: np.ndarray
    ident: np.ndarray
    t_star_s: np.ndarray
    rho_m: np.ndarray


def solve_field(cfg: ApfConfig, fc: FieldConfig, r: Reach, pos_m, vel_m_s,
                obstacles: ObstacleSet, *, path_pos_m, path_vel_m_s, ref_course_rad, goal_m,
                side_n, warm_m=None, neighbour_shift_m=None, max_m=None, guided=None,
                design_sep_m=None, gives_way=None, aircraft_radius_m=None) -> FieldResult:
    """Minimise (1) for N aircraft (module doc). ``side_n`` (N,): preferred side, +1 right / -1
    left. ``warm_m`` (N, 3): the previous shifts (track frame). ``neighbour_shift_m`` (N, 3): the
    world-frame displacement (x, y, h; m) each aircraft plans: as a threat to the others it flies
    from ``pos_m`` to its reference ``path_pos_m`` plus that shift within ``t_manoeuvre_s`` if
    ``guided`` (N,) bool, default all; else on its velocity. ``design_sep_m`` (N, N): the
    designed separation of the aircraft's references (m; the formation's slots), which caps a
    pair's influence radius. ``gives_way`` (N,) bool: the
    aircraft that avoid other aircraft (default all; the leader's followers give way to it).
    ``aircraft_radius_m`` (N,): each aircraft's threat radius as an obstacle (m; None: points).
    ``max_m`` (3,): command limits (along, lateral, up; m)."""
    pos = np.asarray(pos_m, dtype=float).reshape(-1, 3)
    n_ac = pos.shape[0]
    vel = np.asarray(vel_m_s, dtype=float).reshape(-1, 3)
    path_pos = np.asarray(path_pos_m, dtype=float).reshape(-1, 3)
    path_vel = np.asarray(path_vel_m_s, dtype=float).reshape(-1, 3)
    chi = np.broadcast_to(np.asarray(ref_course_rad, dtype=float), (n_ac,))
    t_hat, n_hat = track_axes(chi)
    shift_ac = np.zeros((n_ac, 3)) if neighbour_shift_m is None else np.asarray(neighbour_shift_m)
    guided_ac = (np.ones(n_ac, dtype=bool) if guided is None
                 else np.broadcast_to(np.asarray(guided, dtype=bool), (n_ac,)))
    # another aircraft as a threat: from where it is, converging on its reference plus its
    # planned shift within t_manoeuvre (a guided aircraft flies to its shifted reference; its
    # current velocity extrapolated overshoots that reference, and its position plus the shift
    # counts a shift already flown twice); an unguided one (lost link) on its own velocity
    aim = (path_pos + shift_ac - pos) / max(r.t_manoeuvre_s, 1e-6)
    vel_ac = np.where(guided_ac[:, None], path_vel + aim, vel)
    threats = (ObstacleSet.concat(obstacles, aircraft_obstacles(
        pos, vel_ac, cfg.aircraft.min_separation_m, ident=np.arange(n_ac),
        radius_m=aircraft_radius_m))
               if n_ac > 1 else obstacles)
    # no goal known: far away, the goal factor is 1
    goal = path_pos.mean(axis=0) + 1e12 if goal_m is None else np.asarray(goal_m, dtype=float)
    pr = _pairs(cfg, fc, r, path_pos, path_vel, threats, goal)
    if gives_way is not None and pr.i.size:
        yields = np.asarray(gives_way, dtype=bool)[pr.i] | (threats.kind[pr.j] != KIND_AIRCRAFT)
        pr = _Pairs(**{f: getattr(pr, f)[yields] for f in _Pairs.__dataclass_fields__})
    if design_sep_m is not None and pr.i.size:
        # two aircraft designed closer than d0 (their references' separation) do not repel at
        # that designed separation: the pair's influence radius is the smaller of the two
        sep = np.asarray(design_sep_m, dtype=float)
        ac_pair = threats.kind[pr.j] == KIND_AIRCRAFT
        other = np.where(ac_pair, threats.ident[pr.j], 0)
        pr = dataclasses.replace(pr, d0=np.where(ac_pair, np.minimum(pr.d0, sep[pr.i, other]),
                                                 pr.d0))
    hi = r.lengths_m.copy() if max_m is None else np.minimum(r.lengths_m, max_m)
    warm = np.zeros((n_ac, 3)) if warm_m is None else np.clip(warm_m, -hi, hi)
    # what the aircraft can still do before its next obstacle encounter: a shift can move from
    # the previous one only by what is flyable in the time to go (a side chosen 5 s before the
    # obstacle cannot be swapped for the other, 900 m away: the S-turn moves 50 m in 5 s)
    t_go = np.full(n_ac, np.inf)
    if pr.i.size:
        # an obstacle counts until the aircraft has passed it (its extent plus d0 behind)
        passed = pr.t_star < -(pr.radius + pr.d0) / min(r.speed_m_s, 1e9)
        obstacle_pair = (threats.kind[pr.j] != KIND_AIRCRAFT) & ~passed
        np.minimum.at(t_go, pr.i[obstacle_pair], np.maximum(pr.t_star[obstacle_pair], 0.0))
    slack = np.where(np.isfinite(t_go)[:, None], r.within_m(np.where(np.isfinite(t_go), t_go,
                                                                       0.0)), np.inf)
    box_lo = np.maximum(-hi, np.where(warm_m is None, -np.inf, warm - slack))
    box_hi = np.minimum(hi, np.where(warm_m is None, np.inf, warm + slack))
    lat = np.zeros(n_ac)
    up = np.full(n_ac, np.nan)
    if pr.i.size:
        ext = pr.radius + pr.d0
        np.maximum.at(lat, pr.i, ext)
        top_gap = pr.top[np.arange(pr.i.size), 0] - pr.h[:, 0] + pr.d0
        top_gap = np.where(np.isfinite(top_gap), top_gap, np.inf)
        np.fmax.at(up, pr.i, np.maximum(top_gap, pr.d0))
    up = np.where(np.isfinite(up) & (up <= hi[2]), up, 0.0)
    lat = np.minimum(lat, hi[1])
    starts = [warm,
              np.stack([np.zeros(n_ac), side_n * lat, np.zeros(n_ac)], axis=1),
              np.stack([np.zeros(n_ac), -side_n * lat, np.zeros(n_ac)], axis=1),
              np.stack([np.zeros(n_ac), np.zeros(n_ac), up], axis=1)]
    k = len(starts)
    sm = _samples(fc, pr, t_hat, n_hat) if pr.i.size else None
    lo_k, hi_k = np.tile(box_lo, (k, 1)), np.tile(box_hi, (k, 1))
    d, e = _descend(cfg, fc, None if sm is None else _repeat_samples(sm, n_ac, k),
                    np.clip(np.concatenate(starts), lo_k, hi_k), r, lo_k, hi_k)
    d, e = d.reshape(k, n_ac, 3), e.reshape(k, n_ac)
    best = _choose(d, e, side_n, fc.tie_fraction)
    shift = d[best, np.arange(n_ac)]
    return _result(cfg, pr, sm, shift, e[best, np.arange(n_ac)], r, threats, n_ac)


def _choose(d: np.ndarray, e: np.ndarray, side_n: np.ndarray, tie: float) -> np.ndarray:
    """Index of the start whose minimum is kept, per aircraft (module doc: ties)."""
    e_min = e.min(axis=0)
    tied = e <= e_min * (1.0 + tie) + 1e-12
    # rank: previous shift first, then the preferred side, then energy
    pref = np.sign(d[:, :, 1]) == side_n[None, :]
    rank = np.where(tied, 0.0, 2.0) + np.where(pref, 0.0, 1.0)
    rank[0] = np.where(tied[0], -1.0, rank[0])
    order = np.lexsort((e, rank), axis=0)
    return order[0]


def _result(cfg: ApfConfig, pr, sm, shift, energy, r, threats, n_ac) -> FieldResult:
    kind = np.full(n_ac, -1, dtype=np.int8)
    ident = np.full(n_ac, -1, dtype=np.int64)
    t_star = np.full(n_ac, np.nan)
    rho_m = np.full(n_ac, np.nan)
    if pr.i.size:
        ep, _, rho = _pair_energy(cfg, sm, shift[pr.i], r.reaction_m, False)
        sel = worst_per_aircraft(pr.i, ep)
        sel = sel[ep[sel] > 0]
        a = pr.i[sel]
        kind[a] = threats.kind[pr.j[sel]]
        ident[a] = threats.ident[pr.j[sel]]
        t_star[a] = pr.t_star[sel]
        rho_m[a] = rho[sel]
    return FieldResult(shift, energy, kind, ident, t_star, rho_m)
