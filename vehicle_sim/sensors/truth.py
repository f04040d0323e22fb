"""The true state the sensor models sample, and the small geodetic helpers they share.

:class:`TruthSample` is one plant step in SI units: geodetic position, NED velocity, Euler
attitude, body rates, calibrated airspeed and the specific force in body axes (what an
accelerometer measures). The plant does not report accelerations, so :class:`TruthTracker`
derives the specific force from successive NED velocities: ``f_ned = (v_k - v_{k-1}) / dt - g``
rotated into body axes. Integrating that force back (``v_k = v_{k-1} + (C f + g) dt``) gives the
plant's velocity exactly, so a dead-reckoning filter fed ideal sensors follows the plant.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

GRAVITY_M_S2 = 9.80665  # standard gravity, used both to form and to remove the specific force
WGS84_A_M = 6378137.0
WGS84_E2 = 6.69437999014e-3


@dataclass(frozen=True, slots=True)
class TruthSample:
    """One sample of the true state: ``t_s`` simulation time (s); lat/lon (deg), alt (m AMSL);
    NED velocity (m/s); roll/pitch/yaw (rad); body rates p, q, r (rad/s); calibrated airspeed
    (m/s); specific force in body axes fx, fy, fz (m/s/s, x forward, y right, z down; level
    unaccelerated flight reads fz = -g)."""

    t_s: float
    lat_deg: float
    lon_deg: float
    alt_m: float
    vn_m_s: float
    ve_m_s: float
    vd_m_s: float
    roll_rad: float
    pitch_rad: float
    yaw_rad: float
    p_rad_s: float = 0.0
    q_rad_s: float = 0.0
    r_rad_s: float = 0.0
    cas_m_s: float = 0.0
    fx_m_s2: float = 0.0
    fy_m_s2: float = 0.0
    fz_m_s2: float = -GRAVITY_M_S2


def body_to_ned(roll_rad: float, pitch_rad: float, yaw_rad: float) -> np.ndarray:
    """Direction-cosine matrix C (3x3) with ``v_ned = C @ v_body`` (aerospace Z-Y-X Euler)."""
    sr, cr = math.sin(roll_rad), math.cos(roll_rad)
    sp, cp = math.sin(pitch_rad), math.cos(pitch_rad)
    sy, cy = math.sin(yaw_rad), math.cos(yaw_rad)
    return np.array([[cp * cy, sr * sp * cy - cr * sy, cr * sp * cy + sr * sy],
                     [cp * sy, sr * sp * sy + cr * cy, cr * sp * sy - sr * cy],
                     [-sp, sr * cp, cr * cp]])


def radii_m(lat_deg: float, alt_m: float) -> tuple[float, float]:
    """(meridian, east) radii (m) at ``lat_deg`` and ``alt_m`` on WGS-84: a northward metre is
    ``1 / meridian`` rad of latitude, an eastward one ``1 / east`` rad of longitude."""
    s = math.sin(math.radians(lat_deg))
    w = 1.0 - WGS84_E2 * s * s
    m = WGS84_A_M * (1.0 - WGS84_E2) / (w * math.sqrt(w))
    n = WGS84_A_M / math.sqrt(w)
    return m + alt_m, (n + alt_m) * math.cos(math.radians(lat_deg))


def offset_deg(lat_deg: float, alt_m: float, north_m: float, east_m: float
               ) -> tuple[float, float]:
    """(dlat, dlon) in degrees of a (north, east) offset in metres at (lat, alt)."""
    rm, re = radii_m(lat_deg, alt_m)
    return math.degrees(north_m / rm), math.degrees(east_m / re)


class TruthTracker:
    """Plant samples -> :class:`TruthSample`, with the specific force from velocity steps."""

    def __init__(self):
        self._prev: tuple[float, float, float, float] | None = None  # t, vn, ve, vd

    def sample(self, s) -> TruthSample:
        """The truth of a :class:`vehicle_sim.plant.PlantState` (or anything with its fields);
        the first sample (and one after a time step <= 0) takes the acceleration as zero."""
        acc = (0.0, 0.0, 0.0)
        if self._prev is not None and s.t_s > self._prev[0]:
            dt = s.t_s - self._prev[0]
            acc = ((s.vn_m_s - self._prev[1]) / dt, (s.ve_m_s - self._prev[2]) / dt,
                   (s.vd_m_s - self._prev[3]) / dt)
        self._prev = (s.t_s, s.vn_m_s, s.ve_m_s, s.vd_m_s)
        c = body_to_ned(s.roll_rad, s.pitch_rad, s.yaw_rad)
        f_body = c.T @ np.array([acc[0], acc[1], acc[2] - GRAVITY_M_S2])
        return TruthSample(s.t_s, s.lat_deg, s.lon_deg, s.alt_m, s.vn_m_s, s.ve_m_s, s.vd_m_s,
                           s.roll_rad, s.pitch_rad, s.yaw_rad, s.p_rad_s, s.q_rad_s, s.r_rad_s,
                           s.cas_m_s, float(f_body[0]), float(f_body[1]), float(f_body[2]))
