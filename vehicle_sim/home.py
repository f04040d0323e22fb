"""The vehicle's home: where RTL returns to, what HOME_POSITION and mission item 0 report.

It starts at ground level below the start point; MAV_CMD_DO_SET_HOME moves it. The autopilot
reads it when it enters RTL, the telemetry when it builds HOME_POSITION, the mission server when
it lists item 0, the GUIDED set-point checks for "above home" altitudes.
"""

from __future__ import annotations

from mission.framing import mavlink2
from mission.geodesy import GeoOrigin
from mission.items import MissionItem


class Home:
    """Home at ``lat_deg`` / ``lon_deg`` (deg), ``alt_m`` (m AMSL), in the frame of ``origin``."""

    def __init__(self, origin: GeoOrigin, lat_deg: float, lon_deg: float, alt_m: float):
        self.origin = origin
        self.position = (lat_deg, lon_deg, alt_m)

    @property
    def alt_m(self) -> float:
        """Home's altitude (m AMSL): the ground of "above home" altitudes."""
        return self.position[2]

    def xyh(self) -> tuple[float, float, float]:
        """Home in the local frame (x north, y east, h up; m)."""
        return self.origin.to_local(*self.position)

    def move(self, lat_deg: float, lon_deg: float, alt_m: float) -> None:
        """Home is now there (deg, deg, m AMSL)."""
        self.position = (lat_deg, lon_deg, alt_m)

    def item(self) -> MissionItem:
        """Home as mission item 0 (NAV_WAYPOINT, GLOBAL_INT, alt m AMSL), as ArduPilot lists it."""
        lat, lon, alt = self.position
        return MissionItem(seq=0, frame=mavlink2.MAV_FRAME_GLOBAL_INT,
                           command=mavlink2.MAV_CMD_NAV_WAYPOINT, autocontinue=1,
                           x=round(lat * 1e7), y=round(lon * 1e7), z=float(alt))
