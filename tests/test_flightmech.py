"""Shared conversions: quaternions, wind angles, geodesy, formation geometry."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from mission.flightmech import (attitude_from_wind_angles, euler_to_quaternion,
                                quaternion_to_euler, wind_angles)
from mission.formation import (relative_in_track_frame, relative_in_track_frame_1, slot_error,
                               slot_position)
from mission.geodesy import GeoOrigin

angle = st.floats(-3.0, 3.0)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.floats(-1.4, 1.4), st.floats(-1.4, 1.4), angle)
def test_quaternion_round_trip(roll, pitch, yaw):
    assert_allclose(quaternion_to_euler(*euler_to_quaternion(roll, pitch, yaw)), (roll, pitch, yaw),
                    atol=1e-9)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.floats(-0.2, 0.4), st.floats(-1.2, 1.2), st.floats(-0.5, 0.5), angle)
def test_wind_angles_invert_attitude_from_wind_angles(alpha, mu, gamma, chi):
    roll, pitch, yaw = attitude_from_wind_angles(alpha, mu, gamma, chi)
    v = 200.0
    vn, ve, vd = (v * math.cos(gamma) * math.cos(chi), v * math.cos(gamma) * math.sin(chi),
                  -v * math.sin(gamma))
    V, g, c, a, b, m = wind_angles(roll, pitch, yaw, vn, ve, vd)
    assert_allclose((V, g, a, b, m), (v, gamma, alpha, 0.0, mu), atol=1e-9)
    assert abs(math.remainder(c - chi, 2 * math.pi)) < 1e-9


def test_level_flight_wind_angles():
    # level, wings level, pitch 2 deg, flying north at 200 m/s: alpha = pitch, mu = 0
    V, g, c, a, b, m = wind_angles(0.0, math.radians(2), 0.0, 200.0, 0.0, 0.0)
    assert_allclose((V, g, c, a, b, m), (200.0, 0.0, 0.0, math.radians(2), 0.0, 0.0), atol=1e-12)


def test_geodesy_round_trip_and_altitude_is_altitude():
    o = GeoOrigin()
    for x, y, h in ((70000.0, -1000.0, 3000.0), (-2000.0, 15000.0, 2950.0), (0.0, 0.0, 0.0)):
        lat, lon, alt = o.to_geodetic(x, y, h)
        assert alt == h
        assert_allclose(o.to_local(lat, lon, alt), (x, y, h), atol=1e-3)


def test_formation_geometry_in_track_frame():
    # leader at origin heading east (chi = 90 deg): dx forward = +y, dy right = -x (south)
    chi = math.pi / 2
    x, y, h = slot_position(0.0, 0.0, 3000.0, chi, -500.0, 500.0, 0.0)
    assert_allclose((x, y, h), (-500.0, -500.0, 3000.0), atol=1e-9)
    assert_allclose(relative_in_track_frame(0.0, 0.0, 3000.0, chi, x, y, h), (-500, 500, 0),
                    atol=1e-9)
    # a follower 10 m behind and 5 m left of its slot, 2 m low
    e = slot_error(0.0, 0.0, 3000.0, chi, x + 5.0, y - 10.0, h - 2.0, -500.0, 500.0, 0.0)
    assert_allclose(e, (10.0, 5.0, 2.0), atol=1e-9)
    # vectorised over followers
    ex, ey, ez = slot_error(0.0, 0.0, 0.0, 0.0, np.array([-500.0, -1000.0]), np.zeros(2),
                            np.zeros(2), np.array([-500.0, -500.0]), np.array([0.0, -500.0]), 0.0)
    assert_allclose(ex, [0.0, 500.0])
    assert_allclose(ey, [0.0, -500.0])


def test_one_aircraft_track_frame_matches_the_vectorised_one():
    r = np.random.default_rng(3)
    pts = r.uniform(-1e5, 1e5, (2000, 6))
    chi = r.uniform(-4.0, 4.0, 2000)
    ref = relative_in_track_frame(pts[:, 0], pts[:, 1], pts[:, 2], chi, pts[:, 3], pts[:, 4],
                                  pts[:, 5])
    for k in range(2000):
        got = relative_in_track_frame_1(*(float(v) for v in pts[k, :3]), float(chi[k]),
                                        *(float(v) for v in pts[k, 3:]))
        # the same formula; cos/sin from libm and from numpy may differ in the last bit
        assert_allclose(got, (ref[0][k], ref[1][k], ref[2][k]), rtol=0, atol=1e-9)
