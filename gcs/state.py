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
"""

from __future__ import annotations

import math
from typing import NamedTuple

from mission.angles import wrap_pi
from mission.flightmech import coordinated_turn_rate_rad_s, wind_angles
from mission.geodesy import GeoOrigin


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


class StateTracker:
    """Latest state of one aircraft from its telemetry; never reads a clock."""

    def __init__(self, sysid: int, origin: GeoOrigin):
        self.sysid = sysid
        self.origin = origin
        self._pos = None  # raw GLOBAL_POSITION_INT fields (t_s, lat, lon, alt, vn, ve, vd)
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
        elif kind == "ATTITUDE":
            if not (math.isfinite(msg.roll) and math.isfinite(msg.pitch)
                    and math.isfinite(msg.yaw)):
                return False
            self._att = (msg.time_boot_ms * 1e-3, msg.roll, msg.pitch, msg.yaw,
                         euler_yaw_rate(msg.roll, msg.pitch, msg.pitchspeed, msg.yawspeed))
        else:
            return False
        self._dirty = True
        self.samples += 1
        return True

    @property
    def state(self) -> AircraftState | None:
        """The latest state (position and attitude combined), or None before both arrived."""
        if self._dirty and self._pos is not None and self._att is not None:
            t, lat, lon, alt, vn, ve, vd = self._pos
            x, y, h = self.origin.to_local(lat, lon, alt)
            _, roll, pitch, yaw, yaw_rate = self._att
            # velocity and yaw come in the aircraft's own north-east axes: turn them into the
            # local frame's (the meridian convergence; off the origin's meridian a track frame
            # built on the raw track would be rotated against the positions)
            off = self.origin.north_offset_rad(lat, lon)
            if off != 0.0:
                c, sn = math.cos(off), math.sin(off)
                vn, ve = c * vn - sn * ve, sn * vn + c * ve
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
