"""What the autopilot and the telemetry know of the aircraft (docs/vehicle.md, "Sensors and
the navigation estimate").

With ideal sensors (every ``SIM_*`` parameter at its ideal value) that is the plant's truth
itself, the same object, so such a flight is the flight without sensor models bit for bit.
Otherwise every plant step feeds the truth to the sensor models (:class:`SensorSuite`) and
their readings to the navigation filter (:class:`NavFilter`), and :attr:`Navigation.state`
is a :class:`PlantState` the autopilot and the telemetry read as they read the truth:

- position and NED velocity: the filter's estimate (the truth until its first 3-D fix);
- body rates: the gyro, low-passed at :data:`GYRO_FILTER_HZ` (ArduPlane's INS_GYRO_FILTER)
  and less its bias estimate; attitude: the truth (this version has no attitude estimator, so
  the bias is estimated against the true rates over :data:`GYRO_BIAS_TAU_S`, as the EKF
  estimates it against the attitude it fuses);
- calibrated airspeed: the airspeed sensor; true airspeed and dynamic pressure scaled with it
  (``tas = tas_true cas / cas_true``, ``qbar = qbar_true (cas / cas_true)^2``);
- angle of attack, sideslip, load factor, surfaces, fuel: the truth (what the onboard model
  reads from the airframe).

Setting a parameter away from ideal while flying switches to the sensors on the next step;
setting every one back returns to the truth. The filter starts aligned on the truth of its
first step (an aircraft that starts in flight, or switches to its sensors, has a converged
estimate), then runs on the sensors alone.
The control-input noise (``SIM_CTL_*``, ``SIM_THR_*``) is applied to the commands before the
plant takes them.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from mission.framing import mavlink2
from mission.geodesy import GeoOrigin

from .navfilter import NavEstimate, NavFilter, NavFilterConfig
from .plant import Plant, PlantState
from .sensors import IDEAL, GnssFix, SensorParams, SensorSettings, SensorSuite, TruthTracker

_WARNING, _INFO = mavlink2.MAV_SEVERITY_WARNING, mavlink2.MAV_SEVERITY_INFO
GYRO_FILTER_HZ = 20.0  # ArduPlane's INS_GYRO_FILTER default
GYRO_BIAS_TAU_S = 30.0  # the gyro-bias estimate's time constant


class Navigation:
    """One aircraft's sensors and navigation estimate. ``seed``: the aircraft's seed (the
    scenario's seed + its sysid, as its turbulence); ``sky_seed``: the flight's (the GNSS
    wander every aircraft of the flight shares)."""

    def __init__(self, plant: Plant, params: SensorParams, seed: int, origin: GeoOrigin,
                 sky_seed: int | None = None):
        self.plant = plant
        self.settings = SensorSettings(params)
        self.origin = origin
        self.suite = SensorSuite(self.settings, seed, sky_seed)
        self._truth = TruthTracker()
        self.filter: NavFilter | None = None
        self.estimate: NavEstimate | None = None  # the latest, with sensors; None: the truth
        self._cfg_seen: SensorParams | None = None
        self._ideal = True
        self._nav = PlantState()
        self.state: PlantState = plant.state
        self._gyro_lp: np.ndarray | None = None  # the filtered gyro (rad/s), its bias estimate
        self._gyro_bias = np.zeros(3)
        self._glitching = False  # what :meth:`news` last reported
        self._fix_ok = True
        self._check_cfg()

    @property
    def ideal(self) -> bool:
        """Every sensor parameter at its ideal value: the truth is flown and reported."""
        self._check_cfg()
        return self._ideal

    @property
    def last_fix(self) -> GnssFix | None:
        """The receiver's latest fix (None with ideal sensors or before the first)."""
        return None if self._ideal else self.suite.gnss.last_fix

    def _check_cfg(self) -> None:
        cfg = self.settings.cfg
        if cfg is self._cfg_seen:
            return
        self._cfg_seen = cfg
        self._ideal = cfg == IDEAL
        if self._ideal:
            self.filter, self.estimate, self._gyro_lp = None, None, None
        elif self.filter is None:
            self.filter = NavFilter(NavFilterConfig.matched(cfg), self.origin)
        else:  # the filter's noise model follows the sensors' parameters
            self.filter.cfg = NavFilterConfig.matched(cfg)

    def controls(self, aileron: float, elevator: float, rudder: float, throttle: float
                 ) -> tuple[float, float, float, float]:
        """The commands as the actuators receive them (control-input noise and bias)."""
        if self._ideal:
            return aileron, elevator, rudder, throttle
        return self.suite.controls.apply(aileron, elevator, rudder, throttle)

    def update(self) -> PlantState:
        """After a plant step: sample the sensors, run the filter, refresh :attr:`state`."""
        self._check_cfg()
        truth = self.plant.state
        if self._ideal:
            self.state = truth
            return truth
        readings = self.suite.step(self._truth.sample(truth))
        if not self.filter.initialised:
            self.filter.start_at(self._aligned_fix(truth), readings)
        else:
            self.filter.step(readings)
        est = self.estimate = self.filter.estimate()
        nav = self._nav
        for f in _FIELDS:
            setattr(nav, f, getattr(truth, f))
        if est.initialised:
            nav.lat_deg, nav.lon_deg, nav.alt_m = est.lat_deg, est.lon_deg, est.alt_m
            nav.vn_m_s, nav.ve_m_s, nav.vd_m_s = est.vn_m_s, est.ve_m_s, est.vd_m_s
        p, q, r = self._rates(readings.gyro_rad_s, truth)
        nav.p_rad_s, nav.q_rad_s, nav.r_rad_s = p, q, r
        if truth.cas_m_s > 1.0:
            k = readings.airspeed_m_s / truth.cas_m_s
            nav.cas_m_s, nav.tas_m_s = readings.airspeed_m_s, truth.tas_m_s * k
            nav.qbar_pa = truth.qbar_pa * k * k
        self.state = nav
        return nav

    def news(self) -> list[tuple[int, str]]:
        """(MAV_SEVERITY, text) of the navigation events since the last call, as ArduPlane
        announces them: a GNSS glitch and its end, a lost 3-D fix and its return."""
        out: list[tuple[int, str]] = []
        if self._ideal:
            self._glitching, self._fix_ok = False, True
            return out
        glitching = self.estimate is not None and self.estimate.gnss_glitching
        if glitching != self._glitching:
            self._glitching = glitching
            out.append((_WARNING, "GPS Glitch") if glitching else (_INFO, "GPS Glitch cleared"))
        fix = self.suite.gnss.last_fix
        fix_ok = fix is None or fix.fix_type >= 3
        if fix_ok != self._fix_ok:
            self._fix_ok = fix_ok
            out.append((_INFO, "GPS 1: 3D fix") if fix_ok else (_WARNING, "GPS 1: lost fix"))
        return out

    def _aligned_fix(self, truth: PlantState) -> GnssFix:
        """The fix a flight starts from (:meth:`NavFilter.start_at`): the truth now, with the
        receiver's reported accuracies."""
        p = self.settings.cfg
        h_acc = math.hypot(p.gps1_hnoise_m, p.gps1_own_h_m)
        v_acc = math.hypot(p.gps1_noise_m, p.gps1_own_v_m)
        return GnssFix(truth.t_s, truth.t_s, truth.lat_deg, truth.lon_deg, truth.alt_m,
                       truth.vn_m_s, truth.ve_m_s, truth.vd_m_s, 3, p.gps1_numsats, 1.0, 1.0,
                       h_acc, v_acc, 0.1)

    def _rates(self, gyro: np.ndarray, truth: PlantState) -> tuple[float, float, float]:
        """Body rates (rad/s) from the gyro: low-passed, less the bias estimate."""
        dt = self.plant.dt_s
        if self._gyro_lp is None:
            self._gyro_lp = np.array(gyro, dtype=float)
            self._gyro_bias[:] = 0.0
        else:
            self._gyro_lp += dt / (1.0 / (2.0 * math.pi * GYRO_FILTER_HZ) + dt) * (
                gyro - self._gyro_lp)
        true_rates = np.array([truth.p_rad_s, truth.q_rad_s, truth.r_rad_s])
        self._gyro_bias += dt / (GYRO_BIAS_TAU_S + dt) * (gyro - true_rates - self._gyro_bias)
        p, q, r = self._gyro_lp - self._gyro_bias
        return float(p), float(q), float(r)


_FIELDS = tuple(f.name for f in dataclasses.fields(PlantState))
