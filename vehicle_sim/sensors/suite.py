"""One aircraft's sensors: every model with its own random stream, stepped with the truth."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .gnss import GnssFix, GnssModel
from .models import AirspeedModel, BaroModel, ControlNoise, ImuModel
from .settings import SensorSettings
from .truth import TruthSample

# the order of the models' child streams: adding a model appends, never reorders
_STREAMS = ("gnss", "baro", "airspeed", "imu", "controls")
_SKY_STREAM = 0x5C1  # the flight's common GNSS wander: its own child of the flight's seed


@dataclass(frozen=True, slots=True)
class SensorReadings:
    """What the sensors report at one plant step ``t_s`` (s): a GNSS fix or None between fixes;
    baro altitude (m AMSL) or None when disabled; airspeed (m/s); gyro (rad/s) and specific
    force (m/s/s) in body axes; and the attitude (rad) the filter uses (the truth in this
    version: there is no attitude estimator)."""

    t_s: float
    gnss: GnssFix | None
    baro_alt_m: float | None
    airspeed_m_s: float
    gyro_rad_s: np.ndarray
    accel_m_s2: np.ndarray
    roll_rad: float
    pitch_rad: float
    yaw_rad: float


class SensorSuite:
    """The sensors of one aircraft. ``seed``: the aircraft's seed (scenario seed + sysid, as the
    plant's turbulence); each model draws from its own child of ``SeedSequence(seed)``, so a
    parameter of one model never changes another's noise. ``sky_seed``: the flight's base
    seed, the same for every aircraft: the GNSS wander they share (None: their own)."""

    def __init__(self, settings: SensorSettings, seed: int, sky_seed: int | None = None):
        self.settings = settings
        children = np.random.SeedSequence(seed).spawn(len(_STREAMS))
        gens = {name: np.random.default_rng(ss) for name, ss in zip(_STREAMS, children)}
        sky = None if sky_seed is None else np.random.default_rng(
            np.random.SeedSequence(sky_seed, spawn_key=(_SKY_STREAM,)))
        self.gnss = GnssModel(settings, gens["gnss"], sky)
        self.baro = BaroModel(settings, gens["baro"])
        self.airspeed = AirspeedModel(settings, gens["airspeed"])
        self.imu = ImuModel(settings, gens["imu"])
        self.controls = ControlNoise(settings, gens["controls"])

    def step(self, truth: TruthSample) -> SensorReadings:
        """Sample every sensor at ``truth.t_s``."""
        gyro, accel = self.imu.step((truth.p_rad_s, truth.q_rad_s, truth.r_rad_s),
                                    (truth.fx_m_s2, truth.fy_m_s2, truth.fz_m_s2))
        return SensorReadings(truth.t_s, self.gnss.step(truth),
                              self.baro.step(truth.t_s, truth.alt_m),
                              self.airspeed.step(truth.cas_m_s), gyro, accel,
                              truth.roll_rad, truth.pitch_rad, truth.yaw_rad)
