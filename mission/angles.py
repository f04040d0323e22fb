"""Angle and gravity conventions both sides share.

Angles in radians; ``wrap_pi`` works on floats and on numpy arrays alike.
"""

from __future__ import annotations

import math

G0_M_S2 = 9.80665  # standard gravity (m/s^2), as JSBSim uses


def wrap_pi(a):
    """``a`` (rad) wrapped into [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi
