"""Onboard NDI behaviour (docs/vehicle.md), flown in lockstep through MAVLink bytes."""

import math

import numpy as np
import pytest

from tests.lockstep import Lockstep
from vehicle_sim.config import load_settings
from vehicle_sim.plant import Atmosphere
from vehicle_sim.vehicle import VehicleSpec

STREAM_EVERY = 6  # send the setpoint at 20 Hz, as a GCS would


def _fly(ls: Lockstep, seconds: float, roll_c: float, pitch_c: float, thrust: float, log=None):
    k = {"n": 0}

    def each(ls):
        if k["n"] % STREAM_EVERY == 0:
            ls.send(ls.attitude_target(roll_c, pitch_c, thrust))
        k["n"] += 1
        if log is not None:
            s = ls.state()
            log.append((ls.t, s.roll_rad, s.pitch_rad, s.beta_rad, s.alt_m, s.tas_m_s))

    ls.run(seconds, each)


def test_level_guided_60s_holds_altitude_and_speed():
    ls = Lockstep()
    trim = ls.vehicle.trim
    log = []
    _fly(ls, 60.0, 0.0, ls.state().pitch_rad, trim.thrust, log)
    a = np.array(log)
    assert np.all(np.abs(a[:, 4] - 3000.0) <= 30.0), (a[:, 4].min(), a[:, 4].max())
    assert np.all(np.abs(a[:, 5] - 200.0) <= 5.0), (a[:, 5].min(), a[:, 5].max())


def _roll_step(spec=None, settings=None, seconds=6.0):
    ls = Lockstep(spec, settings)
    pitch0 = ls.state().pitch_rad
    _fly(ls, 1.0, 0.0, pitch0, ls.vehicle.trim.thrust)
    t0 = ls.t
    log = []
    _fly(ls, seconds, math.radians(45), pitch0 + math.radians(1.0), ls.vehicle.trim.thrust, log)
    a = np.array(log)
    t = a[:, 0] - t0
    roll = np.degrees(a[:, 1])
    return t, roll, np.degrees(a[:, 3])


def test_roll_step_45deg():
    t, roll, beta = _roll_step()
    after = roll[t >= 2.5]
    assert np.all(np.abs(after - 45.0) <= 3.0), after.min()
    assert roll.max() <= 45.0 * 1.10
    assert np.all(np.abs(beta) <= 2.0), np.abs(beta).max()


@pytest.mark.parametrize("scale", [0.8, 1.2])
def test_roll_step_with_model_mismatch(scale):
    """The onboard model's control effectiveness off by 20 %: the INDI still tracks."""
    s = load_settings()
    ndi = s.ndi
    import dataclasses
    s = dataclasses.replace(s, ndi=dataclasses.replace(
        ndi, fast=dataclasses.replace(ndi.fast, effectiveness_scale=scale)))
    t, roll, beta = _roll_step(settings=s)
    assert np.all(np.abs(roll[t >= 2.5] - 45.0) <= 3.0)
    assert roll.max() <= 45.0 * 1.10


def test_pitch_step_5deg():
    ls = Lockstep()
    pitch0 = ls.state().pitch_rad
    _fly(ls, 1.0, 0.0, pitch0, ls.vehicle.trim.thrust)
    t0 = ls.t
    log = []
    target = pitch0 + math.radians(5.0)
    _fly(ls, 5.0, 0.0, target, 0.45, log)
    a = np.array(log)
    t = a[:, 0] - t0
    err = np.degrees(a[:, 2] - target)
    assert np.all(np.abs(err[t >= 3.0]) <= 0.5), np.abs(err[t >= 3.0]).max()


def test_roll_tracking_in_moderate_turbulence():
    spec = VehicleSpec(sysid=1, atmosphere=Atmosphere(turbulence="moderate"), seed=7)
    ls = Lockstep(spec)
    pitch0 = ls.state().pitch_rad
    log = []
    # a slow roll doublet: +30 deg, -30 deg, level
    for roll_deg in (30.0, -30.0, 0.0):
        _fly(ls, 10.0, math.radians(roll_deg), pitch0, ls.vehicle.trim.thrust + 0.02, log)
    a = np.array(log)
    # judge tracking after each step's transient (2.5 s after each change)
    t = a[:, 0] - a[0, 0]
    target = np.where(t < 10, 30.0, np.where(t < 20, -30.0, 0.0))
    settled = (t % 10.0) >= 2.5
    err = np.degrees(a[:, 1])[settled] - target[settled]
    rms = float(np.sqrt(np.mean(err ** 2)))
    assert rms <= 2.0, rms
    # and the turbulence is really there: the sideslip jitters from step to step (the spread
    # of its step-to-step change is 0.003 degrees over the same doublet in calm air, 0.06 here)
    assert np.diff(np.degrees(a[:, 3])).std() > 0.02
