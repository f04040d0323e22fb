"""AUTO flies a stored 4-waypoint mission (docs/vehicle.md), uploaded with the mission protocol."""

import math

from mission.geodesy import GeoOrigin
from mission.items import MissionItem
from tests.lockstep import Lockstep, mission_client
from mission.modes import Mode

GLOBAL_REL = 6  # MAV_FRAME_GLOBAL_RELATIVE_ALT_INT
NAV_WAYPOINT = 16
ROUTE = [(0.0, 0.0), (20000.0, 0.0), (30000.0, 15000.0), (15000.0, 30000.0), (0.0, 15000.0)]
ALT_M = 3000.0
RADIUS_M = 500.0


def square_mission(origin: GeoOrigin) -> list[MissionItem]:
    items = []
    for seq, (x, y) in enumerate(ROUTE):
        lat, lon, _ = origin.to_geodetic(x, y, 0.0)
        items.append(MissionItem(seq=seq, frame=GLOBAL_REL, command=NAV_WAYPOINT,
                                 param2=RADIUS_M if seq else 0.0, x=round(lat * 1e7),
                                 y=round(lon * 1e7), z=ALT_M if seq else 0.0))
    return items


def test_auto_flies_four_waypoints_within_acceptance_radius():
    ls = Lockstep()
    client = mission_client(ls)
    client.upload(square_mission(ls.vehicle.origin))
    ls.set_mode(Mode.AUTO)
    alt_err = []
    ls.run(450.0, lambda ls: alt_err.append(abs(ls.state().alt_m - ALT_M)))
    reached = [m.seq for m in ls.client.of_type("MISSION_ITEM_REACHED")]
    assert reached == [1, 2, 3, 4]
    mins = ls.vehicle.autopilot.wp_min_distance_m
    assert all(mins[seq] <= RADIUS_M for seq in (1, 2, 3, 4)), mins
    assert max(alt_err) <= 20.0, max(alt_err)
    # after the last waypoint it loiters there
    x, y, _ = ls.vehicle.xyh()
    assert math.hypot(x - ROUTE[-1][0], y - ROUTE[-1][1]) < 2.5 * ls.vehicle.autopilot.loiter_radius_m
