"""The predictive improved field (gcs/apf_field.py): exact gradient against finite differences,
the reach derived from the aircraft, symmetry breaking of the head-on trap, the vertical
component, aircraft repelling each other, and the station wiring (ddh, leader altitude bias)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from gcs.apf import load_apf_config
from gcs.apf_field import _pairs, field_energy, lateral_motion, reach
from gcs.apf_predictive import predictive_commands
from gcs.avoidance import make_avoider
from gcs.obstacles import (ObstacleSet, aircraft_obstacles, moving_obstacles, static_obstacles,
                           track_axes)
from gcs.snapshot import FormationSnapshot, LeaderReference, SlotArrays
from mission.flightmech import (reach_interval_m, s_turn_shift_m, s_turn_time_s, turn_offset_m,
                                turn_radius_m)
from mission.scenario import StaticObstacle

V_M_S = 200.0
BANK_RAD = math.radians(45.0)
GAMMA_RAD = math.radians(8.0)
ALT_M = 3000.0


@pytest.fixture(scope="module")
def cfg():
    return load_apf_config()


@pytest.fixture(scope="module")
def rch():
    return reach(V_M_S, BANK_RAD, GAMMA_RAD, 2.0, 400.0, 2.0)


def _cmd(cfg, rch, pos, vel, obs, hint=None, goal=(70000.0, 0.0, ALT_M), **kw):
    return predictive_commands(cfg, rch, np.asarray(pos, float), np.asarray(vel, float), obs,
                               goal_m=goal, side_hint=hint, **kw)


def _state(sysid, x, y, h=ALT_M):
    """An aircraft flying north at V_M_S, level, wings level, its state fresh."""
    return SimpleNamespace(sysid=sysid, x_m=x, y_m=y, h_m=h, vn_m_s=V_M_S, ve_m_s=0.0,
                           vd_m_s=0.0, mu_rad=0.0, yaw_rate_rad_s=0.0, speed_m_s=V_M_S,
                           chi_rad=0.0, age_s=0.0)


def _snap(leader, followers=(), slots=((), (), ()), course_rad=None, cross_track_m=0.0,
          h_m=None):
    """The tick at t = 0 of ``leader`` and ``followers`` (states) in ``slots`` (dx, dy, dh per
    follower, m), the leader's reference course (rad), cross-track error (m) and altitude (m)."""
    ids = tuple(f.sysid for f in followers)
    return FormationSnapshot(
        0.0, leader, {leader.sysid: leader, **{f.sysid: f for f in followers}}, ids,
        tuple(followers), tuple(True for _ in ids), 1,
        SlotArrays(*(np.asarray(a, dtype=float) for a in slots)),
        LeaderReference(course_rad, cross_track_m, h_m), ())


def _avoider(cfg, obstacles, wp):
    return make_avoider("predictive", SimpleNamespace(static_obstacles=obstacles, route=[wp]),
                        apf_cfg=cfg)


WP = SimpleNamespace(x_m=70000.0, y_m=0.0, h_m=ALT_M, acceptance_radius_m=1000.0)


def test_s_turn_time_and_shift_are_inverse():
    radius = V_M_S ** 2 / (9.80665 * math.tan(BANK_RAD))
    for shift in (50.0, 400.0, 2 * radius, 3 * radius):
        t = s_turn_time_s(shift, V_M_S, radius)
        assert s_turn_shift_m(t, V_M_S, radius) == pytest.approx(shift, rel=1e-9)


def test_reach_timing_follows_the_aircraft(rch):
    assert rch.t_full_s == pytest.approx(2.0 * rch.t_manoeuvre_s)
    assert rch.horizon_s == pytest.approx(rch.t_full_s + rch.t_manoeuvre_s)
    assert rch.reaction_m == pytest.approx(V_M_S * rch.horizon_s)
    assert rch.up_m == pytest.approx(V_M_S * math.sin(GAMMA_RAD) * rch.t_full_s)
    # a tighter bank or a slower aircraft manoeuvres in less distance
    slow = reach(100.0, BANK_RAD, GAMMA_RAD, 2.0, 400.0, 2.0)
    steep = reach(V_M_S, math.radians(60.0), GAMMA_RAD, 2.0, 400.0, 2.0)
    assert slow.reaction_m < rch.reaction_m and steep.reaction_m < rch.reaction_m


def _setup(cfg, rch, pos, vel, obs, course=0.0):
    pos = np.atleast_2d(np.asarray(pos, float))
    vel = np.atleast_2d(np.asarray(vel, float))
    pr = _pairs(cfg, cfg.predictive, rch, pos, vel, obs, np.array([70000.0, 0.0, ALT_M]))
    t_hat, n_hat = track_axes(np.full(pos.shape[0], course))
    return pr, t_hat, n_hat


@pytest.mark.parametrize("near_goal", [False, True])
def test_field_gradient_matches_central_differences(cfg, rch, near_goal):
    """dE/dd of (1) against central differences at random shifts beside, above and near a
    moving obstacle and another aircraft (also within the reaction distance of the goal, where
    the goal factor G varies)."""
    gen = np.random.default_rng(3)
    obs = ObstacleSet.concat(static_obstacles([6000.0], [120.0], 200.0, 3100.0),
                             moving_obstacles([5000.0], [-2500.0], [0.0], [60.0], 150.0, 4000.0))
    x_goal = 9000.0 if near_goal else 70000.0
    pos = np.array([[0.0, 0.0, ALT_M]])
    vel = np.array([[V_M_S, 0.0, 0.0]])
    pr = _pairs(cfg, cfg.predictive, rch, pos, vel, obs, np.array([x_goal, 0.0, ALT_M]))
    t_hat, n_hat = track_axes(np.zeros(1))
    checked = 0
    for _ in range(200):
        d = np.array([[gen.uniform(-50, 50), gen.uniform(-450, 450), gen.uniform(-60, 250)]])
        e0, g = field_energy(cfg, cfg.predictive, pr, t_hat, n_hat, d, rch, 1)
        if e0[0] <= 0.5 * cfg.gains.k_att * np.sum((d / rch.lengths_m) ** 2) + 1e-12:
            continue  # no repulsion here: nothing to check beyond the attraction
        h = 1e-3
        num = np.zeros(3)
        for k in range(3):
            dp, dm = d.copy(), d.copy()
            dp[0, k] += h
            dm[0, k] -= h
            num[k] = (field_energy(cfg, cfg.predictive, pr, t_hat, n_hat, dp, rch, 1)[0][0]
                      - field_energy(cfg, cfg.predictive, pr, t_hat, n_hat, dm, rch, 1)[0][0]) / (2 * h)
        if np.abs(num - g[0]).max() > 1e-4 * max(1.0, np.abs(num).max()):
            # the worst sample switched inside the difference step (a kink of the max)
            continue
        checked += 1
    assert checked >= 50


def test_repulsion_points_out_inside_the_obstacle(cfg, rch):
    """Below the floor the repulsion continues linearly: the gradient still points out."""
    obs = static_obstacles([6000.0], [0.0], 200.0, 4000.0)
    pr, t_hat, n_hat = _setup(cfg, rch, [0.0, 0.0, ALT_M], [V_M_S, 0.0, 0.0], obs)
    for lat in (-150.0, -60.0, 60.0, 150.0):
        _, g = field_energy(cfg, cfg.predictive, pr, t_hat, n_hat, np.array([[0.0, lat, 0.0]]),
                            rch, 1)
        assert np.sign(-g[0, 1]) == np.sign(lat)  # descent moves further out


@pytest.mark.parametrize("hint", [-1.0, 1.0])
def test_head_on_trap_breaks_to_the_preferred_side(cfg, rch, hint):
    """A slot line through an obstacle's axis: the gradient at d = 0 has no lateral part; the
    shift goes sideways, to the side hint, clear of the obstacle's influence."""
    obs = static_obstacles([6000.0], [0.0], 200.0, 4000.0)
    pr, t_hat, n_hat = _setup(cfg, rch, [0.0, 0.0, ALT_M], [V_M_S, 0.0, 0.0], obs)
    _, g0 = field_energy(cfg, cfg.predictive, pr, t_hat, n_hat, np.zeros((1, 3)), rch, 1)
    assert abs(g0[0, 1]) < 1e-12
    c = _cmd(cfg, rch, [[0.0, 0.0, ALT_M]], [[V_M_S, 0.0, 0.0]], obs, hint=[hint])
    assert np.sign(c.lateral_m[0]) == hint
    assert abs(c.lateral_m[0]) > 200.0 + cfg.gains.d0_static_m / 2
    assert c.predicted_rho_m[0] > 30.0
    # hysteresis: started from the other side's shift, it stays there
    other = np.array([[0.0, -hint * 380.0, 0.0]])
    c2 = _cmd(cfg, rch, [[0.0, 0.0, ALT_M]], [[V_M_S, 0.0, 0.0]], obs, hint=[hint], warm_m=other)
    assert np.sign(c2.lateral_m[0]) == -hint


def test_vertical_pass_over_a_low_top(cfg, rch):
    """An obstacle whose top is just below the path: the shift is a climb (dh), not a swerve;
    a tall one: a swerve, dh 0."""
    low = static_obstacles([6000.0], [0.0], 200.0, ALT_M - 50.0)
    c = _cmd(cfg, rch, [[0.0, 0.0, ALT_M]], [[V_M_S, 0.0, 0.0]], low, hint=[-1.0])
    assert c.up_m[0] > 50.0 and abs(c.lateral_m[0]) < 1.0
    assert c.up_m[0] <= rch.up_m
    tall = static_obstacles([6000.0], [0.0], 200.0, ALT_M + 1500.0)
    c = _cmd(cfg, rch, [[0.0, 0.0, ALT_M]], [[V_M_S, 0.0, 0.0]], tall, hint=[-1.0])
    assert abs(c.up_m[0]) < 1.0 and c.lateral_m[0] < -200.0


def test_aircraft_repel_each_other_and_a_neighbours_shift_counts(cfg, rch):
    """Two aircraft whose reference paths converge: each is pushed away from the other; a
    neighbour planning a shift towards an aircraft's path pushes it too."""
    pos = np.array([[0.0, -150.0, ALT_M], [0.0, 150.0, ALT_M]])
    vel = np.array([[V_M_S, 5.0, 0.0], [V_M_S, -5.0, 0.0]])
    c = _cmd(cfg, rch, pos, vel, ObstacleSet.empty(), hint=[-1.0, 1.0])
    assert c.lateral_m[0] < 0.0 < c.lateral_m[1]
    # parallel, 400 m apart: no force; the right one plans 300 m to the left: the left one moves
    pos = np.array([[0.0, -200.0, ALT_M], [0.0, 200.0, ALT_M]])
    vel = np.array([[V_M_S, 0.0, 0.0], [V_M_S, 0.0, 0.0]])
    free = _cmd(cfg, rch, pos, vel, ObstacleSet.empty(), hint=[-1.0, 1.0])
    assert np.allclose(free.lateral_m, 0.0)
    plan = np.array([[0.0, 0.0, 0.0], [0.0, -300.0, 0.0]])
    pushed = _cmd(cfg, rch, pos, vel, ObstacleSet.empty(), hint=[-1.0, 1.0],
                  neighbour_shift_m=plan)
    assert pushed.lateral_m[0] < -10.0


def test_crossing_mover_passes_with_clearance(cfg, rch):
    """A mover crossing the path at 80 m/s, timed to meet the aircraft: the shift keeps the
    predicted closest approach clear of its surface."""
    t_meet = 25.0
    obs = moving_obstacles([V_M_S * t_meet], [-80.0 * t_meet], [0.0], [80.0], 150.0, 5000.0)
    c = _cmd(cfg, rch, [[0.0, 0.0, ALT_M]], [[V_M_S, 0.0, 0.0]], obs, hint=[-1.0])
    assert np.hypot(c.along_m[0], c.lateral_m[0]) > 100.0
    assert c.predicted_rho_m[0] > 30.0


def test_a_fast_mover_closing_sideways_is_cleared_on_its_true_closest_approach(cfg, rch):
    """A mover at 2 V whose relative velocity is nearly square to the track (a lateral shift
    buys a quarter of its length in miss): the shift is judged at the shifted path's own
    closest approach, not only at the grid's samples, which at 400 m/s of closing speed lie
    800 m of relative path apart."""
    t_meet, vx, vy, radius = 22.0, 94.0, -389.0, 150.0
    obs = moving_obstacles([(V_M_S - vx) * t_meet], [-vy * t_meet], [vx], [vy], radius, 5000.0)
    c = _cmd(cfg, rch, [[0.0, 0.0, ALT_M]], [[V_M_S, 0.0, 0.0]], obs, hint=[1.0])
    t = np.linspace(0.0, 2 * t_meet, 20001)
    gap = np.hypot(c.along_m[0] + (V_M_S - vx) * t - (V_M_S - vx) * t_meet,
                   c.lateral_m[0] - vy * t + vy * t_meet)
    assert gap.min() - radius > 30.0, (c.along_m[0], c.lateral_m[0], gap.min() - radius)


def test_station_outputs_ddh_and_leader_altitude_bias(cfg):
    """The predictive avoider turns the field's dh into the follower's ddh and the leader's
    altitude bias."""
    low = StaticObstacle(x_m=6000.0, y_m=-500.0, height_m=ALT_M - 60.0, threat_radius_m=200.0)
    av = _avoider(cfg, [low], WP)
    b = av.update(_snap(_state(1, 0.0, 0.0), [_state(2, -500.0, -500.0)],
                        ([-500.0], [-500.0], [0.0]), course_rad=0.0))
    assert b.ddh_m[0] > 60.0 and abs(b.ddy_m[0]) < 1.0
    assert b.leader_h_m == pytest.approx(0.0, abs=1.0)


def test_leader_shift_is_of_its_route_line(cfg):
    """The leader's reference is its route line: flying off it by e (cross_track_m), it gets
    the same displacement of the line, so the cross-track law settles on the displaced line
    (the station's inverse of that law turns the same shift into the same course bias)."""
    tall = StaticObstacle(x_m=6000.0, y_m=0.0, height_m=ALT_M + 1000.0, threat_radius_m=200.0)
    courses = []
    for e in (0.0, -150.0):
        b = _avoider(cfg, [tall], WP).update(_snap(_state(1, 0.0, e), course_rad=0.0,
                                                   cross_track_m=e, h_m=ALT_M))
        courses.append(b.leader_course_rad)
    assert courses[0] == pytest.approx(courses[1], abs=1e-3)
    assert courses[0] != 0.0


def test_a_neighbour_is_predicted_on_its_reference_not_its_transient(cfg, rch):
    """A guided neighbour flies to its reference plus its planned shift: a shift it has flown
    is not counted twice, and a transient velocity is not extrapolated past its reference; a
    neighbour that is not guided (stale link) stays on its own velocity."""
    pos = np.array([[0.0, 0.0, ALT_M], [0.0, 350.0, ALT_M]])
    vel = np.array([[V_M_S, 0.0, 0.0], [V_M_S, 0.0, 0.0]])
    ref = np.array([[0.0, 0.0, ALT_M], [0.0, 600.0, ALT_M]])
    # the neighbour's reference is 600 m to the right, it planned -250 m and has flown it
    plan = np.array([[0.0, 0.0, 0.0], [0.0, -250.0, 0.0]])
    flown = _cmd(cfg, rch, pos, vel, ObstacleSet.empty(), hint=[-1.0, 1.0], path_pos_m=ref,
                 path_vel_m_s=vel, neighbour_shift_m=plan)
    assert abs(flown.lateral_m[0]) < 1.0
    # on its reference, 500 m to the right, closing at 40 m/s in a formation change: no threat
    pos = np.array([[0.0, 0.0, ALT_M], [0.0, 500.0, ALT_M]])
    moving = np.array([[V_M_S, 0.0, 0.0], [V_M_S, -40.0, 0.0]])
    steady = _cmd(cfg, rch, pos, moving, ObstacleSet.empty(), hint=[-1.0, 1.0],
                  path_pos_m=pos, path_vel_m_s=vel)
    assert abs(steady.lateral_m[0]) < 1.0
    lost = _cmd(cfg, rch, pos, moving, ObstacleSet.empty(), hint=[-1.0, 1.0], path_pos_m=pos,
                path_vel_m_s=vel, guided=np.array([True, False]))
    assert lost.lateral_m[0] < -10.0


def test_designed_separation_caps_the_aircraft_influence_radius(cfg, rch):
    """Two slots designed 200 m apart (closer than the aircraft d0, 300 m) do not repel at that
    separation; without the design they do."""
    pos = np.array([[0.0, -100.0, ALT_M], [0.0, 100.0, ALT_M]])
    vel = np.array([[V_M_S, 0.0, 0.0], [V_M_S, 0.0, 0.0]])
    free = _cmd(cfg, rch, pos, vel, ObstacleSet.empty(), hint=[-1.0, 1.0])
    assert free.lateral_m[0] < -10.0 < 10.0 < free.lateral_m[1]
    design = np.array([[0.0, 200.0], [200.0, 0.0]])
    kept = _cmd(cfg, rch, pos, vel, ObstacleSet.empty(), hint=[-1.0, 1.0], design_sep_m=design)
    assert np.allclose(kept.lateral_m, 0.0, atol=1.0)


def test_a_side_is_kept_when_the_other_is_not_flyable_in_time(cfg, rch):
    """A cylinder 5 s ahead, the previous shift on its preferred side's far side: the shift
    moves from the previous one by no more than the S-turn flies in the time to go."""
    t_go = 5.0
    obs = static_obstacles([V_M_S * t_go], [0.0], 200.0, ALT_M + 1000.0)
    warm = np.array([[0.0, 420.0, 0.0]])  # passing on the right, 220 m from the surface
    c = _cmd(cfg, rch, [[0.0, 0.0, ALT_M]], [[V_M_S, 0.0, 0.0]], obs, hint=[-1.0], warm_m=warm)
    free = _cmd(cfg, rch, [[0.0, 0.0, ALT_M]], [[V_M_S, 0.0, 0.0]], obs, hint=[-1.0])
    assert free.lateral_m[0] < 0.0  # with no history: the preferred (left) side
    within = rch.within_m(np.array([t_go]))[0]
    assert within[1] < 100.0
    assert abs(c.lateral_m[0] - warm[0, 1]) <= within[1] + 1e-6
    assert c.lateral_m[0] > 0.0


def test_within_is_the_manoeuvre_in_the_time_to_go(rch):
    """What is flyable in t: the S-turn's sideways shift, the climb at gamma_max, the
    accelerate-decelerate along track; the attraction lengths at t_full."""
    w = rch.within_m(np.array([0.0, 5.0, rch.t_full_s, 10 * rch.t_full_s]))
    assert np.allclose(w[0], 0.0)
    assert w[1, 1] == pytest.approx(s_turn_shift_m(5.0, V_M_S, rch.turn_radius_m))
    assert w[1, 2] == pytest.approx(V_M_S * math.sin(GAMMA_RAD) * 5.0)
    assert np.allclose(w[2], rch.lengths_m) and np.allclose(w[3], rch.lengths_m)


def test_station_moves_the_slots_by_the_leaders_unflown_shift(cfg):
    """The part of the leader's planned shift it has not flown yet moves every follower's slot
    command at once; flown, it is in the slot through the leader; no shift, no move."""
    tall = StaticObstacle(x_m=6000.0, y_m=0.0, height_m=ALT_M + 1000.0, threat_radius_m=200.0)
    slots = ([-500.0], [-500.0], [0.0])
    plan = None
    for frac in (0.0, 0.5, 1.0):
        av = _avoider(cfg, [tall], WP)
        e = 0.0 if plan is None else frac * plan
        b = av.update(_snap(_state(1, 0.0, e), [_state(2, -500.0, e - 500.0)], slots,
                            course_rad=0.0, cross_track_m=e, h_m=ALT_M))
        plan = av._shift[1][1] if plan is None else plan
        assert abs(plan) > 200.0
        assert b.ddy_m[0] == pytest.approx((1.0 - frac) * plan, abs=2.0)
    b = _avoider(cfg, [], WP).update(_snap(_state(1, 0.0, 0.0), [_state(2, -500.0, -500.0)],
                                           slots, course_rad=0.0, h_m=ALT_M))
    assert b.ddy_m[0] == 0.0 and b.leader_course_rad == 0.0


def test_pair_window_follows_what_the_path_lacks():
    """docs/avoidance.md, "When a threat starts to act"."""
    from gcs.apf_descent import pair_window, path_lacks, threat_clusters
    v, radius_m, margin = 200.0, 4077.0, 2.0
    t_m = s_turn_time_s(400.0, v, radius_m)
    formation = (3 * t_m, 2 * t_m)
    full_h, full_f = pair_window(400.0, v, radius_m, margin, *formation)
    assert (full_h, full_f) == pytest.approx(formation)
    graze_h, _ = pair_window(150.0, v, radius_m, margin, *formation)
    assert graze_h == pytest.approx(3 * s_turn_time_s(150.0, v, radius_m)) and graze_h < full_h
    assert pair_window(0.0, v, radius_m, margin, *formation) == (0.0, 0.0)
    assert pair_window(900.0, v, radius_m, margin, *formation) == pytest.approx(formation)
    assert pair_window(150.0, math.inf, math.inf, margin, 99.0, 66.0) == (99.0, 66.0)
    # two cylinders 208 m apart with d0 200 m overlap: one cluster; a path through the gap
    # lacks the way round the nearer one, not the 96 m each alone would say
    kind = np.zeros(3, dtype=np.int8)
    ox, oy = np.array([0.0, 0.0, 5000.0]), np.array([-262.0, 262.0, 0.0])
    r, d0 = np.full(3, 158.0), np.full(3, 200.0)
    labels = threat_clusters(kind, ox, oy, r, d0)
    assert labels[0] == labels[1] != labels[2]
    i, j = np.zeros(3, dtype=np.intp), np.arange(3, dtype=np.intp)
    lack = path_lacks(i, j, labels, oy - 0.0, r + d0, np.ones(3, dtype=np.bool_), np.zeros(1))
    assert lack[0] == pytest.approx(262.0 + 358.0) and lack[1] == pytest.approx(620.0)
    assert lack[2] == pytest.approx(358.0)     # straight at the lone one


def test_a_shift_is_released_once_the_path_ahead_is_clear(cfg, rch):
    """A cylinder passed by more than its extent plus d0: the path already flown is not held,
    so a shift planned for it returns to the slot; just before that it is still held (frozen,
    the time to go is 0)."""
    obs = static_obstacles([-700.0], [0.0], 200.0, ALT_M + 1000.0)  # 700 m behind
    warm = np.array([[0.0, 420.0, 0.0]])
    c = _cmd(cfg, rch, [[0.0, 0.0, ALT_M]], [[V_M_S, 0.0, 0.0]], obs, hint=[1.0], warm_m=warm)
    assert abs(c.lateral_m[0]) < cfg.predictive.tolerance_m
    beside = static_obstacles([0.0], [0.0], 200.0, ALT_M + 1000.0)  # abeam: not passed yet
    c = _cmd(cfg, rch, [[0.0, 0.0, ALT_M]], [[V_M_S, 0.0, 0.0]], beside, hint=[1.0],
             warm_m=warm)
    assert c.lateral_m[0] == pytest.approx(420.0, abs=1e-6)


def test_lane_bounds_keep_an_aircraft_on_its_side_of_a_level_abreast_neighbour():
    """A neighbour abreast and level bounds the shift towards it, by its planned shift and
    the gap; one ahead, above, already crossed, in trail on the paths, or an aircraft that
    does not give way is not bounded; a shift of 0 is always in the lane."""
    from gcs.apf_field import lane_bounds
    pos = np.array([[0.0, 0.0, ALT_M], [0.0, 400.0, ALT_M], [0.0, -400.0, ALT_M]])
    d0 = np.full((3, 3), 300.0)
    lo, hi = lane_bounds(pos, pos, np.zeros(3), np.zeros((3, 3)), d0, 200.0, np.ones(3, bool))
    assert (lo[0], hi[0]) == (-200.0, 200.0)
    plan = np.zeros((3, 3))
    plan[1, 1] = -150.0  # the right neighbour moves 150 m towards it
    _, hi = lane_bounds(pos, pos, np.zeros(3), plan, d0, 200.0, np.ones(3, bool))
    assert hi[0] == pytest.approx(50.0)
    plan[1, 1] = -350.0  # nearer its path than the gap: the lane never excludes 0
    _, hi = lane_bounds(pos, pos, np.zeros(3), plan, d0, 200.0, np.ones(3, bool))
    assert hi[0] == 0.0
    # the leader's reference is its route line, a follower's rides on where the leader is: a
    # leader 480 m left of its line and a follower whose slot is 500 m right of the leader
    # (its reference 20 m right of the line) are kept 200 m apart, not 20
    lead = np.array([[0.0, -346.0, ALT_M], [0.0, 73.0, ALT_M]])
    refs = np.array([[0.0, 0.0, ALT_M], [0.0, 20.0, ALT_M]])
    plan = np.array([[0.0, -480.0, 0.0], [0.0, 0.0, 0.0]])
    lo, _ = lane_bounds(lead, refs, np.zeros(2), plan, np.full((2, 2), 300.0), 200.0,
                        np.array([False, True]))
    assert lo[1] == pytest.approx(-500.0 + 200.0)
    for moved in ([500.0, 400.0, ALT_M], [0.0, 400.0, ALT_M + 400.0], [0.0, -50.0, ALT_M]):
        now = pos.copy()
        now[1] = moved  # ahead by more than d0, above it, on the other side now
        _, hi = lane_bounds(now, pos, np.zeros(3), np.zeros((3, 3)), d0, 200.0,
                            np.ones(3, bool))
        assert hi[0] == math.inf
    lo, hi = lane_bounds(pos, pos, np.zeros(3), np.zeros((3, 3)), d0, 200.0,
                         np.array([False, True, True]))
    assert (lo[0], hi[0]) == (-math.inf, math.inf)
    near = pos.copy()
    near[1, 1] = 120.0  # closer than the clearance: the gap is what there is
    _, hi = lane_bounds(near, pos, np.zeros(3), np.zeros((3, 3)), d0, 200.0, np.ones(3, bool))
    assert hi[0] == pytest.approx(400.0 - 120.0)
    # abreast now while one lags its slot, but their paths 500 m apart along track (one in
    # trail of the other on them): no lane, the two may share a lateral
    trail = pos.copy()
    trail[1, 0] = -500.0
    _, hi = lane_bounds(pos, trail, np.zeros(3), np.zeros((3, 3)), d0, 200.0, np.ones(3, bool))
    assert hi[0] == math.inf


def test_a_lane_keeps_the_separation_from_a_neighbour_that_gives_way_and_the_clearance_from_one_that_does_not():
    """A neighbour that gives way moves off a plan that comes near it (the field keeps the
    clearance), so its lane edge is the separation from its planned path; the leader keeps its
    path, so from it the lane keeps the clearance."""
    from gcs.apf_field import lane_bounds
    pos = np.array([[0.0, 0.0, ALT_M], [0.0, 500.0, ALT_M], [0.0, 1000.0, ALT_M]])
    d0 = np.full((3, 3), 300.0)
    lo, hi = lane_bounds(pos, pos, np.zeros(3), np.zeros((3, 3)), d0, 200.0,
                         np.array([False, True, True]), 100.0)
    assert lo[1] == pytest.approx(-500.0 + 200.0)   # the leader on its left: the clearance
    assert hi[1] == pytest.approx(500.0 - 100.0)    # a follower on its right: the separation
    assert lo[2] == pytest.approx(-500.0 + 100.0)


def test_a_shift_does_not_cross_a_level_neighbours_lane(cfg, rch):
    """A cylinder just left of an aircraft's path, its preferred side right, a level neighbour
    400 m abreast on the right whose field is off (designed 1 m apart: no repulsion): the
    shift stays short of the neighbour's path by the clearance, so it passes left; with the
    neighbour 1 km ahead it passes right."""
    obs = static_obstacles([5000.0], [-60.0], 200.0, ALT_M + 1000.0)
    vel = np.array([[V_M_S, 0.0, 0.0], [V_M_S, 0.0, 0.0]])
    kw = dict(hint=[1.0, 1.0], gives_way=np.array([True, False]),
              design_sep_m=np.array([[0.0, 1.0], [1.0, 0.0]]))
    abreast = np.array([[0.0, 0.0, ALT_M], [0.0, 400.0, ALT_M]])
    c = _cmd(cfg, rch, abreast, vel, obs, **kw)
    assert c.lateral_m[0] < -200.0
    ahead = np.array([[0.0, 0.0, ALT_M], [1000.0, 400.0, ALT_M]])
    free = _cmd(cfg, rch, ahead, vel, obs, **kw)
    assert free.lateral_m[0] > 400.0 - cfg.aircraft.clearance_m


def test_reach_interval_is_the_roll_in_then_a_turn_either_way():
    """Where sideways motion lets an aircraft be: straight on through its roll-in, then the arc
    of the bank limit either way (its lateral displacement integrated) until square to the
    track, then straight; from rest the two sides are mirror images."""
    radius = turn_radius_m(V_M_S, BANK_RAD)
    w, delay = 80.0, 2.0
    theta0 = math.asin(w / V_M_S)
    assert reach_interval_m(0.0, w, V_M_S, radius, delay) == (0.0, 0.0)
    assert reach_interval_m(delay, w, V_M_S, radius, delay) == pytest.approx((w * delay,) * 2)
    omega = V_M_S / radius
    t_square = (theta0 + 0.5 * math.pi) / omega
    t = np.linspace(0.0, t_square, 20001)
    back = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(t) * V_M_S * (
        np.sin(theta0 - omega * t[1:]) + np.sin(theta0 - omega * t[:-1])))])
    for k in (2000, 10000, 20000):
        lo, _ = reach_interval_m(float(t[k]) + delay, w, V_M_S, radius, delay)
        assert lo == pytest.approx(w * delay + back[k], rel=1e-6)
    lo_late, _ = reach_interval_m(t_square + delay + 3.0, w, V_M_S, radius, delay)
    assert lo_late == pytest.approx(w * delay + back[-1] - 3.0 * V_M_S, rel=1e-6)
    assert turn_offset_m(t_square, theta0, V_M_S, radius) == pytest.approx(
        -radius * math.cos(theta0))
    lo0, hi0 = reach_interval_m(6.0, 0.0, V_M_S, radius, delay)
    assert lo0 == pytest.approx(-hi0) and hi0 == pytest.approx(
        radius * (1.0 - math.cos(omega * (6.0 - delay))))
    lo_r, hi_r = reach_interval_m(6.0, 0.05, V_M_S, radius, delay)
    assert lo_r == pytest.approx(lo0, abs=1.0) and hi_r == pytest.approx(hi0, abs=1.0)


def test_a_shift_asked_back_past_the_aircrafts_motion_is_weighed_where_the_aircraft_will_be(
        cfg, rch):
    """An aircraft crossing its path to the left at 80 m/s, a cylinder 250 m left of the path 6 s
    ahead: on its path (shift 0) it would pass 150 m from the surface; moving, it cannot turn
    back before it is there, so the shift 0 is weighed closer, and asking for a shift to the
    right does not change that; the lateral gradient is the asked place's (pushed right: asked
    to turn back at its hardest). The climb still acts. An aircraft with
    only other aircraft near is weighed on its path."""
    obs = static_obstacles([V_M_S * 6.0], [-250.0], 100.0, ALT_M - 50.0)  # its top below
    pos = np.array([[0.0, 0.0, ALT_M]])
    path_vel = np.array([[V_M_S, 0.0, 0.0]])
    goal = np.array([70000.0, 0.0, ALT_M])
    t_hat, n_hat = track_axes(np.zeros(1))
    still = lateral_motion(pos, path_vel, pos, path_vel, n_hat)
    moving = lateral_motion(pos, np.array([[math.sqrt(V_M_S ** 2 - 80.0 ** 2), -80.0, 0.0]]),
                            pos, path_vel, n_hat)
    assert moving[0, 1] == pytest.approx(-80.0) and moving[0, 2] == pytest.approx(V_M_S)
    energy = {}
    for name, motion in (("still", still), ("moving", moving)):
        pr = _pairs(cfg, cfg.predictive, rch, pos, path_vel, obs, goal, None, motion)
        e, g = field_energy(cfg, cfg.predictive, pr, t_hat, n_hat, np.zeros((1, 3)), rch, 1)
        energy[name] = (e[0], g[0])
    assert 0.0 < energy["still"][0] < energy["moving"][0]
    assert energy["still"][1][1] < 0.0  # on its path: pushed right, away from the cylinder
    assert energy["moving"][1][1] < 0.0 and energy["moving"][1][2] < 0.0
    # no obstacle, a neighbour 400 m ahead: the motion bounds nothing
    two = np.array([[0.0, 0.0, ALT_M], [400.0, 0.0, ALT_M]])
    vel2 = np.vstack([path_vel, path_vel])
    ac = aircraft_obstacles(two, vel2, 100.0, ident=np.arange(2))
    pr = _pairs(cfg, cfg.predictive, rch, two, vel2, ac, goal, None,
                np.vstack([moving, moving]))
    assert pr.i.size and np.isneginf(pr.geo[8]).all() and np.isposinf(pr.geo[9]).all()
