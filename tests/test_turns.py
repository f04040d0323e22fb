"""Fly-anywhere mechanisms: integral action, formation-turn limits, planned leader turns, the
envelope table and the turn metrics (docs/turns.md), against analytic references."""

import math

import numpy as np
import pytest

from gcs.formation_turns import (FormationTurnConfig, load_envelope, min_turn_radius_m,
                                 turn_limits)
from gcs.leader import PLAN_DT_S, plan_turn, turn_profile
from gcs.pid import PIDBank, PIDChannelConfig
from mission.angles import wrap_pi

DT = 0.02


def _bank(kp=0.01, ki=0.001):
    ch = PIDChannelConfig(kp=kp, ki=ki, out_min=-10.0, out_max=10.0, rate_limit=1e3)
    return PIDBank(1, [ch], [0], [-10.0], [10.0], [[0]])


def _step(bank, e, ec):
    e, ec = np.array([[e]]), np.array([[ec]])
    return bank.compute(e, ec, bank.kp0, bank.ki0, bank.kd0, np.zeros(1), DT)


@pytest.mark.parametrize("error", [0.5, 15.0, 400.0])
def test_a_steady_error_of_any_size_is_integrated(error):
    bank = _bank()
    for _ in range(100):
        _step(bank, error, 0.0)
    np.testing.assert_allclose(bank.integ[0, 0], 100 * 0.001 * error * DT, rtol=1e-12)


def _hold(bank, e, ec, seconds):
    """``seconds`` of steps at error ``e`` and rate ``ec``; returns the I-term's change."""
    i0 = bank.integ[0, 0]
    for _ in range(int(round(seconds / DT))):
        _step(bank, e, ec)
    return bank.integ[0, 0] - i0


def test_an_error_moving_faster_than_the_integral_time_is_not_integrated():
    bank = _bank(kp=0.01, ki=0.001)  # T_i = kp / ki = 10 s; the slow rate averages over 1 s
    _hold(bank, 100.0, -20.0, 3.0)   # closing in 5 s < T_i: frozen once the slow rate has it
    assert _hold(bank, 100.0, -20.0, 2.0) == 0.0
    _hold(bank, 100.0, +20.0, 3.0)   # opening as fast: frozen too
    assert _hold(bank, 100.0, +20.0, 2.0) == 0.0
    _hold(bank, 100.0, -5.0, 3.0)    # 20 s > T_i: integrated
    np.testing.assert_allclose(_hold(bank, 100.0, -5.0, 2.0), 0.001 * 100.0 * 2.0)


def test_a_moving_error_may_unwind_the_integrator_but_not_charge_it():
    bank = _bank(kp=0.01, ki=0.001)  # T_i = 10 s
    bank.integ[0, 0] = 0.05          # charged, e.g. in a turn
    _hold(bank, -5.0, 20.0, 3.0)     # opening fast on the other side: would charge more
    i0 = bank.integ[0, 0]
    np.testing.assert_allclose(_hold(bank, -5.0, 20.0, 1.0), -0.001 * 5.0 * 1.0)  # unwinds
    bank.integ[0, 0] = -0.05
    _hold(bank, -5.0, 20.0, 1.0)
    assert _hold(bank, -5.0, 20.0, 1.0) == 0.0 and i0 > 0.0  # same sign as the I-term: held


def test_the_moving_test_reads_the_rate_averaged_not_its_noise():
    """A steady error whose measured rate is noise (zero mean, 5 times |e| / T_i per tick)
    is integrated as if the rate were 0."""
    rng = np.random.default_rng(0)
    bank = _bank(kp=0.01, ki=0.001)  # T_i = 10 s: |e| / T_i = 0.1 m/s for e = 1 m
    i0 = bank.integ[0, 0]
    n = 5000
    for noise in rng.normal(0.0, 0.5, n):
        _step(bank, 1.0, noise)
    np.testing.assert_allclose(bank.integ[0, 0] - i0, n * 0.001 * 1.0 * DT, rtol=0.1)


def test_a_set_point_step_is_not_integrated_until_its_approach_ends():
    bank = _bank(kp=0.01, ki=0.001)  # T_i = 10 s
    bank.begin_approach(np.array([[True]]))
    assert _hold(bank, 90.0, 0.0, 1.0) == 0.0   # the step's onset: large, not yet moving
    assert _hold(bank, 80.0, +20.0, 3.0) == 0.0  # opening fast: not the approach
    assert _hold(bank, 60.0, -20.0, 3.0) == 0.0  # closing faster than T_i: the approach
    assert bank.approach[0, 0]
    _hold(bank, 5.0, -0.1, 5.0)      # closing slower than T_i: the approach has ended
    assert not bank.approach[0, 0]
    np.testing.assert_allclose(_hold(bank, 5.0, 0.0, 1.0), 0.001 * 5.0 * 1.0)


def test_a_coupled_channel_waits_for_its_rows_approach():
    """A channel named coupled (its set-point did not step, the manoeuvre disturbs it) does not
    integrate while a stepped channel of its row approaches, and integrates once it has ended;
    another row is not held."""
    ch = PIDChannelConfig(kp=0.01, ki=0.001, out_min=-10.0, out_max=10.0, rate_limit=1e3)
    bank = PIDBank(2, [ch, ch], [0, 0], [-10.0], [10.0], [[0, 1]])
    bank.begin_approach(np.array([[True, False], [False, False]]),
                        coupled=np.array([[True, True], [True, True]]))

    def hold(e0, ec0, seconds):
        for _ in range(int(round(seconds / DT))):
            bank.compute(np.array([[e0, 2.0], [0.0, 2.0]]), np.array([[ec0, 0.0], [0.0, 0.0]]),
                         bank.kp0, bank.ki0, bank.kd0, np.zeros(1), DT)

    hold(60.0, -20.0, 3.0)           # row 0's stepped channel closing fast: the approach
    assert bank.approach[0, 0] and bank.integ[0, 1] == 0.0   # its steady coupled channel held
    assert bank.integ[1, 1] > 0.0                            # the other row integrates
    hold(5.0, -0.1, 5.0)             # the approach has ended: the coupled channel integrates
    assert not bank.approach[0, 0] and bank.integ[0, 1] > 0.0 and not bank.coupled.any()


def test_an_approach_ends_when_its_closing_rate_has_decayed_not_its_error_rate():
    """A channel with a long T_i (200 s; its slow rate averages over 20 s): the approach ends
    about one averaging time after the closing stops, not when the slow rate has decayed to
    |e| / T_i of a nearly closed error (minutes later)."""
    bank = _bank(kp=0.01, ki=0.00005)
    bank.begin_approach(np.array([[True]]))
    e = 200.0
    for _ in range(int(round(40.0 / DT))):  # closes 200 m at 5 m/s
        e -= 5.0 * DT
        _step(bank, e, -5.0)
    assert bank.approach[0, 0] and bank.approach_closed[0, 0]
    assert _hold(bank, 0.5, 0.0, 5.0) == 0.0 and bank.approach[0, 0]  # just stopped: held
    _hold(bank, 0.5, 0.0, 30.0)
    assert not bank.approach[0, 0]


def test_a_new_step_without_restart_leaves_an_approach_in_progress_alone():
    bank = _bank(kp=0.01, ki=0.001)  # T_i = 10 s
    bank.begin_approach(np.array([[True]]))
    _hold(bank, 30.0, 0.0, 6.0)
    bank.begin_approach(np.array([[True]]), restart=False)
    assert bank.approach_age_s[0, 0] == pytest.approx(6.0)  # not restarted
    bank.begin_approach(np.array([[True]]))
    assert bank.approach_age_s[0, 0] == 0.0


def test_a_changed_avoidance_shift_is_a_set_point_step_and_a_moving_one_no_restart():
    from gcs.engagement import Engagement
    calls = []

    class Ctrl:
        def begin_approach(self, stepped, coupled=None, restart=True):
            calls.append((stepped.copy(), coupled.copy(), restart))

    eng = Engagement(Ctrl(), (2, 3), {}, 50.0)
    zero = np.zeros(2)
    eng.note_shifts(zero, zero, zero)
    assert calls == []                                   # no shift, nothing to wait out
    eng.note_shifts(zero, np.array([0.0, -40.0]), zero)  # follower 3 gives way in y
    (stepped, coupled, restart), = calls
    assert stepped[:, :3].tolist() == [[False, False, False], [False, True, False]]
    assert coupled[:, :3].tolist() == [[False, False, False], [True, True, True]]
    assert not restart and not stepped[:, 3:].any()
    eng.note_shifts(zero, np.array([0.0, -40.0]), zero)  # held: no change, no call
    eng.note_shifts(zero, zero, zero)                    # the return to the slot: a step too
    assert len(calls) == 2 and calls[1][0][1, 1]


def test_a_shift_change_within_the_avoidances_resolution_is_no_step():
    from gcs.engagement import Engagement
    calls = []

    class Ctrl:
        def begin_approach(self, stepped, coupled=None, restart=True):
            calls.append(stepped.copy())

    eng = Engagement(Ctrl(), (2,), {}, 50.0)
    eng.note_shifts(np.array([1e-14]), np.zeros(1), np.zeros(1), 1.0)  # rounding noise
    assert calls == []
    eng.note_shifts(np.zeros(1), np.array([-400.0]), np.zeros(1), 1.0)  # a step
    assert len(calls) == 1 and calls[0][0, 1]
    for y in (-400.4, -400.8, -400.9):  # settling by fractions of a metre: no step ...
        eng.note_shifts(np.zeros(1), np.array([y]), np.zeros(1), 1.0)
    assert len(calls) == 1
    eng.note_shifts(np.zeros(1), np.array([-401.2]), np.zeros(1), 1.0)  # ... until 1 m is
    assert len(calls) == 2                                             # passed in all


def test_a_planned_turn_holds_every_followers_position_channels_while_it_lasts():
    from gcs.engagement import Engagement
    calls = []

    class Ctrl:
        def hold(self, held):
            calls.append(held.copy())

    eng = Engagement(Ctrl(), (2, 3), {}, 50.0)
    eng.note_turn(False)
    assert calls == []                      # straight flight: nothing held
    eng.note_turn(True)
    eng.note_turn(True)                     # set once for the turn
    assert len(calls) == 1 and calls[0][:, :3].all() and not calls[0][:, 3:].any()
    eng.note_turn(False)                    # the turn's end: released
    assert len(calls) == 2 and not calls[1].any()


def test_a_held_channel_does_not_integrate_until_released():
    bank = _bank(kp=0.01, ki=0.001)
    bank.set_hold(np.array([[True]]))
    assert _hold(bank, 5.0, 0.0, 2.0) == 0.0
    bank.set_hold(np.array([[False]]))
    np.testing.assert_allclose(_hold(bank, 5.0, 0.0, 2.0), 0.001 * 5.0 * 2.0)


def test_an_approach_that_never_closes_ends_after_one_integral_time():
    bank = _bank(kp=0.01, ki=0.001)  # T_i = 10 s
    bank.begin_approach(np.array([[True]]))
    n = int(round(10.0 / DT))
    for _ in range(n):
        _step(bank, 30.0, 0.0)
    assert bank.integ[0, 0] == 0.0
    for _ in range(3):
        _step(bank, 30.0, 0.0)
    assert bank.integ[0, 0] > 0.0 and not bank.approach[0, 0]


def test_an_approach_holds_only_the_channels_marked():
    ch = PIDChannelConfig(kp=0.01, ki=0.001, out_min=-10.0, out_max=10.0, rate_limit=1e3)
    bank = PIDBank(2, [ch, ch], [0, 0], [-10.0], [10.0], [[0, 1]])
    bank.begin_approach(np.array([[True, False], [False, False]]))
    e = np.full((2, 2), 3.0)
    bank.compute(e, np.zeros((2, 2)), bank.kp0, bank.ki0, bank.kd0, np.zeros(1), DT)
    np.testing.assert_array_equal(bank.integ > 0.0, [[False, True], [True, True]])
    bank.reset()
    assert not bank.approach.any()


def test_min_turn_radius_abeam_slots_analytic():
    # a slot abeam at dy: V (R + dy) / R = k_max V outside, V (R - dy) / R = k_min V inside
    dy = 1200.0
    assert min_turn_radius_m([(0.0, dy)], 0.0, 1.25) == pytest.approx(dy / 0.25)
    assert min_turn_radius_m([(0.0, dy)], 0.8, 10.0) == pytest.approx(dy / 0.2)
    assert min_turn_radius_m([(0.0, dy)], 0.8, 1.25) == pytest.approx(max(dy / 0.25, dy / 0.2))
    # a slot behind: rho = hypot(dx, R) <= k_max R
    dx = -900.0
    r = min_turn_radius_m([(dx, 0.0)], 0.0, 1.25)
    assert math.hypot(dx, r) == pytest.approx(1.25 * r)


def test_turn_limits_from_the_envelope():
    env = load_envelope()
    lo, hi = env.speed_range(3000.0)
    assert 0.0 < lo < 200.0 < hi
    acc, dec = env.accelerations(3000.0, 200.0)
    assert acc > 0.0 > dec
    cfg = FormationTurnConfig(speed_margin=0.1, accel_share=0.5, max_roll_rate_deg_s=20.0)
    alone = turn_limits(cfg, env, math.radians(45), [], 200.0, 3000.0)
    assert alone.max_bank_rad == pytest.approx(math.radians(45))
    wide = turn_limits(cfg, env, math.radians(45), [(-1800.0, 1800.0)], 200.0, 3000.0)
    narrow = turn_limits(cfg, env, math.radians(45), [(-300.0, 300.0)], 200.0, 3000.0)
    # the turn-rate acceleration scales with 1 / (the farthest slot's distance)
    np.testing.assert_allclose(narrow.max_turn_accel_rad_s2 / wide.max_turn_accel_rad_s2, 6.0)
    np.testing.assert_allclose(wide.max_turn_accel_rad_s2,
                               0.5 * min(acc, -dec) / math.hypot(1800.0, 1800.0))


@pytest.mark.parametrize("dchi_deg, omega_max, omega_dot", [(60.0, 0.04, 5e-4), (-90.0, 0.03, 5e-3),
                                                            (10.0, 0.05, 1e-3)])
def test_planned_turn_starts_on_the_old_leg_and_ends_on_the_new(dchi_deg, omega_max, omega_dot):
    c0, c1 = math.radians(20.0), math.radians(20.0 + dchi_deg)
    w = turn_profile(c1 - c0, omega_max, omega_dot)
    assert np.abs(w).max() <= omega_max * 1.01
    assert np.abs(np.diff(w)).max() / PLAN_DT_S <= omega_dot * 1.05
    np.testing.assert_allclose(np.trapezoid(w, dx=PLAN_DT_S), c1 - c0, rtol=1e-9)
    cx, cy = 5000.0, -3000.0
    p = plan_turn(cx, cy, c0, c1, 200.0, omega_max, omega_dot)
    # first point on the old leg (behind the corner), last on the new one (past it)
    e0 = -(p.x_m[0] - cx) * math.sin(c0) + (p.y_m[0] - cy) * math.cos(c0)
    e1 = -(p.x_m[-1] - cx) * math.sin(c1) + (p.y_m[-1] - cy) * math.cos(c1)
    assert abs(e0) < 1e-6 and abs(e1) < 1e-6
    assert (p.x_m[0] - cx) * math.cos(c0) + (p.y_m[0] - cy) * math.sin(c0) < 0
    assert (p.x_m[-1] - cx) * math.cos(c1) + (p.y_m[-1] - cy) * math.sin(c1) > 0
    assert abs(wrap_pi(p.chi_rad[-1] - c1)) < 1e-9
