"""The local-frame kernels against pymap3d itself (mission/geodesy.py)."""
import math

import numpy as np
import pymap3d
import pytest

from mission.geodesy import _WGS84, GeoOrigin


def _reference(origin: GeoOrigin, lat, lon, alt):
    """pymap3d's own geodetic2ecef and ECEF -> ENU at the origin (the footprint at the
    origin's altitude; h the altitude above the origin's)."""
    x, y, z = pymap3d.geodetic2ecef(lat, lon, origin.alt_m, ell=_WGS84)
    x0, y0, z0 = pymap3d.geodetic2ecef(origin.lat_deg, origin.lon_deg, origin.alt_m, ell=_WGS84)
    e, n, _ = pymap3d.ecef2enuv(x - x0, y - y0, z - z0, origin.lat_deg, origin.lon_deg)
    return n, e, alt - origin.alt_m


def test_to_local_matches_pymap3d_to_the_micrometre():
    rng = np.random.default_rng(3)
    for origin in (GeoOrigin(), GeoOrigin(-45.0, 170.0, 120.0), GeoOrigin(69.0, -20.0, 0.0)):
        lat = origin.lat_deg + rng.normal(0.0, 0.5, 200)
        lon = origin.lon_deg + rng.normal(0.0, 0.5, 200)
        alt = 3000.0 + rng.normal(0.0, 500.0, 200)
        ref = _reference(origin, lat, lon, alt)
        arr = origin.to_local(lat, lon, alt)
        for k in range(3):
            np.testing.assert_allclose(arr[k], ref[k], rtol=0, atol=1e-6)
        for i in range(0, 200, 37):  # the scalar path gives the array path's values
            assert origin.to_local(float(lat[i]), float(lon[i]), float(alt[i])) == \
                tuple(float(a[i]) for a in arr)


def test_north_offset_is_the_meridian_convergence():
    o = GeoOrigin()
    assert abs(o.north_offset_rad(o.lat_deg + 0.3, o.lon_deg)) < 1e-12
    east = o.north_offset_rad(o.lat_deg, o.lon_deg + 0.25)
    assert east == pytest.approx(-math.radians(0.25) * math.sin(math.radians(o.lat_deg)), rel=1e-3)


def test_round_trip():
    o = GeoOrigin()
    lat, lon, alt = o.to_geodetic(1234.5, -2345.6, 3000.0)
    x, y, h = o.to_local(lat, lon, alt)
    assert abs(x - 1234.5) < 1e-3 and abs(y + 2345.6) < 1e-3 and abs(h - 3000.0) < 1e-6
