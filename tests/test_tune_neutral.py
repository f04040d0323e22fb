"""Neutral starts of `formation tune` (tools/tuning/neutral.py; docs/tuning.md, "Neutral starts").

These check the design's mechanism (units, positivity, how it scales with the condition and the
steps), never how a flight turns out.
"""

from __future__ import annotations

import dataclasses
import math

import pytest

from gcs import controllers as C
from mission.angles import G0_M_S2
from tools.tuning import neutral as N
from tools.tuning import tune as T
from tools.tuning.protocol import load_training_set


def _aircraft(**kw) -> N.Aircraft:
    base = dict(speed_m_s=200.0, thrust_trim=0.3, accel_full_m_s2=11.0, decel_idle_m_s2=2.4,
                lift_accel_per_rad_m_s2=200.0, alpha_trim_rad=0.03, roll_bandwidth_rad_s=3.0,
                pitch_bandwidth_rad_s=2.0)
    return N.Aircraft(**{**base, **kw})


CMD = N.CommandRanges(0.0, 1.0, 1.0472, -0.0349, 0.1745)
STEPS = N.TypicalSteps(200.0, 300.0, 50.0)


def _design(ac=None, steps=STEPS, speed=200.0):
    ac = ac or _aircraft(speed_m_s=speed)
    return N.design(ac, CMD, steps, N.FlightCondition(3000.0, speed))


def test_axis_design_is_critically_damped_and_fills_the_headroom_at_the_step():
    a = N.axis_design(200.0, 8.0, 0.3)
    assert a.bandwidth_rad_s == pytest.approx(math.sqrt(8.0 * 0.3 / 200.0))
    assert a.kp * a.step_m == pytest.approx(a.headroom)             # kp s = u: never saturated
    # inertia e'' + b kd e' + b kp e = 0: omega^2 = b kp / m, 2 zeta omega = b kd / m
    assert math.sqrt(a.plant_gain * a.kp / a.inertia) == pytest.approx(a.bandwidth_rad_s)
    zeta = a.plant_gain * a.kd_total / (2 * a.inertia * a.bandwidth_rad_s)
    assert zeta == pytest.approx(N.DAMPING_RATIO)
    assert a.kp / a.ki == pytest.approx(N.PI_RATIO / a.bandwidth_rad_s)   # T_i = PI_RATIO / omega
    four = N.axis_design(800.0, 8.0, 0.3)                             # 4x the step: omega / 2
    assert four.bandwidth_rad_s == pytest.approx(a.bandwidth_rad_s / 2)
    assert four.kp == pytest.approx(a.kp / 4)
    capped = N.axis_design(200.0, 8.0, 0.3, max_bandwidth_rad_s=0.05)
    assert capped.bandwidth_rad_s == 0.05 and capped.kp * capped.step_m < capped.headroom
    heavy = N.axis_design(200.0, 8.0, 0.3, inertia=1.2)
    assert heavy.kp * heavy.step_m == pytest.approx(0.3)              # the same command at the step
    assert heavy.bandwidth_rad_s == pytest.approx(a.bandwidth_rad_s / math.sqrt(1.2))
    with pytest.raises(ValueError):
        N.axis_design(0.0, 8.0, 0.3)


def test_thrust_side_is_the_side_with_less_acceleration():
    d = _design(_aircraft(thrust_trim=0.3, accel_full_m_s2=11.0, decel_idle_m_s2=2.4))
    assert d.x.headroom == pytest.approx(0.3) and d.x.plant_gain == pytest.approx(2.4 / 0.3)
    assert d.x.bandwidth_rad_s == pytest.approx(math.sqrt(2.4 / STEPS.x_m))   # a / s
    d = _design(_aircraft(thrust_trim=0.8, accel_full_m_s2=1.0, decel_idle_m_s2=5.0))
    assert d.x.headroom == pytest.approx(0.2) and d.x.plant_gain == pytest.approx(1.0 / 0.2)


def test_lateral_design_is_g_per_rad_and_its_damping_channel_scales_with_speed():
    slow, fast = _design(speed=160.0), _design(speed=240.0)
    assert slow.y.plant_gain == fast.y.plant_gain == pytest.approx(G0_M_S2)
    assert slow.y.kp == pytest.approx(fast.y.kp)                      # independent of V
    gs, gf = N.pid_gains(slow), N.pid_gains(fast)
    # V e_chi = de_y/dt: the chi channel's gain is the lateral damping times V
    assert gf["pid:chi.kp"] / gs["pid:chi.kp"] == pytest.approx(240.0 / 160.0)
    assert gs["pid:chi.kp"] == pytest.approx((1 - N.DAMPING_SHARE) * slow.y.kd_total * 160.0)
    assert gf["pid:gamma.kp"] / gs["pid:gamma.kp"] == pytest.approx(240.0 / 160.0)
    assert gs["pid:mu.kp"] == N.BANK_FEEDBACK
    assert slow.y.bandwidth_rad_s <= 3.0 / N.SEPARATION


def test_vertical_design_scales_with_the_lift_per_rad():
    lo = _design(_aircraft(lift_accel_per_rad_m_s2=200.0))
    hi = _design(_aircraft(lift_accel_per_rad_m_s2=800.0))
    assert lo.z.bandwidth_rad_s == hi.z.bandwidth_rad_s == pytest.approx(2.0 / N.SEPARATION)
    assert lo.z.kp / hi.z.kp == pytest.approx(4.0)                    # kp = omega^2 / b
    assert lo.z.headroom == pytest.approx(0.03 + 0.0349)              # alpha trim to alpha min


def test_the_aircraft_at_a_condition_follows_the_physics():
    rho0, a0 = N.isa(0.0)
    assert rho0 == pytest.approx(1.225, rel=1e-3) and a0 == pytest.approx(340.3, rel=1e-3)
    assert N.isa(11_000.0)[0] == pytest.approx(0.3639, rel=2e-3)
    base = N.aircraft_at(N.FlightCondition(3000.0, 200.0))
    for f in dataclasses.fields(base):
        assert getattr(base, f.name) > 0.0, f.name
    assert 0.0 < base.thrust_trim < 1.0
    faster = N.aircraft_at(N.FlightCondition(3000.0, 240.0))
    higher = N.aircraft_at(N.FlightCondition(6000.0, 200.0))
    # qbar S CL_alpha / m: as rho V^2, but for the lift slope, which moves with Mach and alpha
    assert faster.lift_accel_per_rad_m_s2 / base.lift_accel_per_rad_m_s2 == pytest.approx(
        (240.0 / 200.0) ** 2, rel=0.15)
    assert higher.lift_accel_per_rad_m_s2 / base.lift_accel_per_rad_m_s2 == pytest.approx(
        N.isa(6000.0)[0] / N.isa(3000.0)[0], rel=0.15)
    rho, _ = N.isa(3000.0)
    cl_alpha = base.lift_accel_per_rad_m_s2 * 15_073.0 / (0.5 * rho * 200.0 ** 2 * 56.485)
    assert 2.0 < cl_alpha < 5.0                                 # per rad: a swept wing's slope
    assert faster.alpha_trim_rad < base.alpha_trim_rad < higher.alpha_trim_rad
    assert higher.accel_full_m_s2 < base.accel_full_m_s2          # less thrust in thinner air


def test_training_condition_and_steps_are_the_training_sets_medians(tmp_path):
    training = load_training_set()
    cond, steps = N.training_condition(training), N.typical_steps(training)
    assert (cond.alt_m, cond.speed_m_s) == (3500.0, 195.0)
    assert (steps.x_m, steps.y_m, steps.z_m) == (200.0, 325.0, 50.0)
    one = tmp_path / "one.yaml"                  # no dh step: the altitude dispersion instead
    one.write_text("name: one\nruns:\n  - {scenario: trio_east_3800, seed: 1, "
                   "dispersion_alt_m: 8.0}\n")
    steps = N.typical_steps(load_training_set(one))
    assert steps.z_m == 8.0 and steps.x_m == 300.0 and steps.y_m == 600.0


def test_fc_scalings_are_the_designs_scales():
    d = _design()
    g, ch = N.pid_gains(d), N.fc_channels(d)
    assert set(ch) == set(C.CHANNELS)
    for axis in "xyz":
        a = getattr(d, axis)
        assert ch[axis]["e_max"] == a.step_m
        assert ch[axis]["ec_max"] == pytest.approx(a.step_m * a.bandwidth_rad_s / math.e)
        for k in ("kp", "ki", "kd"):
            assert ch[axis][f"d{k}_max"] == pytest.approx(N.FUZZY_SHARE * g[f"pid:{axis}.{k}"])
    assert ch["v"]["e_max"] == pytest.approx(d.x.peak_rate)
    assert ch["chi"]["e_max"] == pytest.approx(d.y.peak_rate / d.condition.speed_m_s)
    for c in ch.values():
        assert c["e_max"] > 0 and c["ec_max"] > 0 and min(c.values()) >= 0


def test_neutral_starts_build_every_controller_and_affc_is_the_fc(tmp_path):
    training = load_training_set()
    installed = T.load_configs()
    pid, d = T.start_configs("pid", "neutral", training, installed)
    assert {p: T.get_param(pid, p) for p in T.PARAMS["pid"]} == pytest.approx(N.pid_gains(d))
    assert pid["fc"] == installed["fc"]                            # only the kind's layer
    fc, _ = T.start_configs("fc", "neutral", training, installed)
    assert fc["pid"] == installed["pid"]
    assert fc["fc"]["channels"]["x"]["e_max"] == 200.0
    affc, _ = T.start_configs("affc", "neutral", training, installed)
    assert (T.get_param(affc, "affc:factor_center"), T.get_param(affc, "affc:factor_spread")) \
        == (1.0, 0.0)
    assert T.start_configs("pid", "installed", training, installed)[0] == installed
    with pytest.raises(ValueError):
        T.start_configs("pid", "paper", training, installed)
    for cfgs in (pid, fc, affc):
        files = dict(T.controller_files(cfgs))
        for kind in T.KINDS:
            C.make_controller(kind, 2, files=files)
    files = dict(T.controller_files(affc))
    fcc, afc = C.make_controller("fc", 3, files=files), C.make_controller("affc", 3, files=files)
    e = [[400.0, -300, 60, 5, 0.02, 0.1, 0.2], [5.0, 1, -2, 0.5, 0.0, 0.01, 0.0],
         [-50.0, 80, 0, -2, -0.01, -0.05, 0.3]]
    ec = [[-20.0, 10, 3, 1, 0.01, 0.02, 0.1], [0.0] * 7, [4.0, -6, 1, 0, 0, 0, -0.2]]
    import numpy as np
    for a, b in zip(fcc.gains(np.array(e), np.array(ec)), afc.gains(np.array(e), np.array(ec))):
        np.testing.assert_array_equal(np.broadcast_to(a, (3, 7)), b)   # f = 1: exactly the FC
