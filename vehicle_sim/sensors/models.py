"""The barometer, airspeed, IMU and control-input models (ArduPilot SITL's meanings: the
``*_RND`` noises are uniform on +-amplitude, as SITL's ``rand_float()`` draws them).

Every model reads its :class:`SensorSettings` at each sample (live parameters) and draws from
its own generator, a fixed count of numbers per sample whatever the parameters are.
"""

from __future__ import annotations

import math

import numpy as np

from .settings import SensorSettings

_BLOCK = 1024  # uniform draws fetched at once (a generator call costs more than its numbers)


class _Uniform:
    """Uniform numbers on [-1, 1) from ``rng``, ``width`` per draw, fetched in blocks."""

    def __init__(self, rng: np.random.Generator, width: int):
        self._rng = rng
        self._width = width
        self._buf = np.empty((0, width))
        self._i = 0

    def draw(self) -> np.ndarray:
        if self._i >= len(self._buf):
            self._buf = self._rng.uniform(-1.0, 1.0, (_BLOCK, self._width))
            self._i = 0
        row = self._buf[self._i]
        self._i += 1
        return row


class BaroModel:
    """Barometric altitude (m AMSL): truth + ``SIM_BARO_DRIFT`` x t + uniform
    +-``SIM_BARO_RND`` + ``SIM_BARO_GLITCH``; None while ``SIM_BARO_DISABLE``; the last value
    while ``SIM_BARO_FREEZE``."""

    def __init__(self, settings: SensorSettings, rng: np.random.Generator):
        self.settings = settings
        self._u = _Uniform(rng, 1)
        self._last: float | None = None

    def step(self, t_s: float, alt_m: float) -> float | None:
        p = self.settings.cfg
        u = self._u.draw()[0]
        if p.baro_disable:
            return None
        if p.baro_freeze and self._last is not None:
            return self._last
        self._last = alt_m + p.baro_drift_m_s * t_s + p.baro_rnd_m * u + p.baro_glitch_m
        return self._last


class AirspeedModel:
    """Airspeed (m/s, calibrated): truth + uniform +-``SIM_ARSPD_RND``; with a nonzero
    ``SIM_ARSPD_FAIL`` the sensor reads that value (plus the noise, as ArduPilot); while
    ``SIM_ARSPD_FREEZE`` it keeps its last reading."""

    def __init__(self, settings: SensorSettings, rng: np.random.Generator):
        self.settings = settings
        self._u = _Uniform(rng, 1)
        self._last: float | None = None

    def step(self, cas_m_s: float) -> float:
        p = self.settings.cfg
        u = self._u.draw()[0]
        if p.arspd_freeze and self._last is not None:
            return self._last
        base = p.arspd_fail_m_s if p.arspd_fail_m_s != 0.0 else cas_m_s
        self._last = max(base + p.arspd_rnd_m_s * u, 0.0)
        return self._last


class ImuModel:
    """Gyro (rad/s) and accelerometer (specific force, m/s/s), body axes: truth + constant bias
    ``SIM_GYR1_BIAS_*`` / ``SIM_ACC1_BIAS_*`` + uniform +-``SIM_GYR1_RND`` (deg/s) /
    ``SIM_ACC1_RND`` per axis and sample."""

    def __init__(self, settings: SensorSettings, rng: np.random.Generator):
        self.settings = settings
        self._u = _Uniform(rng, 6)

    def step(self, gyro_rad_s, accel_m_s2) -> tuple[np.ndarray, np.ndarray]:
        """(gyro, accel) measured from the true body rates and specific force (3-vectors)."""
        p = self.settings.cfg
        u = self._u.draw()
        g_amp = math.radians(p.gyr_rnd_deg_s)
        gyro = np.array([gyro_rad_s[0] + p.gyr_bias_x_rad_s + g_amp * u[0],
                         gyro_rad_s[1] + p.gyr_bias_y_rad_s + g_amp * u[1],
                         gyro_rad_s[2] + p.gyr_bias_z_rad_s + g_amp * u[2]])
        a_amp = p.acc_rnd_m_s2
        accel = np.array([accel_m_s2[0] + p.acc_bias_x_m_s2 + a_amp * u[3],
                          accel_m_s2[1] + p.acc_bias_y_m_s2 + a_amp * u[4],
                          accel_m_s2[2] + p.acc_bias_z_m_s2 + a_amp * u[5]])
        return gyro, accel


class ControlNoise:
    """Noise and bias on the applied commands: surfaces (normalised -1..1) get uniform
    +-``SIM_CTL_RND`` and their ``SIM_CTL_*_BIAS``, the throttle (JSBSim 0..2) uniform
    +-``SIM_THR_RND`` and ``SIM_THR_BIAS``. The plant clips the result to the travel."""

    def __init__(self, settings: SensorSettings, rng: np.random.Generator):
        self.settings = settings
        self._u = _Uniform(rng, 4)

    def apply(self, aileron_norm: float, elevator_norm: float, rudder_norm: float,
              throttle_norm: float) -> tuple[float, float, float, float]:
        """The commands as the actuators receive them."""
        p = self.settings.cfg
        u = self._u.draw()
        r = p.ctl_rnd
        return (aileron_norm + p.ctl_ail_bias + r * float(u[0]),
                elevator_norm + p.ctl_ele_bias + r * float(u[1]),
                rudder_norm + p.ctl_rud_bias + r * float(u[2]),
                throttle_norm + p.thr_bias + p.thr_rnd * float(u[3]))
