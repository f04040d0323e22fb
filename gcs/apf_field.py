"""The predictive improved potential field: Eq. 23 along predicted paths, minimised over a 3-D shift.

The field of mode ``predictive`` (:mod:`gcs.apf_predictive`; docs/avoidance.md has the
derivation and the numbers). This module sets the problem up and picks the answer; the numeric
core (the sampled pairs, a pair's term, the energy, the descent, the starts' bounds, the tie
rule) is :mod:`gcs.apf_descent`'s numba kernels.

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
over ``t in [-hold_s, horizon_s]`` (only ``t >= 0`` counts: the path ahead), densely over the
encounter (``encounter_samples`` about the closest approach of the unshifted paths, as far as a
shift can move it) and at it; the pair's term is the largest sample (the worst point of the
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
is kept. And a sample of an aircraft with an obstacle ahead is weighed both at the asked
shift and, where that lies outside what the aircraft's own sideways motion lets it reach by
that time (:func:`lateral_motion`, :func:`gcs.apf_descent.motion_edges`), at that reach's
nearer end: a shift asked smaller than the aircraft can stop in is weighed where the aircraft
will be too.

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
from mission.flightmech import s_turn_shift_m, s_turn_time_s, turn_radius_m
from mission.jit import kernel

from . import apf_descent
from .apf_kernel import not_self, worst_per_aircraft
from .obstacles import (KIND_AIRCRAFT, ObstacleSet, aircraft_obstacles, candidate_pairs,
                        track_axes)

if TYPE_CHECKING:
    from .apf import ApfConfig


@dataclass(frozen=True)
class FieldConfig:
    """``config/apf.yaml`` ``predictive``: timing margin, sampling, floor, solver, tie rule."""

    manoeuvre_margin: float = field(default=2.0, metadata=rng(1.0, 10.0))
    samples: int = field(default=41, metadata=rng(2, 2000))
    encounter_samples: int = field(default=41, metadata=rng(1, 2000))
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
    angle limit). ``reaction_m``: the distance flown over the horizon. ``roll_in_s``: the
    roll from wings level to the bank limit (s; 0: at once).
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
    roll_in_s: float = 0.0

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
        return _within(t.ravel(), float(self.speed_m_s), float(self.turn_radius_m),
                       float(self.accel_m_s2), float(self.climb_m_s), self.lengths_m)


@kernel(lambda: (np.zeros(2), 200.0, 3000.0, 2.0, 20.0, np.ones(3)))
def _within(t_s, speed_m_s, radius_m, accel_m_s2, climb_m_s, lengths_m):
    """:meth:`Reach.within_m` of (n,) times to go ``t_s`` (s, >= 0)."""
    out = np.empty((t_s.shape[0], 3))
    for k in range(t_s.shape[0]):
        t = t_s[k]
        out[k, 0] = min(0.25 * accel_m_s2 * t * t, lengths_m[0])
        out[k, 1] = min(s_turn_shift_m(t, speed_m_s, radius_m), lengths_m[1])
        out[k, 2] = min(climb_m_s * t, lengths_m[2])
    return out


def reach(speed_m_s: float, bank_rad: float, gamma_rad: float, accel_m_s2: float,
          shift_m: float, margin: float, roll_rate_rad_s: float = math.inf) -> Reach:
    """:class:`Reach` of an aircraft at ``speed_m_s`` with its bank, climb-angle and along-track
    acceleration limits (rad, rad, m/s^2), for a sideways shift ``shift_m`` (m); its roll-in
    to the bank limit at ``roll_rate_rad_s`` (default: at once)."""
    v = max(speed_m_s, 1.0)
    radius = turn_radius_m(v, bank_rad)
    t_m = s_turn_time_s(shift_m, v, radius)
    t_full = margin * t_m
    return Reach(t_m, t_full, t_full + t_m, t_m, 0.25 * accel_m_s2 * t_full ** 2,
                 s_turn_shift_m(t_full, v, radius), v * math.sin(gamma_rad) * t_full,
                 v * (t_full + t_m), v, radius, accel_m_s2, v * math.sin(gamma_rad),
                 bank_rad / roll_rate_rad_s)


def lane_bounds(pos_m, path_pos_m, course_rad, shift_m, d0_m, clearance_m, gives_way,
                separation_m=None) -> tuple[np.ndarray, np.ndarray]:
    """Each aircraft's lateral lane (lo, hi; (N,) m of shift right of its path): it stays on its
    side of every level neighbour abreast of it (docs/avoidance.md, "Aircraft repel each other").

    ``pos_m``, ``path_pos_m`` (N, 3): where the aircraft are and their reference paths (m);
    ``course_rad`` (N,): their track frames; ``shift_m`` (N, 3): their planned shifts (along,
    lateral, up; m); ``d0_m`` (N, N): the pairs' influence radius (m); ``clearance_m``: the
    clearance aimed for (m); ``gives_way`` (N,) bool: the aircraft that are bounded;
    ``separation_m``: the separation every pair keeps (m; None: the clearance). A
    neighbour ``j`` bounds ``i`` when it is within ``d0`` along ``i``'s track now and on their
    reference paths, and in height now, and its planned path (its reference plus its planned shift) is on the same side of
    ``i``'s reference as ``j`` is of ``i`` now: ``i``'s shifted path then stays short of
    ``j``'s planned path by ``min(gap, |lateral now|)``, and the lane never excludes
    ``i``'s own reference (a shift of 0 is always in it). The gap is the clearance from a
    neighbour that does not give way (it keeps its path) and the separation from one that
    does (it is repelled by ``i``'s plan and moves off: the field keeps the clearance)."""
    pos = np.asarray(pos_m, dtype=float).reshape(-1, 3)
    path = np.asarray(path_pos_m, dtype=float).reshape(-1, 3)
    n_ac = pos.shape[0]
    lo, hi = np.full(n_ac, -np.inf), np.full(n_ac, np.inf)
    if n_ac < 2:
        return lo, hi
    t_hat, n_hat = track_axes(np.broadcast_to(np.asarray(course_rad, dtype=float), (n_ac,)))
    shift = np.asarray(shift_m, dtype=float).reshape(-1, 3)
    rel = pos[None, :, :2] - pos[:, None, :2]            # [i, j]: j minus i, now
    rel_path = path[None, :, :2] - path[:, None, :2]     # on the paths
    along = np.einsum("ijk,ik->ij", rel, t_hat)
    along_path = np.einsum("ijk,ik->ij", rel_path, t_hat)
    lat = np.einsum("ijk,ik->ij", rel, n_hat)
    lat_path = np.einsum("ijk,ik->ij", rel_path, n_hat)
    dh = pos[None, :, 2] - pos[:, None, 2]
    d0 = np.asarray(d0_m, dtype=float)
    # j's planned path in i's reference frame: its reference plus its planned lateral shift
    # (the leader's reference is its route line, its followers' ride on where it is: the
    # references alone can put them on either side of each other)
    edge = lat_path + shift[None, :, 1]
    # abreast now and on the paths: two aircraft whose paths are d0 apart along track can
    # share a lateral (one in trail of the other) however they pass each other on the way
    yields = np.asarray(gives_way, dtype=bool)
    bound = ((np.abs(along) < d0) & (np.abs(along_path) < d0) & (np.abs(dh) < d0)
             & (np.sign(lat) == np.sign(edge)) & (lat != 0.0) & yields[:, None])
    np.fill_diagonal(bound, False)
    keep = clearance_m if separation_m is None else np.where(yields, separation_m, clearance_m)
    gap = np.minimum(np.broadcast_to(keep, (n_ac,))[None, :], np.abs(lat))
    right = bound & (lat > 0.0)
    left = bound & (lat < 0.0)
    hi = np.maximum(np.min(np.where(right, edge - gap, np.inf), axis=1), 0.0)
    lo = np.minimum(np.max(np.where(left, edge + gap, -np.inf), axis=1), 0.0)
    return lo, hi


def lateral_motion(pos_m, vel_m_s, path_pos_m, path_vel_m_s, n_hat) -> np.ndarray:
    """(N, 3) each aircraft's offset right of its reference path (m), its rate across it (its
    velocity less its path's, m/s) and its ground speed (m/s); ``n_hat`` (N, 2): the paths'
    right normals."""
    off = np.einsum("ij,ij->i", (pos_m - path_pos_m)[:, :2], n_hat)
    rate = np.einsum("ij,ij->i", (vel_m_s - path_vel_m_s)[:, :2], n_hat)
    return np.column_stack([off, rate, np.hypot(vel_m_s[:, 0], vel_m_s[:, 1])])


@dataclass(frozen=True, eq=False)
class _Pairs:
    """Per (aircraft, threat) pair: the sampled unshifted geometry and the pair's constants."""

    i: np.ndarray          # aircraft index (P,)
    j: np.ndarray          # threat index (P,)
    geo: np.ndarray        # (10, P, S) unshifted samples (gcs.apf_descent's doc; m)
    valid: np.ndarray      # (P, S) samples inside the pair's window
    radius: np.ndarray     # (P,)
    d0: np.ndarray
    w: np.ndarray          # time weight
    t_star: np.ndarray

    @property
    def h(self) -> np.ndarray:
        """(P, S) aircraft altitude (m), unshifted."""
        return self.geo[2]

    @property
    def top(self) -> np.ndarray:
        """(P, S) threat top (m)."""
        return self.geo[4]

    def subset(self, keep: np.ndarray) -> "_Pairs":
        """The pairs selected by the (P,) mask ``keep``."""
        return _Pairs(self.i[keep], self.j[keep], self.geo[:, keep], self.valid[keep],
                      self.radius[keep], self.d0[keep], self.w[keep], self.t_star[keep])


def _pairs(cfg: ApfConfig, fc: FieldConfig, r: Reach, path_pos, path_vel, obs: ObstacleSet,
           goal, slack_m=None, motion=None) -> _Pairs:
    """The pairs that can act (:func:`gcs.apf_descent.pair_geometry`); ``slack_m`` (N,): each
    aircraft's planned lateral shift (m; default none); ``motion`` (N, 3): its
    :func:`lateral_motion` (default: on its path, not crossing it)."""
    t_lo, t_hi = -r.hold_s, r.horizon_s
    d0_all = cfg.d0_by_kind()[obs.kind]
    ext = obs.radius_m + d0_all + r.lateral_m
    i, j = candidate_pairs(path_pos[:, :2], path_vel[:, :2], obs, ext, t_lo, t_hi)
    keep = not_self(obs.kind[j], obs.ident[j], i)
    i, j = i[keep], j[keep]
    return _Pairs(*apf_descent.pair_geometry(
        i.astype(np.intp), j.astype(np.intp), path_pos, path_vel, obs.kind, obs.x_m, obs.y_m,
        obs.vx_m_s, obs.vy_m_s, obs.vh_m_s, obs.bottom_m, obs.top_m, obs.radius_m, d0_all, ext,
        np.linspace(t_lo, t_hi, fc.samples), int(fc.encounter_samples), float(t_lo),
        float(t_hi), float(r.t_manoeuvre_s),
        float(r.horizon_s), float(r.t_full_s), float(r.hold_s), np.asarray(goal, dtype=float),
        np.zeros(len(path_pos)) if slack_m is None else np.asarray(slack_m, dtype=float),
        float(r.speed_m_s), float(r.turn_radius_m), float(fc.manoeuvre_margin),
        np.zeros((len(path_pos), 3)) if motion is None else np.asarray(motion, dtype=float),
        float(r.roll_in_s)))


def _packed(fc: FieldConfig, pr: _Pairs, t_hat, n_hat) -> tuple:
    """The pairs as :mod:`gcs.apf_descent`'s kernels take them: ``pair_i, axes, geo, valid,
    const`` (that module's doc)."""
    pair_i = pr.i.astype(np.intp)
    axes, const = apf_descent.pack(pair_i, t_hat, n_hat, pr.radius, pr.d0, pr.w, float(fc.floor))
    return pair_i, axes, np.ascontiguousarray(pr.geo), np.ascontiguousarray(pr.valid), const


def _law(cfg: ApfConfig) -> tuple:
    """Eq. 23's constants as the kernels take them: K_rep, zeta, n."""
    g = cfg.gains
    return float(g.k_rep), float(g.zeta), float(g.n)


def field_energy(cfg: ApfConfig, fc: FieldConfig, pr: _Pairs, t_hat, n_hat, d: np.ndarray,
                 r: Reach, n_ac: int):
    """E_i(d_i) of (1) for every aircraft (``d``: (N, 3) shifts, track frame; m) and dE/dd
    (N, 3; 1/m)."""
    return apf_descent.field_energy(np.asarray(d, dtype=float), n_ac,
                                    *_packed(fc, pr, t_hat, n_hat), r.lengths_m,
                                    float(cfg.gains.k_att), *_law(cfg), float(r.reaction_m))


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
    slack = None if warm_m is None else np.abs(np.asarray(warm_m, dtype=float)[:, 1])
    pr = _pairs(cfg, fc, r, path_pos, path_vel, threats, goal, slack,
                lateral_motion(pos, vel, path_pos, path_vel, n_hat))
    if gives_way is not None and pr.i.size:
        yields = np.asarray(gives_way, dtype=bool)[pr.i] | (threats.kind[pr.j] != KIND_AIRCRAFT)
        pr = pr.subset(yields)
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
    t_go, lat, up = apf_descent.start_bounds(
        n_ac, pr.i, pr.j, threats.kind, pr.t_star, pr.radius, pr.d0,
        np.ascontiguousarray(pr.top[:, 0]), np.ascontiguousarray(pr.h[:, 0]),
        min(float(r.speed_m_s), 1e9), float(hi[1]), float(hi[2]))
    slack = np.where(np.isfinite(t_go)[:, None], r.within_m(np.where(np.isfinite(t_go), t_go,
                                                                       0.0)), np.inf)
    lane_lo, lane_hi = lane_bounds(
        pos, path_pos, chi, warm, _aircraft_d0(cfg, n_ac, design_sep_m),
        float(cfg.aircraft.clearance_m),
        np.ones(n_ac, dtype=bool) if gives_way is None else gives_way,
        float(cfg.aircraft.min_separation_m))
    start, lo_k, hi_k = apf_descent.start_shifts(
        warm, slack, hi, warm_m is not None, np.asarray(side_n, dtype=float), lat, up,
        lane_lo, lane_hi)
    k = 4
    packed = _packed(fc, pr, t_hat, n_hat)
    # no step longer than half the smallest influence radius: a step must not jump over a
    # threat (another aircraft is a point: one long step could cross it to the far side)
    d, e = apf_descent.descend(start, n_ac, *packed,
                               r.lengths_m, float(cfg.gains.k_att), *_law(cfg),
                               float(r.reaction_m), lo_k, hi_k,
                               0.5 * float(np.min(cfg.d0_by_kind())), int(fc.iterations),
                               float(fc.tolerance_m))
    d, e = d.reshape(k, n_ac, 3), e.reshape(k, n_ac)
    best = apf_descent.tie_break(d, e, np.asarray(side_n, dtype=float),
                                 float(fc.tie_fraction))
    shift = d[best, np.arange(n_ac)]
    return _result(cfg, pr, packed, shift, e[best, np.arange(n_ac)], r, threats, n_ac)


def _aircraft_d0(cfg: ApfConfig, n_ac: int, design_sep_m) -> np.ndarray:
    """(N, N) influence radius (m) of each aircraft pair: the config's, at most the pair's
    designed separation."""
    d0 = np.full((n_ac, n_ac), float(cfg.aircraft.influence_m))
    return d0 if design_sep_m is None else np.minimum(d0, np.asarray(design_sep_m, dtype=float))


def _result(cfg: ApfConfig, pr, packed, shift, energy, r, threats, n_ac) -> FieldResult:
    kind = np.full(n_ac, -1, dtype=np.int8)
    ident = np.full(n_ac, -1, dtype=np.int64)
    t_star = np.full(n_ac, np.nan)
    rho_m = np.full(n_ac, np.nan)
    if pr.i.size:
        ep, rho = apf_descent.pair_terms(shift, *packed, *_law(cfg), float(r.reaction_m))
        sel = worst_per_aircraft(pr.i, ep)
        sel = sel[ep[sel] > 0]
        a = pr.i[sel]
        kind[a] = threats.kind[pr.j[sel]]
        ident[a] = threats.ident[pr.j[sel]]
        t_star[a] = pr.t_star[sel]
        rho_m[a] = rho[sel]
    return FieldResult(shift, energy, kind, ident, t_star, rho_m)
