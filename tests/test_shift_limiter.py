"""The avoidance's slot shifts flown within the aircraft's rates (gcs/shift_limiter.py)."""

import math

import numpy as np
import pytest

from gcs.apf_field import reach
from gcs.shift_limiter import ShiftLimiter, ShiftLimits

DT = 0.02
LIM = ShiftLimits((10.0, 60.0, 20.0), (1.0, 4.0, 2.0))


def _fly(lim, asked, seconds, sl=None):
    sl = sl or ShiftLimiter(asked.shape[0])
    out = []
    for _ in range(int(round(seconds / DT))):
        out.append(sl.update(asked, lim, DT))
    return sl, np.array(out)


@pytest.mark.parametrize("step_m, t_opt_s", [
    (500.0, 2.0 * math.sqrt(500.0 / 4.0)),    # never at the speed limit: 22.4 s
    (2000.0, 2000.0 / 60.0 + 60.0 / 4.0),     # cruises at 60 m/s: 48.3 s
])
def test_a_step_is_flown_within_the_speed_and_acceleration_and_arrives_at_rest(step_m, t_opt_s):
    asked = np.array([[0.0, step_m, 0.0]])
    sl, path = _fly(LIM, asked, 70.0)
    y = path[:, 0, 1]
    v = np.diff(np.r_[0.0, y]) / DT
    k = int(np.argmax(y >= step_m))          # the step that lands on the target
    assert y[-1] == step_m and sl.rate_m_s[0, 1] == 0.0 and np.all(y <= step_m)
    assert np.all(np.abs(v) <= 60.0 + 1e-9)
    # the acceleration limit holds up to the landing, which drops the last few m/s at once
    assert np.all(np.abs(np.diff(np.r_[0.0, v[:k]])) <= 4.0 * DT * 1.01 + 1e-9)
    assert abs(v[k - 1]) < 3.0
    assert k * DT == pytest.approx(t_opt_s, rel=0.03)


def test_a_reversal_keeps_the_rate_continuous():
    sl, _ = _fly(LIM, np.array([[0.0, 400.0, 0.0]]), 6.0)
    v0 = sl.rate_m_s[0, 1]
    y0 = sl.shift_m[0, 1]
    sl.update(np.array([[0.0, -400.0, 0.0]]), LIM, DT)
    assert v0 > 0.0 and sl.rate_m_s[0, 1] == pytest.approx(v0 - 4.0 * DT)
    assert sl.shift_m[0, 1] > y0  # still moving the old way while it brakes


def test_each_axis_and_row_has_its_own_state_and_a_bad_ask_is_no_shift():
    sl = ShiftLimiter(2)
    sl.update(np.array([[100.0, np.nan, 0.0], [0.0, 0.0, -50.0]]), LIM, DT)
    assert sl.rate_m_s[0, 0] == pytest.approx(1.0 * DT) and sl.shift_m[0, 1] == 0.0
    assert sl.rate_m_s[1, 2] == pytest.approx(-2.0 * DT) and sl.rate_m_s[1, 0] == 0.0
    sl.reset(np.array([True, False]))
    assert not sl.shift_m[0].any() and sl.rate_m_s[1, 2] != 0.0


def test_limits_from_the_avoidances_reach():
    bank, gamma = math.radians(45.0), math.radians(8.0)
    r = reach(200.0, bank, gamma, 2.4, 400.0, 2.0)
    lim = ShiftLimits.from_reach(r, math.radians(30.0), 40.0)
    assert lim.accel_m_s2[1] == pytest.approx(9.80665 * math.tan(bank))
    assert lim.speed_m_s[1] == pytest.approx(100.0)  # 200 sin 30: the intercept's
    wide = ShiftLimits.from_reach(r, math.radians(45.0), 15.0)
    assert wide.speed_m_s[1] == pytest.approx(math.sqrt(215.0 ** 2 - 200.0 ** 2))  # the bias's
    assert lim.speed_m_s[2] == pytest.approx(200.0 * math.sin(gamma))
    assert lim.accel_m_s2[2] == pytest.approx(9.80665 * (1.0 / math.cos(bank) - 1.0))
    assert lim.speed_m_s[0] == 40.0 and lim.accel_m_s2[0] == pytest.approx(2.4)
    assert ShiftLimits.from_reach(reach(200.0, bank, gamma, 0.0, 400.0, 2.0),
                                  math.radians(30.0), 15.0).accel_m_s2[0] > 0.0
    with pytest.raises(ValueError):
        ShiftLimits((1.0, 0.0, 1.0), (1.0, 1.0, 1.0))
