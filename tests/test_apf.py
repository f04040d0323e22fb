"""APF tests: Eq. 23 and its exact gradient (paper mode), docs/model.md facts (a) and (b), look-ahead
avoidance in a point-mass kinematic simulation, inter-aircraft repulsion, pair-search scaling."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from gcs.apf import ApfConfig, leader_course, load_apf_config, slot_reference
from gcs.apf_lookahead import lookahead_commands
from gcs.apf_paper import paper_commands, paper_field
from gcs.obstacles import (ObstacleSet, aircraft_obstacles, min_surface_distance,
                           moving_from_specs, moving_obstacles, static_from_specs,
                           static_obstacles, surface_distance)
from mission.scenario import load_scenario
from tools.bench.apf import benchmark_apf

G_M_S2 = 9.80665
SPEED_M_S = 200.0
TURN_RATE_MAX_RAD_S = G_M_S2 * math.tan(math.radians(45.0)) / SPEED_M_S   # 45 deg bank
ALT_M = 3000.0


@pytest.fixture(scope="module")
def cfg() -> ApfConfig:
    return load_apf_config()


@pytest.fixture(scope="module")
def scenario():
    return load_scenario("config/missions/paper_wedge.yaml")


def _with(cfg: ApfConfig, **kw) -> ApfConfig:
    return dataclasses.replace(cfg, **kw)


# --------------------------------------------------------------------------- geometry

def test_surface_distance_beside_above_and_point():
    # beside: horizontal distance to the axis minus the threat radius
    assert surface_distance(0.0, 500.0, 3000.0, 0.0, 0.0, 200.0, -np.inf, 4000.0) == pytest.approx(300.0)
    assert surface_distance(0.0, 50.0, 3000.0, 0.0, 0.0, 200.0, -np.inf, 4000.0) == pytest.approx(-150.0)
    # above the top, over the disc: straight down; outside the rim: to the rim edge
    assert surface_distance(0.0, 50.0, 4100.0, 0.0, 0.0, 200.0, -np.inf, 4000.0) == pytest.approx(100.0)
    assert surface_distance(0.0, 230.0, 4040.0, 0.0, 0.0, 200.0, -np.inf, 4000.0) == pytest.approx(50.0)
    # another aircraft (point): plain 3-D distance
    assert surface_distance(30.0, 40.0, 3120.0, 0.0, 0.0, 0.0, 3000.0, 3000.0) == pytest.approx(130.0)


# --------------------------------------------------------------------------- paper mode, Eq. 23

def _random_field_points(rng, obs: ObstacleSet, d0, n_per):
    """Points within d0 of each obstacle's surface, away from the rim edge, the floor and d0."""
    pts = []
    for k in range(len(obs)):
        got = 0
        while got < n_per:
            ang = rng.uniform(0, 2 * np.pi)
            if obs.kind[k] == 2:                      # aircraft: a point, any direction in 3-D
                r = rng.uniform(10.0, d0[k] - 5.0)
                el = rng.uniform(-1.2, 1.2)
                p = [obs.x_m[k] + r * np.cos(el) * np.cos(ang), obs.y_m[k] + r * np.cos(el) * np.sin(ang),
                     obs.top_m[k] + r * np.sin(el)]
            elif rng.uniform() < 0.6:                 # beside the cylinder
                r = obs.radius_m[k] + rng.uniform(10.0, d0[k] - 5.0)
                p = [obs.x_m[k] + r * np.cos(ang), obs.y_m[k] + r * np.sin(ang), obs.top_m[k] - rng.uniform(20, 2000)]
            else:                                     # above the top, over the disc or off the rim
                r = rng.choice([rng.uniform(0.0, obs.radius_m[k] - 10.0),
                                obs.radius_m[k] + rng.uniform(10.0, 0.5 * d0[k])])
                p = [obs.x_m[k] + r * np.cos(ang), obs.y_m[k] + r * np.sin(ang),
                     obs.top_m[k] + rng.uniform(10.0, 0.6 * d0[k])]
            p = np.array(p)
            rho_all = min_surface_distance(p[None], obs)[0]
            near = rho_all < d0 + 5.0
            if np.all((rho_all > 8.0) & (np.abs(rho_all - d0) > 2.0)) and near.sum() == 1:
                pts.append(p)
                got += 1
    return np.array(pts)


def _test_obstacles():
    return ObstacleSet.concat(
        static_obstacles([35000.0, 38000.0], [250.0, -1000.0], 200.0, [4000.0, 4500.0], 30.0),
        moving_obstacles(60000.0, -2000.0, 0.0, 50.0, 150.0, 5000.0),
        aircraft_obstacles([[20000.0, 5000.0, 3000.0]], [[200.0, 0.0, 0.0]], ident=[99]))


@pytest.mark.parametrize("exponent", ["d0", "metres"])
@pytest.mark.parametrize("k_att", [0.0, 0.8])
def test_paper_gradient_matches_central_differences(cfg, exponent, k_att):
    """F = -grad E, exact and analytic, against central finite differences at random points."""
    c = _with(cfg, exponent_distance=exponent, gains=dataclasses.replace(cfg.gains, k_att=k_att))
    obs = _test_obstacles()
    d0 = c.d0_by_kind()[obs.kind]
    rng = np.random.default_rng(1)
    pts = _random_field_points(rng, obs, d0, 60)
    goal = np.array([70000.0, 0.0, 3000.0])
    fld = paper_field(c, pts, goal, obs)
    assert np.all(np.linalg.norm(fld.force_rep, axis=1) > 0)
    step = 1e-3
    fd = np.zeros_like(pts)
    for k in range(3):
        e = np.zeros(3)
        e[k] = step
        fd[:, k] = (paper_field(c, pts + e, goal, obs).energy
                    - paper_field(c, pts - e, goal, obs).energy) / (2 * step)
    grad = -fld.force
    scale = np.linalg.norm(grad, axis=1, keepdims=True)
    assert_allclose(fd, grad, rtol=1e-5, atol=1e-7 * float(scale.min()))
    # the repulsive part points away from the obstacle (F1) and the attraction to the goal (F2)
    if k_att:
        assert np.all(np.einsum("ij,ij->i", fld.force_att, goal - pts) > 0)


def test_paper_field_is_zero_beyond_d0(cfg):
    obs = static_obstacles(38000.0, -1000.0, 200.0, 4500.0)
    ang = np.linspace(0, 2 * np.pi, 50)
    for rho in (200.01, 201.0, 500.0, 5000.0):
        r = 200.0 + rho
        pts = np.column_stack([38000 + r * np.cos(ang), -1000 + r * np.sin(ang), np.full(50, 3000.0)])
        fld = paper_field(cfg, pts, [70000.0, 0.0, 3000.0], obs)
        assert np.all(fld.force_rep == 0.0)
        assert_allclose(fld.energy, 0.5 * cfg.gains.k_att * np.linalg.norm(pts - [70000, 0, 3000], axis=1) ** 2)
    # and above the top by more than d0
    fld = paper_field(cfg, [[38000.0, -1000.0, 4500.0 + 250.0]], [70000.0, 0.0, 3000.0], obs)
    assert np.all(fld.force_rep == 0.0)


def test_fact_a_literal_exponent_vanishes(cfg):
    """docs/model.md fact (a): exp(-0.4 rho) with rho in metres is e^-40 at 100 m: no repulsion at all."""
    obs = static_obstacles(38000.0, -1000.0, 200.0, 4500.0)
    p = np.array([[38000.0 - 300.0, -1000.0, 3000.0]])          # rho = 100 m, head-on
    goal = [70000.0, -1000.0, 3000.0]
    lit = paper_field(_with(cfg, exponent_distance="metres"), p, goal, obs)
    norm = paper_field(_with(cfg, exponent_distance="d0"), p, goal, obs)
    ratio = np.linalg.norm(lit.force_rep) / np.linalg.norm(norm.force_rep)
    assert ratio == pytest.approx(math.exp(-40.0) / math.exp(-0.2), rel=0.05)
    assert ratio < 1e-16
    # and relative to the attraction, the literal repulsion is nothing
    assert np.linalg.norm(lit.force_rep) < 1e-12 * np.linalg.norm(lit.force_att)


# --------------------------------------------------------------------------- kinematic simulation

# the two modes flown here, as functions of (cfg, pos, vel, obstacles, goal, side hint, reference
# path position and velocity, reference course)
MODES = {
    "lookahead": lambda cfg, pos, vel, obs, goal, hint, ppos, pvel, chi: lookahead_commands(
        cfg, pos, vel, obs, path_pos_m=ppos, path_vel_m_s=pvel, ref_course_rad=chi,
        side_hint=hint),
    "paper": lambda cfg, pos, vel, obs, goal, hint, ppos, pvel, chi: paper_commands(
        cfg, pos, vel, obs, goal, ref_course_rad=chi),
}


def fly(cfg: ApfConfig, mode: str, start_xy, courses_rad, obstacles_at, t0_s: float, t_end_s: float,
        *, goal=None, side_hint=None, dt_s: float = 0.1, l1_m: float = 1500.0, k_chi: float = 1.0):
    """Point-mass aircraft at constant 200 m/s, turn rate limited by a 45 deg bank.

    Each aircraft follows its reference line (through its start, on its course) displaced by the
    APF command (``leader_course``). Returns the minimum distances (m) to every obstacle's threat
    surface per aircraft (N, M), the minimum pairwise separation (m) and the trajectories.
    """
    xy = np.array(start_xy, dtype=float).reshape(-1, 2)
    n = xy.shape[0]
    ref_chi = np.broadcast_to(np.asarray(courses_rad, dtype=float), (n,)).copy()
    chi = ref_chi.copy()
    line_pt = np.column_stack([xy, np.full(n, ALT_M)])
    commands = MODES[mode]
    t_ref = np.column_stack([np.cos(ref_chi), np.sin(ref_chi)])
    min_obs = None
    min_sep = np.inf
    traj = []
    t = t0_s
    while t <= t_end_s:
        pos = np.column_stack([xy, np.full(n, ALT_M)])
        vel = np.column_stack([SPEED_M_S * np.cos(chi), SPEED_M_S * np.sin(chi), np.zeros(n)])
        obs = obstacles_at(t)
        d = min_surface_distance(pos, obs)
        min_obs = d if min_obs is None else np.minimum(min_obs, d)
        if n > 1:
            sep = np.linalg.norm(pos[:, None] - pos[None], axis=2) + np.eye(n) * 1e12
            min_sep = min(min_sep, float(sep.min()))
        # reference point abeam on the undisplaced line, moving along it at the aircraft's speed
        along = np.einsum("ij,ij->i", xy - line_pt[:, :2], t_ref)
        ref = line_pt[:, :2] + t_ref * along[:, None]
        cmd = commands(cfg, pos, vel, obs, goal, side_hint,
                       np.column_stack([ref, np.full(n, ALT_M)]),
                       np.column_stack([SPEED_M_S * t_ref, np.zeros(n)]), ref_chi)
        chi_c, _ = leader_course(pos, line_pt, ref_chi, cmd, l1_m)
        err = (chi_c - chi + np.pi) % (2 * np.pi) - np.pi
        chi = chi + np.clip(k_chi * err, -TURN_RATE_MAX_RAD_S, TURN_RATE_MAX_RAD_S) * dt_s
        xy = xy + SPEED_M_S * np.column_stack([np.cos(chi), np.sin(chi)]) * dt_s
        traj.append(xy.copy())
        t += dt_s
    return min_obs, min_sep, np.array(traj)


def _statics(scenario):
    obs = static_from_specs(scenario.static_obstacles)
    return lambda t: obs


@pytest.mark.parametrize("y0, k_obs, goal_y, hint", [(-1000.0, 1, -1000.0, -1.0), (250.0, 0, 250.0, 1.0)])
def test_head_on_static_lookahead_avoids_paper_does_not(cfg, scenario, y0, k_obs, goal_y, hint):
    """Aircraft flying straight at obstacle 2 (y=-1000) or 1 (y=+250), dead ahead on the axis."""
    obs_at = _statics(scenario)
    safe = scenario.static_obstacles[k_obs].safe_distance_m
    x0 = scenario.static_obstacles[k_obs].x_m - 10_000.0
    look, _, traj = fly(cfg, "lookahead", [(x0, y0)], 0.0, obs_at, 0.0, 80.0, side_hint=hint)
    goal = [70000.0, goal_y, ALT_M]
    paper, _, _ = fly(cfg, "paper", [(x0, y0)], 0.0, obs_at, 0.0, 80.0, goal=goal, side_hint=hint)
    paper_lit, _, _ = fly(_with(cfg, exponent_distance="metres"), "paper", [(x0, y0)], 0.0, obs_at,
                          0.0, 80.0, goal=goal, side_hint=hint)
    print(f"\nhead-on y0={y0}: min rho lookahead {look[0, k_obs]:.1f} m, paper(d0) "
          f"{paper[0, k_obs]:.1f} m, paper(metres) {paper_lit[0, k_obs]:.1f} m")
    assert look[0, k_obs] >= safe
    assert paper[0, k_obs] < safe and paper_lit[0, k_obs] < safe
    # it passed on the preferred side (away from the formation centre) and came back
    tr = traj[:, 0, :]
    i_abeam = int(np.argmin(np.abs(tr[:, 0] - scenario.static_obstacles[k_obs].x_m)))
    assert np.sign(tr[i_abeam, 1] - y0) == hint
    print(f"  abeam offset {tr[i_abeam, 1] - y0:+.0f} m, final offset {tr[-1, 1] - y0:+.0f} m")
    assert abs(tr[-1, 1] - y0) < 150.0


def test_moving_obstacle_crossing(cfg, scenario):
    """Obstacle 3 crosses the x-axis at x=60 km at t=308 s; an aircraft on the axis meets it then."""
    mov = scenario.moving_obstacles
    obs_at = lambda t: moving_from_specs(mov, t)  # noqa: E731
    t0 = 270.0
    x0 = mov[0].x_m - SPEED_M_S * (308.0 - t0)
    look, _, _ = fly(cfg, "lookahead", [(x0, 0.0)], 0.0, obs_at, t0, 340.0)
    paper, _, _ = fly(cfg, "paper", [(x0, 0.0)], 0.0, obs_at, t0, 340.0, goal=[70000.0, 0.0, ALT_M])
    straight = min_surface_distance(np.array([[60000.0, 0.0, ALT_M]]), obs_at(308.0))[0, 0]
    print(f"\nmoving crossing: min rho lookahead {look[0, 0]:.1f} m, paper {paper[0, 0]:.1f} m, "
          f"straight line {straight:.1f} m")
    assert straight < 0            # flown straight, the aircraft would be inside obstacle 3
    assert look[0, 0] >= mov[0].safe_distance_m
    assert paper[0, 0] < mov[0].safe_distance_m


@pytest.mark.parametrize("case", ["head_on", "converging"])
def test_inter_aircraft_repulsion_keeps_100_m(cfg, case):
    if case == "head_on":       # opposite courses, 40 m lateral offset, meet after 30 s
        start, courses = [(0.0, 0.0), (12000.0, 40.0)], [0.0, np.pi]
    else:                       # +30 / -30 deg, lines cross 3.5 km ahead, meet after 20 s
        start, courses = [(0.0, -2000.0), (0.0, 2000.0)], [np.radians(30.0), -np.radians(30.0)]
    empty = lambda t: ObstacleSet.empty()  # noqa: E731
    _, sep, _ = fly(cfg, "lookahead", start, courses, empty, 0.0, 60.0)
    off = _with(cfg, aircraft=dataclasses.replace(cfg.aircraft, influence_m=1e-3, clearance_m=0.0))
    _, sep_off, _ = fly(off, "lookahead", start, courses, empty, 0.0, 60.0)
    print(f"\ninter-aircraft {case}: min separation {sep:.1f} m (without repulsion {sep_off:.1f} m)")
    assert sep_off < cfg.aircraft.min_separation_m
    assert sep >= cfg.aircraft.min_separation_m


# --------------------------------------------------------------------------- outputs, scale

def test_commands_in_the_wedge_pick_sides_away_from_the_formation(cfg, scenario):
    """Look-ahead mode. Wedge slots with the leader at x = 34.5 km: F4 (dy=-1000) on obstacle
    2's axis goes left (more -y); the leader and F1 (dy=+500), which pass obstacle 1 about 50 m outside its threat
    surface, are left alone (docs/model.md: they pass it without avoiding; clearance_static_m 45 m), and
    so are F2 and F3."""
    slots = np.array([[0, 0], [-500, 500], [-500, -500], [-1000, 1000], [-1000, -1000]], float)
    ref = np.column_stack([34500.0 + slots[:, 0], slots[:, 1], np.full(5, ALT_M)])
    vel = np.tile([SPEED_M_S, 0.0, 0.0], (5, 1))
    cmd = lookahead_commands(cfg, ref, vel, static_from_specs(scenario.static_obstacles),
                             side_hint=np.sign(slots[:, 1]), ref_course_rad=0.0)
    lat = cmd.lateral_m
    # F4 pushed well sideways (the full paper run passes obstacle 2 ~46 m outside its threat
    # surface), everyone else untouched
    print(f"\nlateral commands (m): {np.round(lat, 1)}")
    assert lat[4] < -120
    assert lat[0] == 0.0 and lat[1] == 0.0 and lat[2] == 0.0 and lat[3] == 0.0
    moved = slot_reference(ref, 0.0, cmd)
    assert_allclose(moved[:, 1], ref[:, 1] + lat)     # heading north: right = +y


def test_benchmark_1000_aircraft_50_obstacles():
    res = benchmark_apf(n_aircraft=1000, n_obstacles=50, repeats=5)
    print(f"\nbenchmark: {res}")
    assert res["lookahead_ms"] > 0 and res["paper_ms"] > 0
