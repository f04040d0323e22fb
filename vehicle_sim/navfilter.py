"""The onboard navigation estimate: a linear Kalman filter (error covariance in metres) that
dead-reckons the IMU's specific force at the plant rate and is corrected by GNSS fixes (at
their measurement epoch) and the barometric altitude. docs/vehicle.md, "Sensors and the
navigation estimate", has the equations.

States (13): position error N, E, D (m; the nominal position is kept geodetic, so nothing
depends on a flat-earth frame), velocity N, E, D (m/s), accelerometer bias in body axes
(m/s/s), the GNSS receiver's correlated wander N, E, D (m, first-order Gauss-Markov) and the
barometer's bias (m, down). The attitude is taken as given (the truth in this version: there
is no attitude estimator), so the filter is linear with a time-varying transition.

Outputs follow MAVLink EKF_STATUS_REPORT as ArduPilot fills it: the solution flags
(EKF_STATUS_FLAGS) and, in its "variance" fields, the square roots of the innovation test
ratios (1 = at the gate); the physical variances are reported beside them.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from mission.configio import rng
from mission.framing import mavlink2
from mission.geodesy import GeoOrigin
from mission.jit import kernel

from .sensors.gnss import GnssFix
from .sensors.settings import SensorParams
from .sensors.suite import SensorReadings
from .sensors.truth import GRAVITY_M_S2, WGS84_A_M, WGS84_E2, body_to_ned, radii_m

EKF_ATTITUDE = mavlink2.EKF_ATTITUDE
EKF_VELOCITY_HORIZ = mavlink2.EKF_VELOCITY_HORIZ
EKF_VELOCITY_VERT = mavlink2.EKF_VELOCITY_VERT
EKF_POS_HORIZ_REL = mavlink2.EKF_POS_HORIZ_REL
EKF_POS_HORIZ_ABS = mavlink2.EKF_POS_HORIZ_ABS
EKF_POS_VERT_ABS = mavlink2.EKF_POS_VERT_ABS
EKF_PRED_POS_HORIZ_REL = mavlink2.EKF_PRED_POS_HORIZ_REL
EKF_PRED_POS_HORIZ_ABS = mavlink2.EKF_PRED_POS_HORIZ_ABS
EKF_UNINITIALIZED = mavlink2.EKF_UNINITIALIZED
EKF_GPS_GLITCHING = mavlink2.EKF_GPS_GLITCHING

N_STATES = 13
_V, _BA, _GW, _BB = slice(3, 6), slice(6, 9), slice(9, 12), 12
_HISTORY_S = 1.2  # nominal states kept for fixes delivered late (lag <= 1 s)


@dataclass(frozen=True)
class NavFilterConfig:
    """Filter tuning: the sensors' noise as the filter assumes it, process noise, gates and the
    limits behind the status flags. :meth:`matched` derives it from the sensor parameters."""

    gnss_white_h_m: float = field(default=0.3, metadata=rng(0.01, 100.0))  # per axis, 1 sigma
    gnss_white_v_m: float = field(default=0.5, metadata=rng(0.01, 100.0))
    gnss_wander_h_m: float = field(default=1.06, metadata=rng(0.0, 100.0))  # per axis, 1 sigma
    gnss_wander_v_m: float = field(default=2.0, metadata=rng(0.0, 100.0))
    gnss_wander_tau_s: float = field(default=120.0, metadata=rng(0.1, 10000.0))
    gnss_vel_m_s: float = field(default=0.1, metadata=rng(0.01, 50.0))  # per axis, 1 sigma
    baro_noise_m: float = field(default=0.2, metadata=rng(0.01, 100.0))
    baro_bias_walk_m_rt_s: float = field(default=0.02, metadata=rng(0.0, 10.0))
    acc_noise_m_s2: float = field(default=0.03, metadata=rng(0.001, 10.0))  # per sample
    vel_psd_m2_s3: float = field(default=1e-3, metadata=rng(0.0, 10.0))  # unmodelled accel
    acc_bias_init_m_s2: float = field(default=0.05, metadata=rng(0.0, 10.0))
    acc_bias_walk_m_s2_rt_s: float = field(default=1e-4, metadata=rng(0.0, 1.0))
    gate_sigma: float = field(default=5.0, metadata=rng(1.0, 100.0))  # EK3_*_I_GATE / 100
    glitch_reset_s: float = field(default=10.0, metadata=rng(0.5, 600.0))
    aid_timeout_s: float = field(default=5.0, metadata=rng(0.1, 600.0))
    vel_limit_m_s: float = field(default=5.0, metadata=rng(0.01, 1000.0))
    pred_pos_limit_m: float = field(default=100.0, metadata=rng(0.1, 100000.0))

    @classmethod
    def matched(cls, p: SensorParams, **changes) -> "NavFilterConfig":
        """The tuning that matches the sensor parameters ``p`` (uniform amplitudes -> sigma
        ``a / sqrt 3``; floors keep the ideal preset well conditioned), with ``changes``."""
        r3 = math.sqrt(3.0)
        verr = max(p.gps1_verr_n_m_s, p.gps1_verr_e_m_s, p.gps1_verr_d_m_s) / r3
        base = dict(
            gnss_white_h_m=max(p.gps1_white_h_m, 0.01), gnss_white_v_m=max(p.gps1_white_v_m, 0.01),
            gnss_wander_h_m=p.gps1_hnoise_m / math.sqrt(2.0), gnss_wander_v_m=p.gps1_noise_m,
            gnss_wander_tau_s=p.gps1_wander_tau_s, gnss_vel_m_s=max(verr, 0.01),
            baro_noise_m=max(p.baro_rnd_m / r3, 0.01),
            acc_noise_m_s2=max(p.acc_rnd_m_s2 / r3, 0.001),
            acc_bias_init_m_s2=max(abs(p.acc_bias_x_m_s2), abs(p.acc_bias_y_m_s2),
                                   abs(p.acc_bias_z_m_s2), 0.01) * 2.0)
        base.update(changes)
        return cls(**base)


@dataclass(frozen=True)
class NavEstimate:
    """One snapshot of the estimate at ``time_s`` (s). Position geodetic (deg, deg, m AMSL)
    and, with an origin, local NED about it (m); NED velocity (m/s); variances of position per
    NED axis (m^2) and velocity per axis ((m/s)^2); innovation test ratios (innovation^2 over
    gate^2 x its variance; > 1 rejected) of the last GNSS velocity, GNSS horizontal position
    and baro height; ``flags`` as EKF_STATUS_FLAGS; ``gnss_age_s`` since a GNSS position was
    last fused (inf if never)."""

    time_s: float
    initialised: bool
    lat_deg: float
    lon_deg: float
    alt_m: float
    north_m: float
    east_m: float
    down_m: float
    vn_m_s: float
    ve_m_s: float
    vd_m_s: float
    pos_var_ned_m2: tuple[float, float, float]
    vel_var_ned_m2_s2: tuple[float, float, float]
    vel_test_ratio: float
    pos_test_ratio: float
    hgt_test_ratio: float
    flags: int
    gnss_glitching: bool
    gnss_age_s: float
    accel_bias_m_s2: tuple[float, float, float]

    @property
    def pos_horiz_var_m2(self) -> float:
        return self.pos_var_ned_m2[0] + self.pos_var_ned_m2[1]

    @property
    def pos_vert_var_m2(self) -> float:
        return self.pos_var_ned_m2[2]

    @property
    def vel_var_m2_s2(self) -> float:
        return sum(self.vel_var_ned_m2_s2)


def ekf_status_report_fields(est: NavEstimate) -> dict[str, float | int]:
    """EKF_STATUS_REPORT as ArduPilot sends it: flags, and sqrt of the velocity, horizontal
    position and height test ratios in the "variance" fields (no compass, terrain or airspeed
    fusion: 0)."""
    return {"flags": est.flags, "velocity_variance": math.sqrt(est.vel_test_ratio),
            "pos_horiz_variance": math.sqrt(est.pos_test_ratio),
            "pos_vert_variance": math.sqrt(est.hgt_test_ratio), "compass_variance": 0.0,
            "terrain_alt_variance": 0.0, "airspeed_variance": 0.0}


class NavFilter:
    """One aircraft's navigation filter. ``origin``: the frame of the local NED outputs (None:
    local outputs are NaN). Feed it :meth:`step` every plant step."""

    def __init__(self, cfg: NavFilterConfig = NavFilterConfig(), origin: GeoOrigin | None = None):
        self.cfg = cfg
        self.origin = origin
        self.initialised = False
        self.t_s = 0.0
        # the nominal state: lat (deg), lon (deg), alt (m), velocity NED (m/s), accelerometer
        # bias (m/s/s, body), GNSS wander NED (m), baro bias (m; baro alt = alt - bias)
        self.x = np.zeros(N_STATES)
        self.x[0:3] = math.nan
        self._baro_ready = False
        self.P = np.zeros((N_STATES, N_STATES))
        self._history: deque[tuple] = deque()
        self.vel_test_ratio = self.pos_test_ratio = self.hgt_test_ratio = 0.0
        self.gnss_glitching = False
        self._glitch_since_s = math.nan
        self._last_pos_s = -math.inf
        self._last_vel_s = -math.inf
        self._last_hgt_s = -math.inf
        self._baro_reject_since_s = math.nan
        self.counters = {"gnss_pos_fused": 0, "gnss_pos_rejected": 0, "gnss_vel_fused": 0,
                         "gnss_vel_rejected": 0, "baro_fused": 0, "baro_rejected": 0,
                         "gnss_resets": 0, "baro_resets": 0}

    # -- the nominal state's parts (views of ``x``) ------------------------------------------
    lat_deg = property(lambda self: self.x[0], lambda self, v: self.x.__setitem__(0, v))
    lon_deg = property(lambda self: self.x[1], lambda self, v: self.x.__setitem__(1, v))
    alt_m = property(lambda self: self.x[2], lambda self, v: self.x.__setitem__(2, v))
    vel = property(lambda self: self.x[3:6],
                   lambda self, v: self.x.__setitem__(slice(3, 6), v))
    acc_bias = property(lambda self: self.x[6:9],
                        lambda self, v: self.x.__setitem__(slice(6, 9), v))
    wander = property(lambda self: self.x[9:12],
                      lambda self, v: self.x.__setitem__(slice(9, 12), v))
    baro_bias_m = property(lambda self: self.x[12], lambda self, v: self.x.__setitem__(12, v))

    # -- the step ---------------------------------------------------------------------------
    def step(self, r: SensorReadings) -> None:
        """Propagate to ``r.t_s`` with the IMU, then fuse the fix and the baro sample in ``r``."""
        if not self.initialised:
            self.t_s = r.t_s
            if r.gnss is not None and r.gnss.has_position and r.gnss.fix_type >= 3:
                self._initialise(r.gnss, r)
                if r.baro_alt_m is not None:
                    self._init_baro(r.baro_alt_m)
            return
        dt = r.t_s - self.t_s
        if dt > 0.0:
            self._predict(dt, r)
        self.t_s = r.t_s
        self._remember()
        if r.gnss is not None and r.gnss.has_position:
            self._fuse_gnss(r.gnss)
        if r.baro_alt_m is not None:
            if self._baro_ready:
                self._fuse_baro(r.baro_alt_m)
            else:
                self._init_baro(r.baro_alt_m)

    # -- initialisation ---------------------------------------------------------------------
    def start_at(self, fix: GnssFix, r: SensorReadings) -> None:
        """Start converged at ``fix`` now (an aircraft that starts in flight, its navigation
        aligned before), instead of waiting for the receiver's first 3-D fix. ``fix`` is the
        truth (the alignment knows where the aircraft is); the receiver's wander is not in it,
        so the wander starts unknown (its full variance) and uncorrelated with the position
        error, and the first fixes are judged against that (a start that took the wander as
        known rejected the first fixes of a receiver whose wander started a few metres out)."""
        self.t_s = r.t_s
        self._initialise(fix, r, wander_in_fix=False)
        if r.baro_alt_m is not None:
            self._init_baro(r.baro_alt_m)

    def _initialise(self, fix: GnssFix, r: SensorReadings, wander_in_fix: bool = True) -> None:
        """Start at the fix, carried from its epoch to now with the present acceleration.
        ``wander_in_fix``: the fix is a receiver's, so the position error is the wander's
        opposite (fully correlated); False for a fix without wander (:meth:`start_at`)."""
        c = self.cfg
        t_s = r.t_s
        lag = t_s - fix.time_s
        a = body_to_ned(r.roll_rad, r.pitch_rad, r.yaw_rad) @ np.asarray(r.accel_m_s2, float)
        a[2] += GRAVITY_M_S2
        v_fix = np.array([fix.vn_m_s, fix.ve_m_s, fix.vd_m_s])
        self.vel = v_fix + a * lag
        d = v_fix * lag + 0.5 * a * lag * lag
        rm, re = radii_m(fix.lat_deg, fix.alt_m)
        self.lat_deg = fix.lat_deg + math.degrees(d[0] / rm)
        self.lon_deg = fix.lon_deg + math.degrees(d[1] / re)
        self.alt_m = fix.alt_m - d[2]
        P = np.zeros((N_STATES, N_STATES))
        w = np.array([c.gnss_wander_h_m, c.gnss_wander_h_m, c.gnss_wander_v_m]) ** 2
        white = np.array([c.gnss_white_h_m, c.gnss_white_h_m, c.gnss_white_v_m]) ** 2
        vel = c.gnss_vel_m_s ** 2
        for i in range(3):
            P[i, i] = (w[i] if wander_in_fix else 0.0) + white[i] + vel * lag * lag
            P[9 + i, 9 + i] = w[i]
            P[i, 9 + i] = P[9 + i, i] = -w[i] if wander_in_fix else 0.0
            P[3 + i, 3 + i] = vel
            P[6 + i, 6 + i] = c.acc_bias_init_m_s2 ** 2
        self.P = P
        self.wander[:] = 0.0
        self.initialised = True
        self._last_pos_s = self._last_vel_s = self._last_hgt_s = t_s
        self._remember()

    def _init_baro(self, baro_alt_m: float) -> None:
        """The baro bias that makes this sample agree with the estimate's altitude."""
        if not self.initialised:
            return
        self.baro_bias_m = self.alt_m - baro_alt_m
        P = self.P
        P[_BB, :] = -P[2, :]
        P[:, _BB] = -P[:, 2]
        P[_BB, _BB] = P[2, 2] + self.cfg.baro_noise_m ** 2
        self._baro_ready = True

    # -- prediction -------------------------------------------------------------------------
    def _predict(self, dt: float, r: SensorReadings) -> None:
        cfg = self.cfg
        phi = math.exp(-dt / cfg.gnss_wander_tau_s)
        predict(self.x, self.P, r.accel_m_s2, r.roll_rad, r.pitch_rad, r.yaw_rad, dt, phi,
                cfg.acc_noise_m_s2 ** 2 * dt * dt + cfg.vel_psd_m2_s3 * dt,
                cfg.acc_bias_walk_m_s2_rt_s ** 2 * dt, (1.0 - phi * phi) * cfg.gnss_wander_h_m ** 2,
                (1.0 - phi * phi) * cfg.gnss_wander_v_m ** 2, cfg.baro_bias_walk_m_rt_s ** 2 * dt)

    def _remember(self) -> None:
        h = self._history
        h.append((self.t_s, *self.x[:6].tolist()))
        while len(h) > 2 and h[1][0] < self.t_s - _HISTORY_S:
            h.popleft()

    def _at(self, t_s: float) -> tuple:
        """The nominal (lat, lon, alt, vn, ve, vd) at ``t_s``, interpolated from the history."""
        h = self._history
        if t_s >= h[-1][0]:
            return h[-1][1:]
        for i in range(len(h) - 1, 0, -1):
            s0, s1 = h[i - 1], h[i]
            if s0[0] <= t_s:
                w = (t_s - s0[0]) / (s1[0] - s0[0])
                return tuple(a + w * (b - a) for a, b in zip(s0[1:], s1[1:]))
        return h[0][1:]

    # -- corrections ------------------------------------------------------------------------
    def _correct(self, H: np.ndarray, y: np.ndarray, R: np.ndarray) -> None:
        """Kalman update of the error state with rows ``H``, innovations ``y``, noise ``R``
        (Joseph form), applied to the nominal state."""
        P = self.P
        PHt = P @ H.T
        S = H @ PHt + R
        K = np.linalg.solve(S, PHt.T).T
        dx = K @ y
        IKH = np.eye(N_STATES) - K @ H
        self.P = IKH @ P @ IKH.T + K @ R @ K.T
        rm, re = radii_m(self.lat_deg, self.alt_m)
        self.lat_deg += math.degrees(dx[0] / rm)
        self.lon_deg += math.degrees(dx[1] / re)
        self.alt_m -= dx[2]
        self.vel += dx[_V]
        self.acc_bias += dx[_BA]
        self.wander += dx[_GW]
        self.baro_bias_m += dx[_BB]

    def _fuse_gnss(self, fix: GnssFix) -> None:
        c = self.cfg
        g2 = c.gate_sigma ** 2
        lat, lon, alt, vn, ve, vd = self._at(fix.time_s)
        rm, re = radii_m(lat, alt)
        y_pos = np.array([math.radians(fix.lat_deg - lat) * rm - self.wander[0],
                          math.radians(fix.lon_deg - lon) * re - self.wander[1],
                          (alt - fix.alt_m) - self.wander[2]])
        y_vel = np.array([fix.vn_m_s - vn, fix.ve_m_s - ve, fix.vd_m_s - vd])
        P = self.P
        r_h, r_v = c.gnss_white_h_m ** 2, c.gnss_white_v_m ** 2
        r_vel = c.gnss_vel_m_s ** 2
        s_pos = [P[i, i] + 2 * P[i, 9 + i] + P[9 + i, 9 + i] for i in range(3)]
        s_vel = [P[3 + i, 3 + i] + r_vel for i in range(3)]
        self.pos_test_ratio = (y_pos[0] ** 2 + y_pos[1] ** 2) / (g2 * (s_pos[0] + s_pos[1]
                                                                      + 2 * r_h))
        vert_ratio = y_pos[2] ** 2 / (g2 * (s_pos[2] + r_v))
        self.vel_test_ratio = float(y_vel @ y_vel) / (g2 * sum(s_vel))
        rows, ys, rs = [], [], []
        if self.vel_test_ratio <= 1.0:
            for i in range(3):
                h = np.zeros(N_STATES)
                h[3 + i] = 1.0
                rows.append(h)
                ys.append(y_vel[i])
                rs.append(r_vel)
            self._last_vel_s = self.t_s
            self.counters["gnss_vel_fused"] += 1
        else:
            self.counters["gnss_vel_rejected"] += 1
        pos_ok = self.pos_test_ratio <= 1.0
        if pos_ok:
            for i in range(2):
                h = np.zeros(N_STATES)
                h[i] = h[9 + i] = 1.0
                rows.append(h)
                ys.append(y_pos[i])
                rs.append(r_h)
            self._last_pos_s = self.t_s
            self.counters["gnss_pos_fused"] += 1
            self.gnss_glitching = False
            self._glitch_since_s = math.nan
        else:
            self.counters["gnss_pos_rejected"] += 1
            if not self.gnss_glitching:
                self.gnss_glitching = True
                self._glitch_since_s = self.t_s
        if vert_ratio <= 1.0 and pos_ok and fix.fix_type >= 3:  # a 2-D fix has no height
            h = np.zeros(N_STATES)
            h[2] = h[11] = 1.0
            rows.append(h)
            ys.append(y_pos[2])
            rs.append(r_v)
            self._last_hgt_s = self.t_s
        if rows:
            self._correct(np.array(rows), np.array(ys), np.diag(rs))
        if self.gnss_glitching and self.t_s - self._glitch_since_s >= c.glitch_reset_s:
            self._reset_to_gnss(fix)

    def _reset_to_gnss(self, fix: GnssFix) -> None:
        """After ``glitch_reset_s`` of rejected fixes, take the receiver's position (as
        ArduPilot's EKF resets to the GPS after its retry time)."""
        c = self.cfg
        lag = self.t_s - fix.time_s
        rm, re = radii_m(fix.lat_deg, fix.alt_m)
        self.lat_deg = fix.lat_deg + math.degrees((self.vel[0] * lag - self.wander[0]) / rm)
        self.lon_deg = fix.lon_deg + math.degrees((self.vel[1] * lag - self.wander[1]) / re)
        P = self.P
        for i in range(2):
            P[i, :] = 0.0
            P[:, i] = 0.0
            P[i, i] = c.gnss_white_h_m ** 2 + P[9 + i, 9 + i] + P[3 + i, 3 + i] * lag * lag
            P[i, 9 + i] = P[9 + i, i] = -P[9 + i, 9 + i]
        self._history.clear()
        self._remember()
        self.gnss_glitching = False
        self._glitch_since_s = math.nan
        self._last_pos_s = self.t_s
        self.counters["gnss_resets"] += 1

    def _fuse_baro(self, baro_alt_m: float) -> None:
        c = self.cfg
        self.hgt_test_ratio = height_update(self.x, self.P, baro_alt_m, c.baro_noise_m ** 2,
                                            c.gate_sigma ** 2)
        if self.hgt_test_ratio > 1.0:
            self.counters["baro_rejected"] += 1
            if math.isnan(self._baro_reject_since_s):
                self._baro_reject_since_s = self.t_s
            elif self.t_s - self._baro_reject_since_s >= c.glitch_reset_s:
                self._baro_ready = False  # re-anchor the bias on the next sample
                self._baro_reject_since_s = math.nan
                self.counters["baro_resets"] += 1
            return
        self._baro_reject_since_s = math.nan
        self._last_hgt_s = self.t_s
        self.counters["baro_fused"] += 1

    # -- outputs ----------------------------------------------------------------------------
    def flags(self) -> int:
        """EKF_STATUS_FLAGS of the current solution (docs/vehicle.md lists their meaning)."""
        if not self.initialised:
            return EKF_UNINITIALIZED
        c, P, t = self.cfg, self.P, self.t_s
        f = EKF_ATTITUDE
        if math.sqrt(P[3, 3] + P[4, 4]) <= c.vel_limit_m_s:
            f |= EKF_VELOCITY_HORIZ
        if math.sqrt(P[5, 5]) <= c.vel_limit_m_s:
            f |= EKF_VELOCITY_VERT
        if t - self._last_pos_s <= c.aid_timeout_s:
            f |= EKF_POS_HORIZ_ABS | EKF_POS_HORIZ_REL
        if t - self._last_hgt_s <= c.aid_timeout_s:
            f |= EKF_POS_VERT_ABS
        if math.sqrt(P[0, 0] + P[1, 1]) <= c.pred_pos_limit_m:
            f |= EKF_PRED_POS_HORIZ_ABS | EKF_PRED_POS_HORIZ_REL
        if self.gnss_glitching:
            f |= EKF_GPS_GLITCHING
        return f

    def estimate(self) -> NavEstimate:
        """The current estimate (NaN position before the first 3-D fix)."""
        P = self.P
        if self.initialised and self.origin is not None:
            n, e, h = self.origin.to_local(float(self.lat_deg), float(self.lon_deg),
                                           float(self.alt_m))
            north, east, down = float(n), float(e), -float(h)
        else:
            north = east = down = math.nan
        return NavEstimate(
            self.t_s, self.initialised, float(self.lat_deg), float(self.lon_deg),
            float(self.alt_m), north, east, down, float(self.vel[0]), float(self.vel[1]),
            float(self.vel[2]), (float(P[0, 0]), float(P[1, 1]), float(P[2, 2])),
            (float(P[3, 3]), float(P[4, 4]), float(P[5, 5])), float(self.vel_test_ratio),
            float(self.pos_test_ratio), float(self.hgt_test_ratio), self.flags(),
            self.gnss_glitching, self.t_s - self._last_pos_s if self.initialised else math.inf,
            tuple(float(b) for b in self.acc_bias))


def _example_propagate():
    return (np.eye(N_STATES), np.eye(3), 1.0 / 120.0, 0.999, 1e-6, 1e-9, 1e-4, 1e-4, 1e-6)


@kernel(_example_propagate)
def propagate_covariance(P, c_bn, dt, phi, q_vel, q_bias, q_wander_h, q_wander_v, q_baro):
    """``P <- F P F' + Q`` in place for one step ``dt`` (s): position integrates velocity,
    velocity the bias-corrected specific force rotated by ``c_bn`` (body -> NED), the wander
    decays by ``phi``; ``Q``: the velocity noise ``q_vel`` ((m/s)^2, with its position terms as
    white acceleration over the step), the bias walk ``q_bias`` ((m/s/s)^2), the wander's
    ``q_wander_h/v`` (m^2) and the baro bias walk ``q_baro`` (m^2)."""
    n = P.shape[0]
    F = np.eye(n)
    for i in range(3):
        F[i, 3 + i] = dt
        F[9 + i, 9 + i] = phi
        for j in range(3):
            F[i, 6 + j] = -0.5 * dt * dt * c_bn[i, j]
            F[3 + i, 6 + j] = -dt * c_bn[i, j]
    FP = np.zeros((n, n))
    for i in range(n):
        for k in range(n):
            f = F[i, k]
            if f != 0.0:
                for j in range(n):
                    FP[i, j] += f * P[k, j]
    for i in range(n):
        for j in range(n):
            acc = 0.0
            for k in range(n):
                f = F[j, k]
                if f != 0.0:
                    acc += FP[i, k] * f
            P[i, j] = acc
    for i in range(3):
        P[i, i] += 0.25 * q_vel * dt * dt
        P[i, 3 + i] += 0.5 * q_vel * dt
        P[3 + i, i] += 0.5 * q_vel * dt
        P[3 + i, 3 + i] += q_vel
        P[6 + i, 6 + i] += q_bias
    P[9, 9] += q_wander_h
    P[10, 10] += q_wander_h
    P[11, 11] += q_wander_v
    P[12, 12] += q_baro


def _example_predict():
    x = np.zeros(N_STATES)
    x[0], x[1], x[2] = 31.2, 121.5, 3000.0
    return (x, np.eye(N_STATES), np.zeros(3), 0.0, 0.0, 0.0, 1.0 / 120.0, 0.999, 1e-6, 1e-9,
            1e-4, 1e-4, 1e-6)


@kernel(_example_predict)
def predict(x, P, f_body, roll, pitch, yaw, dt, phi, q_vel, q_bias, q_wander_h, q_wander_v,
            q_baro):
    """One step ``dt`` (s) of the nominal state ``x`` (in place): the specific force
    ``f_body`` (m/s/s) less the bias estimate, rotated to NED by the attitude (rad), plus
    gravity, integrated into the velocity and (at mid-step velocity) the geodetic position;
    the wander decays by ``phi``. Then :func:`propagate_covariance` of ``P``."""
    sr, cr = math.sin(roll), math.cos(roll)
    sp, cp = math.sin(pitch), math.cos(pitch)
    sy, cy = math.sin(yaw), math.cos(yaw)
    c = np.empty((3, 3))
    c[0, 0], c[0, 1], c[0, 2] = cp * cy, sr * sp * cy - cr * sy, cr * sp * cy + sr * sy
    c[1, 0], c[1, 1], c[1, 2] = cp * sy, sr * sp * sy + cr * cy, cr * sp * sy - sr * cy
    c[2, 0], c[2, 1], c[2, 2] = -sp, sr * cp, cr * cp
    f0, f1, f2 = f_body[0] - x[6], f_body[1] - x[7], f_body[2] - x[8]
    a = np.empty(3)
    for i in range(3):
        a[i] = c[i, 0] * f0 + c[i, 1] * f1 + c[i, 2] * f2
    a[2] += GRAVITY_M_S2
    vm_n = x[3] + 0.5 * dt * a[0]
    vm_e = x[4] + 0.5 * dt * a[1]
    vm_d = x[5] + 0.5 * dt * a[2]
    for i in range(3):
        x[3 + i] += dt * a[i]
    s = math.sin(math.radians(x[0]))
    w = 1.0 - WGS84_E2 * s * s
    rm = WGS84_A_M * (1.0 - WGS84_E2) / (w * math.sqrt(w)) + x[2]
    re = (WGS84_A_M / math.sqrt(w) + x[2]) * math.cos(math.radians(x[0]))
    x[0] += math.degrees(vm_n * dt / rm)
    x[1] += math.degrees(vm_e * dt / re)
    x[2] -= vm_d * dt
    for i in range(3):
        x[9 + i] *= phi
    propagate_covariance(P, c, dt, phi, q_vel, q_bias, q_wander_h, q_wander_v, q_baro)


def _example_height():
    x = np.zeros(N_STATES)
    x[0], x[1], x[2] = 31.2, 121.5, 3000.0
    return x, np.eye(N_STATES), 3000.0, 0.04, 25.0


@kernel(_example_height)
def height_update(x, P, baro_alt_m, r, gate2):
    """The baro altitude ``baro_alt_m`` (m) with noise variance ``r`` (m^2): its innovation
    test ratio against the gate ``gate2`` (sigma^2), returned; below 1, the scalar Kalman
    update of ``x`` and ``P`` in place (H picks the down position and the baro bias)."""
    n = P.shape[0]
    y = (x[2] - baro_alt_m) - x[12]
    s = P[2, 2] + 2.0 * P[2, 12] + P[12, 12] + r
    ratio = y * y / (gate2 * s)
    if ratio > 1.0:
        return ratio
    ph = np.empty(n)
    for i in range(n):
        ph[i] = P[i, 2] + P[i, 12]
    for i in range(n):
        for j in range(n):
            P[i, j] -= ph[i] * ph[j] / s
    for i in range(n):
        for j in range(i + 1, n):
            m = 0.5 * (P[i, j] + P[j, i])
            P[i, j] = m
            P[j, i] = m
    k = y / s
    sl = math.sin(math.radians(x[0]))
    w = 1.0 - WGS84_E2 * sl * sl
    rm = WGS84_A_M * (1.0 - WGS84_E2) / (w * math.sqrt(w)) + x[2]
    re = (WGS84_A_M / math.sqrt(w) + x[2]) * math.cos(math.radians(x[0]))
    x[0] += math.degrees(k * ph[0] / rm)
    x[1] += math.degrees(k * ph[1] / re)
    x[2] -= k * ph[2]
    for i in range(3, n):
        x[i] += k * ph[i]
    return ratio
