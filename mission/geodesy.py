"""Geodetic <-> scenario-local frame (x north, y east, h up; metres), on pymap3d's WGS-84.

Local ``(x, y)`` are the north/east components, on the origin's tangent plane (ENU), of the
point's footprint at the origin's altitude; ``h`` is the geodetic altitude above the origin's.
Keeping ``h`` an altitude (not the ENU "up", which drops ~385 m below the tangent plane at 70 km)
means an aircraft holding 3000 m flies level in local coordinates, as in the paper's flat-earth
model, while horizontal positions stay exact on the WGS-84 ellipsoid.

The forward conversion runs for every telemetry sample, so it is a kernel
(:func:`geodetic_to_local`): pymap3d's ``geodetic2ecef`` and the ECEF -> ENU rotation written
in the same operations, which gives pymap3d's results to the last bit (tests/test_geodesy.py
compares them); the origin, the inverse and everything else use pymap3d itself.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pymap3d
from pymap3d.ellipsoid import Ellipsoid

from mission.jit import kernel

# built once: pymap3d makes a new WGS-84 Ellipsoid per call without it (half of a conversion)
_WGS84 = Ellipsoid.from_name("wgs84")


@dataclass(frozen=True)
class GeoOrigin:
    """Scenario origin: latitude/longitude in degrees, altitude in metres (WGS-84 ellipsoid)."""

    lat_deg: float = 31.2
    lon_deg: float = 121.5
    alt_m: float = 0.0

    @cached_property
    def _frame(self) -> np.ndarray:
        """The origin as :func:`geodetic_to_local` takes it: its ECEF position (m), the
        ECEF -> ENU rotation terms, its altitude (m) and the ellipsoid's axes (m); once per
        origin."""
        x0, y0, z0 = pymap3d.geodetic2ecef(self.lat_deg, self.lon_deg, self.alt_m, ell=_WGS84)
        lat, lon = math.radians(self.lat_deg), math.radians(self.lon_deg)
        return np.array([float(x0), float(y0), float(z0), math.sin(lat), math.cos(lat),
                         math.sin(lon), math.cos(lon), self.alt_m, _WGS84.semimajor_axis,
                         _WGS84.semiminor_axis])

    def to_local(self, lat_deg, lon_deg, alt_m):
        """(lat, lon, alt) -> (x_north_m, y_east_m, h_up_m); accepts floats or numpy arrays
        (:func:`geodetic_to_local`)."""
        if type(lat_deg) is float and type(lon_deg) is float and type(alt_m) is float:
            return geodetic_to_local(lat_deg, lon_deg, alt_m, self._frame)  # (per sample)
        lat, lon, alt = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64)
                                              for a in (lat_deg, lon_deg, alt_m)))
        if lat.ndim == 0:
            return geodetic_to_local(float(lat), float(lon), float(alt), self._frame)
        out = np.empty((3,) + lat.shape)
        geodetic_to_local_array(lat.ravel(), lon.ravel(), alt.ravel(), self._frame,
                                out.reshape(3, -1))
        return out[0], out[1], out[2]

    def north_offset_rad(self, lat_deg: float, lon_deg: float) -> float:
        """Angle (rad, clockwise) from the origin frame's x axis to true north at (lat, lon):
        a bearing ``b`` measured there (a track, a heading) is ``b + offset`` in the local
        frame. It is the meridian convergence, about ``dlon sin(lat)``: 0 on the origin's
        meridian, 0.12 deg 25 km east of it at 31 N (where 1.8 km behind the leader is 4 m
        sideways)."""
        return north_offset(lat_deg, lon_deg, self._frame)

    def to_geodetic(self, x_north_m: float, y_east_m: float, h_up_m: float) -> tuple[float, float, float]:
        """(x_north, y_east, h_up) -> (lat_deg, lon_deg, alt_m); exact inverse of to_local (< 1 mm)."""
        up = 0.0
        for _ in range(6):
            lat, lon, alt = pymap3d.enu2geodetic(y_east_m, x_north_m, up, self.lat_deg,
                                                 self.lon_deg, self.alt_m, ell=_WGS84)
            err = float(alt) - self.alt_m
            if abs(err) < 1e-4:
                break
            up -= err
        return float(lat), float(lon), float(h_up_m + self.alt_m)


def _example_point():
    return 31.2, 121.5, 3000.0, GeoOrigin()._frame


@kernel(_example_point)
def geodetic_to_local(lat_deg, lon_deg, alt_m, frame):
    """(lat, lon, alt) (deg, deg, m) -> (x_north_m, y_east_m, h_up_m) about the origin
    ``frame`` (:attr:`GeoOrigin._frame`): the point's footprint at the origin's altitude in
    ECEF (pymap3d's ``geodetic2ecef``), rotated into the origin's ENU axes; h the altitude
    above the origin's."""
    x0, y0, z0, slat, clat, slon, clon, alt0, a, b = (frame[0], frame[1], frame[2], frame[3],
                                                      frame[4], frame[5], frame[6], frame[7],
                                                      frame[8], frame[9])
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    n_m = a ** 2 / math.hypot(a * math.cos(lat), b * math.sin(lat))  # prime vertical radius
    x = (n_m + alt0) * math.cos(lat) * math.cos(lon)
    y = (n_m + alt0) * math.cos(lat) * math.sin(lon)
    z = (n_m * (b / a) ** 2 + alt0) * math.sin(lat)
    dx, dy, dz = x - x0, y - y0, z - z0
    t = clon * dx + slon * dy
    east = -slon * dx + clon * dy
    north = -slat * t + clat * dz
    return north, east, alt_m - alt0


def _example_array():
    z = np.zeros(2)
    return z, z, z, GeoOrigin()._frame, np.zeros((3, 2))


@kernel(_example_array)
def geodetic_to_local_array(lat_deg, lon_deg, alt_m, frame, out):
    """:func:`geodetic_to_local` of every point of the (P,) arrays into ``out`` (3, P)."""
    for p in range(lat_deg.shape[0]):
        out[0, p], out[1, p], out[2, p] = geodetic_to_local(lat_deg[p], lon_deg[p], alt_m[p],
                                                            frame)


@kernel(lambda: (31.2, 121.5, GeoOrigin()._frame))
def north_offset(lat_deg, lon_deg, frame):
    """:meth:`GeoOrigin.north_offset_rad` about the origin ``frame``: true north at (lat, lon)
    in ECEF, projected on the origin's east and north axes (rad, clockwise)."""
    slat0, clat0, slon0, clon0 = frame[3], frame[4], frame[5], frame[6]
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    slat, clat, slon, clon = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
    nx, ny, nz = -slat * clon, -slat * slon, clat
    east0 = -slon0 * nx + clon0 * ny
    north0 = -slat0 * (clon0 * nx + slon0 * ny) + clat0 * nz
    return math.atan2(east0, north0)
