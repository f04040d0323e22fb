"""The GCS's state tracker: telemetry to local states, carried to the guidance time."""

import math

import pytest

from gcs.state import StateTracker, turn_rate_rad_s
from mission.angles import G0_M_S2
from mission.framing import mavlink2
from mission.geodesy import GeoOrigin

ORIGIN = GeoOrigin(31.2, 121.5, 0.0)


def _body_rates(bank_rad: float, pitch_rad: float, yaw_rate_rad_s: float) -> tuple:
    """(p, q, r) of a steady turn at ``yaw_rate_rad_s``: q = w sin(phi) cos(theta), r = w cos(phi)
    cos(theta)."""
    c = math.cos(pitch_rad) * yaw_rate_rad_s
    return 0.0, c * math.sin(bank_rad), c * math.cos(bank_rad)


def _tracker(t_ms: int, bank_rad: float = 0.0, yaw_rate_rad_s: float | None = None
             ) -> StateTracker:
    """One sample at ``t_ms``: 3000 m up, 200 m/s north, wings at ``bank_rad``, turning at
    ``yaw_rate_rad_s`` (default: the coordinated turn at that bank)."""
    if yaw_rate_rad_s is None:
        yaw_rate_rad_s = G0_M_S2 * math.tan(bank_rad) / 200.0
    tr = StateTracker(2, ORIGIN)
    tr.on_message(mavlink2.MAVLink_global_position_int_message(
        t_ms, 312_000_000, 1_215_000_000, 3_000_000, 3_000_000, 20_000, 0, 0, 0))
    tr.on_message(mavlink2.MAVLink_attitude_message(
        t_ms, bank_rad, 0.05, 0.0, *_body_rates(bank_rad, 0.05, yaw_rate_rad_s)))
    return tr


@pytest.mark.parametrize("bank_rad, yaw_rate", [(0.5, 0.0259), (-0.002, 0.0), (0.3, -0.01)])
def test_the_turn_rate_is_the_measured_yaw_rate_not_the_bank(bank_rad, yaw_rate):
    """An aircraft may fly straight at a small trim bank: its turn rate is its Euler yaw rate
    from the body rates, whatever the bank says (docs/turns.md, "Slot motion")."""
    s = _tracker(1000, bank_rad, yaw_rate).state
    assert turn_rate_rad_s(s) == pytest.approx(yaw_rate, abs=1e-12)
    fwd = StateTracker.predict(_tracker(1000, bank_rad, yaw_rate), 2.0)
    assert fwd.chi_rad - s.chi_rad == pytest.approx(yaw_rate, abs=1e-12)


def test_without_body_rates_the_turn_is_the_coordinated_one_and_bounded():
    s = _tracker(1000, 0.5).state._replace(yaw_rate_rad_s=math.nan)
    assert turn_rate_rad_s(s) == pytest.approx(G0_M_S2 * math.tan(s.mu_rad) / s.speed_m_s)
    wild = s._replace(yaw_rate_rad_s=50.0)   # out of range: bounded by a 1.3 rad coordinated turn
    assert turn_rate_rad_s(wild) == pytest.approx(G0_M_S2 * math.tan(1.3) / s.speed_m_s)


def test_a_sample_is_carried_forward_to_the_guidance_time():
    tr = _tracker(10_000)
    s = tr.state
    p = tr.predict(10.009)
    assert p.t_s == 10.009 and p.age_s == pytest.approx(0.009)
    assert p.x_m - s.x_m == pytest.approx(200.0 * 0.009, abs=1e-3)  # 1.8 m north
    assert tr.predict(10.0) is s  # at its own time: the sample itself


@pytest.mark.parametrize("bank_rad", [0.0, 0.5])
def test_a_sample_stamped_after_the_guidance_time_is_carried_back(bank_rad):
    """Clocks mapped by TIMESYNC agree only to a few ms: a sample 9 ms in the GCS's future
    is carried back along the same (turning) path, not used as it is (1.8 m off)."""
    tr = _tracker(10_000, bank_rad)
    s = tr.state
    back, fwd = tr.predict(9.991), tr.predict(10.009)
    assert back.x_m - s.x_m == pytest.approx(-(fwd.x_m - s.x_m), abs=1e-3)
    assert back.chi_rad - s.chi_rad == pytest.approx(-(fwd.chi_rad - s.chi_rad), abs=1e-12)
    assert math.hypot(back.x_m - s.x_m, back.y_m - s.y_m) == pytest.approx(1.8, abs=0.01)
    assert back.age_s == 0.0  # a sample from the future is fresh, not stale


@pytest.mark.parametrize("lat_deg, lon_deg", [(31.2, 121.5), (31.0, 121.8), (31.6, 121.1)])
def test_velocity_and_yaw_are_turned_into_the_local_frame(lat_deg, lon_deg):
    """Off the origin's meridian true north is not the local x axis (meridian convergence):
    an aircraft flying true north there moves along the local direction a northward step of
    its position takes, and its track and yaw say so."""
    tr = StateTracker(2, ORIGIN)
    tr.on_message(mavlink2.MAVLink_global_position_int_message(
        1000, int(lat_deg * 1e7), int(lon_deg * 1e7), 3_000_000, 3_000_000, 20_000, 0, 0, 0))
    tr.on_message(mavlink2.MAVLink_attitude_message(1000, 0.0, 0.05, 0.0, 0.0, 0.0, 0.0))
    s = tr.state
    a = ORIGIN.to_local(lat_deg, lon_deg, 3000.0)
    b = ORIGIN.to_local(lat_deg + 1e-5, lon_deg, 3000.0)
    step_dir = math.atan2(b[1] - a[1], b[0] - a[0])
    assert s.chi_rad == pytest.approx(step_dir, abs=1e-6)
    assert s.yaw_rad == pytest.approx(step_dir, abs=1e-6)
    assert s.ground_speed_m_s == pytest.approx(200.0)
