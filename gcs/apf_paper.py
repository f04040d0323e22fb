"""Paper mode of the APF (``mode: paper``): Eq. 23 literally, at the aircraft's *current*
position (docs/avoidance.md)::

    E_rep = 0.5 K_rep (1/rho - 1/d0)^2 rho_g^n exp(-zeta rho / L)   rho < d0, else 0
    E_att = 0.5 K_att rho_g^2,        F = -grad(E_att + sum E_rep)

with rho the distance to the threat surface (:mod:`gcs.obstacles`, 3-D), rho_g the 3-D distance
to the goal and the exact analytic gradient with respect to the aircraft position (x, y, h).
``L`` is ``exponent_distance``: ``metres`` (L = 1 m, the paper's literal text: e^-40 at 100 m,
docs/avoidance.md) or ``d0`` (L = d0, default). rho is floored at ``min_rho_m``; below the floor
the force is held at its value at the floor (no longer a gradient: the aircraft is inside).
The force is a direction of travel: its deflection ``dchi`` from the pure attraction direction
is the command, mapped to a lateral displacement ``L_c tan(dchi)`` (``limits``). This mode is
kept to show that a 200 m influence radius at 200 m/s leaves about a second
(docs/avoidance.md, "Gains from the aircraft"). Its knobs are the top-level
``exponent_distance`` and ``min_rho_m`` of ``config/apf.yaml`` with the shared ``gains``,
``aircraft`` and ``limits``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .apf_kernel import AvoidanceCommand, as3, eq23, not_self
from .avoider import AvoidanceBias, StationScene
from .obstacles import (ObstacleSet, aircraft_obstacles, angle_from, pairs_within,
                        surface_distance)
from .snapshot import FormationSnapshot

if TYPE_CHECKING:
    from .apf import ApfConfig


@dataclass(frozen=True, eq=False)
class PaperField:
    """Eq. 23 at N points: total potential ``energy`` (N,), force -grad (N, 3), repulsive part."""

    energy: np.ndarray
    force: np.ndarray
    force_rep: np.ndarray
    force_att: np.ndarray


def _exp_length(cfg: ApfConfig, d0: np.ndarray) -> np.ndarray:
    return d0 if cfg.exponent_distance == "d0" else np.ones_like(d0)


def paper_field(cfg: ApfConfig, pos_m, goal_m, obstacles: ObstacleSet) -> PaperField:
    """Eq. 23 potential and its exact gradient at N points (x, y, h; m), vectorised over pairs.

    ``goal_m`` is (3,) or (N, 3). Aircraft entries of ``obstacles`` whose ``ident`` equals the
    point's index are skipped (an aircraft does not repel itself).
    """
    p = as3(pos_m)
    n_pts = p.shape[0]
    g = as3(goal_m, n_pts)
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
        keep = not_self(obs.kind[j], obs.ident[j], i)
        i, j = i[keep], j[keep]
        rho, (gx, gy, gh) = surface_distance(p[i, 0], p[i, 1], p[i, 2], obs.x_m[j], obs.y_m[j],
                                             obs.radius_m[j], obs.bottom_m[j], obs.top_m[j],
                                             with_grad=True)
        d0 = d0_all[j]
        act = rho < d0
        i, rho, d0, gx, gy, gh = i[act], rho[act], d0[act], gx[act], gy[act], gh[act]
        rr = np.maximum(rho, cfg.min_rho_m)
        rg = rho_g[i]
        e, de_drho, de_dg = eq23(rr, d0, gn.k_rep, gn.zeta, _exp_length(cfg, d0), rg ** gn.n)
        rg_safe = np.maximum(rg, 1e-12)
        de_drg = np.where(rg > 1e-12, de_dg * gn.n * rg ** (gn.n - 1.0), 0.0)
        grad = (de_drho[:, None] * np.stack([gx, gy, gh], axis=1)
                + (de_drg / rg_safe)[:, None] * dg[i])
        e_rep = np.bincount(i, weights=e, minlength=n_pts)
        f_rep = -np.stack([np.bincount(i, weights=grad[:, k], minlength=n_pts)
                           for k in range(3)], axis=1)
    return PaperField(e_att + e_rep, f_att + f_rep, f_rep, f_att)


def paper_commands(cfg: ApfConfig, pos_m, vel_m_s, obstacles: ObstacleSet, goal_m, *,
                   ref_course_rad=None, aircraft_radius_m=None) -> AvoidanceCommand:
    """Paper mode as guidance for N aircraft at ``pos_m`` (N, 3; m) with ``vel_m_s`` (m/s):
    the other aircraft (at their current positions) join ``obstacles``; the deflection of F
    from the attraction direction becomes a lateral displacement.

    dchi = angle(F_att -> F_att + F_rep) clipped to ``max_course_bias_rad``;
    ``lateral_m = course_lookahead_m * tan(dchi)`` (a line-following guidance with that look-ahead
    length turns it back into a course bias of dchi). No along-track or speed command; no side
    rule (Eq. 23 has none). ``goal_m``: (3,) or (N, 3), m; ``ref_course_rad``: the direction
    taken where the attraction vanishes (at the goal).
    """
    p = as3(pos_m)
    n_pts = p.shape[0]
    ac = aircraft_obstacles(p, as3(vel_m_s, n_pts), cfg.aircraft.min_separation_m,
                            ident=np.arange(n_pts), radius_m=aircraft_radius_m)
    fld = paper_field(cfg, p, goal_m, ObstacleSet.concat(obstacles, ac))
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


class PaperAvoider:
    """The paper mode as the station's :class:`gcs.avoider.Avoider`: Eq. 23 at every
    aircraft's current position of ``scene``, towards the route's last point."""

    def __init__(self, cfg: ApfConfig, scene: StationScene):
        self.cfg, self.scene = cfg, scene

    def update(self, snap: FormationSnapshot) -> AvoidanceBias:
        sc = self.scene.scene(snap)
        if sc.goal_m is None:
            raise ValueError("paper mode needs a goal: the mission has no route")
        cmd = paper_commands(self.cfg, sc.pos_m, sc.vel_m_s, sc.obstacles, sc.goal_m,
                             ref_course_rad=sc.course_rad,
                             aircraft_radius_m=sc.aircraft_radius_m)
        return self.scene.bias(snap, sc, cmd)
