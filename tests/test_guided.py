"""GUIDED fly-to (docs/vehicle.md, "GUIDED fly-to"), in lockstep over encoded bytes: the
guided waypoint (MISSION_ITEM(_INT) current = 2), MAV_CMD_DO_REPOSITION, DO_CHANGE_SPEED while
flying to the point, and the priority of formation attitude setpoints."""

import math

from tests.lockstep import Lockstep, mavlink2 as M
from mission.modes import Mode

EAST_M = 30000.0


def _east_point(ls, east_m: float = EAST_M):
    lat, lon, _ = ls.vehicle.origin.to_geodetic(0.0, east_m, 0.0)
    return lat, lon


def guided_item_int(ls, lat, lon, alt_m, frame=M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, current=2):
    return M.MAVLink_mission_item_int_message(
        ls.vehicle.sysid, 1, 0, frame, M.MAV_CMD_NAV_WAYPOINT, current, 0, 0, 0, 0, 0,
        round(lat * 1e7), round(lon * 1e7), alt_m)


def mission_acks(ls):
    return [a.type for a in ls.client.of_type("MISSION_ACK")]


def course_deg(ls) -> float:
    return math.degrees(ls.vehicle.plant.state.course_rad) % 360.0


def test_guided_waypoint_turns_towards_the_point_and_loiters_there():
    ls = Lockstep()
    v = ls.vehicle
    lat, lon = _east_point(ls)
    ls.send(guided_item_int(ls, lat, lon, 3000.0))  # 3000 m above home, legacy DroneKit frame
    assert mission_acks(ls) == [M.MAV_MISSION_ACCEPTED]
    assert v.mission.items() == (v.home.item(),)  # a fly-to is not a mission upload
    ls.run(10.0)
    assert 10.0 < course_deg(ls) < 100.0  # north at the start: turning east within 10 s
    nav = ls.client.of_type("NAV_CONTROLLER_OUTPUT")[-1]
    x, y, _ = v.xyh()
    want = math.degrees(math.atan2(EAST_M - y, 0.0 - x)) % 360.0
    assert abs(nav.target_bearing - want) <= 2 and 15000 < nav.wp_dist < 31000
    radius_m = v.autopilot.loiter_radius_m
    dist = []
    ls.run(400.0, every_step=lambda s: dist.append(
        math.hypot(s.vehicle.xyh()[0] - 0.0, s.vehicle.xyh()[1] - EAST_M))
        if s.vehicle._steps % 120 == 0 else None)
    arrived = next(i for i, d in enumerate(dist) if d < 1.5 * radius_m)
    after = dist[arrived + 60:]  # a minute after arrival: on the loiter circle
    assert after and all(0.5 * radius_m < d < 1.5 * radius_m for d in after)
    assert v.mode == Mode.GUIDED and v.failsafe.state.value == "ok"
    assert abs(v.xyh()[2] - 3000.0) < 100.0


def test_guided_waypoint_outside_guided_or_malformed_is_refused():
    ls = Lockstep()
    lat, lon = _east_point(ls)
    ls.set_mode(Mode.LOITER)
    ls.send(guided_item_int(ls, lat, lon, 3000.0))
    bad = guided_item_int(ls, lat, lon, float("nan"))
    ls.set_mode(Mode.GUIDED)
    ls.send(bad)
    ls.send(guided_item_int(ls, 91.0, lon, 3000.0))
    assert mission_acks(ls) == [M.MAV_MISSION_ERROR] * 3
    c = ls.vehicle.counters
    assert c["fly_to_rejected:not_guided"] == 1 and c["fly_to_rejected:invalid_item"] == 2
    assert ls.vehicle.autopilot.guided_point is None


def test_attitude_setpoints_keep_priority_over_a_fly_to():
    ls = Lockstep()
    lat, lon = _east_point(ls)
    feed = lambda s: s.send(s.attitude_target(0.0, 0.05, 0.6)) if s.vehicle._steps % 6 == 0 \
        else None  # 20 Hz formation setpoints
    ls.run(1.0, every_step=feed)
    ls.send(guided_item_int(ls, lat, lon, 3000.0))
    assert mission_acks(ls) == [M.MAV_MISSION_DENIED]
    ls.send(M.MAVLink_command_int_message(
        1, 1, M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, M.MAV_CMD_DO_REPOSITION, 0, 0, -1,
        M.MAV_DO_REPOSITION_FLAGS_CHANGE_MODE, 0, 0, round(lat * 1e7), round(lon * 1e7), 3000.0))
    ack = [a for a in ls.client.of_type("COMMAND_ACK") if a.command == M.MAV_CMD_DO_REPOSITION]
    assert ack[-1].result == M.MAV_RESULT_TEMPORARILY_REJECTED
    assert ls.vehicle.autopilot.attitude_target is not None
    # once the setpoints are stale, the same fly-to is taken
    ls.run(ls.vehicle.settings.failsafe.short_timeout_s * 0.5)
    ls.vehicle.failsafe.last_setpoint_s -= 10.0  # stale (the clock is the plant's)
    ls.set_mode(Mode.GUIDED)
    ls.send(guided_item_int(ls, lat, lon, 3000.0))
    assert mission_acks(ls)[-1] == M.MAV_MISSION_ACCEPTED


def test_do_reposition_with_change_mode_and_do_change_speed():
    ls = Lockstep()
    v = ls.vehicle
    lat, lon = _east_point(ls)
    ls.set_mode(Mode.LOITER)

    def reposition(flags):
        ls.send(M.MAVLink_command_int_message(
            1, 1, M.MAV_FRAME_GLOBAL_INT, M.MAV_CMD_DO_REPOSITION, 0, 0, -1, flags, 0, 0,
            round(lat * 1e7), round(lon * 1e7), v.home.alt_m + 3200.0))
        return [a for a in ls.client.of_type("COMMAND_ACK")
                if a.command == M.MAV_CMD_DO_REPOSITION][-1].result

    assert reposition(0) == M.MAV_RESULT_FAILED and v.mode == Mode.LOITER
    assert reposition(M.MAV_DO_REPOSITION_FLAGS_CHANGE_MODE) == M.MAV_RESULT_ACCEPTED
    assert v.mode == Mode.GUIDED
    gx, gy, gh = v.autopilot.guided_point
    assert abs(gy - EAST_M) < 1.0 and abs(gh - 3200.0) < 0.5
    ls.send(ls.command_long(M.MAV_CMD_DO_CHANGE_SPEED, 0, 230.0, -1))
    ls.run(60.0)
    assert abs(v.plant.state.tas_m_s - 230.0) < 10.0
    assert abs(course_deg(ls) - 90.0) < 20.0
