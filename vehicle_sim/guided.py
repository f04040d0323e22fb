"""GUIDED fly-to requests, validated into a point to fly to and loiter at, as ArduPlane takes
them: the guided waypoint (MISSION_ITEM / MISSION_ITEM_INT with ``current`` = 2: DroneKit's
``simple_goto``, MAVProxy's ``guided LAT LON ALT``, a ground station's "fly to here") and
MAV_CMD_DO_REPOSITION (MAVProxy with ``guided_use_reposition``, QGroundControl, MAVSDK's
``goto_location``). docs/vehicle.md, "GUIDED fly-to", has the rules.

A request becomes ``(lat_deg, lon_deg, alt_m AMSL)`` or a rejection reason (the vehicle counts
reasons and answers MISSION_ACK MAV_MISSION_ERROR or COMMAND_ACK FAILED/DENIED).
"""

from __future__ import annotations

import math

from mission.framing import mavlink2
from mission.items import MISSION_TYPE_MISSION, MissionItem
from mission.protocol import check_item_msg

GUIDED_WAYPOINT = 2  # MISSION_ITEM.current meaning "fly here now" (ArduPilot)
ABSOLUTE_FRAMES = frozenset({mavlink2.MAV_FRAME_GLOBAL, mavlink2.MAV_FRAME_GLOBAL_INT})
RELATIVE_FRAMES = frozenset({mavlink2.MAV_FRAME_GLOBAL_RELATIVE_ALT,
                             mavlink2.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT})
FLY_TO_COMMANDS = frozenset({mavlink2.MAV_CMD_NAV_WAYPOINT, mavlink2.MAV_CMD_NAV_LOITER_UNLIM})
MIN_ALT_M, MAX_ALT_M = -500.0, 30000.0  # the altitudes a MAVLink position may carry here


def fly_to_point(frame: int, lat_deg: float, lon_deg: float, alt_m: float,
                 home_alt_m: float) -> tuple[float, float, float] | str:
    """A global-frame position -> (lat, lon, alt m AMSL); relative frames are above home."""
    if frame in RELATIVE_FRAMES:
        offset_m = home_alt_m
    elif frame in ABSOLUTE_FRAMES:
        offset_m = 0.0
    else:
        return "unsupported_frame"
    if not (math.isfinite(lat_deg) and math.isfinite(lon_deg)) \
            or not (-90.0 <= lat_deg <= 90.0 and -180.0 <= lon_deg <= 180.0) \
            or (lat_deg == 0.0 and lon_deg == 0.0):
        return "lat_lon_out_of_range"
    if not math.isfinite(alt_m) or not MIN_ALT_M <= alt_m <= MAX_ALT_M:
        return "alt_out_of_range"
    return lat_deg, lon_deg, alt_m + offset_m


def guided_waypoint(msg, home_alt_m: float) -> tuple[float, float, float] | str:
    """MISSION_ITEM(_INT) with current = 2 -> the point, or a rejection reason."""
    if getattr(msg, "mission_type", MISSION_TYPE_MISSION) != MISSION_TYPE_MISSION:
        return "not_a_mission_item"
    if msg.command not in FLY_TO_COMMANDS:
        return "unsupported_command"
    if check_item_msg(msg, MISSION_TYPE_MISSION) is not None:
        return "invalid_item"
    item = MissionItem.from_msg(msg)
    return fly_to_point(msg.frame, item.lat_deg, item.lon_deg, float(msg.z), home_alt_m)
