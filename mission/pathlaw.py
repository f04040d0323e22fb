"""Route-following laws that both the vehicle's AUTO and the GCS's leader guidance fly.

Local frame: x north, y east, h up (m); courses from north, positive to the east (rad).

- A **leg** runs from (x0, y0) to the waypoint (x1, y1). Its waypoint is reached within the
  waypoint's acceptance radius, or once the aircraft is abeam of it or beyond (its projection
  on the leg past the end), so that a waypoint missed wide is not circled back to.
- **Cross-track intercept**: the course is the leg's track less
  ``chi_inf (2 / pi) atan(k e)``, with ``e`` the cross-track error (positive right of the line),
  ``chi_inf`` the intercept angle far from the line and ``k`` the gain (1/m).
- **Altitude law**: ``gamma_c = atan2(h_c - h, V tau)``, a first-order approach to the target
  altitude with time constant ``tau``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Leg:
    """From (x0_m, y0_m) to the waypoint (x1_m, y1_m)."""

    x0_m: float
    y0_m: float
    x1_m: float
    y1_m: float

    @property
    def track_rad(self) -> float:
        return math.atan2(self.y1_m - self.y0_m, self.x1_m - self.x0_m)

    @property
    def length2_m2(self) -> float:
        """The leg's squared length (m^2)."""
        return (self.x1_m - self.x0_m) ** 2 + (self.y1_m - self.y0_m) ** 2

    def along_m2(self, x_m: float, y_m: float) -> float:
        """How far along the leg (x, y) is, as the dot product with the leg (m^2): 0 abeam of
        the start, :attr:`length2_m2` abeam of the waypoint."""
        return (x_m - self.x0_m) * (self.x1_m - self.x0_m) + (y_m - self.y0_m) * (self.y1_m - self.y0_m)

    def reached(self, x_m: float, y_m: float, acceptance_radius_m: float) -> bool:
        """Whether an aircraft at (x, y) has reached the waypoint (module doc)."""
        d = math.hypot(self.x1_m - x_m, self.y1_m - y_m)
        leg2 = self.length2_m2
        return d <= acceptance_radius_m or (leg2 > 0 and self.along_m2(x_m, y_m) >= leg2)


def cross_track_m(x_m: float, y_m: float, x0_m: float, y0_m: float, track_rad: float) -> float:
    """Distance of (x, y) right of the line through (x0, y0) along ``track_rad`` (m)."""
    return -(x_m - x0_m) * math.sin(track_rad) + (y_m - y0_m) * math.cos(track_rad)


def intercept_offset_rad(cross_track_m: float, max_intercept_rad: float, gain_1_m: float) -> float:
    """The intercept angle to subtract from the track: ``chi_inf (2 / pi) atan(k e)`` (rad)."""
    return max_intercept_rad * (2.0 / math.pi) * math.atan(gain_1_m * cross_track_m)


def altitude_gamma_rad(dh_m: float, speed_m_s: float, tau_s: float) -> float:
    """The flight-path angle (rad) that closes ``dh_m`` (target minus current) at time
    constant ``tau_s`` and speed ``speed_m_s``: ``atan2(dh, V tau)`` (not limited)."""
    return math.atan2(dh_m, speed_m_s * tau_s)
