"""The predictive field's numeric core as numba kernels (:mod:`mission.jit`): the pairs that can
act and their sampled geometry, a pair's term of (1) in :mod:`gcs.apf_field`, the field energy of
many shifts, the projected descent, the starts' bounds and the tie rule.

Arrays (built once per solve by :mod:`gcs.apf_field`): P pairs of S samples each.

- ``pair_i`` (P,) int: the pair's aircraft;
- ``axes`` (4, P): the aircraft's track axes, forward (x, y) and right (x, y);
- ``geo`` (10, P, S): the unshifted samples' rx, ry (aircraft minus threat axis, m), h (aircraft
  altitude, m), bottom, top (threat extent, m), gx, gy, gh (aircraft minus goal, m) and the
  lateral shift's bounds lo, hi (m right of the path: where the aircraft's own sideways motion
  lets it be at that time, :func:`motion_edges`; -inf, inf where it does not bound it);
- ``valid`` (P, S) bool: the samples inside the pair's window;
- ``const`` (4, P): radius, d0, floor x d0 (m) and the time weight.

A shift ``d`` is (along, lateral, up; m) in the aircraft's track frame; a row of ``d`` is one
(start, aircraft): row ``s n_ac + i`` is aircraft ``i`` from start ``s``. Sums run in pair order
and the attraction's three terms left to right, the order numpy's reductions take over such
arrays, so that the kernels agree with the array form of (1) to the last bit. A sample outside its
window or at d0 or more from the surface costs one surface distance.
"""

from __future__ import annotations

import math

import numpy as np

from mission.flightmech import reach_interval_m, s_turn_time_s
from mission.jit import kernel

from .apf_kernel import eq23_point, time_weight_point
from .obstacles import KIND_AIRCRAFT, KIND_STATIC, closest_point, surface_point


@kernel()
def rep_point(rho, d0, floor_m, k_rep, zeta):
    """Eq. 23 in units of d0 without the goal factor at ``rho`` (m), and d/d rho (1/m); C1 below
    the floor ``floor_m`` (= floor x d0, m; linear extension), 0 from d0 on."""
    e, de_q, _ = eq23_point(max(rho, floor_m) / d0, 1.0, k_rep, zeta, 1.0, 1.0)
    de = de_q / d0
    if rho < floor_m:
        e = e + de * (rho - floor_m)
    if rho < d0:
        return e, de
    return 0.0, 0.0


@kernel()
def _sample(p, s, sx, sy, su, geo, radius, d0, floor_m, k_rep, zeta, n, reach_m):
    """Sample ``s`` of pair ``p`` shifted by (sx, sy, su) (world frame, m): rho (m) and its
    gradient, E_rep and dE_rep/drho, the goal offset (m), rho_g, G / reach and G."""
    ph = geo[2, p, s] + su
    rho, drx, dry, drh = surface_point(geo[0, p, s] + sx, geo[1, p, s] + sy, ph, 0.0, 0.0,
                                       radius, geo[3, p, s], geo[4, p, s])
    e_r, de_r = rep_point(rho, d0, floor_m, k_rep, zeta)
    gx, gy, gh = geo[5, p, s] + sx, geo[6, p, s] + sy, geo[7, p, s] + su
    rho_g = math.sqrt(gx * gx + gy * gy + gh * gh)
    ratio = min(rho_g / reach_m, 1.0)
    return rho, drx, dry, drh, e_r, de_r, gx, gy, gh, rho_g, ratio, ratio ** n


@kernel()
def pair_term(p, a, l, u, axes, geo, valid, const, k_rep, zeta, n, reach_m):
    """Pair ``p``'s term w max_t E_rep G at the shift (a, l, u) (m, track frame), its gradient
    (along, lateral, up) and rho (m) at the worst sample (the first of the largest; a row whose
    terms are all 0 takes its first sample). Where a sample's lateral bounds (``geo`` rows 8,
    9: where the aircraft's motion lets it be at that time) exclude ``l``, the sample is weighed
    both at ``l`` (where it is asked to go: what makes it turn back at once) and within the
    bounds (where it will be, which ``l`` does not change), the worse of the two; the lateral
    gradient is always the one at ``l`` (docs/avoidance.md, "A shift can only change by what
    is still flyable")."""
    tx, ty, nx, ny = axes[0, p], axes[1, p], axes[2, p], axes[3, p]
    radius, d0, floor_m, w = const[0, p], const[1, p], const[2, p], const[3, p]
    sel = 0
    sel_l = l
    best = 0.0
    for s in range(geo.shape[2]):
        # a sample outside the window, or at d0 or more from the surface, has the term 0 (what
        # the first sample starts with): only the others are evaluated in full
        if not valid[p, s]:
            continue
        l_b = min(max(l, geo[8, p, s]), geo[9, p, s])
        for v in range(2):
            if v == 1 and l_b == l:
                break
            l_s = l if v == 0 else l_b
            sx = tx * a + nx * l_s
            sy = ty * a + ny * l_s
            rho = surface_point(geo[0, p, s] + sx, geo[1, p, s] + sy, geo[2, p, s] + u, 0.0,
                                0.0, radius, geo[3, p, s], geo[4, p, s])[0]
            if rho >= d0:
                continue
            smp = _sample(p, s, sx, sy, u, geo, radius, d0, floor_m, k_rep, zeta, n, reach_m)
            e = smp[4] * smp[11]
            if (s == 0 and v == 0) or e > best:
                sel, sel_l, best = s, l_s, e
    sx = tx * a + nx * sel_l
    sy = ty * a + ny * sel_l
    wx, wy, wh, rho = _shift_gradient(p, sel, sx, sy, u, geo, radius, d0, floor_m, k_rep, zeta,
                                      n, reach_m)
    if sel_l != l:
        # past the reach the lateral gradient is the asked place's: asking further makes the
        # aircraft fly harder
        lx, ly, _, _ = _shift_gradient(p, sel, tx * a + nx * l, ty * a + ny * l, u, geo, radius,
                                       d0, floor_m, k_rep, zeta, n, reach_m)
    else:
        lx, ly = wx, wy
    return (w * best, w * (wx * tx + wy * ty), w * (lx * nx + ly * ny), w * wh, rho)


@kernel()
def _shift_gradient(p, s, sx, sy, su, geo, radius, d0, floor_m, k_rep, zeta, n, reach_m):
    """The gradient (world frame x, y, up) of E_rep G of sample ``s`` of pair ``p`` shifted by
    (sx, sy, su) (m), and its rho (m)."""
    (rho, drx, dry, drh, e_s, de_s, gx, gy, gh, rho_g, ratio_s,
     bg_s) = _sample(p, s, sx, sy, su, geo, radius, d0, floor_m, k_rep, zeta, n, reach_m)
    # d G / d p = n ratio^(n-1) / reach * (p - goal) / rho_g, inside the reach
    dg = n * ratio_s ** (n - 1.0) / reach_m / max(rho_g, 1e-9) if ratio_s < 1.0 else 0.0
    return (de_s * bg_s * drx + e_s * dg * gx, de_s * bg_s * dry + e_s * dg * gy,
            de_s * bg_s * drh + e_s * dg * gh, rho)


def _examples(rows: int = 2):
    """One set of arguments of the types :mod:`gcs.apf_field` passes (one pair, three samples)."""
    geo = np.zeros((10, 1, 3))
    geo[0] = 500.0
    geo[3] = -np.inf
    geo[4] = 4000.0
    geo[5:8] = -1e5
    geo[8] = -np.inf
    geo[9] = np.inf
    const = np.array([[200.0], [800.0], [40.0], [1.0]])
    axes = np.array([[1.0], [0.0], [0.0], [1.0]])
    return (np.zeros((rows, 3)), 1, np.zeros(1, dtype=np.intp), axes, geo,
            np.ones((1, 3), dtype=np.bool_), const, np.array([100.0, 400.0, 200.0]), 0.8, 1.2,
            0.4, 1.6, 3e4)


@kernel(_examples)
def field_energy(d, n_ac, pair_i, axes, geo, valid, const, lengths, k_att, k_rep, zeta, n,
                 reach_m):
    """E of (1) and dE/dd (rows, 3) at the shifts ``d`` (rows, 3; rows = starts x ``n_ac``)."""
    rows = d.shape[0]
    n_pairs = pair_i.shape[0]
    acc_e = np.zeros(rows)
    acc_g = np.zeros((rows, 3))
    for start in range(rows // n_ac):
        for p in range(n_pairs):
            row = start * n_ac + pair_i[p]
            e, ga, gl, gu, _ = pair_term(p, d[row, 0], d[row, 1], d[row, 2], axes, geo, valid,
                                         const, k_rep, zeta, n, reach_m)
            acc_e[row] += e
            acc_g[row, 0] += ga
            acc_g[row, 1] += gl
            acc_g[row, 2] += gu
    energy = np.empty(rows)
    grad = np.empty((rows, 3))
    for row in range(rows):
        q0, q1, q2 = d[row, 0] / lengths[0], d[row, 1] / lengths[1], d[row, 2] / lengths[2]
        energy[row] = 0.5 * k_att * (q0 * q0 + q1 * q1 + q2 * q2)
        for c in range(3):
            grad[row, c] = k_att * d[row, c] / (lengths[c] * lengths[c])
        if n_pairs:
            energy[row] = energy[row] + acc_e[row]
            for c in range(3):
                grad[row, c] += acc_g[row, c]
    return energy, grad


@kernel(lambda: (np.zeros((1, 3)), np.zeros(1, dtype=np.intp)) + _examples()[3:7]
        + _examples()[9:])
def pair_terms(d, pair_i, axes, geo, valid, const, k_rep, zeta, n, reach_m):
    """Per pair: its term at its aircraft's shift ``d`` (N, 3) and rho (m) at the worst sample."""
    n_pairs = pair_i.shape[0]
    energy = np.empty(n_pairs)
    rho = np.empty(n_pairs)
    for p in range(n_pairs):
        a = pair_i[p]
        energy[p], _, _, _, rho[p] = pair_term(p, d[a, 0], d[a, 1], d[a, 2], axes, geo, valid,
                                               const, k_rep, zeta, n, reach_m)
    return energy, rho


@kernel(lambda: _examples(8) + (np.full((8, 3), -100.0), np.full((8, 3), 100.0), 100.0, 25,
                                1.0))
def descend(d, n_ac, pair_i, axes, geo, valid, const, lengths, k_att, k_rep, zeta, n, reach_m,
            box_lo, box_hi, max_step, iterations, tolerance_m):
    """Projected, preconditioned gradient descent with per-row backtracking from the shifts
    ``d`` (rows, 3; m) in the box ``box_lo .. box_hi`` (rows, 3; m): step ``L^2 / K_att`` times
    the gradient, no step longer than ``max_step`` (m), until no row moves by ``tolerance_m``
    (m) or after ``iterations``. Returns the shifts and their energies."""
    rows = d.shape[0]
    d = d.copy()
    precond = np.empty(3)
    for c in range(3):
        precond[c] = lengths[c] * lengths[c] / max(k_att, 1e-9)
    step = np.ones(rows)
    e, g = field_energy(d, n_ac, pair_i, axes, geo, valid, const, lengths, k_att, k_rep, zeta,
                        n, reach_m)
    trial = np.empty((rows, 3))
    for _ in range(iterations):
        moved_max = 0.0
        for row in range(rows):
            s0 = step[row] * precond[0] * g[row, 0]
            s1 = step[row] * precond[1] * g[row, 1]
            s2 = step[row] * precond[2] * g[row, 2]
            norm = math.sqrt(s0 * s0 + s1 * s1 + s2 * s2)
            f = min(1.0, max_step / max(norm, 1e-12))
            delta = (s0 * f, s1 * f, s2 * f)
            for c in range(3):
                x = d[row, c] - delta[c]
                trial[row, c] = min(max(x, box_lo[row, c]), box_hi[row, c])
                moved_max = max(moved_max, abs(trial[row, c] - d[row, c]))
        if moved_max < tolerance_m:
            break  # every row has converged (or is pinned to the box)
        e_t, g_t = field_energy(trial, n_ac, pair_i, axes, geo, valid, const, lengths, k_att,
                                k_rep, zeta, n, reach_m)
        for row in range(rows):
            if e_t[row] < e[row]:
                d[row] = trial[row]
                e[row] = e_t[row]
                g[row] = g_t[row]
                step[row] = min(step[row] * 2.0, 1.0)
            else:
                step[row] = step[row] * 0.25
    return d, e


def _sample_examples():
    one = np.zeros(1)
    return (np.zeros(1, dtype=np.intp), np.zeros(1, dtype=np.intp),
            np.linspace(-10.0, 30.0, 3).reshape(1, 3), one, one, np.zeros((1, 3)),
            np.ones((1, 3)), np.zeros((1, 2)), np.ones((1, 2)), one, one, one, np.zeros(3),
            np.array([[0.0, 0.0, 200.0]]), np.ones(1, dtype=np.bool_), 4000.0, 2.0)


@kernel(lambda: (0.0, 10.0, 0.0, 200.0, 4000.0, 2.0))
def motion_edges(t_s, offset_m, rate_m_s, speed_m_s, radius_m, delay_s):
    """The lateral shift's bounds (lo, hi; m right of the path) at ``t_s`` (s) ahead of an
    aircraft ``offset_m`` right of its path now and crossing it at ``rate_m_s`` (m/s, right +)
    at ``speed_m_s``: where it can be then, :func:`mission.flightmech.reach_interval_m` about
    ``offset_m`` (turning either way at ``radius_m``, the bank limit, after the roll-in
    ``delay_s``); unbounded (-inf, inf) before now and for an aircraft whose speed is not given
    (0)."""
    if t_s < 0.0 or not speed_m_s > 0.0:
        return -np.inf, np.inf
    lo, hi = reach_interval_m(t_s, rate_m_s, speed_m_s, radius_m, delay_s)
    return offset_m + lo, offset_m + hi


@kernel(_sample_examples)
def pair_samples(pair_i, pair_j, times, t_lo, t_hi, path_pos, path_vel, rel0, vrel, vh, bottom,
                 top, goal, motion, moving, turn_radius, roll_in):
    """The pairs' unshifted samples at their times ``times`` (P, S; s): ``geo`` (10, P, S)
    (module doc) and ``valid`` (P, S), the samples within the pair's window ``t_lo .. t_hi``
    (s). ``path_pos``, ``path_vel`` (N, 3): the aircraft's paths (m, m/s); ``rel0``, ``vrel``
    (P, 2): aircraft minus threat, position and velocity (m, m/s); ``vh``, ``bottom``, ``top``
    (M,): the threats' climb rate and extent (m/s, m); ``goal`` (m). ``motion`` (N, 3): each
    aircraft's offset right of its path (m), its rate across it (m/s) and its speed (m/s);
    ``moving`` (N,) bool: the aircraft whose motion bounds their shift (:func:`motion_edges`
    at ``turn_radius``, m, after ``roll_in``, s)."""
    n_pairs = pair_i.shape[0]
    n_s = times.shape[1]
    geo = np.empty((10, n_pairs, n_s))
    valid = np.empty((n_pairs, n_s), dtype=np.bool_)
    for p in range(n_pairs):
        i, j = pair_i[p], pair_j[p]
        for s in range(n_s):
            t = times[p, s]
            vh_t = vh[j] * t
            h = path_pos[i, 2] + path_vel[i, 2] * t
            geo[0, p, s] = rel0[p, 0] + vrel[p, 0] * t
            geo[1, p, s] = rel0[p, 1] + vrel[p, 1] * t
            geo[2, p, s] = h
            geo[3, p, s] = bottom[j] + vh_t
            geo[4, p, s] = top[j] + vh_t
            geo[5, p, s] = path_pos[i, 0] + path_vel[i, 0] * t - goal[0]
            geo[6, p, s] = path_pos[i, 1] + path_vel[i, 1] * t - goal[1]
            geo[7, p, s] = h - goal[2]
            geo[8, p, s], geo[9, p, s] = -np.inf, np.inf
            if moving[i]:
                geo[8, p, s], geo[9, p, s] = motion_edges(t, motion[i, 0], motion[i, 1],
                                                          motion[i, 2], turn_radius, roll_in)
            # never the path already flown: a shift held for it would keep the formation
            # apart after the threat has passed (docs/avoidance.md, "Re-forming")
            valid[p, s] = (t >= max(t_lo[p], 0.0) - 1e-9) and (t <= t_hi[p] + 1e-9)
    return geo, valid


@kernel(lambda: (np.linspace(-10.0, 30.0, 3), np.zeros(1), np.full(1, 500.0), np.ones((1, 2)),
                 5))
def sample_times(t_grid, t_star, reach_m, vrel, encounter):
    """Each pair's sample times (P, S + ``encounter`` + 1; s): the window's grid ``t_grid``
    (S,), ``encounter`` times over the encounter -- the interval about the closest approach
    ``t_star`` (P,) in which a shift of the path by up to ``reach_m`` (P,; m, the threat's
    extent plus the shift's) can put the closest approach at the relative speed ``|vrel|``
    ((P, 2); m/s) -- and ``t_star`` itself. A grid alone is too coarse for a fast encounter: at
    600 m/s of closing speed its 2-s spacing is 1.2 km of relative path, and a shift that
    moves the closest approach between two samples would seem to clear a threat it meets."""
    n_pairs = t_star.shape[0]
    n_g = t_grid.shape[0]
    times = np.empty((n_pairs, n_g + encounter + 1))
    for p in range(n_pairs):
        for s in range(n_g):
            times[p, s] = t_grid[s]
        v = math.hypot(vrel[p, 0], vrel[p, 1])
        half = reach_m[p] / v if v > 0.0 else 0.0
        half = min(half, t_grid[n_g - 1] - t_grid[0])
        for s in range(encounter):
            f = -1.0 + 2.0 * s / (encounter - 1) if encounter > 1 else 0.0
            times[p, n_g + s] = t_star[p] + f * half
        times[p, n_g + encounter] = t_star[p]
    return times


@kernel(lambda: (np.zeros(2, dtype=np.int8), np.array([0.0, 300.0]), np.zeros(2), np.ones(2),
                 np.ones(2)))
def threat_clusters(kind, ox, oy, radius, d0):
    """A cluster label per threat (M,): static obstacles whose influence discs (``radius +
    d0``, m, about the axis ``ox, oy``) overlap belong to one cluster (transitively); every
    other threat is its own."""
    m = kind.shape[0]
    label = np.arange(m)
    for a in range(m):
        if kind[a] != KIND_STATIC:
            continue
        for b in range(a + 1, m):
            if kind[b] != KIND_STATIC:
                continue
            if math.hypot(ox[a] - ox[b], oy[a] - oy[b]) < radius[a] + d0[a] + radius[b] + d0[b]:
                la, lb = label[a], label[b]
                lo, hi = min(la, lb), max(la, lb)
                for k in range(m):
                    if label[k] == hi:
                        label[k] = lo
    return label


@kernel(lambda: (150.0, 200.0, 4000.0, 2.0, 38.0, 25.0))
def pair_window(lack_m, speed, turn_radius, margin, horizon, full):
    """An obstacle pair's weight window ``(horizon_s, full_s)``: the S-turn at ``speed`` (m/s)
    and ``turn_radius`` (m) that moves the path by ``lack_m`` (m) takes ``t_m`` s; full weight
    from ``margin * t_m`` s to go, ramped in from ``(margin + 1) t_m``, never earlier than the
    formation's window ``(horizon, full)`` (s). A path that lacks nothing gets ``(0, 0)`` (the
    pair does not act); an aircraft whose speed is not given keeps the formation's window."""
    if not (math.isfinite(speed) and math.isfinite(turn_radius)):
        return horizon, full
    if lack_m <= 0.0:
        return 0.0, 0.0
    t_m = s_turn_time_s(lack_m, speed, turn_radius)
    return min((margin + 1.0) * t_m, horizon), min(margin * t_m, full)


@kernel(lambda: (np.zeros(2, dtype=np.intp), np.zeros(2, dtype=np.intp), np.arange(2),
                 np.array([-100.0, 250.0]), np.full(2, 400.0), np.ones(2, dtype=np.bool_),
                 np.zeros(1)))
def path_lacks(pair_i, pair_j, cluster, side_m, width_m, obstacle, slack):
    """What each pair's path lacks (m) of clearing the cluster of its threat: the threats of one
    cluster (:func:`threat_clusters`) that the aircraft meets span the lateral interval of
    ``side_m +- width_m`` (the axis's signed offset right of the path at the closest approach,
    and radius + d0; m); a path inside it lacks the sideways distance to its nearer edge
    (0 outside), plus ``slack[i]`` (the aircraft's planned lateral shift, m). Pairs that are not
    an ``obstacle`` get 0."""
    n = pair_i.shape[0]
    out = np.zeros(n)
    for p in range(n):
        if not obstacle[p]:
            continue
        lo, hi = side_m[p] - width_m[p], side_m[p] + width_m[p]
        for q in range(n):
            if q != p and obstacle[q] and pair_i[q] == pair_i[p] and \
                    cluster[pair_j[q]] == cluster[pair_j[p]]:
                lo = min(lo, side_m[q] - width_m[q])
                hi = max(hi, side_m[q] + width_m[q])
        lack = min(-lo, hi) if lo < 0.0 < hi else 0.0
        out[p] = lack + slack[pair_i[p]]
    return out


def _geometry_examples():
    m = np.zeros(2)
    return (np.zeros(1, dtype=np.intp), np.zeros(1, dtype=np.intp), np.zeros((1, 3)),
            np.ones((1, 3)), np.zeros(2, dtype=np.int8), m, m, m, m, m, m, m, m, np.ones(2),
            np.ones(2), np.linspace(-10.0, 30.0, 3), 5, -10.0, 30.0, 10.0, 30.0, 20.0, 10.0,
            np.zeros(3), np.zeros(1), 200.0, 4000.0, 2.0, np.array([[0.0, 0.0, 200.0]]), 2.0)


@kernel(_geometry_examples)
def pair_geometry(pair_i, pair_j, path_pos, path_vel, kind, ox, oy, ovx, ovy, ovh, bottom, top,
                  radius, d0, ext, t_grid, encounter, t_lo, t_hi, t_manoeuvre, horizon, full,
                  hold, goal, slack, speed, turn_radius, margin, motion, roll_in):
    """The pairs (aircraft ``pair_i``, threat ``pair_j``) that can act: weighted by the time to
    go to the closest approach of the unshifted paths (another aircraft at full weight over
    its next ``t_manoeuvre`` s only) and passing within ``ext`` (M,; m) of the threat's axis.

    ``path_pos``, ``path_vel`` (N, 3): the aircraft's paths (m, m/s); threats (M,): ``kind``,
    axis ``ox, oy`` (m), velocity ``ovx, ovy, ovh`` (m/s), ``bottom, top, radius, d0`` (m);
    the window ``t_lo .. t_hi`` (s) sampled at ``t_grid`` (s) and over the encounter
    (:func:`sample_times`, ``encounter`` samples within ``ext`` of the axis), the weight's
    ``horizon, full, hold`` (s; :func:`gcs.apf_kernel.time_weight_point`), ``goal`` (3,; m).

    An obstacle pair's weight ramps in over its own window (:func:`pair_window`): the S-turn
    that clears what the path lacks of the threat's cluster (:func:`path_lacks`; ``slack``
    (N,; m), each aircraft's lateral shift already planned, counted as lacking), at ``speed``
    (m/s) and ``turn_radius`` (m), full weight ``margin`` times that S-turn's time to go
    (docs/avoidance.md, "When a threat starts to act").

    ``motion`` (N, 3): each aircraft's offset right of its path (m), rate across it (m/s) and
    speed (m/s); an aircraft with an obstacle pair that acts has its samples' lateral shift
    bounded by where that motion lets it be (:func:`motion_edges`, rolling into a turn in
    ``roll_in`` s; docs/avoidance.md, "A shift can only change by what is still flyable").

    Returns the kept pairs' ``i, j``, :func:`pair_samples`' ``geo`` and ``valid``, and their
    radius, d0, weight and time to go (s)."""
    n_pairs = pair_i.shape[0]
    t_star = np.empty(n_pairs)
    w = np.empty(n_pairs)
    lo = np.empty(n_pairs)
    hi = np.empty(n_pairs)
    rel = np.empty((n_pairs, 4))
    miss = np.empty(n_pairs)
    side = np.empty(n_pairs)
    width = np.empty(n_pairs)
    obstacle = np.empty(n_pairs, dtype=np.bool_)
    near = np.zeros(n_pairs, dtype=np.bool_)
    for p in range(n_pairs):
        i, j = pair_i[p], pair_j[p]
        rel[p, 0] = path_pos[i, 0] - ox[j]
        rel[p, 1] = path_pos[i, 1] - oy[j]
        rel[p, 2] = path_vel[i, 0] - ovx[j]
        rel[p, 3] = path_vel[i, 1] - ovy[j]
        ac = kind[j] == KIND_AIRCRAFT
        obstacle[p] = not ac
        lo[p] = 0.0 if ac else t_lo
        hi[p] = t_manoeuvre if ac else t_hi
        t_star[p], bx, by, _ = closest_point(rel[p, 0], rel[p, 1], rel[p, 2], rel[p, 3], lo[p],
                                             hi[p])
        miss[p] = math.hypot(bx, by)
        # the axis's offset right of the relative path: -(aircraft - axis) . its right normal
        vx, vy = rel[p, 2], rel[p, 3]
        vn = math.hypot(vx, vy)
        side[p] = (bx * vy - by * vx) / vn if vn > 0.0 else miss[p]
        width[p] = radius[j] + d0[j]
    lack = path_lacks(pair_i, pair_j, threat_clusters(kind, ox, oy, radius, d0), side, width,
                      obstacle, slack)
    for p in range(n_pairs):
        if obstacle[p]:
            h_p, f_p = pair_window(lack[p], speed, turn_radius, margin, horizon, full)
            w[p] = time_weight_point(t_star[p], h_p, f_p, hold) if h_p > 0 else 0.0
        else:
            w[p] = 1.0
        near[p] = w[p] > 0 and miss[p] < ext[pair_j[p]]
    k = np.flatnonzero(near)
    i_k, j_k = pair_i[k], pair_j[k]
    moving = np.zeros(path_pos.shape[0], dtype=np.bool_)
    for p in k:
        if obstacle[p]:
            moving[pair_i[p]] = True
    times = sample_times(t_grid, t_star[k], ext[j_k], rel[k, 2:], encounter)
    geo, valid = pair_samples(i_k, j_k, times, lo[k], hi[k], path_pos, path_vel,
                              rel[k, :2], rel[k, 2:], ovh, bottom, top, goal, motion, moving,
                              turn_radius, roll_in)
    return i_k, j_k, geo, valid, radius[j_k], d0[j_k], w[k], t_star[k]


@kernel(lambda: (2, np.zeros(1, dtype=np.intp), np.zeros(1, dtype=np.intp),
                 np.zeros(2, dtype=np.int8), np.zeros(1), np.ones(1), np.ones(1), np.ones(1),
                 np.zeros(1), 200.0, 900.0, 400.0))
def start_bounds(n_ac, pair_i, pair_j, kind, t_star, radius, d0, top0, h0, speed, lat_max,
                 up_max):
    """Per aircraft: the time to go (s) to its next obstacle encounter (inf: none; an obstacle
    counts until passed by its extent plus d0 at ``speed`` m/s), and the lateral and climb
    starts (m): the largest ``radius + d0`` in range (at most ``lat_max``), and d0 above the
    highest top in range (``top0``, ``h0``: the threat's top and the aircraft's altitude at the
    first sample, m; 0 when none is finite or it exceeds ``up_max``)."""
    t_go = np.full(n_ac, np.inf)
    lat = np.zeros(n_ac)
    up = np.full(n_ac, np.nan)
    for p in range(pair_i.shape[0]):
        i = pair_i[p]
        passed = t_star[p] < -(radius[p] + d0[p]) / speed
        if kind[pair_j[p]] != KIND_AIRCRAFT and not passed:
            t_go[i] = min(t_go[i], max(t_star[p], 0.0))
        lat[i] = max(lat[i], radius[p] + d0[p])
        top_gap = top0[p] - h0[p] + d0[p]
        if not math.isfinite(top_gap):
            top_gap = np.inf
        v = max(top_gap, d0[p])
        up[i] = v if math.isnan(up[i]) else max(up[i], v)
    for i in range(n_ac):
        if not (math.isfinite(up[i]) and up[i] <= up_max):
            up[i] = 0.0
        lat[i] = min(lat[i], lat_max)
    return t_go, lat, up


@kernel(lambda: (np.zeros((4, 2, 3)), np.zeros((4, 2)), np.ones(2), 0.05))
def tie_break(d, e, side_n, tie):
    """Index of the start (of ``d`` (K, N, 3), energies ``e`` (K, N)) whose minimum is kept, per
    aircraft: among those within ``tie`` (fraction) of the lowest energy the previous shift
    (start 0) first, then one on the preferred side ``side_n`` (N,; +1 right, -1 left), then
    the lower energy, then the earlier start."""
    k, n_ac = e.shape
    best = np.zeros(n_ac, dtype=np.intp)
    for a in range(n_ac):
        e_min = e[0, a]
        for s in range(1, k):
            e_min = min(e_min, e[s, a])
        best_rank, best_e = np.inf, np.inf
        for s in range(k):
            tied = e[s, a] <= e_min * (1.0 + tie) + 1e-12
            rank = (0.0 if tied else 2.0) + (0.0 if np.sign(d[s, a, 1]) == side_n[a] else 1.0)
            if s == 0 and tied:
                rank = -1.0
            if rank < best_rank or (rank == best_rank and e[s, a] < best_e):
                best[a], best_rank, best_e = s, rank, e[s, a]
    return best


@kernel(lambda: (np.zeros(1, dtype=np.intp), np.ones((1, 2)), np.ones((1, 2)), np.ones(1),
                 np.ones(1), np.ones(1), 0.05))
def pack(pair_i, t_hat, n_hat, radius, d0, w, floor):
    """The pairs' ``axes`` and ``const`` (module doc) from the aircraft's track axes ``t_hat``,
    ``n_hat`` (N, 2), the pairs' radius, d0 (m) and weight, and the floor (fraction of d0)."""
    n_pairs = pair_i.shape[0]
    axes = np.empty((4, n_pairs))
    const = np.empty((4, n_pairs))
    for p in range(n_pairs):
        i = pair_i[p]
        axes[0, p], axes[1, p] = t_hat[i, 0], t_hat[i, 1]
        axes[2, p], axes[3, p] = n_hat[i, 0], n_hat[i, 1]
        const[0, p], const[1, p], const[2, p], const[3, p] = radius[p], d0[p], floor * d0[p], w[p]
    return axes, const


@kernel(lambda: (np.zeros((2, 3)), np.ones((2, 3)), np.ones(3), True, np.ones(2), np.ones(2),
                 np.ones(2), np.full(2, -np.inf), np.full(2, np.inf)))
def start_shifts(warm, slack, hi, has_warm, side_n, lat, up, lane_lo, lane_hi):
    """The descent's starts (4 N, 3) and their box (two (4 N, 3); m), start by start: the
    previous shift ``warm`` (N, 3), ``lat`` (N,) to the preferred side ``side_n`` and to the
    other, a climb by ``up`` (N,); the box within ``hi`` (3,) and, with ``has_warm``, within
    ``slack`` (N, 3) of ``warm``, its lateral side within the lane ``lane_lo .. lane_hi`` (N,;
    m) as far as the lane overlaps it; every start inside it."""
    n_ac = warm.shape[0]
    box_lo = np.empty((4 * n_ac, 3))
    box_hi = np.empty((4 * n_ac, 3))
    d = np.zeros((4 * n_ac, 3))
    for a in range(n_ac):
        for c in range(3):
            lo = max(-hi[c], warm[a, c] - slack[a, c] if has_warm else -np.inf)
            top = min(hi[c], warm[a, c] + slack[a, c] if has_warm else np.inf)
            if c == 1:
                # the lane where it overlaps what is flyable (what is flyable wins)
                lo, top = min(max(lo, lane_lo[a]), top), max(min(top, lane_hi[a]), lo)
            for s in range(4):
                box_lo[s * n_ac + a, c] = lo
                box_hi[s * n_ac + a, c] = top
        d[a] = warm[a]
        d[n_ac + a, 1] = side_n[a] * lat[a]
        d[2 * n_ac + a, 1] = -side_n[a] * lat[a]
        d[3 * n_ac + a, 2] = up[a]
    for row in range(4 * n_ac):
        for c in range(3):
            d[row, c] = min(max(d[row, c], box_lo[row, c]), box_hi[row, c])
    return d, box_lo, box_hi
