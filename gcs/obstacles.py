"""Obstacle geometry for the APF: vertical cylinders, distances to their threat surface, pair search.

Frame: the scenario's local frame, x north, y east, h up (metres), as everywhere in the project.

An obstacle is a vertical cylinder of threat radius ``radius_m`` about a (possibly moving) axis,
spanning heights ``bottom_m`` .. ``top_m``:

- static obstacles (Table 5; the GCS learns them from the leader's FENCE as
  MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION items): ground (``bottom_m = -inf``) to their height;
- moving obstacles (learned from ADSB_VEHICLE): the same, with a horizontal velocity;
- other aircraft: a *point* (radius 0, ``bottom_m == top_m ==`` its altitude) moving with its
  velocity, so that the distance below is the plain 3-D distance between the two aircraft.

Distance to the threat surface (``rho``, m), i.e. the Euclidean distance from a point to the solid
cylinder (negative inside it)::

    r  = horizontal distance from the point to the axis
    dz = bottom_m - h  if h < bottom_m;  h - top_m  if h > top_m;  0 otherwise
    rho = r - radius_m                       if dz == 0   (beside it: docs/model.md's definition;
                                                           negative = inside the threat radius)
    rho = hypot(max(r - radius_m, 0), dz)    if dz > 0    (above the top: distance to the top disc,
                                                           i.e. straight down onto it when r <= R,
                                                           to its rim edge when r > R)

``rho`` is continuous everywhere; its gradient is continuous except on the rim edge and on the
axis. :func:`surface_point` (one point; a numba kernel, :mod:`mission.jit`) is the law, which
the predictive field's kernels call directly; :func:`surface_distance` applies it to arrays.
Pairs within a cutoff are found with :class:`scipy.spatial.cKDTree` (never all pairs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable

import numpy as np
from scipy.spatial import cKDTree

from mission.jit import kernel

KIND_STATIC = 0
KIND_MOVING = 1
KIND_AIRCRAFT = 2

_EPS_M = 1e-9


@dataclass(frozen=True, eq=False)
class ObstacleSet:
    """M obstacles as parallel numpy arrays (metres, m/s, local frame).

    ``x_m, y_m, h_m`` is the axis position (``h_m``: reference altitude, used to move the vertical
    extent with ``vh_m_s``; 0 for ground obstacles) at the time the set describes;
    ``vx_m_s, vy_m_s, vh_m_s`` its velocity; ``bottom_m, top_m`` the vertical extent at that time;
    ``radius_m`` the threat radius; ``safe_m`` the required clearance from the threat surface;
    ``kind`` one of KIND_STATIC / KIND_MOVING / KIND_AIRCRAFT; ``ident`` an id for reports (the
    obstacle number, ADS-B ICAO address or aircraft index).
    """

    x_m: np.ndarray
    y_m: np.ndarray
    vx_m_s: np.ndarray
    vy_m_s: np.ndarray
    vh_m_s: np.ndarray
    bottom_m: np.ndarray
    top_m: np.ndarray
    radius_m: np.ndarray
    safe_m: np.ndarray
    kind: np.ndarray
    ident: np.ndarray

    def __len__(self) -> int:
        return int(self.x_m.shape[0])

    @property
    def xy_m(self) -> np.ndarray:
        """(M, 2) horizontal axis positions (m)."""
        return np.stack([self.x_m, self.y_m], axis=-1)

    @property
    def vxy_m_s(self) -> np.ndarray:
        """(M, 2) horizontal velocities (m/s)."""
        return np.stack([self.vx_m_s, self.vy_m_s], axis=-1)

    def advanced(self, dt_s: float) -> "ObstacleSet":
        """The set ``dt_s`` seconds later (straight-line motion)."""
        return ObstacleSet(self.x_m + self.vx_m_s * dt_s, self.y_m + self.vy_m_s * dt_s,
                           self.vx_m_s, self.vy_m_s, self.vh_m_s,
                           self.bottom_m + self.vh_m_s * dt_s, self.top_m + self.vh_m_s * dt_s,
                           self.radius_m, self.safe_m, self.kind, self.ident)

    def subset(self, mask: np.ndarray) -> "ObstacleSet":
        """The obstacles selected by a boolean mask or index array."""
        return ObstacleSet(*(getattr(self, f)[mask] for f in _FIELDS))

    @staticmethod
    def empty() -> "ObstacleSet":
        """A set with no obstacles."""
        return _make(np.zeros(0), np.zeros(0), kind=KIND_STATIC)

    @staticmethod
    def concat(*sets: "ObstacleSet") -> "ObstacleSet":
        """All obstacles of ``sets`` in one set (order kept)."""
        if not sets:
            return ObstacleSet.empty()
        return ObstacleSet(*(np.concatenate([getattr(s, f) for s in sets]) for f in _FIELDS))


_FIELDS = ("x_m", "y_m", "vx_m_s", "vy_m_s", "vh_m_s", "bottom_m", "top_m", "radius_m", "safe_m",
           "kind", "ident")


def _make(x_m, y_m, *, kind: int, vx_m_s=0.0, vy_m_s=0.0, vh_m_s=0.0, bottom_m=-np.inf,
          top_m=np.inf, radius_m=0.0, safe_m=0.0, ident=None) -> ObstacleSet:
    x = np.atleast_1d(np.asarray(x_m, dtype=float))
    m = x.shape[0]

    def arr(v):
        a = np.asarray(v, dtype=float)
        if a.ndim == 0:  # the usual scalar: np.full, not broadcast_to (5x its cost at this size)
            return np.full(m, a)
        return np.broadcast_to(a, (m,)).copy()

    idents = np.arange(m) if ident is None else np.asarray(ident, dtype=np.int64).reshape(m)
    return ObstacleSet(x, arr(y_m), arr(vx_m_s), arr(vy_m_s), arr(vh_m_s), arr(bottom_m),
                       arr(top_m), arr(radius_m), arr(safe_m), np.full(m, kind, dtype=np.int8),
                       idents)


def static_obstacles(x_m, y_m, radius_m, top_m, safe_m=30.0, ident=None) -> ObstacleSet:
    """Static cylinders from the ground to ``top_m`` (arrays or scalars, metres).

    This is what a FENCE circle exclusion carries (threat radius in param1, safe distance in
    param3, top altitude in z; lat/lon converted to the local frame by the caller).
    """
    return _make(x_m, y_m, kind=KIND_STATIC, radius_m=radius_m, top_m=top_m, safe_m=safe_m,
                 ident=ident)


def static_from_specs(specs: Iterable) -> ObstacleSet:
    """From objects with ``x_m, y_m, height_m, threat_radius_m, safe_distance_m`` (such as
    :class:`mission.scenario.StaticObstacle`); idents are 1-based list positions."""
    specs = list(specs)
    if not specs:
        return ObstacleSet.empty()
    return static_obstacles([s.x_m for s in specs], [s.y_m for s in specs],
                            [s.threat_radius_m for s in specs], [s.height_m for s in specs],
                            [s.safe_distance_m for s in specs], ident=np.arange(1, len(specs) + 1))


def moving_obstacles(x_m, y_m, vx_m_s, vy_m_s, radius_m, top_m, safe_m=30.0,
                     ident=None) -> ObstacleSet:
    """Moving ground-to-``top_m`` cylinders at (x_m, y_m) with velocity (vx, vy) m/s (ADS-B)."""
    return _make(x_m, y_m, kind=KIND_MOVING, vx_m_s=vx_m_s, vy_m_s=vy_m_s, radius_m=radius_m,
                 top_m=top_m, safe_m=safe_m, ident=ident)


def moving_from_specs(specs: Iterable, t_s: float, first_ident: int = 1) -> ObstacleSet:
    """From objects like :class:`mission.scenario.MovingObstacle`, positioned at time ``t_s`` (s)."""
    specs = list(specs)
    if not specs:
        return ObstacleSet.empty()
    xy = np.array([s.position_at(t_s) for s in specs], dtype=float)
    return moving_obstacles(xy[:, 0], xy[:, 1], [s.vx_m_s for s in specs],
                            [s.vy_m_s for s in specs], [s.radius_m for s in specs],
                            [s.height_m for s in specs], [s.safe_distance_m for s in specs],
                            ident=np.arange(first_ident, first_ident + len(specs)))


def aircraft_obstacles(pos_m: np.ndarray, vel_m_s: np.ndarray, safe_m: float = 100.0,
                       ident=None, radius_m=None) -> ObstacleSet:
    """Aircraft as moving points: (N, 3) positions (x, y, h; m) and velocities (m/s).

    ``radius_m`` (N,) or None: a threat radius widening each (m; the GCS's margin for an
    aircraft whose navigation is inaccurate or degraded, :mod:`gcs.nav_health`): a disc of that
    radius at its altitude instead of a point."""
    pos = np.asarray(pos_m, dtype=float).reshape(-1, 3)
    vel = np.asarray(vel_m_s, dtype=float).reshape(-1, 3)
    return _make(pos[:, 0], pos[:, 1], kind=KIND_AIRCRAFT, vx_m_s=vel[:, 0], vy_m_s=vel[:, 1],
                 vh_m_s=vel[:, 2], bottom_m=pos[:, 2], top_m=pos[:, 2],
                 radius_m=0.0 if radius_m is None else radius_m, safe_m=safe_m, ident=ident)


@kernel()
def surface_point(px, py, ph, ox, oy, radius, bottom, top):
    """Distance (m) from the point (px, py, ph) to a cylinder's threat surface (module doc) and
    its gradient with respect to the point, ``(rho, d rho/dx, d rho/dy, d rho/dh)``
    (dimensionless, unit length away from the surface; on the axis the horizontal part is 0)."""
    dx = px - ox
    dy = py - oy
    r = math.hypot(dx, dy)
    dz = max(max(bottom - ph, ph - top), 0.0)
    dr = r - radius
    beside = dz <= 0.0
    drp = max(dr, 0.0)
    outside = math.hypot(drp, dz)
    rho = dr if beside else outside
    r_safe = max(r, _EPS_M)
    ux = dx / r_safe if r > _EPS_M else 0.0
    uy = dy / r_safe if r > _EPS_M else 0.0
    o_safe = max(outside, _EPS_M)
    k_h = 1.0 if beside else drp / o_safe               # d rho / d r
    s_v = 1.0 if ph > top else -1.0                     # dz grows upwards above, downwards below
    g_h = 0.0 if beside else s_v * dz / o_safe          # d rho / d h
    return rho, k_h * ux, k_h * uy, g_h


def _surface_examples():
    a = np.array([1.0, 2.0])
    return a, a, a, a, a, a, a, a


@kernel(_surface_examples)
def _surface_many(px, py, ph, ox, oy, radius, bottom, top):
    """:func:`surface_point` over (n,) arrays: rho and its gradient, four (n,) arrays."""
    n = px.shape[0]
    rho, gx, gy, gh = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    for k in range(n):
        rho[k], gx[k], gy[k], gh[k] = surface_point(px[k], py[k], ph[k], ox[k], oy[k],
                                                    radius[k], bottom[k], top[k])
    return rho, gx, gy, gh


def surface_distance(px, py, ph, ox, oy, radius, bottom, top, *, with_grad: bool = False):
    """Distance (m) from points (px, py, ph) to cylinders' threat surfaces (:func:`surface_point`),
    broadcast.

    With ``with_grad`` also returns the gradient (d rho/dx, d rho/dy, d rho/dh) with respect to the
    *point* (dimensionless, unit length away from the surface; on the axis the horizontal part is
    taken as 0).
    """
    args = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                 for a in (px, py, ph, ox, oy, radius, bottom, top)))
    shape = args[0].shape
    rho, gx, gy, gh = (x.reshape(shape)[()] for x in _surface_many(*(a.ravel() for a in args)))
    if not with_grad:
        return rho
    return rho, (gx, gy, gh)


def pairs_within(a_xy_m: np.ndarray, b_xy_m: np.ndarray, radius_m: float,
                 same: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Index pairs (i, j) with |a_i - b_j| <= radius_m (horizontal, m), found with cKDTree.

    With ``same`` (``a`` is ``b``) the pairs i != j are returned in both orders.
    """
    a = np.asarray(a_xy_m, dtype=float).reshape(-1, 2)
    empty = (np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp))
    if same:
        if a.shape[0] < 2:
            return empty
        pr = cKDTree(a).query_pairs(radius_m, output_type="ndarray")
        if pr.size == 0:
            return empty
        return (np.concatenate([pr[:, 0], pr[:, 1]]).astype(np.intp),
                np.concatenate([pr[:, 1], pr[:, 0]]).astype(np.intp))
    b = np.asarray(b_xy_m, dtype=float).reshape(-1, 2)
    if a.shape[0] == 0 or b.shape[0] == 0:
        return empty
    lists = cKDTree(b).query_ball_point(a, radius_m, return_sorted=False)
    counts = np.fromiter((len(x) for x in lists), dtype=np.intp, count=len(lists))
    if counts.sum() == 0:
        return empty
    i = np.repeat(np.arange(a.shape[0], dtype=np.intp), counts)
    j = np.fromiter((k for x in lists for k in x), dtype=np.intp, count=int(counts.sum()))
    return i, j


def _mids_examples():
    a = np.zeros((2, 3))[:, :2]
    m = np.zeros(2)
    return a, a, m, m, m, m, m, 10.0, 20.0


@kernel(_mids_examples)
def _candidate_mids(a_xy, a_vxy, ox, oy, ovx, ovy, ext, t_mid, half):
    """:func:`candidate_pairs`' mid-window positions of the paths and obstacles (N, 2), (M, 2)
    (m) and its query radius (m)."""
    n, m = a_xy.shape[0], ox.shape[0]
    mid_a = np.empty((n, 2))
    mid_o = np.empty((m, 2))
    v0 = v1 = 0.0
    for k in range(n):
        mid_a[k, 0] = a_xy[k, 0] + a_vxy[k, 0] * t_mid
        mid_a[k, 1] = a_xy[k, 1] + a_vxy[k, 1] * t_mid
        v0 += a_vxy[k, 0]
        v1 += a_vxy[k, 1]
    v0, v1 = v0 / n, v1 / n
    dev_a = dev_o = -np.inf
    for k in range(n):
        dev_a = max(dev_a, math.hypot(a_vxy[k, 0] - v0, a_vxy[k, 1] - v1))
    ext_max = -np.inf
    for k in range(m):
        mid_o[k, 0] = ox[k] + ovx[k] * t_mid
        mid_o[k, 1] = oy[k] + ovy[k] * t_mid
        dev_o = max(dev_o, math.hypot(ovx[k] - v0, ovy[k] - v1))
        ext_max = max(ext_max, ext[k])
    return mid_a, mid_o, (dev_a + dev_o) * half + ext_max


@kernel(lambda: (np.zeros(1, dtype=np.intp), np.zeros(1, dtype=np.intp), np.zeros((2, 3))[:, :2],
                 np.zeros(2), np.zeros(2), np.zeros((2, 2)), np.zeros((2, 2)), np.zeros(2), 20.0))
def _candidate_keep(i, j, a_vxy, ovx, ovy, mid_a, mid_o, ext, half):
    """:func:`candidate_pairs`' filter of the query's pairs (P,) by their relative motion."""
    keep = np.empty(i.shape[0], dtype=np.bool_)
    for p in range(i.shape[0]):
        a, o = i[p], j[p]
        rel_len = math.hypot(a_vxy[a, 0] - ovx[o], a_vxy[a, 1] - ovy[o]) * half
        mid_gap = math.hypot(mid_a[a, 0] - mid_o[o, 0], mid_a[a, 1] - mid_o[o, 1])
        keep[p] = mid_gap <= rel_len + ext[o]
    return keep


def candidate_pairs(a_xy_m: np.ndarray, a_vxy_m_s: np.ndarray, obs: ObstacleSet,
                    ext_m: np.ndarray, t_lo_s: float, t_hi_s: float,
                    same: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (i, j) of straight paths ``a + v t`` (N, 2) and obstacles that may come within
    ``ext_m[j]`` (m, horizontal) of each other for some t in [t_lo_s, t_hi_s] (a superset).

    Only relative motion matters. It is bounded through a common reference velocity v (the mean
    path velocity): |v_a - v_o| <= |v_a - v| + |v_o - v|. A pair can come within ext of each
    other over the window only if their mid-window positions are within that bound plus ext, so
    a formation flying together queries a small radius whatever its size (O(N)), while static
    obstacles still get the full path length. With ``same`` the obstacles are the paths
    themselves (pairs i != j in both orders).
    """
    if len(obs) == 0 or a_xy_m.shape[0] == 0:
        return np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp)
    t_mid, half = 0.5 * (t_hi_s + t_lo_s), 0.5 * (t_hi_s - t_lo_s)
    a_xy = np.asarray(a_xy_m, dtype=float)
    a_vxy = np.asarray(a_vxy_m_s, dtype=float)
    ext = np.asarray(ext_m, dtype=float)
    mid_a, mid_o, cutoff = _candidate_mids(a_xy, a_vxy, obs.x_m, obs.y_m, obs.vx_m_s,
                                           obs.vy_m_s, ext, float(t_mid), float(half))
    i, j = pairs_within(mid_a, mid_o, cutoff, same=same)
    keep = _candidate_keep(i, j, a_vxy, obs.vx_m_s, obs.vy_m_s, mid_a, mid_o, ext, float(half))
    return i[keep], j[keep]


def track_axes(course_rad) -> tuple[np.ndarray, np.ndarray]:
    """Unit forward ``t`` and right ``n`` horizontal vectors (N, 2) for track angles (rad from north)."""
    chi = np.atleast_1d(np.asarray(course_rad, dtype=float))
    c, s = np.cos(chi), np.sin(chi)
    return np.stack([c, s], axis=1), np.stack([-s, c], axis=1)


def angle_from(a_xy: np.ndarray, b_xy: np.ndarray) -> np.ndarray:
    """Signed horizontal angle (rad) from a to b, positive clockwise seen from above (to the right)."""
    cross = a_xy[:, 0] * b_xy[:, 1] - a_xy[:, 1] * b_xy[:, 0]
    dot = np.einsum("ij,ij->i", a_xy, b_xy)
    return np.arctan2(cross, dot)


@kernel()
def closest_point(r0x, r0y, vx, vy, t_lo, t_hi):
    """Horizontal closest approach of ``r0 + v t`` (m, m/s), t in [t_lo, t_hi] (s): the time
    ``t*`` (0 with no relative motion), the miss vector at t* (m) and |v|^2 (m^2/s^2)."""
    vv = vx * vx + vy * vy
    t = min(max(-(r0x * vx + r0y * vy) / vv, t_lo), t_hi) if vv > 1e-6 else 0.0
    return t, r0x + vx * t, r0y + vy * t, vv


@kernel(lambda: (np.zeros((2, 2)), np.ones((2, 2)), np.zeros(2), np.ones(2)))
def _closest_many(r0, vrel, t_lo, t_hi):
    """:func:`closest_point` of (P, 2) arrays: t* (P,), the miss vectors (P, 2), |v|^2 (P,)."""
    n = r0.shape[0]
    t_star, b, vv = np.empty(n), np.empty((n, 2)), np.empty(n)
    for p in range(n):
        t_star[p], b[p, 0], b[p, 1], vv[p] = closest_point(r0[p, 0], r0[p, 1], vrel[p, 0],
                                                           vrel[p, 1], t_lo[p], t_hi[p])
    return t_star, b, vv


def _per_pair(x, n: int) -> np.ndarray:
    """A scalar or (n,) bound as (n,) floats."""
    return np.full(n, float(x)) if np.ndim(x) == 0 else np.asarray(x, dtype=float).reshape(n)


def closest_approach(r0_m: np.ndarray, vrel_m_s: np.ndarray, t_lo_s, t_hi_s,
                     fallback: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Horizontal closest approach of straight relative motion ``r0 + vrel t``, t in [t_lo, t_hi]
    (:func:`closest_point`; bounds scalars or (P,)).

    Returns per pair the time ``t*`` (s), the miss vector ``b`` (m, at t*) and the unit normal
    ``p`` to the relative velocity (rotated 90 deg to the right of it); with no relative motion
    t* = 0 and ``p`` is the direction of ``b`` (``fallback`` if b = 0). ``|b|`` is the minimum
    horizontal distance over the window (|r(t)| is convex).
    """
    r0 = np.asarray(r0_m, dtype=float).reshape(-1, 2)
    vrel = np.asarray(vrel_m_s, dtype=float).reshape(-1, 2)
    n = r0.shape[0]
    t_star, b, vv = _closest_many(r0, vrel, _per_pair(t_lo_s, n), _per_pair(t_hi_s, n))
    moving = vv > 1e-6
    vn = np.sqrt(np.where(moving, vv, 1.0))
    p_rel = np.stack([-vrel[:, 1] / vn, vrel[:, 0] / vn], axis=1)
    bn = np.hypot(b[:, 0], b[:, 1])
    p_still = np.where((bn > 1e-9)[:, None], b / np.maximum(bn, 1e-9)[:, None], fallback)
    return t_star, b, np.where(moving[:, None], p_rel, p_still)


def min_surface_distance(pos_m: np.ndarray, obstacles: ObstacleSet) -> np.ndarray:
    """(N, M) distances (m) from aircraft positions (N, 3) to every obstacle's threat surface.

    Dense: meant for metrics and tests on small sets, not for the guidance loop.
    """
    p = np.asarray(pos_m, dtype=float).reshape(-1, 3)
    o = obstacles
    return surface_distance(p[:, 0:1], p[:, 1:2], p[:, 2:3], o.x_m[None], o.y_m[None],
                            o.radius_m[None], o.bottom_m[None], o.top_m[None])
