"""Analytic trajectories for the sensor and navigation-filter tests: level flight at constant
speed, straight or at a constant turn rate, sampled at the plant's 120 Hz."""

from __future__ import annotations

import math

import numpy as np

from vehicle_sim.sensors import GRAVITY_M_S2, TruthSample, body_to_ned
from vehicle_sim.sensors.truth import radii_m

DT_S = 1.0 / 120.0


def level_flight(duration_s: float, speed_m_s: float = 200.0, turn_rate_rad_s: float = 0.0,
                 heading_rad: float = 0.3, lat_deg: float = 31.2, lon_deg: float = 121.5,
                 alt_m: float = 3000.0, dt_s: float = DT_S):
    """TruthSamples of a coordinated level turn (straight for rate 0): heading
    ``heading + rate t``, bank ``atan(V rate / g)``, the specific force of that turn; the
    position integrated exactly along the heading at mid-step."""
    bank = math.atan(speed_m_s * turn_rate_rad_s / GRAVITY_M_S2)
    lat, lon = lat_deg, lon_deg
    for k in range(int(round(duration_s / dt_s)) + 1):
        t = k * dt_s
        psi = heading_rad + turn_rate_rad_s * t
        acc = np.array([-speed_m_s * turn_rate_rad_s * math.sin(psi),
                        speed_m_s * turn_rate_rad_s * math.cos(psi), -GRAVITY_M_S2])
        f = body_to_ned(bank, 0.0, psi).T @ acc
        yield TruthSample(t, lat, lon, alt_m, speed_m_s * math.cos(psi),
                          speed_m_s * math.sin(psi), 0.0, bank, 0.0, psi, 0.0, 0.0,
                          turn_rate_rad_s, speed_m_s, float(f[0]), float(f[1]), float(f[2]))
        mid = heading_rad + turn_rate_rad_s * (t + 0.5 * dt_s)
        rm, re = radii_m(lat, alt_m)
        lat += math.degrees(speed_m_s * math.cos(mid) * dt_s / rm)
        lon += math.degrees(speed_m_s * math.sin(mid) * dt_s / re)


def ned_error_m(lat_deg: float, lon_deg: float, alt_m: float, truth: TruthSample
                ) -> tuple[float, float, float]:
    """(north, east, down) of a position relative to the truth's, in metres."""
    rm, re = radii_m(truth.lat_deg, truth.alt_m)
    return (math.radians(lat_deg - truth.lat_deg) * rm, math.radians(lon_deg - truth.lon_deg) * re,
            truth.alt_m - alt_m)


def still(t_s: float, lat_deg: float = 31.2, lon_deg: float = 121.5, alt_m: float = 3000.0,
          cas_m_s: float = 200.0) -> TruthSample:
    """A truth sample at rest at a fixed point (for noise statistics)."""
    return TruthSample(t_s, lat_deg, lon_deg, alt_m, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                       cas_m_s=cas_m_s)
