"""The GNSS receiver model, with ArduPilot SITL's meanings (libraries/SITL/SIM_GPS.cpp):

- **rate**: a fix every ``1 / SIM_GPS1_HZ`` s of simulation time, nothing in between (the
  first step gives the first fix);
- **latency**: a fix delivered at ``t`` reports the truth of ``t - SIM_GPS1_LAG_MS``,
  interpolated between the plant steps around it (as SIM_GPS.cpp's ``interpolate_data``);
- **position error** = a correlated wander + white noise + the deterministic terms: the wander
  is a first-order Gauss-Markov process per axis with correlation time ``SIM_GPS1_TAU_S``,
  horizontal RMS radius ``SIM_GPS1_HNSE`` (sigma ``HNSE / sqrt 2`` per axis) and vertical sigma
  ``SIM_GPS1_NOISE`` (ArduPilot draws the same amplitudes as a deterministic 12.6 s circle and
  sine, the same for every vehicle; a random process of that size is what a receiver's error
  looks like and what a filter can be tested against). That wander is the sky's: satellite
  orbits and clocks and the atmosphere's delays, common to receivers a few kilometres apart,
  so it is drawn from the flight's ``sky`` generator, the same for every aircraft of a flight
  (as long as they share their fix rate); each receiver adds its own wander (multipath,
  tracking noise) of RMS radius ``SIM_GPS1_OWN_H`` and vertical sigma ``SIM_GPS1_OWN_V`` from
  its own generator, with the same correlation time; white noise ``SIM_GPS1_WHT_H`` / ``_WHT_V`` per fix; the altitude
  sine ``SIM_GPS1_DRFTALT`` (0.02 rad/s) and offset ``SIM_GPS1_ALT_OFS``; the glitch
  ``SIM_GPS1_GLTCH_X/Y/Z`` (deg of latitude, deg of longitude, m) added after the lag, as
  ArduPilot does;
- **velocity error**: uniform on +-``SIM_GPS1_VERR_X/Y/Z`` per axis, plus the velocity glitch
  ``SIM_GPS1_GLTV_*``, whose integral also moves the reported position (cleared when it is
  set back to zero);
- **lost**: with ``SIM_GPS1_ENABLE`` 0, before ``SIM_GPS1_LCKTIME``, or a ``SIM_GPS1_FIXTYPE``
  below 2, fixes keep coming at the rate with ``fix_type`` NO_FIX, 3 satellites at most, and
  no position or velocity (NaN).

The reported quality is the model's own: ``h_acc`` is the RMS horizontal error radius,
``sqrt(ACC^2 + HNSE^2 + 2 WHT_H^2)``; ``v_acc`` = ``sqrt(ACC^2 + NOISE^2 + WHT_V^2)``;
``vel_acc`` the RMS 3-D velocity error ``sqrt(sum VERR^2 / 3)``; HDOP and VDOP are those
accuracies over a user-range error of :data:`GNSS_UERE_M`.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from .settings import SensorSettings
from .truth import TruthSample, offset_deg

GNSS_UERE_M = 1.5  # 1-sigma user-range error (m) of a single-band receiver: accuracy = DOP x this
NO_FIX_DOP = 99.99
GPS_FIX_TYPE_NO_FIX = 1
_HISTORY_S = 1.2  # truth kept for the lag (SIM_GPS1_LAG_MS <= 1000)


@dataclass(frozen=True, slots=True)
class GnssFix:
    """One receiver output. ``time_s``: the epoch it describes (s, simulation time; delivery
    time minus the lag); ``received_s``: when it was delivered. Position lat/lon (deg), alt (m
    AMSL), NED velocity (m/s): NaN without a fix. ``fix_type`` as MAVLink GPS_FIX_TYPE;
    ``hdop``/``vdop`` unitless; ``h_acc_m``/``v_acc_m``/``vel_acc_m_s`` the reported 1-sigma
    accuracies (NaN without a fix)."""

    time_s: float
    received_s: float
    lat_deg: float
    lon_deg: float
    alt_m: float
    vn_m_s: float
    ve_m_s: float
    vd_m_s: float
    fix_type: int
    satellites: int
    hdop: float
    vdop: float
    h_acc_m: float
    v_acc_m: float
    vel_acc_m_s: float

    @property
    def has_position(self) -> bool:
        return self.fix_type >= 2 and not math.isnan(self.lat_deg)


class GnssModel:
    """One receiver, sampling the truth at every plant step. ``settings`` is read at each step
    (live parameters); ``rng`` is this receiver's own generator."""

    def __init__(self, settings: SensorSettings, rng: np.random.Generator,
                 sky: np.random.Generator | None = None):
        """``sky``: the flight's common generator of the sky's wander (None: ``rng``, a
        receiver alone)."""
        self.settings = settings
        self._rng = rng
        self._sky = sky
        self._history: deque[tuple] = deque()
        self._next_fix_s: float | None = None
        self._wander = [0.0, 0.0, 0.0]  # NED wander (m): the sky's
        self._own = [0.0, 0.0, 0.0]  # and this receiver's own
        self._wander_t_s: float | None = None
        self._vglitch_ofs = [0.0, 0.0, 0.0]  # NED position offset integrated from GLTV (m)
        self._vglitch_t_s: float | None = None
        self.last_fix: GnssFix | None = None  # held between fixes (GPS_RAW_INT repeats it)

    def step(self, truth: TruthSample) -> GnssFix | None:
        """Record ``truth``; return the fix due at ``truth.t_s``, or None between fixes."""
        t = truth.t_s
        h = self._history
        h.append((t, truth.lat_deg, truth.lon_deg, truth.alt_m, truth.vn_m_s, truth.ve_m_s,
                  truth.vd_m_s))
        while len(h) > 2 and h[1][0] < t - _HISTORY_S:
            h.popleft()
        p = self.settings.cfg
        if t - p.gps1_lag_ms * 1e-3 < h[0][0] - 1e-9:
            return None  # the receiver's first epoch is not in the past yet
        period = 1.0 / p.gps1_hz
        if self._next_fix_s is not None and t < self._next_fix_s - 1e-9:
            return None
        nxt = (self._next_fix_s if self._next_fix_s is not None else t) + period
        self._next_fix_s = nxt if nxt > t + 1e-9 else t + period
        self.last_fix = self._fix(t, p)
        return self.last_fix

    def _delayed(self, t_meas: float) -> tuple:
        """The truth at ``t_meas`` (lat, lon, alt, vn, ve, vd), interpolated; the oldest kept
        sample if ``t_meas`` is older."""
        h = self._history
        if t_meas >= h[-1][0]:
            return h[-1][1:]
        for i in range(len(h) - 1, 0, -1):
            s0, s1 = h[i - 1], h[i]
            if s0[0] <= t_meas:
                w = (t_meas - s0[0]) / (s1[0] - s0[0])
                return tuple(a + w * (b - a) for a, b in zip(s0[1:], s1[1:]))
        return h[0][1:]

    def _fix(self, t: float, p) -> GnssFix:
        # every fix draws the same numbers, so a parameter change never shifts the stream
        zs = (self._sky or self._rng).standard_normal(3).tolist()
        z = self._rng.standard_normal(6).tolist()
        u = self._rng.uniform(-1.0, 1.0, 3).tolist()
        t_meas = t - p.gps1_lag_ms * 1e-3
        r2 = math.sqrt(2.0)
        sig = (p.gps1_hnoise_m / r2, p.gps1_hnoise_m / r2, p.gps1_noise_m)
        own = (p.gps1_own_h_m / r2, p.gps1_own_h_m / r2, p.gps1_own_v_m)
        if self._wander_t_s is None:
            self._wander = [s * zi for s, zi in zip(sig, zs)]
            self._own = [s * zi for s, zi in zip(own, z)]
        else:
            phi = math.exp(-max(t_meas - self._wander_t_s, 0.0) / p.gps1_wander_tau_s)
            k = math.sqrt(1.0 - phi * phi)
            self._wander = [phi * w + k * s * zi for w, s, zi in zip(self._wander, sig, zs)]
            self._own = [phi * w + k * s * zi for w, s, zi in zip(self._own, own, z)]
        self._wander_t_s = t_meas
        vg = (p.gps1_vglitch_n_m_s, p.gps1_vglitch_e_m_s, p.gps1_vglitch_d_m_s)
        if not any(vg):
            self._vglitch_ofs = [0.0, 0.0, 0.0]
        elif self._vglitch_t_s is not None:
            dt = t - self._vglitch_t_s
            self._vglitch_ofs = [o + v * dt for o, v in zip(self._vglitch_ofs, vg)]
        self._vglitch_t_s = t
        sats = p.gps1_numsats
        if not p.gps1_enable or t < p.gps1_lock_time_s or p.gps1_fix_type < 2:
            nan = math.nan
            return GnssFix(t_meas, t, nan, nan, nan, nan, nan, nan, GPS_FIX_TYPE_NO_FIX,
                           min(sats, 3), NO_FIX_DOP, NO_FIX_DOP, nan, nan, nan)
        lat, lon, alt, vn, ve, vd = self._delayed(t_meas)
        err_n = self._wander[0] + self._own[0] + p.gps1_white_h_m * z[3] + self._vglitch_ofs[0]
        err_e = self._wander[1] + self._own[1] + p.gps1_white_h_m * z[4] + self._vglitch_ofs[1]
        err_d = self._wander[2] + self._own[2] + p.gps1_white_v_m * z[5] + self._vglitch_ofs[2]
        if err_n != 0.0 or err_e != 0.0:
            dlat, dlon = offset_deg(lat, alt, err_n, err_e)
            lat, lon = lat + dlat, lon + dlon
        alt = alt - err_d + p.gps1_alt_ofs_m
        if p.gps1_drift_alt_m > 0.0:
            alt += p.gps1_drift_alt_m * math.sin(0.02 * t)
        lat += p.gps1_glitch_lat_deg
        lon += p.gps1_glitch_lon_deg
        alt += p.gps1_glitch_alt_m
        vn += p.gps1_verr_n_m_s * u[0] + vg[0]
        ve += p.gps1_verr_e_m_s * u[1] + vg[1]
        vd += p.gps1_verr_d_m_s * u[2] + vg[2]
        acc2 = p.gps1_acc_m ** 2
        h_acc = math.sqrt(acc2 + p.gps1_hnoise_m ** 2 + p.gps1_own_h_m ** 2
                          + 2.0 * p.gps1_white_h_m ** 2)
        v_acc = math.sqrt(acc2 + p.gps1_noise_m ** 2 + p.gps1_own_v_m ** 2
                          + p.gps1_white_v_m ** 2)
        vel_acc = math.sqrt((p.gps1_verr_n_m_s ** 2 + p.gps1_verr_e_m_s ** 2
                             + p.gps1_verr_d_m_s ** 2) / 3.0)
        return GnssFix(t_meas, t, lat, lon, alt, vn, ve, vd, p.gps1_fix_type, sats,
                       h_acc / GNSS_UERE_M, v_acc / GNSS_UERE_M, h_acc, v_acc, vel_acc)


def gps_raw_int_fields(fix: GnssFix) -> dict[str, int]:
    """The GPS_RAW_INT fields of ``fix`` in MAVLink's units (``time_usec`` the fix epoch;
    lat/lon degE7, alt mm AMSL, eph/epv DOP x100, vel cm/s, cog cdeg, h_acc/v_acc mm, vel_acc
    mm/s; without a fix lat = lon = alt = 0 and the unknown markers UINT16_MAX)."""
    unknown = 65535
    base = {"time_usec": int(round(fix.time_s * 1e6)), "fix_type": fix.fix_type,
            "satellites_visible": fix.satellites}
    if not fix.has_position:
        return {**base, "lat": 0, "lon": 0, "alt": 0, "eph": unknown, "epv": unknown,
                "vel": unknown, "cog": unknown, "h_acc": 0, "v_acc": 0, "vel_acc": 0}
    speed = math.hypot(fix.vn_m_s, fix.ve_m_s)
    cog = math.degrees(math.atan2(fix.ve_m_s, fix.vn_m_s)) % 360.0
    return {**base, "lat": int(round(fix.lat_deg * 1e7)), "lon": int(round(fix.lon_deg * 1e7)),
            "alt": int(round(fix.alt_m * 1e3)),
            "eph": min(int(round(fix.hdop * 100)), unknown - 1),
            "epv": min(int(round(fix.vdop * 100)), unknown - 1),
            "vel": min(int(round(speed * 100)), unknown - 1),
            "cog": int(round(cog * 100)) % 36000,
            "h_acc": int(round(fix.h_acc_m * 1e3)), "v_acc": int(round(fix.v_acc_m * 1e3)),
            "vel_acc": int(round(fix.vel_acc_m_s * 1e3))}
