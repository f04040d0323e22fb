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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gcs.obstacles import (KIND_AIRCRAFT, KIND_MOVING, ObstacleSet, candidate_pairs,
                           closest_approach, surface_distance)


def drop_self(kind_j: np.ndarray, ident_j: np.ndarray, i: np.ndarray) -> np.ndarray:
    """Mask of pairs whose threat is not the aircraft itself."""
    return ~((kind_j == KIND_AIRCRAFT) & (ident_j == i))


@dataclass(frozen=True, eq=False)
class _Best:
    """Per aircraft: command of its most threatening pair (zeros / NaN where none)."""

    lateral_m: np.ndarray
    along_m: np.ndarray
    t_star_s: np.ndarray
    rho_m: np.ndarray
    kind: np.ndarray
    ident: np.ndarray


def nan_as(x: np.ndarray, value: float) -> np.ndarray:
    """``x`` with NaN replaced by ``value`` (np.nan_to_num for finite-or-NaN input, without its
    Python-level overhead)."""
    return np.where(np.isnan(x), value, x)


def side_sign(side: str) -> float:
    """+1 for ``right``, -1 for ``left``."""
    return 1.0 if side == "right" else -1.0


def threats(cfg, path_pos: np.ndarray, path_vel: np.ndarray, t_hat: np.ndarray,
            n_hat: np.ndarray, side_n: np.ndarray, obs: ObstacleSet, same: bool) -> _Best:
    """Look-ahead evaluation of N predicted paths against ``obs`` (module doc; ``cfg`` a
    :class:`gcs.apf.ApfConfig`); the best pair of each aircraft."""
    la = cfg.lookahead
    n_ac = path_pos.shape[0]
    best = _Best(np.zeros(n_ac), np.zeros(n_ac), np.full(n_ac, np.nan), np.full(n_ac, np.nan),
                 np.full(n_ac, -1, dtype=np.int8), np.full(n_ac, -1, dtype=np.int64))
    if n_ac == 0 or len(obs) == 0:
        return best
    t_lo, t_hi = -la.hold_after_s, la.horizon_s
    d0_all = cfg.d0_by_kind()[obs.kind]
    ext = obs.radius_m + d0_all
    ovel = obs.vxy_m_s
    i, j = candidate_pairs(path_pos[:, :2], path_vel[:, :2], obs, ext, t_lo, t_hi, same=same)
    if not same:
        keep = drop_self(obs.kind[j], obs.ident[j], i)
        i, j = i[keep], j[keep]
    if i.size == 0:
        return best
    t_star, b, p_hat = closest_approach(path_pos[i, :2] - obs.xy_m[j], path_vel[i, :2] - ovel[j],
                                        t_lo, t_hi, n_hat[i])
    bn = np.hypot(b[:, 0], b[:, 1])
    m = np.einsum("ij,ij->i", b, p_hat)
    # |b| is the minimum horizontal distance over the window, a lower bound of the 3-D rho: pairs
    # that stay beyond d0 horizontally cannot threaten (this prunes before the sampling)
    d0 = d0_all[j]
    near = bn - obs.radius_m[j] < d0
    if not near.any():
        return best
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
    w_in = np.clip((t_hi - t_star) / (t_hi - la.full_weight_s), 0.0, 1.0)
    w_out = np.clip(1.0 + t_star / la.hold_after_s, 0.0, 1.0)
    w = w_in * w_out * (rho_min < d0)
    rr = np.maximum(rho_min, cfg.min_rho_m)
    shape = (1.0 / rr - 1.0 / d0) ** 2 * np.exp(-cfg.gains.zeta * rr / d0)
    score = shape * w
    act = score > 0
    if not act.any():
        return best
    idx = np.flatnonzero(act)
    order = idx[np.lexsort((score[idx], i[idx]))]      # by aircraft, then score ascending
    last = np.r_[i[order][1:] != i[order][:-1], True]
    sel = order[last]
    ac = i[sel]
    best.lateral_m[ac] = d_lat[sel] * w[sel]
    best.along_m[ac] = d_al[sel] * w[sel]
    best.t_star_s[ac] = t_star[sel]
    best.rho_m[ac] = rho_min[sel]
    best.kind[ac] = kind[sel]
    best.ident[ac] = obs.ident[j[sel]]
    return best
