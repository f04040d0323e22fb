"""gcs.shift_shaper: the avoidance's slot shifts flown as jerk-limited trajectories."""

import math

import numpy as np
import pytest

from gcs.apf_field import reach
from gcs.leader_ride import Ride
from gcs.shift_shaper import ShiftLimits, ShiftLimitSet, ShiftShaper

DT_S = 0.02
LIMITS = ShiftLimits((20.0, 90.0, 40.0), (2.0, 9.8, 4.0), (0.9, 4.4, 1.8))


def _fly(shaper, asked, seconds, ride=None):
    rows = []
    for _ in range(int(round(seconds / DT_S))):
        cmd = shaper.update(asked, LIMITS, DT_S, ride)
        rows.append((cmd.copy(), shaper.rate_m_s.copy(), shaper.accel_m_s2.copy()))
    return rows


def test_a_step_asked_is_flown_within_the_limits_and_arrives_at_rest_without_overshoot():
    shaper = ShiftShaper(2)
    asked = np.array([[0.0, 500.0, 0.0], [100.0, -300.0, 200.0]])
    rows = _fly(shaper, asked, 40.0)
    cmd = np.array([r[0] for r in rows])
    rate = np.array([r[1] for r in rows])
    acc = np.array([r[2] for r in rows])
    steps = np.abs(np.diff(np.concatenate([np.zeros((1, 2, 3)), cmd]), axis=0))
    assert np.all(steps <= np.array(LIMITS.speed_m_s) * DT_S + 1e-9)  # no step
    assert np.all(np.abs(rate) <= np.array(LIMITS.speed_m_s) + 1e-6)
    assert np.all(np.abs(acc) <= np.array(LIMITS.accel_m_s2) + 1e-6)
    jerk = np.abs(np.diff(acc, axis=0)) / DT_S
    assert np.all(jerk <= np.array(LIMITS.jerk_m_s3) * 1.01 + 1e-6)
    assert cmd[-1] == pytest.approx(asked, abs=1e-6)
    assert np.all(np.abs(rate[-1]) < 1e-6)
    assert cmd[:, 0, 1].max() <= 500.0 + 1e-6 and cmd[:, 1, 1].min() >= -300.0 - 1e-6
    assert shaper.failures == 0


def test_non_finite_asks_for_no_shift_and_bad_shapes_are_rejected():
    shaper = ShiftShaper(1)
    out = shaper.update(np.array([[math.nan, math.inf, 0.0]]), LIMITS, DT_S)
    assert np.all(np.isfinite(out)) and np.all(out == 0.0)
    with pytest.raises(ValueError):
        shaper.update(np.zeros((2, 3)), LIMITS, DT_S)
    with pytest.raises(ValueError):
        shaper.update(np.zeros((1, 3)), LIMITS, 0.0)
    with pytest.raises(ValueError):
        ShiftLimits((1.0, 1.0, 1.0), (1.0, 0.0, 1.0), (1.0, 1.0, 1.0))


def _ride(offset_lat, rate_lat=0.0, accel_lat=0.0, speed=200.0):
    return Ride(np.array([0.0, offset_lat, 0.0]), np.array([0.0, rate_lat, 0.0]),
                np.array([0.0, accel_lat, 0.0]), speed)


def test_the_leaders_ride_moves_the_slots_already_and_a_jump_of_its_line_does_not_move_them():
    """The slots sit on the leader: a follower asked to stay beside a leader that flies its
    own shift is sent the asked shift less the ride once the profile has arrived, its motion
    fed forward is the shaper's less the ride's, and when the leader resumes its leg (the
    ride jumps back to 0 with its line) the command does not step."""
    shaper = ShiftShaper(1)
    asked = np.array([[0.0, -7.0, 0.0]])  # its own shift plus the leader's unflown part
    for _ in range(int(30.0 / DT_S)):
        cmd = shaper.update(asked, LIMITS, DT_S, _ride(-323.0))
    assert cmd[0, 1] == pytest.approx(-7.0, abs=1e-6)
    shaper.update(asked, LIMITS, DT_S, _ride(-323.0, rate_lat=-5.0, accel_lat=1.0))
    assert shaper.slot_rate_m_s[0, 1] == pytest.approx(shaper.rate_m_s[0, 1] + 5.0)
    assert shaper.slot_accel_m_s2[0, 1] == pytest.approx(shaper.accel_m_s2[0, 1] - 1.0)
    before = shaper.update(asked, LIMITS, DT_S, _ride(-323.0))[0, 1]
    after = shaper.update(np.zeros((1, 3)), LIMITS, DT_S, _ride(0.0))[0, 1]
    assert abs(after - before) <= LIMITS.speed_m_s[1] * DT_S


def test_limits_are_the_followers_envelope():
    """The load factor is the smaller of the bank limit's and the alpha limit's over the 1-g
    alpha; sideways its level-turn acceleration reached over the roll-in at the formation's
    roll rate, the intercept angle's speed within the speed bias; up the climb rate and the
    load factor less 1 g."""
    v, g = 200.0, 9.80665
    # along-track acceleration ample: the envelope bounds the sideways acceleration
    r = reach(v, math.radians(45.0), math.radians(15.0), 20.0, 300.0, 2.0, math.radians(20.0))
    roll = math.radians(20.0)
    lim = ShiftLimits.of(r, math.radians(45.0), 20.0, math.radians(60.0), math.radians(10.0),
                         math.radians(2.5), roll)
    assert lim.accel_m_s2[1] == pytest.approx(g * math.tan(math.radians(60.0)))
    assert lim.jerk_m_s3[1] == pytest.approx(lim.accel_m_s2[1] / (math.radians(60.0) / roll))
    assert lim.speed_m_s[1] == pytest.approx(math.sqrt(220.0 ** 2 - 200.0 ** 2))
    assert lim.speed_m_s[2] == pytest.approx(r.climb_m_s)
    assert lim.accel_m_s2[2] == pytest.approx(g * (2.0 - 1.0))
    # a high 1-g alpha: the alpha limit holds the load factor to 10 / 6.25 = 1.6
    slow = ShiftLimits.of(r, math.radians(45.0), 20.0, math.radians(60.0), math.radians(10.0),
                          math.radians(6.25), roll)
    assert slow.accel_m_s2[2] == pytest.approx(g * 0.6)
    assert slow.accel_m_s2[1] == pytest.approx(g * math.sqrt(1.6 ** 2 - 1.0))
    # the 1-g alpha not known yet: the bank limit alone
    assert ShiftLimits.of(r, math.radians(45.0), 20.0, math.radians(60.0), math.radians(10.0),
                          None, roll) == lim


class SteppedShift:
    """Asks every follower's slot 400 m right from ``at_s``; with ``limits`` it also tells the
    station what a follower can fly (as the predictive field does)."""

    def __init__(self, at_s: float, limits: ShiftLimits | None):
        self.at_s, self.limits = at_s, limits
        if limits is not None:
            self.shift_limits = lambda *_: limits

    def update(self, snap):
        from gcs.avoider import AvoidanceBias
        n = len(snap.follower_ids)
        dy = np.full(n, 400.0 if snap.t_s >= self.at_s else 0.0)
        return AvoidanceBias(0.0, 0.0, np.zeros(n), dy, np.zeros(n))


def _commanded_dy(limits):
    from tools.runtime.lockstep import make_world
    from tools.runtime.world import fly
    world, _ = make_world("config/missions/quick_trio.yaml", "pid", SteppedShift(1.0, limits))
    out = []
    for k in range(1, 41):
        fly(world, 0.1 * k)
        out.append(float(world.station._bias.ddy_m[0]))
    return np.array(out)


def test_the_station_flies_a_stepped_shift_when_the_avoider_gives_limits_and_hands_it_over_otherwise():
    shaped = _commanded_dy(LIMITS)
    assert np.max(np.abs(np.diff(shaped))) <= LIMITS.speed_m_s[1] * 0.1 + 1e-6
    assert 0.0 < shaped[-1] < 400.0
    asked = _commanded_dy(None)
    assert asked[-1] == 400.0 and np.max(np.diff(asked)) == 400.0


def test_the_sideways_acceleration_changes_the_slots_speed_within_a_share_of_the_along_track_limit():
    """At the lateral speed limit v the slot moves at sqrt(V^2 + v^2), which a sideways
    acceleration a changes at v a / sqrt(V^2 + v^2): a is bounded so that this stays within the
    given share of the along-track acceleration limit, and the jerk follows the smaller acceleration's roll-in."""
    v, g = 200.0, 9.80665
    roll = math.radians(20.0)
    r = reach(v, math.radians(45.0), math.radians(15.0), 2.4, 300.0, 2.0, roll)
    lim = ShiftLimits.of(r, math.radians(45.0), 20.0, math.radians(60.0), math.radians(10.0),
                         math.radians(2.5), roll, accel_share=0.5)
    v_lat = lim.speed_m_s[1]
    a_lat = lim.accel_m_s2[1]
    assert a_lat < g * math.tan(math.radians(60.0))
    assert v_lat * a_lat / math.hypot(v, v_lat) == pytest.approx(0.5 * lim.accel_m_s2[0])
    assert lim.jerk_m_s3[1] == pytest.approx(a_lat / (math.atan(a_lat / g) / roll))


def test_a_shift_moves_out_within_the_outward_limits_and_back_within_the_inward_ones():
    """Away from the slot (or across it, to the other side) a shift may take the followers'
    envelope, and an outward motion is stopped with it; coming back towards the slot only the
    inward limits."""
    inward = ShiftLimits((20.0, 90.0, 40.0), (2.0, 2.5, 4.0), (0.9, 3.4, 1.8))
    both = ShiftLimitSet(LIMITS, inward)
    shaper, outward_only = ShiftShaper(1), ShiftShaper(1)
    out = np.array([[0.0, 300.0, 0.0]])
    acc_out = []
    for _ in range(int(round(3.0 / DT_S))):  # still accelerating outward when called back
        shaper.update(out, both, DT_S)
        outward_only.update(out, LIMITS, DT_S)
        acc_out.append(abs(shaper.accel_m_s2[0, 1]))
    assert max(acc_out) > inward.accel_m_s2[1] + 1.0
    far, far_outward_only, acc_back = 0.0, 0.0, []
    for _ in range(int(round(90.0 / DT_S))):
        cmd = shaper.update(np.zeros((1, 3)), both, DT_S)
        far = max(far, cmd[0, 1])
        far_outward_only = max(far_outward_only,
                               outward_only.update(np.zeros((1, 3)), LIMITS, DT_S)[0, 1])
        a_now = abs(shaper.accel_m_s2[0, 1])
        if acc_back or (shaper.rate_m_s[0, 1] < 0.0 and a_now <= inward.accel_m_s2[1]):
            acc_back.append(a_now)  # from when it is within the inward limits, it stays
    assert far == pytest.approx(far_outward_only, abs=1.0)  # stopped as fast as it can be
    assert acc_back and max(acc_back) <= inward.accel_m_s2[1] + 1e-6
    assert cmd[0] == pytest.approx(0.0, abs=1e-6)
    assert shaper.failures == 0
    # a return that has passed the slot (here put 5 m past it, moving away) keeps the inward
    # limits: switching back to the outward ones there starts a limit cycle about the slot
    shaper.shift_m[0, 1], shaper.rate_m_s[0, 1] = -5.0, -2.0
    for _ in range(int(round(30.0 / DT_S))):
        cmd = shaper.update(np.zeros((1, 3)), both, DT_S)
        assert abs(shaper.accel_m_s2[0, 1]) <= inward.accel_m_s2[1] + 1e-6
    assert cmd[0] == pytest.approx(0.0, abs=1e-6)
    # called back while moving fast towards the slot: it brakes with the outward limits and
    # does not pass the slot by more than the outward-only shaper from the same state
    fast, fast_outward_only = ShiftShaper(1), ShiftShaper(1)
    for sh in (fast, fast_outward_only):
        sh.shift_m[0, 1], sh.rate_m_s[0, 1] = 170.0, -59.0
    low = min(fast.update(np.zeros((1, 3)), both, DT_S)[0, 1] for _ in range(int(60 / DT_S)))
    low_outward_only = min(fast_outward_only.update(np.zeros((1, 3)), LIMITS, DT_S)[0, 1]
                           for _ in range(int(60 / DT_S)))
    assert low >= low_outward_only - 1.0
    assert fast.update(np.zeros((1, 3)), both, DT_S)[0, 1] == pytest.approx(0.0, abs=1e-3)
    # asked to the other side of the slot: outward limits again
    for _ in range(int(round(3.0 / DT_S))):
        shaper.update(np.array([[0.0, -300.0, 0.0]]), both, DT_S)
    assert abs(shaper.accel_m_s2[0, 1]) > inward.accel_m_s2[1] + 1.0
