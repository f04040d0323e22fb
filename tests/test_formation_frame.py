"""The slots' frame: the leader's reference course, slewed within the bank limit's turn rate
(gcs/formation_frame.py), and the slot errors taken in it (gcs/slot_errors.py)."""

import math

import numpy as np
import pytest

from gcs.formation_frame import FormationFrame, FrameTracker
from gcs.slot_errors import error_rows
from gcs.snapshot import LeaderReference
from gcs.state import AircraftState
from mission.flightmech import coordinated_turn_rate_rad_s

DT = 0.02


def _state(x=0.0, y=0.0, chi_deg=0.0, v=200.0, sysid=1):
    chi = math.radians(chi_deg)
    return AircraftState(sysid, 0.0, x, y, 3000.0, v * math.cos(chi), v * math.sin(chi), 0.0,
                         0.0, 0.0, chi, v, 0.0, chi, 0.05, 0.0, 0.0, yaw_rate_rad_s=0.0)


def test_the_frame_is_the_reference_course_not_the_leaders_track():
    ft = FrameTracker(math.radians(45.0))
    ft.update(_state(chi_deg=0.0), LeaderReference(0.0), DT)
    f = ft.update(_state(chi_deg=25.0), LeaderReference(0.0), DT)  # the leader sidesteps at 25 degrees
    assert f.course_rad == 0.0 and f.rate_rad_s == 0.0


def test_a_reference_that_jumps_is_slewed_at_the_bank_limits_rate_then_followed_at_its_own():
    ft = FrameTracker(math.radians(45.0))
    lead = _state()
    ft.update(lead, LeaderReference(0.0), DT)
    f = ft.update(lead, LeaderReference(math.radians(90.0)), DT)
    bound = coordinated_turn_rate_rad_s(200.0, math.radians(45.0))
    assert f.rate_rad_s == pytest.approx(bound) and f.course_rad == pytest.approx(bound * DT)
    for _ in range(2000):
        f = ft.update(lead, LeaderReference(math.radians(90.0), rate_rad_s=0.01), DT)
    assert f.course_rad == pytest.approx(math.radians(90.0)) and f.rate_rad_s == 0.01


def test_without_a_reference_the_frame_is_the_leaders_track():
    f = FrameTracker(math.radians(45.0)).update(_state(chi_deg=12.0), LeaderReference(), DT)
    assert f == FormationFrame.of_track(_state(chi_deg=12.0))


def test_a_leader_off_its_course_translates_the_slots_instead_of_rotating_them():
    # the leader 100 m right of its line, flying 20 degrees right of it; a follower exactly
    # 1000 m behind it along the line: on the reference frame its slot error is zero
    lead = _state(y=100.0, chi_deg=20.0)
    f = _state(x=-1000.0, y=100.0, chi_deg=20.0, sysid=2)
    frame = FormationFrame(0.0, 0.0)
    E, rates, _ = error_rows(lead, [f], [-1000.0], [0.0], [0.0], 0.05, 0.6, frame=frame)
    assert np.allclose(E[0, :3], 0.0, atol=1e-9) and np.allclose(rates[0, :3], 0.0, atol=1e-9)
    assert E[0, 5] == pytest.approx(0.0, abs=1e-12)  # its track is the leader's: no track error
    E_track, _, _ = error_rows(lead, [f], [-1000.0], [0.0], [0.0], 0.05, 0.6)
    assert abs(E_track[0, 1]) == pytest.approx(1000.0 * math.sin(math.radians(20.0)), rel=1e-6)


def test_a_shifts_load_factor_raises_the_thrust_feed_forward_by_its_types_drag_rise():
    """A slot accelerating sideways at a (a shift being flown) takes the load factor
    n^2 = 1 + (a / g)^2: its thrust feed-forward is the trim times 1 + drag_rise (n^2 - 1);
    no acceleration, or no drag rise known, leaves the trim."""
    lead = _state()
    fs = [_state(x=-500.0, y=500.0, sysid=2), _state(x=-500.0, y=-500.0, sysid=3)]
    args = (lead, fs, [-500.0, -500.0], [500.0, -500.0], [0.0, 0.0], 0.05, 0.3)
    a = 9.80665 * 0.5
    accel = np.array([[0.0, a, 0.0], [0.0, 0.0, 0.0]])
    _e, _r, ff = error_rows(*args, slot_accel_m_s2=accel, drag_rises=[0.25, 0.25])
    assert ff[0, 1] == pytest.approx(0.3 * (1.0 + 0.25 * 0.25))
    assert ff[1, 1] == pytest.approx(0.3)
    _e, _r, unknown = error_rows(*args, slot_accel_m_s2=accel, drag_rises=[math.nan, None])
    assert unknown[0, 1] == pytest.approx(0.3)
