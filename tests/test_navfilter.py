"""The navigation filter on analytic trajectories at 200 m/s (straight and a constant-rate
turn): errors bounded by its reported variance, variance growth while GNSS is lost, glitch
detection by innovation gating, the EKF_STATUS_REPORT flags and fields."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from mission.framing import mavlink2
from mission.geodesy import GeoOrigin
from tests.sensor_helpers import level_flight, ned_error_m
from vehicle_sim.navfilter import (EKF_ATTITUDE, EKF_GPS_GLITCHING, EKF_POS_HORIZ_ABS,
                                   EKF_POS_VERT_ABS, EKF_PRED_POS_HORIZ_ABS, EKF_UNINITIALIZED,
                                   EKF_VELOCITY_HORIZ, NavFilter, NavFilterConfig,
                                   ekf_status_report_fields)
from vehicle_sim.plant import Plant, PlantInit
from vehicle_sim.sensors import DEFAULT, IDEAL, SensorSettings, SensorSuite, TruthTracker

TURN = math.radians(3.0)  # rate 1 turn at 200 m/s: bank 47 deg


def fly(params, duration_s, turn_rate=0.0, seed=1, events=(), every=1, **cfg):
    """Run sensors + filter along the trajectory; ``events``: (t_s, {field: value}) sensor
    parameter changes; yields (truth, filter) every ``every`` steps once initialised."""
    settings = SensorSettings(params)
    suite = SensorSuite(settings, seed)
    nav = NavFilter(NavFilterConfig.matched(params, **cfg))
    pending = sorted(events, key=lambda e: e[0])
    for k, tr in enumerate(level_flight(duration_s, turn_rate_rad_s=turn_rate)):
        while pending and tr.t_s >= pending[0][0] - 1e-9:
            settings.configure(**pending.pop(0)[1])
        nav.step(suite.step(tr))
        if nav.initialised and k % every == 0:
            yield tr, nav


def normalised_errors(run, after_s=5.0):
    """Per sample: position N/E/D and velocity N/E/D errors over their reported sigma."""
    out = []
    for tr, nav in run:
        if tr.t_s < after_s:
            continue
        e = ned_error_m(nav.lat_deg, nav.lon_deg, nav.alt_m, tr)
        dv = (nav.vel[0] - tr.vn_m_s, nav.vel[1] - tr.ve_m_s, nav.vel[2] - tr.vd_m_s)
        sig = np.sqrt(np.diag(nav.P)[:6])
        out.append(np.array(e + dv) / sig)
    return np.array(out)


@pytest.mark.parametrize("turn_rate", [0.0, TURN], ids=["straight", "turn"])
@pytest.mark.parametrize("seed", [1, 2])
def test_errors_within_three_sigma(turn_rate, seed):
    z = normalised_errors(fly(DEFAULT, 90.0, turn_rate, seed=seed, every=4))
    coverage = (np.abs(z) <= 3.0).mean(axis=0)
    assert np.all(coverage >= 0.99), coverage
    assert np.all(np.abs(z).max(axis=0) < 4.5)


def test_ideal_sensors_track_the_truth():
    worst = 0.0
    for tr, nav in fly(IDEAL, 20.0, TURN, every=6):
        worst = max(worst, max(abs(x) for x in ned_error_m(nav.lat_deg, nav.lon_deg,
                                                           nav.alt_m, tr)))
    assert worst < 0.02


def test_latency_is_compensated():
    """An ideal receiver 200 ms late in a turn: fixes fused at their epoch are all accepted
    and the estimate stays on the truth (fused as if current they would be 40 m off)."""
    p = dataclasses.replace(IDEAL, gps1_lag_ms=200, gps1_hz=5)
    worst, nav = 0.0, None
    for tr, nav in fly(p, 30.0, TURN, every=6):
        worst = max(worst, max(abs(x) for x in ned_error_m(nav.lat_deg, nav.lon_deg,
                                                           nav.alt_m, tr)))
    assert nav.counters["gnss_pos_rejected"] == 0 and nav.counters["gnss_pos_fused"] > 140
    assert worst < 0.1


def test_gnss_loss_dead_reckons_with_growing_variance():
    lost_at, back_at = 40.0, 70.0
    run = fly(DEFAULT, 90.0, TURN, events=[(lost_at, {"gps1_enable": 0}),
                                           (back_at, {"gps1_enable": 1})], every=12)
    hist = []
    for tr, nav in run:
        e = ned_error_m(nav.lat_deg, nav.lon_deg, nav.alt_m, tr)
        hist.append((tr.t_s, nav.estimate().pos_horiz_var_m2, math.hypot(e[0], e[1]),
                     nav.flags()))
    t, var, err, flags = (np.array(x) for x in zip(*hist))
    lost = (t > lost_at + 0.5) & (t < back_at)
    assert np.all(np.diff(var[lost]) > 0)  # grows monotonically
    assert var[lost][-1] > 10 * var[t < lost_at][-1]
    assert np.all(err[lost] <= 3 * np.sqrt(var[lost]))
    # absolute position good until the aiding timeout, predicted position kept throughout
    assert np.all(flags[t < lost_at] & EKF_POS_HORIZ_ABS)
    assert not np.any(flags[lost & (t > lost_at + 5.5)] & EKF_POS_HORIZ_ABS)
    assert np.all(flags[lost] & EKF_PRED_POS_HORIZ_ABS)
    assert np.all(flags[lost] & EKF_POS_VERT_ABS)  # the baro keeps the height
    recovered = t > back_at + 2.0
    assert np.all(flags[recovered] & EKF_POS_HORIZ_ABS)
    assert var[recovered][-1] < 2 * var[t < lost_at][-1]


def test_loss_beyond_the_prediction_limit_drops_the_predicted_flag():
    run = fly(DEFAULT, 50.0, TURN, events=[(10.0, {"gps1_enable": 0})], every=60,
              pred_pos_limit_m=5.0, vel_limit_m_s=0.3)
    flags = [(tr.t_s, nav.flags()) for tr, nav in run]
    late = [f for t, f in flags if t > 45.0]
    assert late and not any(f & EKF_PRED_POS_HORIZ_ABS for f in late)
    assert not any(f & EKF_VELOCITY_HORIZ for f in late)
    assert all(f & EKF_ATTITUDE for _, f in flags)


def test_glitch_flagged_within_one_second_and_rejected():
    glitch_at = 30.0
    run = fly(DEFAULT, 36.0, TURN, events=[(glitch_at, {"gps1_glitch_lat_deg": 0.002})])
    first_flag, worst = None, 0.0
    for tr, nav in run:
        if nav.flags() & EKF_GPS_GLITCHING and first_flag is None:
            first_flag = tr.t_s
        if tr.t_s > glitch_at:
            e = ned_error_m(nav.lat_deg, nav.lon_deg, nav.alt_m, tr)
            worst = max(worst, abs(e[0]) / math.sqrt(nav.P[0, 0]))
    assert first_flag is not None and glitch_at < first_flag <= glitch_at + 1.0
    assert worst < 4.0  # the 222 m jump was not fused
    assert nav.counters["gnss_pos_rejected"] >= 25
    assert nav.estimate().gnss_glitching


def test_glitch_cleared_when_it_ends_and_reset_when_it_persists():
    run = fly(DEFAULT, 40.0, 0.0, events=[(20.0, {"gps1_glitch_lat_deg": 0.002}),
                                          (23.0, {"gps1_glitch_lat_deg": 0.0})])
    flags = {round(tr.t_s, 3): nav.flags() for tr, nav in run}
    assert flags[22.0] & EKF_GPS_GLITCHING and not flags[25.0] & EKF_GPS_GLITCHING
    reset_s = 4.0
    run = fly(DEFAULT, 40.0, 0.0, events=[(20.0, {"gps1_glitch_lat_deg": 0.002})],
              glitch_reset_s=reset_s)
    for tr, nav in run:
        pass
    assert nav.counters["gnss_resets"] == 1 and not nav.gnss_glitching
    north = ned_error_m(nav.lat_deg, nav.lon_deg, nav.alt_m, tr)[0]
    assert north == pytest.approx(math.radians(0.002) * 6.357e6, rel=0.03)  # follows the GNSS


def test_baro_glitch_rejected_then_reanchored():
    run = fly(DEFAULT, 30.0, 0.0, events=[(15.0, {"baro_glitch_m": 80.0})], every=12)
    worst, during = 0.0, []
    for tr, nav in run:
        if tr.t_s > 15.0:
            worst = max(worst, abs(ned_error_m(nav.lat_deg, nav.lon_deg, nav.alt_m, tr)[2]))
        if 15.5 < tr.t_s < 24.0:
            during.append(ekf_status_report_fields(nav.estimate())["pos_vert_variance"])
    assert min(during) > 1.0  # every sample beyond the gate
    assert worst < 10.0  # the height did not follow the 80 m jump
    # after glitch_reset_s (10 s) of rejections the baro bias is re-anchored and fused again
    assert nav.counters["baro_resets"] == 1
    assert nav.estimate().hgt_test_ratio < 1.0 and nav.flags() & EKF_POS_VERT_ABS


def test_uninitialised_until_the_first_fix():
    p = dataclasses.replace(DEFAULT, gps1_lock_time_s=2.0)
    settings = SensorSettings(p)
    suite = SensorSuite(settings, 1)
    nav = NavFilter(NavFilterConfig.matched(p), origin=GeoOrigin(31.2, 121.5, 0.0))
    states = []
    for tr in level_flight(3.0):
        nav.step(suite.step(tr))
        states.append((tr.t_s, nav.flags(), nav.estimate()))
    assert all(f == EKF_UNINITIALIZED for t, f, _ in states if t < 2.0)
    t, f, est = states[-1]
    assert est.initialised and f & EKF_POS_HORIZ_ABS and not f & EKF_UNINITIALIZED
    assert est.down_m == pytest.approx(-3000.0, abs=10.0)
    assert math.isnan(states[0][2].lat_deg)


def test_ekf_status_report_fields_are_test_ratio_roots():
    for tr, nav in fly(DEFAULT, 10.0, 0.0):
        pass
    est = nav.estimate()
    fields = ekf_status_report_fields(est)
    assert fields["velocity_variance"] == pytest.approx(math.sqrt(est.vel_test_ratio))
    assert fields["pos_horiz_variance"] == pytest.approx(math.sqrt(est.pos_test_ratio))
    assert fields["pos_vert_variance"] == pytest.approx(math.sqrt(est.hgt_test_ratio))
    assert 0.0 <= fields["pos_horiz_variance"] < 1.0
    mavlink2.MAVLink_ekf_status_report_message(**fields)
    assert est.flags & (EKF_ATTITUDE | EKF_VELOCITY_HORIZ | EKF_POS_HORIZ_ABS) == (
        EKF_ATTITUDE | EKF_VELOCITY_HORIZ | EKF_POS_HORIZ_ABS)
    assert est.pos_horiz_var_m2 == pytest.approx(nav.P[0, 0] + nav.P[1, 1])


def test_plant_truth_through_the_tracker_is_dead_reckoned_exactly():
    """The JSBSim plant's states through TruthTracker and ideal sensors: the filter follows
    the plant to a millimetre while it rolls into a turn (the specific force derived from the
    plant's velocity steps integrates back to them)."""
    plant = Plant(PlantInit(31.2, 121.5, 3000.0, 200.0, 0.5), seed=3)
    trim = plant.start()
    tracker, suite = TruthTracker(), SensorSuite(SensorSettings(IDEAL), 3)
    nav = NavFilter(NavFilterConfig.matched(IDEAL))
    worst = 0.0
    for k in range(120 * 8):
        plant.set_controls(0.05 if k < 240 else 0.0, trim.elevator_norm, 0.0,
                           trim.throttle_norm)
        tr = tracker.sample(plant.step())
        nav.step(suite.step(tr))
        if nav.initialised:
            worst = max(worst, max(map(abs, ned_error_m(nav.lat_deg, nav.lon_deg, nav.alt_m,
                                                        tr))))
    assert abs(math.degrees(tr.roll_rad)) > 3.0
    assert worst < 1e-3


def test_an_in_flight_start_does_not_reject_the_receivers_first_fixes():
    """start_at aligns at the truth: the receiver's wander, a few metres at the start, is
    unknown to the filter and must not read as a glitch (it did for ~1 aircraft in 20)."""
    from vehicle_sim.sensors.gnss import GnssFix
    rejected = 0
    for seed in range(40):
        suite = SensorSuite(SensorSettings(DEFAULT), seed, sky_seed=seed // 7)
        nav = NavFilter(NavFilterConfig.matched(DEFAULT))
        for tr in level_flight(10.0):
            r = suite.step(tr)
            if not nav.initialised:
                nav.start_at(GnssFix(tr.t_s, tr.t_s, tr.lat_deg, tr.lon_deg, tr.alt_m,
                                     tr.vn_m_s, tr.ve_m_s, tr.vd_m_s, 3, 16, 1.0, 1.0,
                                     1.5, 2.1, 0.1), r)
            else:
                nav.step(r)
        rejected += nav.counters["gnss_pos_rejected"] + nav.counters["gnss_vel_rejected"]
    assert rejected == 0
