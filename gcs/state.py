"""What the GCS knows of each aircraft: telemetry turned into the scenario's local frame.

GLOBAL_POSITION_INT (position, NED velocity) and ATTITUDE (Euler angles, body rates) are
combined into one :class:`AircraftState`, stamped with the aircraft's ``time_boot_ms``
(simulation time) and converted to local metres with pymap3d (:mod:`mission.geodesy`).
Velocities and yaw are turned from the aircraft's own north into the local frame's
(:meth:`mission.geodesy.GeoOrigin.north_offset_rad`). Derived: V, gamma, chi, alpha, beta, mu
(:func:`mission.flightmech.wind_angles`).
:meth:`StateTracker.predict` carries a state to the guidance time (constant speed and turn
rate), which is how stale or delayed samples are used; a sample stamped a little after the
guidance time (clocks agree to a few ms) is carried back the same way.

Noisy navigation data (docs/architecture.md, "Navigation health"): while the vehicle reports
the accuracy of its fix (GPS_RAW_INT h_acc / v_acc / vel_acc > 0, given as :attr:`StateTracker.
noise` by :mod:`gcs.nav_health`), each GLOBAL_POSITION_INT is a measurement of a small Kalman
filter per local axis (position and velocity; the mean carried between samples along the same
constant turn as :meth:`StateTracker.predict`, process noise a white acceleration of
``accel_noise_m_s2`` plus ``manoeuvre_noise`` of the turn's acceleration V |chi_dot|). With no
reported accuracy (h_acc = v_acc = 0: ideal sensors, or no GPS_RAW_INT yet) the tracker is an
exact pass-through: the state is the last sample's, bit for bit. Every sample is also checked
against the previous state carried to its time: a position farther than the jump gate
(``jump_gate_m`` + ``jump_gate_sigmas`` reported accuracies + ``jump_accel_m_s2`` dt^2 / 2) is
a **jump** (counted in :attr:`StateTracker.jumps`, the filter restarting at the new position).
While it filters, the turn rate from ATTITUDE's body rates (the gyro's noise is in them) is
low-passed too, first order over ``yaw_rate_filter_s``: the slots' motion and the states'
prediction follow it, and a rate noise of a milli-radian per second moves a slot 1 km out
sideways by a metre a second.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from mission.angles import wrap_pi
from mission.flightmech import coordinated_turn_rate_rad_s, wind_angles
from mission.geodesy import GeoOrigin

from .config import NavConfig

MAX_FILTER_GAP_S = 2.0  # samples farther apart restart the filter at the new one


class AircraftState(NamedTuple):
    """One aircraft at simulation time ``t_s`` (local frame: x north, y east, h up; SI units).

    Immutable; a named tuple rather than a frozen dataclass because the GCS builds about ten
    of them per guidance tick (3 us each as a frozen dataclass of 18 fields, 0.6 us as this).
    """

    sysid: int
    t_s: float
    x_m: float
    y_m: float
    h_m: float
    vn_m_s: float
    ve_m_s: float
    vd_m_s: float
    roll_rad: float
    pitch_rad: float
    yaw_rad: float
    speed_m_s: float  # |v|, inertial
    gamma_rad: float
    chi_rad: float
    alpha_rad: float
    beta_rad: float
    mu_rad: float
    age_s: float = 0.0  # how far it was predicted forward from the last sample (s)
    # Euler yaw rate (rad/s) from ATTITUDE's body rates: the air-relative turn rate, 0 in
    # straight flight whatever bank the aircraft trims at; NaN if the vehicle sent none
    yaw_rate_rad_s: float = math.nan

    @property
    def ground_speed_m_s(self) -> float:
        return math.hypot(self.vn_m_s, self.ve_m_s)


def euler_yaw_rate(roll_rad: float, pitch_rad: float, q_rad_s: float, r_rad_s: float) -> float:
    """psi_dot = (q sin(phi) + r cos(phi)) / cos(theta) (rad/s); NaN if a rate is not finite."""
    if not (math.isfinite(q_rad_s) and math.isfinite(r_rad_s)):
        return math.nan
    return (q_rad_s * math.sin(roll_rad) + r_rad_s * math.cos(roll_rad)) / max(
        math.cos(pitch_rad), 0.1)


def turn_rate_rad_s(s: AircraftState) -> float:
    """The aircraft's turn rate (rad/s, positive to the right), the rate its track frame turns.

    Its Euler yaw rate (measured, from the body rates), bounded by the coordinated turn at
    1.3 rad of bank; the coordinated turn at its bank, g tan(mu) / V, only when the vehicle
    reports no rates. Not the bank alone: an aircraft flying straight may trim at a small
    bank (the F-15 model at about -0.1 degree), which the coordinated formula reads as a turn
    (docs/turns.md, "Slot motion").
    """
    bound = coordinated_turn_rate_rad_s(max(s.speed_m_s, 50.0), 1.3)
    r = s.yaw_rate_rad_s
    if math.isfinite(r):
        return max(-bound, min(bound, r))
    return coordinated_turn_rate_rad_s(max(s.speed_m_s, 50.0), max(-1.3, min(1.3, s.mu_rad)))


class MeasurementNoise(NamedTuple):
    """1-sigma noise of one GLOBAL_POSITION_INT sample, per local axis: horizontal and vertical
    position (m), velocity (m/s); from the vehicle's GPS_RAW_INT (:mod:`gcs.nav_health`)."""

    pos_h_m: float
    pos_v_m: float
    vel_m_s: float
    h_acc_m: float = 0.0  # the reported horizontal accuracy itself (m; the jump gate's)
    v_acc_m: float = 0.0


class Jump(NamedTuple):
    """A sample that jumped from the tracker's prediction: its time (s, vehicle clock), the
    distance (m; horizontal, or vertical if that one tripped) and the gate it passed (m)."""

    t_s: float
    distance_m: float
    gate_m: float
    vertical: bool


class _Filter:
    """The per-axis (x, y, h) constant-velocity Kalman filter state (module doc)."""

    __slots__ = ("t_s", "pos", "vel", "p11", "p12", "p22", "off")

    def __init__(self, t_s, pos, vel, noise: MeasurementNoise, off: float):
        self.t_s = t_s
        self.pos, self.vel = list(pos), list(vel)
        rp = (noise.pos_h_m, noise.pos_h_m, noise.pos_v_m)
        self.p11 = [r * r for r in rp]
        self.p12 = [0.0, 0.0, 0.0]
        self.p22 = [noise.vel_m_s ** 2] * 3
        self.off = off


class StateTracker:
    """Latest state of one aircraft from its telemetry; never reads a clock. ``nav``: the
    filter's and the jump gate's settings (config/gcs.yaml ``nav``)."""

    def __init__(self, sysid: int, origin: GeoOrigin, nav: NavConfig | None = None):
        self.sysid = sysid
        self.origin = origin
        self.nav = nav or NavConfig()
        self._pos = None  # raw GLOBAL_POSITION_INT fields (t_s, lat, lon, alt, vn, ve, vd)
        # the last sample in the local frame: (t_s, x, y, h, vn, ve, vd, north offset)
        self._local = None
        self._kf: _Filter | None = None  # the filter, while the vehicle reports its accuracy
        # the measurement noise of the samples (None: no accuracy reported: pass-through)
        self.noise: MeasurementNoise | None = None
        self.jumps = 0
        self.last_jump: Jump | None = None
        self._att = None  # (t_s, roll, pitch, yaw, yaw rate)
        self._state: AircraftState | None = None
        self._dirty = False
        self.samples = 0
        # the vehicle's clock minus the GCS's (s, from TIMESYNC): every vehicle process keeps
        # its own simulation clock, so its time_boot_ms is mapped onto ours before predicting
        self.clock_offset_s = 0.0

    def on_message(self, msg) -> bool:
        """Feed GLOBAL_POSITION_INT / ATTITUDE; True if it was usable. The state itself is
        derived lazily, once per new sample, when :attr:`state` or :meth:`predict` asks."""
        kind = msg.get_type()
        if kind == "GLOBAL_POSITION_INT":
            if not (-900_000_000 <= msg.lat <= 900_000_000
                    and -1_800_000_000 <= msg.lon <= 1_800_000_000):
                return False
            self._pos = (msg.time_boot_ms * 1e-3, msg.lat * 1e-7, msg.lon * 1e-7, msg.alt * 1e-3,
                         msg.vx * 0.01, msg.vy * 0.01, msg.vz * 0.01)
            self._on_position()
        elif kind == "ATTITUDE":
            if not (math.isfinite(msg.roll) and math.isfinite(msg.pitch)
                    and math.isfinite(msg.yaw)):
                return False
            t = msg.time_boot_ms * 1e-3
            r = euler_yaw_rate(msg.roll, msg.pitch, msg.pitchspeed, msg.yawspeed)
            prev = self._att
            if self.noise is not None and prev is not None and math.isfinite(prev[4]) \
                    and math.isfinite(r) and t > prev[0]:
                # a vehicle on real sensors reports its gyro's noise in the rates: the turn
                # rate the slots move by is low-passed (first order, yaw_rate_filter_s)
                dt = t - prev[0]
                r = prev[4] + dt / (self.nav.yaw_rate_filter_s + dt) * (r - prev[4])
            self._att = (t, msg.roll, msg.pitch, msg.yaw, r)
        else:
            return False
        self._dirty = True
        self.samples += 1
        return True

    @property
    def state(self) -> AircraftState | None:
        """The latest state (position and attitude combined), or None before both arrived."""
        if self._dirty and self._local is not None and self._att is not None:
            kf = self._kf
            if kf is not None:
                t, off = kf.t_s, kf.off
                (x, y, h), (vn, ve, vu) = kf.pos, kf.vel
                vd = -vu
            else:
                t, x, y, h, vn, ve, vd, off = self._local
            _, roll, pitch, yaw, yaw_rate = self._att
            if off != 0.0:
                yaw = wrap_pi(yaw + off)
            v, gamma, chi, alpha, beta, mu = wind_angles(roll, pitch, yaw, vn, ve, vd)
            # stamped with the POSITION's time: at 200 m/s one 8 ms plant step is 1.7 m, so
            # the position must be carried forward from its own sample time, not from a newer
            # ATTITUDE's (with jitter the two arrive in either order); attitude changes slowly
            self._state = AircraftState(self.sysid, t, x, y, h, vn, ve, vd,
                                        roll, pitch, yaw, v, gamma, chi, alpha, beta, mu,
                                        0.0, yaw_rate)
            self._dirty = False
        return self._state

    def predict(self, t_s: float) -> AircraftState | None:
        """The state carried to ``t_s`` (at its turn rate, :func:`turn_rate_rad_s`), forward or
        back: a sample stamped after ``t_s`` (the GCS's clock and the vehicle's, mapped by
        TIMESYNC, agree only to a few ms; a guidance tick runs a little late) is carried back,
        not used as it is (at 200 m/s, 9 ms is 1.8 m of slot error)."""
        s = self.state
        if s is None:
            return None
        dt = t_s - (s.t_s - self.clock_offset_s)
        if dt == 0.0:
            return s
        return carry(s, t_s, dt)

    # -- the filter and the jump gate (module doc) --------------------------------------------
    def _on_position(self) -> None:
        """The new raw sample ``_pos`` into the local frame, checked against the prediction,
        filtered while the vehicle reports its accuracy."""
        t, lat, lon, alt, vn, ve, vd = self._pos
        x, y, h = self.origin.to_local(lat, lon, alt)
        # velocity and yaw come in the aircraft's own north-east axes: turn them into the
        # local frame's (the meridian convergence; off the origin's meridian a track frame
        # built on the raw track would be rotated against the positions)
        off = self.origin.north_offset_rad(lat, lon)
        if off != 0.0:
            c, sn = math.cos(off), math.sin(off)
            vn, ve = c * vn - sn * ve, sn * vn + c * ve
        prev = self.state if self._local is not None else None
        jumped = prev is not None and self._jumped(prev, t, x, y, h)
        self._local = (t, x, y, h, vn, ve, vd, off)
        noise = self.noise
        if noise is None:
            self._kf = None
            return
        kf = self._kf
        if kf is not None and not jumped and t <= kf.t_s:
            return  # older than the filter's (reordered, repeated): the filter ignores it
        if jumped or kf is None or prev is None or t - kf.t_s > MAX_FILTER_GAP_S:
            self._kf = _Filter(t, (x, y, h), (vn, ve, -vd), noise, off)
            return
        self._filter(kf, carry(prev, t, t - prev.t_s), t, (x, y, h), (vn, ve, -vd), noise)
        kf.off = off

    def _jumped(self, prev: AircraftState, t: float, x: float, y: float, h: float) -> bool:
        dt = t - prev.t_s
        if dt <= 0.0:
            return False  # a repeated or reordered sample: nothing to compare it with
        p = carry(prev, t, dt)
        nav, n = self.nav, self.noise
        grow = nav.jump_gate_m + 0.5 * nav.jump_accel_m_s2 * dt * dt
        h_acc, v_acc = (n.h_acc_m, n.v_acc_m) if n is not None else (0.0, 0.0)
        d_h, d_v = math.hypot(x - p.x_m, y - p.y_m), abs(h - p.h_m)
        gate_h, gate_v = grow + nav.jump_gate_sigmas * h_acc, grow + nav.jump_gate_sigmas * v_acc
        if d_h > gate_h or d_v > gate_v:
            vertical = d_h <= gate_h
            self.jumps += 1
            self.last_jump = Jump(t, d_v if vertical else d_h, gate_v if vertical else gate_h,
                                  vertical)
            return True
        return False

    def _filter(self, kf: _Filter, pred: AircraftState, t: float, z_pos, z_vel,
                noise: MeasurementNoise) -> None:
        """One step of the per-axis filter: prior mean ``pred`` (the last filtered state
        carried to ``t``), covariance grown by the white acceleration, measurement update."""
        dt = t - kf.t_s
        sigma_a = self.nav.accel_noise_m_s2 + self.nav.manoeuvre_noise * abs(
            pred.speed_m_s * turn_rate_rad_s(pred))
        q = sigma_a * sigma_a  # (m/s^2)^2 per second of white acceleration
        prior_p = (pred.x_m, pred.y_m, pred.h_m)
        prior_v = (pred.vn_m_s, pred.ve_m_s, -pred.vd_m_s)
        rv2 = noise.vel_m_s ** 2
        for k, rp in enumerate((noise.pos_h_m, noise.pos_h_m, noise.pos_v_m)):
            p11, p12, p22 = kf.p11[k], kf.p12[k], kf.p22[k]
            p11 += dt * (2.0 * p12 + dt * p22) + q * dt ** 3 / 3.0
            p12 += dt * p22 + q * dt * dt / 2.0
            p22 += q * dt
            s11, s22 = p11 + rp * rp, p22 + rv2
            det = s11 * s22 - p12 * p12
            k11, k12 = (p11 * s22 - p12 * p12) / det, (p12 * s11 - p11 * p12) / det
            k21, k22 = (p12 * s22 - p22 * p12) / det, (p22 * s11 - p12 * p12) / det
            ip, iv = z_pos[k] - prior_p[k], z_vel[k] - prior_v[k]
            kf.pos[k] = prior_p[k] + k11 * ip + k12 * iv
            kf.vel[k] = prior_v[k] + k21 * ip + k22 * iv
            kf.p11[k] = (1.0 - k11) * p11 - k12 * p12
            kf.p12[k] = (1.0 - k11) * p12 - k12 * p22
            kf.p22[k] = -k21 * p12 + (1.0 - k22) * p22
        kf.t_s = t


def carry(s: AircraftState, t_s: float, dt: float) -> AircraftState:
    """``s`` carried ``dt`` seconds (forward or back) along its constant turn
    (:func:`turn_rate_rad_s`), stamped ``t_s``."""
    vg = s.ground_speed_m_s
    chi_dot = turn_rate_rad_s(s)
    chi = s.chi_rad + chi_dot * dt
    if abs(chi_dot) > 1e-6:
        dx = vg * (math.sin(chi) - math.sin(s.chi_rad)) / chi_dot
        dy = -vg * (math.cos(chi) - math.cos(s.chi_rad)) / chi_dot
    else:
        dx, dy = s.vn_m_s * dt, s.ve_m_s * dt
    # (built directly, not with _replace: this runs for every aircraft at every tick)
    return AircraftState(s.sysid, t_s, s.x_m + dx, s.y_m + dy, s.h_m - s.vd_m_s * dt,
                         vg * math.cos(chi), vg * math.sin(chi), s.vd_m_s, s.roll_rad,
                         s.pitch_rad, s.yaw_rad + chi_dot * dt, s.speed_m_s, s.gamma_rad, chi,
                         s.alpha_rad, s.beta_rad, s.mu_rad,
                         s.age_s + dt if dt > 0.0 else s.age_s,  # a future sample is fresh
                         s.yaw_rate_rad_s)
