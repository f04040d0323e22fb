"""Formation geometry in the leader's horizontal track frame (dx forward, dy right, dh up; m).

Vectorised with numpy: leader quantities are scalars or arrays broadcast against arrays of
followers. Used by the GCS (errors fed to the controllers) and by the metrics (responses).
"""

from __future__ import annotations

import math

import numpy as np


def relative_in_track_frame(x_l, y_l, h_l, chi_l, x, y, h):
    """Position of (x, y, h) relative to the leader, in its track frame -> (dx, dy, dh) m."""
    c, s = np.cos(chi_l), np.sin(chi_l)
    dn, de = np.subtract(x, x_l), np.subtract(y, y_l)
    return c * dn + s * de, -s * dn + c * de, np.subtract(h, h_l)


def relative_in_track_frame_1(x_l: float, y_l: float, h_l: float, chi_l: float, x: float,
                              y: float, h: float) -> tuple[float, float, float]:
    """:func:`relative_in_track_frame` of one aircraft in plain floats, ~10x cheaper for the
    GCS's few followers per tick: the same arithmetic, with libm's cos/sin for numpy's (they
    may differ in the last bit on some platforms; tests/test_flightmech.py bounds the
    difference, 1e-9 m at 100 km)."""
    c, s = math.cos(chi_l), math.sin(chi_l)
    dn, de = x - x_l, y - y_l
    return c * dn + s * de, -s * dn + c * de, h - h_l


def slot_position(x_l, y_l, h_l, chi_l, dx, dy, dh):
    """Local (x, y, h) of the slot (dx, dy, dh) of a leader at (x_l, y_l, h_l) tracking chi_l."""
    c, s = np.cos(chi_l), np.sin(chi_l)
    return (np.add(x_l, c * dx - s * dy), np.add(y_l, s * dx + c * dy), np.add(h_l, dh))


def slot_error(x_l, y_l, h_l, chi_l, x, y, h, dx, dy, dh):
    """Offset error (desired - current) in the leader's track frame -> (e_x, e_y, e_z) m.

    e_x > 0: the follower is behind its slot; e_y > 0: left of it; e_z > 0: below it.
    """
    rx, ry, rh = relative_in_track_frame(x_l, y_l, h_l, chi_l, x, y, h)
    return np.subtract(dx, rx), np.subtract(dy, ry), np.subtract(dh, rh)
