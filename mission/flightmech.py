"""Flight-mechanics conversions shared by the vehicle and the GCS (angles in rad).

The conversions run for every aircraft at every tick are kernels (:mod:`mission.jit`); the
small closed forms stay plain Python (a kernel call costs more than they do)."""

from __future__ import annotations

import math

from mission.angles import G0_M_S2
from mission.jit import kernel


def coordinated_turn_rate_rad_s(speed_m_s: float, bank_rad: float) -> float:
    """The turn rate (rad/s, positive right) of a coordinated level turn at ``bank_rad`` and
    true airspeed ``speed_m_s``: g tan(mu) / V."""
    return turn_rate_of_tan_rad_s(speed_m_s, math.tan(bank_rad))


def turn_rate_of_tan_rad_s(speed_m_s: float, tan_bank: float) -> float:
    """:func:`coordinated_turn_rate_rad_s` of a bank given by its tangent ``tan_bank``."""
    return G0_M_S2 * tan_bank / speed_m_s


def coordinated_bank_rad(speed_m_s: float, turn_rate_rad_s: float) -> float:
    """The bank (rad) of a coordinated level turn at ``turn_rate_rad_s`` and ``speed_m_s``:
    atan(V omega / g), the inverse of :func:`coordinated_turn_rate_rad_s`."""
    return math.atan(speed_m_s * turn_rate_rad_s / G0_M_S2)


def turn_radius_m(speed_m_s: float, bank_rad: float) -> float:
    """The radius (m) of a coordinated level turn at ``bank_rad`` and ``speed_m_s``:
    V^2 / (g tan(mu)) (V / omega)."""
    return speed_m_s * speed_m_s / (G0_M_S2 * math.tan(bank_rad))


def bank_for_radius_rad(speed_m_s: float, radius_m: float) -> float:
    """The bank (rad) of a coordinated level turn of ``radius_m`` at ``speed_m_s``:
    atan(V^2 / (g R)), the inverse of :func:`turn_radius_m`."""
    return math.atan(speed_m_s * speed_m_s / (G0_M_S2 * radius_m))


@kernel(lambda: (100.0, 200.0, 3000.0))
def s_turn_time_s(shift_m: float, speed_m_s: float, radius_m: float) -> float:
    """Time (s) of two opposite arcs of ``radius_m`` that move the track sideways by ``shift_m``
    (m) at ``speed_m_s`` (beyond 2 R: two quarter turns and a straight cross leg)."""
    if shift_m <= 2.0 * radius_m:
        return 2.0 * radius_m * math.acos(1.0 - shift_m / (2.0 * radius_m)) / speed_m_s
    return (math.pi * radius_m + shift_m - 2.0 * radius_m) / speed_m_s


@kernel(lambda: (10.0, 200.0, 3000.0))
def s_turn_shift_m(t_s: float, speed_m_s: float, radius_m: float) -> float:
    """Sideways displacement (m) an S-turn of ``t_s`` (s) at ``radius_m`` makes (the inverse of
    :func:`s_turn_time_s`)."""
    theta = speed_m_s * t_s / (2.0 * radius_m)
    if theta <= math.pi / 2:
        return 2.0 * radius_m * (1.0 - math.cos(theta))
    return 2.0 * radius_m + speed_m_s * t_s - math.pi * radius_m


@kernel(lambda: (5.0, 0.3, 200.0, 4000.0))
def turn_offset_m(t_s: float, heading_rad: float, speed_m_s: float, radius_m: float) -> float:
    """Sideways displacement (m, right +) after ``t_s`` (s) of an aircraft at ``speed_m_s``
    flying ``heading_rad`` right of its track (|heading| <= pi/2) that turns left on an arc of
    ``radius_m`` until it flies square to the track, then straight on:
    R (cos(heading - V t / R) - cos(heading)), then -V per second."""
    t_arc = (heading_rad + 0.5 * math.pi) * radius_m / max(speed_m_s, 1e-9)
    if t_s <= t_arc:
        return radius_m * (math.cos(heading_rad - speed_m_s * t_s / radius_m)
                           - math.cos(heading_rad))
    return -radius_m * math.cos(heading_rad) - speed_m_s * (t_s - t_arc)


@kernel(lambda: (5.0, 40.0, 200.0, 4000.0, 2.0))
def reach_interval_m(t_s: float, lateral_speed_m_s: float, speed_m_s: float, radius_m: float,
                     delay_s: float) -> tuple[float, float]:
    """Where (lo, hi; m right of where it is now) an aircraft at ``speed_m_s`` crossing its
    track at ``lateral_speed_m_s`` (right +) can be after ``t_s`` (s): on at that rate through
    ``delay_s`` (s, its roll into a turn), then turning either way on arcs of ``radius_m``
    (:func:`turn_offset_m`, to the left for lo, mirrored for hi)."""
    ratio = max(-1.0, min(1.0, lateral_speed_m_s / max(speed_m_s, 1e-9)))
    heading = math.asin(ratio)
    drift = lateral_speed_m_s * min(t_s, delay_s)
    t = max(t_s - delay_s, 0.0)
    return (drift + turn_offset_m(t, heading, speed_m_s, radius_m),
            drift - turn_offset_m(t, -heading, speed_m_s, radius_m))


@kernel(lambda: (1.0, 0.0, 0.0, 0.0))
def quaternion_to_euler(w: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    """Unit quaternion (MAVLink order w, x, y, z) -> (roll, pitch, yaw) rad, ZYX."""
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    sp = 2.0 * (w * y - z * x)
    pitch = math.asin(max(-1.0, min(1.0, sp)))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


@kernel(lambda: (0.1, 0.05, 0.2))
def euler_to_quaternion(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


@kernel()
def _dcm_ned_to_body(roll: float, pitch: float, yaw: float):
    """Rows: body x, y, z axes expressed in NED (ZYX Euler)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return ((cp * cy, cp * sy, -sp),
            (sr * sp * cy - cr * sy, sr * sp * sy + cr * cy, sr * cp),
            (cr * sp * cy + sr * sy, cr * sp * sy - sr * cy, cr * cp))


@kernel()
def _perpendicular(a0, a1, a2, t):
    """The unit component of (a0, a1, a2) perpendicular to the unit vector ``t``."""
    d = a0 * t[0] + a1 * t[1] + a2 * t[2]
    p = (a0 - d * t[0], a1 - d * t[1], a2 - d * t[2])
    n = math.sqrt(p[0] ** 2 + p[1] ** 2 + p[2] ** 2)
    if n == 0.0:
        n = 1.0
    return (p[0] / n, p[1] / n, p[2] / n)


@kernel(lambda: (0.1, 0.05, 0.2, 200.0, 3.0, 1.0))
def wind_angles(roll: float, pitch: float, yaw: float, vn: float, ve: float, vd: float
                ) -> tuple[float, float, float, float, float, float]:
    """Attitude (rad) + velocity (m/s NED) -> (V m/s, gamma, chi, alpha, beta, mu) rad.

    Uses the inertial velocity (no wind known to the GCS), so alpha/beta/mu are the
    ground-referenced angles; they equal the aerodynamic ones in still air. mu is the bank of
    the lift plane about the velocity vector, measured from the vertical plane through it.
    """
    v = math.sqrt(vn * vn + ve * ve + vd * vd)
    if v < 1e-6:
        return 0.0, 0.0, yaw, 0.0, 0.0, roll
    gamma = math.asin(max(-1.0, min(1.0, -vd / v)))
    chi = math.atan2(ve, vn)
    bx, by, bz = _dcm_ned_to_body(roll, pitch, yaw)
    u = bx[0] * vn + bx[1] * ve + bx[2] * vd
    vb = by[0] * vn + by[1] * ve + by[2] * vd
    w = bz[0] * vn + bz[1] * ve + bz[2] * vd
    alpha = math.atan2(w, u)
    beta = math.asin(max(-1.0, min(1.0, vb / v)))
    t = (vn / v, ve / v, vd / v)
    # "up" references perpendicular to the velocity: body -z, and world up (-D)
    lift = _perpendicular(-bz[0], -bz[1], -bz[2], t)
    up = _perpendicular(0.0, 0.0, -1.0, t)
    cross = (up[1] * lift[2] - up[2] * lift[1], up[2] * lift[0] - up[0] * lift[2],
             up[0] * lift[1] - up[1] * lift[0])
    sin_mu = cross[0] * t[0] + cross[1] * t[1] + cross[2] * t[2]
    cos_mu = up[0] * lift[0] + up[1] * lift[1] + up[2] * lift[2]
    return v, gamma, chi, alpha, beta, math.atan2(sin_mu, cos_mu)


@kernel(lambda: (0.05, 0.1, 0.0, 0.2, 0.0))
def attitude_from_wind_angles(alpha: float, mu: float, gamma: float, chi: float,
                              beta: float = 0.0) -> tuple[float, float, float]:
    """(alpha, mu, gamma, chi[, beta]) rad -> Euler (roll, pitch, yaw) rad.

    DCM(NED -> body) = R_z(-beta) R_y(alpha) W, with W = R_x(mu) R_y(gamma) R_z(chi) the wind
    frame; written out in closed form (called for every aircraft at every guidance tick).
    """
    ca, sa = math.cos(alpha), math.sin(alpha)
    cm, sm = math.cos(mu), math.sin(mu)
    cg, sg = math.cos(gamma), math.sin(gamma)
    cc, sc = math.cos(chi), math.sin(chi)
    cb, sb = math.cos(beta), math.sin(beta)
    w0 = (cg * cc, cg * sc, -sg)
    w1 = (sm * sg * cc - cm * sc, sm * sg * sc + cm * cc, sm * cg)
    w2 = (cm * sg * cc + sm * sc, cm * sg * sc - sm * cc, cm * cg)
    a0 = (ca * w0[0] - sa * w2[0], ca * w0[1] - sa * w2[1], ca * w0[2] - sa * w2[2])
    a2 = (sa * w0[0] + ca * w2[0], sa * w0[1] + ca * w2[1], sa * w0[2] + ca * w2[2])
    c00, c01, c02 = cb * a0[0] - sb * w1[0], cb * a0[1] - sb * w1[1], cb * a0[2] - sb * w1[2]
    c12 = sb * a0[2] + cb * w1[2]
    pitch = -math.asin(max(-1.0, min(1.0, c02)))
    return math.atan2(c12, a2[2]), pitch, math.atan2(c01, c00)
