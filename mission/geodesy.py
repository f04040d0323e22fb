"""Geodetic <-> scenario-local frame (x north, y east, h up; metres), via pymap3d.

Local ``(x, y)`` are the north/east components, on the origin's tangent plane (ENU), of the
point's footprint at the origin's altitude; ``h`` is the geodetic altitude above the origin's.
Keeping ``h`` an altitude (not the ENU "up", which drops ~385 m below the tangent plane at 70 km)
means an aircraft holding 3000 m flies level in local coordinates, as in the paper's flat-earth
model, while horizontal positions stay exact on the WGS-84 ellipsoid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import pymap3d
from pymap3d.ellipsoid import Ellipsoid

# built once: pymap3d makes a new WGS-84 Ellipsoid per call without it (half of a conversion)
_WGS84 = Ellipsoid.from_name("wgs84")


@dataclass(frozen=True)
class GeoOrigin:
    """Scenario origin: latitude/longitude in degrees, altitude in metres (WGS-84 ellipsoid)."""

    lat_deg: float = 31.2
    lon_deg: float = 121.5
    alt_m: float = 0.0

    @cached_property
    def _frame(self) -> tuple:
        """Origin ECEF (m) and the ECEF->ENU rotation terms, computed once per origin."""
        x0, y0, z0 = pymap3d.geodetic2ecef(self.lat_deg, self.lon_deg, self.alt_m, ell=_WGS84)
        lat, lon = math.radians(self.lat_deg), math.radians(self.lon_deg)
        return (float(x0), float(y0), float(z0), math.sin(lat), math.cos(lat), math.sin(lon),
                math.cos(lon))

    def to_local(self, lat_deg, lon_deg, alt_m):
        """(lat, lon, alt) -> (x_north_m, y_east_m, h_up_m); accepts floats or numpy arrays.

        pymap3d's geodetic2enu, with the origin's ECEF position and rotation cached (this runs
        for every telemetry sample).
        """
        x0, y0, z0, slat, clat, slon, clon = self._frame
        x, y, z = pymap3d.geodetic2ecef(lat_deg, lon_deg, self.alt_m, ell=_WGS84)
        dx, dy, dz = x - x0, y - y0, z - z0
        t = clon * dx + slon * dy
        e = -slon * dx + clon * dy
        n = -slat * t + clat * dz
        if not hasattr(n, "shape") or n.shape == ():
            return float(n), float(e), float(alt_m - self.alt_m)
        return n, e, alt_m - self.alt_m

    def north_offset_rad(self, lat_deg: float, lon_deg: float) -> float:
        """Angle (rad, clockwise) from the origin frame's x axis to true north at (lat, lon):
        a bearing ``b`` measured there (a track, a heading) is ``b + offset`` in the local
        frame. It is the meridian convergence, about ``dlon sin(lat)``: 0 on the origin's
        meridian, 0.12 deg 25 km east of it at 31 N (where 1.8 km behind the leader is 4 m
        sideways)."""
        _, _, _, slat0, clat0, slon0, clon0 = self._frame
        lat, lon = math.radians(lat_deg), math.radians(lon_deg)
        slat, clat, slon, clon = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
        # true north there, in ECEF, projected on the origin's east and north axes
        nx, ny, nz = -slat * clon, -slat * slon, clat
        east0 = -slon0 * nx + clon0 * ny
        north0 = -slat0 * (clon0 * nx + slon0 * ny) + clat0 * nz
        return math.atan2(east0, north0)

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
