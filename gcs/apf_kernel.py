"""What every APF mode shares, written once: Eq. 23, the time weight, self exclusion, the worst
threat per aircraft, and the command type (docs/avoidance.md).

Eq. 23 (:func:`eq23`), the repulsive potential of a threat at distance ``rho`` from its surface::

    E_rep = 0.5 K_rep (1/rho - 1/d0)^2 G exp(-zeta rho / L)        rho < d0, else 0

with ``G`` the goal factor and ``L`` the exponent's length. The paper mode evaluates it in
metres (:mod:`gcs.apf_paper`); the predictive field in units of d0 (``rho / d0``, ``d0 = 1``,
``L = 1``; :mod:`gcs.apf_field`); the look-ahead mode ranks its threats by its shape alone
(``0.5 K_rep = 1``, ``G = 1``; :mod:`gcs.apf_lookahead`). The laws are numba kernels of one
value (:func:`eq23_point`, :func:`time_weight_point`; :mod:`mission.jit`), which the field's
kernels call directly; :func:`eq23` and :func:`time_weight` apply them to arrays.

Arrays: N aircraft, P (aircraft, threat) pairs; x north, y east, h up (m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mission.jit import kernel

from .obstacles import KIND_AIRCRAFT


@kernel()
def eq23_point(rho, d0, k_rep, zeta, length, goal_factor):
    """Eq. 23 at one ``rho`` (> 0: floored by the caller; same unit as ``d0`` and ``length``):
    ``(E_rep, dE_rep/drho, dE_rep/dG)``. Inside d0 only: the caller masks ``rho >= d0``."""
    u = 1.0 / rho - 1.0 / d0
    ex = math.exp(-zeta * rho / length)
    half_u2 = 0.5 * k_rep * u * u
    energy = half_u2 * goal_factor * ex
    per_goal = half_u2 * ex
    d_rho = 0.5 * k_rep * goal_factor * ex * (-2.0 * u / (rho * rho) - zeta / length * u * u)
    return energy, d_rho, per_goal


def _eq23_examples():
    a = np.array([0.5, 0.7])
    return a, a, a, a, 1.2, 0.4


@kernel(_eq23_examples)
def _eq23_many(rho, d0, length, goal_factor, k_rep, zeta):
    """:func:`eq23_point` over (n,) arrays."""
    n = rho.shape[0]
    energy, d_rho, per_goal = np.empty(n), np.empty(n), np.empty(n)
    for k in range(n):
        energy[k], d_rho[k], per_goal[k] = eq23_point(rho[k], d0[k], k_rep, zeta, length[k],
                                                      goal_factor[k])
    return energy, d_rho, per_goal


def eq23(rho, d0, k_rep: float, zeta: float, length, goal_factor=1.0, with_grad: bool = True):
    """Eq. 23 (:func:`eq23_point`) at ``rho``, broadcast with ``d0``, ``length`` and
    ``goal_factor`` (arrays or scalars; rho > 0, same unit as ``d0`` and ``length``).

    Returns ``(E_rep, dE_rep/drho, dE_rep/dG)``; the derivative in rho is None without
    ``with_grad``. Inside d0 only: the caller masks ``rho >= d0``.
    """
    args = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (rho, d0, length,
                                                                       goal_factor)))
    shape = args[0].shape
    energy, d_rho, per_goal = _eq23_many(*(a.ravel() for a in args), float(k_rep), float(zeta))
    energy, per_goal = energy.reshape(shape)[()], per_goal.reshape(shape)[()]
    return energy, (d_rho.reshape(shape)[()] if with_grad else None), per_goal


@kernel()
def time_weight_point(t_star_s, horizon_s, full_s, hold_s):
    """A threat's weight by its time to go ``t_star_s`` (s) to the closest approach: 0 at
    ``horizon_s``, ramped in to 1 at ``full_s``, 1 down to 0 s, ramped out to 0 at ``-hold_s``."""
    w_in = min(max((horizon_s - t_star_s) / (horizon_s - full_s), 0.0), 1.0)
    w_out = min(max(1.0 + t_star_s / hold_s, 0.0), 1.0)
    return w_in * w_out


@kernel(lambda: (np.zeros(2), 30.0, 20.0, 10.0))
def _time_weight_many(t_star_s, horizon_s, full_s, hold_s):
    """:func:`time_weight_point` over an (n,) array."""
    out = np.empty(t_star_s.shape[0])
    for k in range(t_star_s.shape[0]):
        out[k] = time_weight_point(t_star_s[k], horizon_s, full_s, hold_s)
    return out


def time_weight(t_star_s, horizon_s: float, full_s: float, hold_s: float):
    """:func:`time_weight_point` of an array of times to go ``t_star_s`` (s)."""
    t = np.asarray(t_star_s, dtype=float)
    return _time_weight_many(t.ravel(), float(horizon_s), float(full_s),
                             float(hold_s)).reshape(t.shape)


def not_self(kind_j: np.ndarray, ident_j: np.ndarray, i: np.ndarray) -> np.ndarray:
    """Mask of pairs (aircraft ``i``, threat ``j``) whose threat is not the aircraft itself (an
    aircraft as a threat carries its index as ``ident``)."""
    return ~((kind_j == KIND_AIRCRAFT) & (ident_j == i))


@kernel(lambda: (np.zeros(2, dtype=np.intp), np.zeros(2)))
def _worst(i, score):
    """:func:`worst_per_aircraft` of (P,) aircraft indices and scores."""
    best = np.full(i.max() + 1, -1, dtype=np.intp)
    for p in range(i.shape[0]):
        cur = best[i[p]]
        # NaN counts as the largest score
        if cur < 0 or math.isnan(score[p]) or (not math.isnan(score[cur])
                                               and score[p] >= score[cur]):
            best[i[p]] = p
    return best[best >= 0]


def worst_per_aircraft(i: np.ndarray, score: np.ndarray) -> np.ndarray:
    """Index of the pair with the largest ``score`` of each aircraft in ``i`` (P,), by aircraft
    (ties: the later pair). ``i`` must not be empty."""
    return _worst(np.asarray(i, dtype=np.intp), np.asarray(score, dtype=float))


def nan_as(x: np.ndarray, value: float) -> np.ndarray:
    """``x`` with NaN replaced by ``value`` (np.nan_to_num for finite-or-NaN input, without its
    Python-level overhead)."""
    return np.where(np.isnan(x), value, x)


def side_sign(side: str) -> float:
    """+1 for ``right``, -1 for ``left``."""
    return 1.0 if side == "right" else -1.0


def as3(a, n: int | None = None) -> np.ndarray:
    """``a`` as (N, 3) floats; a single row broadcast to ``n`` rows."""
    arr = np.asarray(a, dtype=float)
    arr = arr.reshape(-1, 3) if arr.ndim <= 2 else arr
    if n is not None and arr.shape[0] == 1 and n != 1:
        arr = np.broadcast_to(arr, (n, 3))
    return arr


@dataclass(frozen=True, eq=False)
class Paths:
    """N aircraft: actual states ``pos_m`` (m), ``vel_m_s`` (m/s), the reference paths
    evaluated (``path_pos_m``, ``path_vel_m_s``), the output's track frame ``course_rad`` and the
    preferred side on axis ``side_n`` (+1 right, -1 left)."""

    pos_m: np.ndarray
    vel_m_s: np.ndarray
    path_pos_m: np.ndarray
    path_vel_m_s: np.ndarray
    course_rad: np.ndarray
    side_n: np.ndarray


def reference_paths(pos_m, vel_m_s, path_pos_m, path_vel_m_s, ref_course_rad, side_hint,
                    default_side: str) -> Paths:
    """The mode functions' common inputs: paths default to the actual states, the track frame
    to the path velocity's track, a side hint of 0 (or none) to ``default_side``."""
    pos = as3(pos_m)
    n_ac = pos.shape[0]
    vel = as3(vel_m_s, n_ac)
    path_pos = pos if path_pos_m is None else as3(path_pos_m, n_ac)
    path_vel = vel if path_vel_m_s is None else as3(path_vel_m_s, n_ac)
    chi = (np.arctan2(path_vel[:, 1], path_vel[:, 0]) if ref_course_rad is None
           else np.broadcast_to(np.asarray(ref_course_rad, dtype=float), (n_ac,)))
    hint = (np.zeros(n_ac) if side_hint is None
            else np.broadcast_to(np.sign(np.asarray(side_hint, dtype=float)), (n_ac,)))
    return Paths(pos, vel, path_pos, path_vel, chi,
                 np.where(hint == 0, side_sign(default_side), hint))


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

    def with_first_row(self, first: "AvoidanceCommand") -> "AvoidanceCommand":
        """A new command: this one with its first row (all but ``force``) from ``first``'s."""
        def row0(a, b):
            if a is None:
                return None
            out = a.copy()
            out[0] = b[0]
            return out
        return AvoidanceCommand(*(row0(getattr(self, f), getattr(first, f)) for f in (
            "lateral_m", "along_m", "speed_bias_m_s", "threat_kind", "threat_ident",
            "time_to_go_s", "predicted_rho_m")), self.force, row0(self.up_m, first.up_m))
