"""The sensor models against their parameters: statistics over long seeded samples, the
fault behaviours, the ideal preset, the parameter table and the YAML loader."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from mission.configio import ConfigError
from mission.framing import mavlink2
from tests.sensor_helpers import level_flight, ned_error_m, still
from vehicle_sim.params import ParamTable
from vehicle_sim.sensors import (DEFAULT, IDEAL, PARAM_NAMES, SensorSettings, SensorSuite,
                                 TruthSample, TruthTracker, gps_raw_int_fields,
                                 load_sensor_params, sensor_param_specs)
from vehicle_sim.sensors.gnss import GNSS_UERE_M, GnssModel
from vehicle_sim.sensors.models import AirspeedModel, BaroModel, ControlNoise, ImuModel
from vehicle_sim.sensors.truth import GRAVITY_M_S2, body_to_ned


def gen(seed: int = 1) -> np.random.Generator:
    return np.random.default_rng(seed)


def settings(**changes) -> SensorSettings:
    return SensorSettings(dataclasses.replace(IDEAL, **changes))


def fixes_at_rest(model: GnssModel, n: int, dt_s: float):
    """``n`` steps of a receiver at rest, ``dt_s`` apart; the fixes it gives."""
    out = []
    for k in range(n):
        f = model.step(still(k * dt_s))
        if f is not None:
            out.append(f)
    return out


def first_fix(model: GnssModel):
    """The first fix of a receiver at rest stepped at 120 Hz (after its lag)."""
    for k in range(240):
        f = model.step(still(k / 120))
        if f is not None:
            return f
    raise AssertionError("no fix in 2 s")


def errors(fixes) -> np.ndarray:
    ref = still(0.0)
    return np.array([ned_error_m(f.lat_deg, f.lon_deg, f.alt_m, ref) for f in fixes])


# --- the ideal preset ------------------------------------------------------------------------
def test_ideal_preset_reports_the_truth_exactly():
    suite = SensorSuite(SensorSettings(IDEAL), seed=3)
    n = 0
    for tr in level_flight(3.0, turn_rate_rad_s=math.radians(3.0)):
        r = suite.step(tr)
        f = r.gnss
        assert f is not None  # a fix at every plant step
        n += 1
        assert (f.time_s, f.lat_deg, f.lon_deg, f.alt_m) == (tr.t_s, tr.lat_deg, tr.lon_deg,
                                                               tr.alt_m)
        assert (f.vn_m_s, f.ve_m_s, f.vd_m_s) == (tr.vn_m_s, tr.ve_m_s, tr.vd_m_s)
        assert r.baro_alt_m == tr.alt_m and r.airspeed_m_s == tr.cas_m_s
        assert tuple(r.gyro_rad_s) == (tr.p_rad_s, tr.q_rad_s, tr.r_rad_s)
        assert tuple(r.accel_m_s2) == (tr.fx_m_s2, tr.fy_m_s2, tr.fz_m_s2)
        assert f.h_acc_m == 0.0 and f.fix_type == 6
    assert n == 361
    assert suite.controls.apply(0.1, -0.2, 0.3, 0.8) == (0.1, -0.2, 0.3, 0.8)


# --- GNSS ------------------------------------------------------------------------------------
@pytest.mark.parametrize("hz", [5, 7, 10])
def test_gnss_fix_rate(hz):
    model = GnssModel(settings(gps1_hz=hz), gen())
    fixes = fixes_at_rest(model, 120 * 60, 1 / 120)
    assert model.last_fix is fixes[-1]
    times = [f.received_s for f in fixes]
    assert abs(len(times) - 60 * hz) <= 1
    gaps = np.diff(times)
    assert abs(gaps.mean() - 1 / hz) < 1e-3
    assert gaps.max() <= 1 / hz + 1 / 120 + 1e-9  # held to the plant step


def test_gnss_latency_reports_the_truth_of_lag_ago():
    model = GnssModel(settings(gps1_hz=5, gps1_lag_ms=200), gen())
    truth = list(level_flight(5.0, turn_rate_rad_s=math.radians(3.0)))
    fixes = [f for f in (model.step(tr) for tr in truth) if f is not None]
    assert fixes[0].received_s >= 0.2 - 1e-9  # no fix before the lag has history
    for f in fixes:
        assert f.time_s == pytest.approx(f.received_s - 0.2, abs=1e-9)
        k = f.time_s * 120
        i0 = int(math.floor(k + 1e-9))
        a, b = truth[i0], truth[min(i0 + 1, len(truth) - 1)]
        w = k - i0
        assert f.lat_deg == pytest.approx(a.lat_deg + w * (b.lat_deg - a.lat_deg), abs=1e-12)
        assert f.vn_m_s == pytest.approx(a.vn_m_s + w * (b.vn_m_s - a.vn_m_s), abs=1e-9)
        now = truth[round(f.received_s * 120)]
        assert ned_error_m(f.lat_deg, f.lon_deg, f.alt_m, now)[0] != pytest.approx(0.0, abs=1.0)


def test_gnss_white_noise_std():
    model = GnssModel(settings(gps1_white_h_m=2.0, gps1_white_v_m=3.0), gen(5))
    e = errors(fixes_at_rest(model, 20000, 1 / 120))
    assert e.mean(axis=0) == pytest.approx([0, 0, 0], abs=0.1)
    assert e.std(axis=0) == pytest.approx([2.0, 2.0, 3.0], rel=0.03)
    lag1 = np.corrcoef(e[:-1, 0], e[1:, 0])[0, 1]
    assert abs(lag1) < 0.03


def test_gnss_wander_is_gauss_markov_with_its_sigma_and_correlation_time():
    tau, dt = 2.0, 0.1
    model = GnssModel(settings(gps1_hz=10, gps1_hnoise_m=2.0, gps1_noise_m=3.0,
                               gps1_wander_tau_s=tau), gen(7))
    e = errors(fixes_at_rest(model, 40000, dt))  # 4000 s = 2000 correlation times
    assert e.std(axis=0) == pytest.approx([2.0 / math.sqrt(2), 2.0 / math.sqrt(2), 3.0],
                                          rel=0.06)
    assert np.sqrt((e[:, 0] ** 2 + e[:, 1] ** 2).mean()) == pytest.approx(2.0, rel=0.06)
    for axis in range(3):
        x = e[:, axis]
        for lag_steps in (1, int(tau / dt)):
            rho = np.corrcoef(x[:-lag_steps], x[lag_steps:])[0, 1]
            assert rho == pytest.approx(math.exp(-lag_steps * dt / tau), abs=0.04)


def test_gnss_velocity_error_uniform_with_verr_amplitude():
    model = GnssModel(settings(gps1_verr_n_m_s=0.3, gps1_verr_e_m_s=0.6, gps1_verr_d_m_s=0.9),
                      gen(2))
    fixes = fixes_at_rest(model, 20000, 1 / 120)
    v = np.array([(f.vn_m_s, f.ve_m_s, f.vd_m_s) for f in fixes])
    amp = np.array([0.3, 0.6, 0.9])
    assert np.all(np.abs(v) <= amp)
    assert v.std(axis=0) == pytest.approx(amp / math.sqrt(3), rel=0.03)
    assert fixes[0].vel_acc_m_s == pytest.approx(math.sqrt((amp ** 2).sum() / 3))


def test_gnss_reported_accuracy_matches_the_noise():
    p = dataclasses.replace(IDEAL, gps1_hnoise_m=1.5, gps1_white_h_m=0.3, gps1_noise_m=2.0,
                            gps1_white_v_m=0.5, gps1_acc_m=0.3, gps1_numsats=14,
                            gps1_fix_type=3)
    f = GnssModel(SensorSettings(p), gen()).step(still(0.0))
    h = math.sqrt(0.3 ** 2 + 1.5 ** 2 + 2 * 0.3 ** 2)
    v = math.sqrt(0.3 ** 2 + 2.0 ** 2 + 0.5 ** 2)
    assert (f.h_acc_m, f.v_acc_m) == (pytest.approx(h), pytest.approx(v))
    assert (f.hdop, f.vdop) == (pytest.approx(h / GNSS_UERE_M), pytest.approx(v / GNSS_UERE_M))
    assert (f.fix_type, f.satellites) == (3, 14)
    raw = gps_raw_int_fields(f)
    assert raw["eph"] == round(100 * h / GNSS_UERE_M) and raw["h_acc"] == round(1000 * h)
    assert abs(raw["lat"] - 31.2e7) < 1000 and raw["satellites_visible"] == 14  # 11 m
    mavlink2.MAVLink_gps_raw_int_message(**{**raw, "alt_ellipsoid": 0, "hdg_acc": 0, "yaw": 0})


def test_gnss_glitch_jumps_the_position_by_its_offset():
    s = settings()
    model = GnssModel(s, gen())
    before = model.step(still(0.0))
    s.configure(gps1_glitch_lat_deg=0.001, gps1_glitch_lon_deg=-0.002, gps1_glitch_alt_m=30.0)
    during = model.step(still(1 / 120))
    assert during.lat_deg - before.lat_deg == pytest.approx(0.001, abs=1e-12)
    assert during.lon_deg - before.lon_deg == pytest.approx(-0.002, abs=1e-12)
    assert during.alt_m - before.alt_m == pytest.approx(30.0)
    s.configure(gps1_glitch_lat_deg=0.0, gps1_glitch_lon_deg=0.0, gps1_glitch_alt_m=0.0)
    assert model.step(still(2 / 120)).lat_deg == before.lat_deg


def test_gnss_velocity_glitch_moves_the_position_with_it():
    s = settings(gps1_hz=10)
    model = GnssModel(s, gen())
    model.step(still(0.0))
    s.configure(gps1_vglitch_n_m_s=2.0)
    fixes = [f for f in (model.step(still(k / 120)) for k in range(1, 1201)) if f]
    assert fixes[-1].vn_m_s == 2.0
    assert ned_error_m(fixes[-1].lat_deg, 121.5, 3000.0, still(0))[0] == pytest.approx(
        2.0 * fixes[-1].received_s, rel=1e-6)  # integrated since the last fix before it
    s.configure(gps1_vglitch_n_m_s=0.0)
    assert model.step(still(10.2)).lat_deg == 31.2


def test_gnss_altitude_drift_and_offset():
    model = GnssModel(settings(gps1_drift_alt_m=5.0, gps1_alt_ofs_m=-7.0), gen())
    for k in range(0, 12000, 600):
        f = model.step(still(k / 120))
        assert f.alt_m - 3000.0 == pytest.approx(-7.0 + 5.0 * math.sin(0.02 * k / 120))


@pytest.mark.parametrize("change", [dict(gps1_enable=0), dict(gps1_fix_type=1),
                                    dict(gps1_lock_time_s=1e6)])
def test_gnss_lost_gives_no_fix_at_the_rate(change):
    model = GnssModel(settings(gps1_hz=5, gps1_numsats=12, **change), gen())
    fixes = fixes_at_rest(model, 1200, 1 / 120)
    assert len(fixes) == 50
    for f in fixes:
        assert f.fix_type == mavlink2.GPS_FIX_TYPE_NO_FIX and f.satellites <= 3
        assert not f.has_position and math.isnan(f.lat_deg) and math.isnan(f.h_acc_m)
    raw = gps_raw_int_fields(fixes[0])
    assert (raw["lat"], raw["lon"], raw["eph"], raw["vel"]) == (0, 0, 65535, 65535)


def test_gnss_lock_time_then_fix():
    model = GnssModel(settings(gps1_hz=5, gps1_lock_time_s=2.0, gps1_fix_type=3), gen())
    fixes = fixes_at_rest(model, 600, 1 / 120)
    first = next(f for f in fixes if f.has_position)
    assert first.received_s == pytest.approx(2.0, abs=1e-9)
    assert all(not f.has_position for f in fixes if f.received_s < 2.0 - 1e-9)


# --- baro, airspeed, IMU, controls ---------------------------------------------------------
def test_baro_noise_drift_glitch_freeze_disable():
    s = settings(baro_rnd_m=0.6)
    baro = BaroModel(s, gen(4))
    e = np.array([baro.step(k / 120, 1000.0) - 1000.0 for k in range(20000)])
    assert np.all(np.abs(e) <= 0.6) and e.std() == pytest.approx(0.6 / math.sqrt(3), rel=0.03)
    s.configure(baro_rnd_m=0.0, baro_drift_m_s=0.5)
    assert baro.step(100.0, 1000.0) == pytest.approx(1050.0)
    s.configure(baro_drift_m_s=0.0, baro_glitch_m=-40.0)
    assert baro.step(101.0, 1000.0) == pytest.approx(960.0)
    s.configure(baro_freeze=1)
    assert baro.step(102.0, 2000.0) == pytest.approx(960.0)
    s.configure(baro_freeze=0, baro_disable=1)
    assert baro.step(103.0, 2000.0) is None


def test_airspeed_noise_fail_freeze():
    s = settings(arspd_rnd_m_s=1.2)
    asp = AirspeedModel(s, gen(6))
    e = np.array([asp.step(200.0) - 200.0 for _ in range(20000)])
    assert e.std() == pytest.approx(1.2 / math.sqrt(3), rel=0.03) and abs(e.mean()) < 0.02
    s.configure(arspd_rnd_m_s=0.0, arspd_fail_m_s=12.0)
    assert asp.step(200.0) == 12.0
    s.configure(arspd_fail_m_s=0.0)
    last = asp.step(180.0)
    s.configure(arspd_freeze=1)
    assert [asp.step(v) for v in (150.0, 250.0)] == [last, last]


def test_imu_bias_and_noise_per_axis():
    s = settings(gyr_rnd_deg_s=0.5, acc_rnd_m_s2=0.2, gyr_bias_x_rad_s=0.01,
                 gyr_bias_y_rad_s=-0.02, gyr_bias_z_rad_s=0.03, acc_bias_x_m_s2=0.1,
                 acc_bias_y_m_s2=-0.2, acc_bias_z_m_s2=0.3)
    imu = ImuModel(s, gen(8))
    g, a = zip(*(imu.step((0.1, 0.0, -0.1), (1.0, 0.0, -GRAVITY_M_S2)) for _ in range(20000)))
    g, a = np.array(g), np.array(a)
    assert g.mean(axis=0) == pytest.approx([0.11, -0.02, -0.07], abs=2e-4)
    assert a.mean(axis=0) == pytest.approx([1.1, -0.2, 0.3 - GRAVITY_M_S2], abs=2e-3)
    assert g.std(axis=0) == pytest.approx([math.radians(0.5) / math.sqrt(3)] * 3, rel=0.03)
    assert a.std(axis=0) == pytest.approx([0.2 / math.sqrt(3)] * 3, rel=0.03)


def test_control_noise_and_bias():
    s = settings(ctl_rnd=0.01, ctl_ail_bias=0.02, ctl_ele_bias=-0.03, ctl_rud_bias=0.04,
                 thr_rnd=0.05, thr_bias=0.1)
    ctl = ControlNoise(s, gen(9))
    out = np.array([ctl.apply(0.0, 0.0, 0.0, 1.0) for _ in range(20000)])
    assert out.mean(axis=0) == pytest.approx([0.02, -0.03, 0.04, 1.1], abs=1e-3)
    assert out.std(axis=0) == pytest.approx(np.array([0.01, 0.01, 0.01, 0.05]) / math.sqrt(3),
                                            rel=0.03)


# --- truth, seeds ------------------------------------------------------------------------------
def test_truth_tracker_specific_force_from_velocity_steps():
    class S:
        pass

    tracker = TruthTracker()
    out = []
    for k in range(3):
        s = S()
        s.t_s, s.lat_deg, s.lon_deg, s.alt_m = k / 120, 31.2, 121.5, 3000.0
        s.vn_m_s, s.ve_m_s, s.vd_m_s = 200.0 + 2.0 * k / 120, 0.0, 0.0
        s.roll_rad, s.pitch_rad, s.yaw_rad = 0.0, 0.0, 0.0
        s.p_rad_s = s.q_rad_s = s.r_rad_s = 0.0
        s.cas_m_s = 200.0
        out.append(tracker.sample(s))
    assert (out[0].fx_m_s2, out[0].fz_m_s2) == (0.0, -GRAVITY_M_S2)
    assert out[2].fx_m_s2 == pytest.approx(2.0) and out[2].fz_m_s2 == pytest.approx(-GRAVITY_M_S2)
    c = body_to_ned(0.2, -0.1, 1.0)
    assert c @ c.T == pytest.approx(np.eye(3))


def _readings(seed: int, params=DEFAULT, n=600):
    suite = SensorSuite(SensorSettings(params), seed)
    return [suite.step(tr) for tr in level_flight(n / 120)]


def test_seeded_streams_repeat_and_are_independent_per_model():
    a, b = _readings(11), _readings(11)
    assert [r.gnss for r in a] == [r.gnss for r in b]
    assert [r.baro_alt_m for r in a] == [r.baro_alt_m for r in b]
    c = _readings(12)
    assert [r.baro_alt_m for r in a] != [r.baro_alt_m for r in c]
    d = _readings(11, dataclasses.replace(DEFAULT, baro_rnd_m=5.0, acc_rnd_m_s2=1.0))
    assert [r.gnss for r in a] == [r.gnss for r in d]


# --- parameters and YAML ---------------------------------------------------------------------
def test_param_specs_names_ranges_and_live_set():
    s = SensorSettings(DEFAULT)
    sent = []
    specs = sensor_param_specs(s)
    names = [p.name for p in specs]
    assert len(names) == len(set(names)) == len(PARAM_NAMES)
    assert all(n.startswith("SIM_") and len(n) <= 16 for n in names)
    table = ParamTable(specs, sent.append)
    assert table.value("SIM_GPS1_HZ") == 5 and table.value("SIM_GPS1_LAG_MS") == 120
    assert table.set_local("SIM_GPS1_ENABLE", 0) and s.cfg.gps1_enable == 0
    assert table.set_local("SIM_GPS1_GLTCH_X", 0.001) and s.cfg.gps1_glitch_lat_deg == 0.001
    assert not table.set_local("SIM_GPS1_HZ", 500)  # out of range
    assert not table.set_local("SIM_GPS1_NUMSATS", 7.5)  # an integer parameter
    assert not table.set_local("SIM_BARO_RND", float("nan"))
    assert s.cfg.gps1_hz == 5 and s.cfg.gps1_numsats == 16
    model = GnssModel(s, gen())
    assert not first_fix(model).has_position  # the set took effect live


def test_yaml_presets_overrides_and_unknown_keys(tmp_path):
    assert load_sensor_params() == DEFAULT  # config/sensors.yaml
    p = tmp_path / "s.yaml"
    p.write_text("preset: ideal\ngps1_hz: 10\nbaro_rnd_m: 0.5\n")
    assert load_sensor_params(p) == dataclasses.replace(IDEAL, gps1_hz=10, baro_rnd_m=0.5)
    p.write_text("gps1_noise: 1.0\n")
    with pytest.raises(ConfigError, match="gps1_noise"):
        load_sensor_params(p)
    p.write_text("gps1_hz: 0\n")
    with pytest.raises(ConfigError, match="gps1_hz"):
        load_sensor_params(p)
    p.write_text("preset: perfect\n")
    with pytest.raises(ConfigError, match="preset"):
        load_sensor_params(p)


def test_default_preset_is_an_m8_class_receiver():
    d = DEFAULT
    assert (d.gps1_hz, d.gps1_lag_ms, d.gps1_fix_type) == (5, 120, 3)
    assert 0.5 <= d.gps1_hnoise_m <= 2.5
    f = first_fix(GnssModel(SensorSettings(d), gen()))
    assert 1.0 < f.h_acc_m < 2.5 and 0.5 < f.hdop < 1.5


def test_truth_sample_defaults_are_level_unaccelerated():
    t = TruthSample(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert (t.fx_m_s2, t.fy_m_s2, t.fz_m_s2) == (0.0, 0.0, -GRAVITY_M_S2)
