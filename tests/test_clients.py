"""Real third-party MAVLink clients against `formation vehicle` (docs/vehicle.md).

MAVProxy 1.8 (headless, commands typed on stdin) sets modes by name, reads and sets a
parameter, and round-trips a mission with `wp load` / `wp list`; MAVSDK-Python 4.x connects,
reads position, attitude and the autopilot version, arms, and uploads a mission with
MissionRaw. Each client talks to the vehicle through a recording proxy (what it sent, what
the vehicle answered), and every effect is checked independently by a pymavlink peer
connected to the same vehicle port (the vehicle answers several peers at once).

One client session per module fixture; the tests then judge its record. Each session is
bounded (about 9 s for MAVProxy, 2 s for MAVSDK here; every wait has a timeout).
"""

from __future__ import annotations

import math
import time
import re
from types import SimpleNamespace

import pytest

from tests.client_helpers import (MAVPROXY, MavproxySession, Observer, SniffProxy,
                                  plane_mode_number)
from tests.udp_helpers import vehicle_process

pytestmark = [pytest.mark.clients, pytest.mark.udp, pytest.mark.timeout(90)]

NAV_WAYPOINT = 16
FRAME_GLOBAL = 0
FRAME_GLOBAL_RELATIVE_ALT = 3
FRAME_GLOBAL_RELATIVE_ALT_INT = 6
MAV_CMD_COMPONENT_ARM_DISARM = 400
MAV_CMD_REQUEST_MESSAGE = 512
MSG_ID_AUTOPILOT_VERSION = 148
MAV_RESULT_ACCEPTED = 0
MAV_MODE_FLAG_SAFETY_ARMED = 128
EKF_POS_HORIZ_ABS = 16

# QGC WPL 110 as MAVProxy's `wp save` writes it: line 0 is home (ArduPilot's seq 0), then
# the route, frame GLOBAL_RELATIVE_ALT, param2 = acceptance radius.
HOME = (31.2, 121.5, 0.0)
WAYPOINTS = [(31.25, 121.5, 3000.0, 500.0), (31.25, 121.55, 3100.0, 500.0),
             (31.2, 121.55, 3000.0, 400.0), (31.2123456, 121.5234567, 2900.0, 600.0)]
MODES = ("LOITER", "CIRCLE", "RTL", "GUIDED")
GUIDED_POINT = (31.2, 121.5 + 30000.0 / (111320.0 * math.cos(math.radians(31.2))), 3000.0)  # 30 km east

NUM = r"(-?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)"
WP_LIST_LINE = re.compile(rf"\b(\d+) (\d+) {NUM} {NUM} {NUM} p1={NUM} p2={NUM} p3={NUM} "
                          rf"p4={NUM} cur=(\d) auto=(\d)")


def write_wpl(path) -> None:
    lines = ["QGC WPL 110",
             f"0\t1\t{FRAME_GLOBAL}\t{NAV_WAYPOINT}\t0\t0\t0\t0\t{HOME[0]:.7f}\t{HOME[1]:.7f}"
             f"\t{HOME[2]:.6f}\t1"]
    for seq, (lat, lon, alt, radius) in enumerate(WAYPOINTS, start=1):
        lines.append(f"{seq}\t0\t{FRAME_GLOBAL_RELATIVE_ALT}\t{NAV_WAYPOINT}\t0\t{radius:g}\t0\t0"
                     f"\t{lat:.7f}\t{lon:.7f}\t{alt:.6f}\t1")
    path.write_text("\n".join(lines) + "\n")


def close_degE7(got: int, deg: float) -> bool:
    # MAVProxy converts MISSION_ITEM degrees to degE7 with int() (truncation): 1 unit slack
    return abs(got - deg * 1e7) <= 1.5


# --- MAVProxy --------------------------------------------------------------------------------

MAVPROXY_SYSID = 7


@pytest.fixture(scope="module")
def mavproxy(tmp_path_factory):
    """One scripted MAVProxy session; returns its record (output, sniffed traffic, results)."""
    assert MAVPROXY.exists(), f"MAVProxy not installed at {MAVPROXY}: run `make install`"
    workdir = tmp_path_factory.mktemp("mavproxy")
    wpl = workdir / "square.waypoints"
    write_wpl(wpl)
    run = SimpleNamespace(modes={}, acks={}, workdir=workdir)
    with vehicle_process(MAVPROXY_SYSID) as (_proc, port), SniffProxy(port) as sniff:
        obs = Observer(port, MAVPROXY_SYSID)
        mp = MavproxySession(f"udpout:127.0.0.1:{sniff.port}", workdir).start()
        try:
            pump = obs.idle
            run.detected = mp.expect(rf"Detected vehicle {MAVPROXY_SYSID}:1", 0, 15, pump)
            # MAVProxy fetches parameters (FTP first, PARAM_REQUEST_LIST after the NAK) before
            # it is useful; wait for that instead of sleeping.
            run.params = mp.expect(r"Received (\d+) parameters", 0, 20, pump)

            for name in MODES:
                since = mp.send(f"mode {name}")
                ack = mp.expect(r"Got COMMAND_ACK: DO_SET_MODE: (\w+)", since, 10, pump)
                run.acks[name] = ack and ack.group(1)
                hb = obs.wait_mode(plane_mode_number(name), timeout_s=8)
                run.modes[name] = hb.custom_mode if hb is not None else None
                # MAVProxy names the new mode from the heartbeat ("Mode LOITER")
                run.modes[name, "named"] = mp.expect(rf"\bMode {name}\b", since, 5, pump)

            # `guided LAT LON ALT` (in GUIDED, the last mode above), both ways MAVProxy sends it:
            # DO_REPOSITION (its default) and ArduPlane's guided waypoint (MISSION_ITEM_INT
            # current = 2)
            guided = f"guided {GUIDED_POINT[0]:.7f} {GUIDED_POINT[1]:.7f} {GUIDED_POINT[2]:g}"
            mp.send("set guided_use_reposition 1")
            since = mp.send(guided)
            run.reposition_ack = mp.expect(r"Got COMMAND_ACK: DO_REPOSITION: (\w+)", since, 5, pump)
            mp.send("set guided_use_reposition 0")
            since = mp.send(guided)
            run.guided_shown = mp.expect(r"Guided \(", since, 5, pump)
            end = time.monotonic() + 5.0  # the answer, as the proxy saw it reach MAVProxy
            while not sniff.messages("down", "MISSION_ACK") and time.monotonic() < end:
                obs.idle(0.1)
            run.guided_acks = [m.type for m in sniff.messages("down", "MISSION_ACK")]
            run.guided_nav = obs.wait("NAV_CONTROLLER_OUTPUT",
                                      lambda m: 20000 < m.wp_dist < 40000, timeout_s=5)
            run.guided_course = obs.wait(
                "GLOBAL_POSITION_INT", lambda m: 20.0 < math.degrees(math.atan2(m.vy, m.vx)) < 160.0,
                timeout_s=15)  # the start course is north: turned east, towards the point

            run.fs_short_peer = obs.read_param("FS_SHORT_TIMEOUT")
            since = mp.send("param show FS_SHORT_TIMEOUT")
            run.fs_short_shown = mp.expect(rf"\bFS_SHORT_TIMEOUT\s+{NUM}", since, 10, pump)

            run.wp_radius_before = obs.read_param("WP_RADIUS")
            since = mp.send("param set WP_RADIUS 600")
            run.wp_radius_after = None
            for _ in range(10):
                value = obs.read_param("WP_RADIUS")
                if value is not None and abs(value - 600.0) < 1e-3:
                    run.wp_radius_after = value
                    break
                obs.idle(0.5)
            since = mp.send("param show WP_RADIUS")
            run.wp_radius_shown = mp.expect(rf"\bWP_RADIUS\s+{NUM}", since, 10, pump)

            # a SITL sensor parameter (docs/vehicle.md): the receiver lost, then back
            run.fix_before = obs.wait("GPS_RAW_INT", lambda m: m.fix_type >= 3, timeout_s=5)
            mp.send("param set SIM_GPS1_ENABLE 0")
            run.fix_lost = obs.wait("GPS_RAW_INT", lambda m: m.fix_type < 3, timeout_s=5)
            run.ekf_lost = obs.wait("EKF_STATUS_REPORT",
                                    lambda m: not m.flags & EKF_POS_HORIZ_ABS, timeout_s=12)
            mp.send("param set SIM_GPS1_ENABLE 1")
            run.fix_back = obs.wait("GPS_RAW_INT", lambda m: m.fix_type >= 3, timeout_s=5)

            since = mp.send(f"wp load {wpl}")
            run.wp_loaded = mp.expect(r"Loaded (\d+) waypoints from", since, 10, pump)
            run.wp_ack = mp.expect(r"Got MISSION_ACK: TYPE_MISSION: (\w+)", since, 20, pump)
            run.downloaded = obs.download_mission()

            since = mp.send("wp list")
            run.wp_saved = mp.expect(r"Saved (\d+) waypoints to", since, 20, pump)
            run.wp_list = [m for m in map(WP_LIST_LINE.search, mp.output(since)) if m]
            obs.idle(1.0)  # let any late "Failed to set ..." appear
        finally:
            run.rc = mp.stop()
            run.output = mp.output()
            run.transcript = mp.transcript
            run.up = sniff.messages("up")
            run.down = sniff.messages("down")
            obs.close()
    return run


def _explain(run) -> str:
    return "MAVProxy transcript:\n" + "\n".join(run.transcript[-80:])


def test_mavproxy_connects_and_fetches_parameters(mavproxy):
    assert mavproxy.detected, _explain(mavproxy)
    assert mavproxy.params and int(mavproxy.params.group(1)) > 0, _explain(mavproxy)
    # it asked over MAVFTP first, got a NAK, then fell back to PARAM_REQUEST_LIST
    kinds = [m.get_type() for m in mavproxy.up]
    assert "FILE_TRANSFER_PROTOCOL" in kinds
    assert "PARAM_REQUEST_LIST" in kinds
    assert kinds.index("FILE_TRANSFER_PROTOCOL") < kinds.index("PARAM_REQUEST_LIST")
    ftp_down = [m for m in mavproxy.down if m.get_type() == "FILE_TRANSFER_PROTOCOL"]
    assert ftp_down and all(m.payload[3] == 129 for m in ftp_down)  # opcode NAK
    # and it exits 1 whatever happened (MAVProxy 1.8), so its output is the verdict
    assert mavproxy.rc is not None


def test_mavproxy_sets_modes_by_name(mavproxy):
    for name in MODES:
        assert mavproxy.acks[name] == "ACCEPTED", (name, _explain(mavproxy))
        assert mavproxy.modes[name] == plane_mode_number(name), (name, _explain(mavproxy))
        assert mavproxy.modes[name, "named"], (name, _explain(mavproxy))
    sent = [m for m in mavproxy.up if m.get_type() == "COMMAND_LONG" and m.command == 176]
    assert {int(m.param2) for m in sent} >= {plane_mode_number(n) for n in MODES}


def test_mavproxy_guided_flies_to_a_point(mavproxy):
    assert mavproxy.reposition_ack and mavproxy.reposition_ack.group(1) == "ACCEPTED", \
        _explain(mavproxy)
    assert [m for m in mavproxy.up if m.get_type() == "COMMAND_INT" and m.command == 192]
    assert mavproxy.guided_shown, _explain(mavproxy)
    sent = [m for m in mavproxy.up if m.get_type() in ("MISSION_ITEM_INT", "MISSION_ITEM")
            and m.current == 2]
    assert sent, "MAVProxy sent no guided waypoint"
    assert mavproxy.guided_acks == [0]  # MAV_MISSION_ACCEPTED
    assert mavproxy.guided_nav is not None, "NAV_CONTROLLER_OUTPUT does not name the point"
    assert abs(mavproxy.guided_nav.target_bearing - 90) <= 10
    assert mavproxy.guided_course is not None, "the track did not turn towards the point"


def test_mavproxy_reads_a_parameter(mavproxy):
    assert mavproxy.fs_short_peer is not None
    assert mavproxy.fs_short_shown, _explain(mavproxy)
    assert float(mavproxy.fs_short_shown.group(1)) == pytest.approx(mavproxy.fs_short_peer,
                                                                    abs=1e-6)
    assert mavproxy.fs_short_peer == pytest.approx(1.5)


def test_mavproxy_sets_a_parameter(mavproxy):
    assert mavproxy.wp_radius_before is not None and mavproxy.wp_radius_before != 600.0
    assert mavproxy.wp_radius_after == pytest.approx(600.0), _explain(mavproxy)
    assert mavproxy.wp_radius_shown and float(mavproxy.wp_radius_shown.group(1)) == 600.0
    assert not any("Failed to set" in line for line in mavproxy.output), _explain(mavproxy)
    sets = [m for m in mavproxy.up if m.get_type() == "PARAM_SET" and m.param_id == "WP_RADIUS"]
    assert sets and sets[0].param_value == 600.0


def test_mavproxy_sets_a_sitl_sensor_parameter_and_the_telemetry_shows_it(mavproxy):
    assert mavproxy.fix_before is not None, _explain(mavproxy)
    assert mavproxy.fix_lost is not None, _explain(mavproxy)       # GPS_RAW_INT: no fix
    assert mavproxy.ekf_lost is not None, _explain(mavproxy)       # EKF: no absolute position
    assert mavproxy.fix_back is not None, _explain(mavproxy)
    sets = [m for m in mavproxy.up if m.get_type() == "PARAM_SET"
            and m.param_id == "SIM_GPS1_ENABLE"]
    assert [m.param_value for m in sets] == [0.0, 1.0]


def test_mavproxy_wp_load_stores_the_file_on_the_vehicle(mavproxy):
    n = 1 + len(WAYPOINTS)
    assert mavproxy.wp_loaded and int(mavproxy.wp_loaded.group(1)) == n, _explain(mavproxy)
    assert mavproxy.wp_ack and mavproxy.wp_ack.group(1) == "ACCEPTED", _explain(mavproxy)
    got = mavproxy.downloaded
    assert len(got) == n
    assert got[0].command == NAV_WAYPOINT and got[0].frame == FRAME_GLOBAL  # home line, seq 0
    assert close_degE7(got[0].x, HOME[0]) and close_degE7(got[0].y, HOME[1])
    for item, (lat, lon, alt, radius) in zip(got[1:], WAYPOINTS):
        assert item.command == NAV_WAYPOINT
        # MAVProxy sends MISSION_ITEM_INT with the file's frame (GLOBAL_RELATIVE_ALT, not the
        # deprecated *_INT variant), and the vehicle keeps it as sent
        assert item.frame == FRAME_GLOBAL_RELATIVE_ALT
        assert close_degE7(item.x, lat) and close_degE7(item.y, lon), item
        assert item.z == pytest.approx(alt) and item.param2 == pytest.approx(radius)
        assert item.autocontinue == 1


def test_mavproxy_wp_list_shows_the_mission(mavproxy):
    n = 1 + len(WAYPOINTS)
    assert mavproxy.wp_saved and int(mavproxy.wp_saved.group(1)) == n, _explain(mavproxy)
    rows = mavproxy.wp_list
    assert len(rows) == n, _explain(mavproxy)
    assert [int(r.group(1)) for r in rows] == [NAV_WAYPOINT] * n
    for row, (lat, lon, alt, radius) in zip(rows[1:], WAYPOINTS):
        assert int(row.group(2)) == FRAME_GLOBAL_RELATIVE_ALT
        assert float(row.group(3)) == pytest.approx(lat, abs=2e-7)
        assert float(row.group(4)) == pytest.approx(lon, abs=2e-7)
        assert float(row.group(5)) == pytest.approx(alt)
        assert float(row.group(7)) == pytest.approx(radius)


MAV_SYS_STATUS_GEOFENCE = 0x100000


def test_mavproxy_sees_no_fence_breach(mavproxy):
    status = [m for m in mavproxy.down if m.get_type() == "SYS_STATUS"]
    assert status
    assert all(m.onboard_control_sensors_health & MAV_SYS_STATUS_GEOFENCE for m in status), \
        f"health bitmask {status[-1].onboard_control_sensors_health:#x}"
    assert not any("fence breach" in line for line in mavproxy.output)


# --- MAVSDK ----------------------------------------------------------------------------------

MAVSDK_SYSID = 8
MAVSDK_ITEMS = [  # MAVLink MISSION_ITEM_INT fields: (frame, command, param2, lat, lon, alt)
    (FRAME_GLOBAL_RELATIVE_ALT_INT, NAV_WAYPOINT, 0.0, 31.2, 121.5, 0.0),
    (FRAME_GLOBAL_RELATIVE_ALT_INT, NAV_WAYPOINT, 500.0, 31.3, 121.5, 3000.0),
    (FRAME_GLOBAL_RELATIVE_ALT_INT, NAV_WAYPOINT, 500.0, 31.3, 121.6, 3050.0),
    (FRAME_GLOBAL_RELATIVE_ALT_INT, NAV_WAYPOINT, 450.0, 31.2, 121.6, 2950.0),
]


@pytest.fixture(scope="module")
def mavsdk_session():
    """A MAVSDK 4.x instance (sysid 245, ground station) connected through the recording proxy
    to a vehicle, its plugins, and a pymavlink observer on the vehicle's port."""
    import mavsdk  # installed by `make install` (extra "clients"): a missing client is a failure
    from mavsdk.plugins.action import Action
    from mavsdk.plugins.info import Info
    from mavsdk.plugins.mission_raw import MissionRaw
    from mavsdk.plugins.telemetry import Telemetry

    with vehicle_process(MAVSDK_SYSID) as (_proc, port), SniffProxy(port) as sniff:
        obs = Observer(port, MAVSDK_SYSID)
        cfg = mavsdk.Configuration.create_with_component_type(mavsdk.ComponentType.GROUND_STATION)
        sdk = mavsdk.Mavsdk(cfg)
        try:
            result = sdk.add_any_connection(f"udpout://127.0.0.1:{sniff.port}")
            assert result == mavsdk.ConnectionResult.SUCCESS, result
            system = sdk.first_autopilot(15.0)
            assert system is not None, "MAVSDK found no autopilot within 15 s"
            yield SimpleNamespace(sdk=sdk, system=system, telemetry=Telemetry(system),
                                  info=Info(system), action=Action(system),
                                  mission_raw=MissionRaw(system), obs=obs, sniff=sniff)
        finally:
            sdk.destroy()
            obs.close()


def _finite_sample(read, fields, obs, timeout_s=10.0):
    """MAVSDK's cached telemetry is NaN until the first message: poll until all finite."""
    sample = None
    for _ in range(int(timeout_s / 0.2)):
        sample = read()
        if all(math.isfinite(getattr(sample, f)) for f in fields):
            return sample
        obs.idle(0.2)
    return sample


def test_mavsdk_connects_and_reads_position_and_attitude(mavsdk_session):
    s = mavsdk_session
    assert s.system.get_system_id() == MAVSDK_SYSID
    pos = _finite_sample(s.telemetry.position, ("latitude_deg", "longitude_deg",
                                                "absolute_altitude_m"), s.obs)
    assert math.isfinite(pos.latitude_deg), vars(pos)
    assert pos.latitude_deg == pytest.approx(31.2, abs=0.3)
    assert pos.longitude_deg == pytest.approx(121.5, abs=0.3)
    assert pos.absolute_altitude_m == pytest.approx(3000.0, abs=100.0)
    att = _finite_sample(s.telemetry.attitude_euler, ("roll_deg", "pitch_deg", "yaw_deg"),
                         s.obs)
    assert all(math.isfinite(v) for v in (att.roll_deg, att.pitch_deg, att.yaw_deg)), vars(att)
    assert abs(att.roll_deg) < 10.0 and abs(att.pitch_deg) < 15.0  # trimmed, wings level
    # the same numbers a plain pymavlink peer sees
    gpi = s.obs.wait("GLOBAL_POSITION_INT", timeout_s=3.0)
    assert gpi is not None
    assert gpi.lat * 1e-7 == pytest.approx(pos.latitude_deg, abs=0.05)


def test_mavsdk_reads_the_autopilot_version(mavsdk_session):
    s = mavsdk_session
    version = s.info.get_version()
    av = s.sniff.messages("down", "AUTOPILOT_VERSION")
    assert av, s.sniff.summary("down")
    v = av[-1].flight_sw_version
    assert (version.flight_sw_major, version.flight_sw_minor, version.flight_sw_patch) == \
        ((v >> 24) & 0xFF, (v >> 16) & 0xFF, (v >> 8) & 0xFF)
    assert (version.flight_sw_major, version.flight_sw_minor, version.flight_sw_patch) != (0, 0, 0)
    # MAVSDK asks for it with MAV_CMD_REQUEST_MESSAGE, and the vehicle acknowledges that
    requests = s.sniff.messages("up", "COMMAND_LONG",
                                lambda m: m.command == MAV_CMD_REQUEST_MESSAGE
                                and int(m.param1) == MSG_ID_AUTOPILOT_VERSION)
    assert requests
    is_ack = lambda m: m.command == MAV_CMD_REQUEST_MESSAGE  # noqa: E731
    # bounded wait: on a loaded machine the recording thread may not have run yet
    assert s.sniff.wait("down", "COMMAND_ACK", is_ack, 0, 5.0, s.obs.idle), s.sniff.summary("down")
    acks = s.sniff.messages("down", "COMMAND_ACK", is_ack)
    assert all(a.result == MAV_RESULT_ACCEPTED for a in acks)


def test_mavsdk_arms(mavsdk_session):
    from mavsdk.plugins.action import ActionResult

    s = mavsdk_session
    assert s.action.arm() == ActionResult.SUCCESS  # already armed (airborne start) is fine
    cmds = s.sniff.messages("up", "COMMAND_LONG",
                            lambda m: m.command == MAV_CMD_COMPONENT_ARM_DISARM)
    assert cmds and cmds[-1].param1 == 1.0
    acks = s.sniff.messages("down", "COMMAND_ACK",
                            lambda m: m.command == MAV_CMD_COMPONENT_ARM_DISARM)
    assert acks and acks[-1].result == MAV_RESULT_ACCEPTED
    hb = s.obs.heartbeat()
    assert hb is not None and hb.base_mode & MAV_MODE_FLAG_SAFETY_ARMED


def test_mavsdk_uploads_a_mission_with_mission_raw(mavsdk_session):
    from mavsdk.plugins.mission_raw import MissionItem, MissionRawResult

    s = mavsdk_session
    items = [MissionItem(seq=seq, frame=frame, command=command, current=int(seq == 0),
                         autocontinue=1, param1=0.0, param2=param2, param3=0.0, param4=0.0,
                         x=round(lat * 1e7), y=round(lon * 1e7), z=alt, mission_type=0)
             for seq, (frame, command, param2, lat, lon, alt) in enumerate(MAVSDK_ITEMS)]
    assert s.mission_raw.upload_mission(items) == MissionRawResult.SUCCESS
    acks = s.sniff.messages("down", "MISSION_ACK")
    assert acks and acks[-1].type == 0  # MAV_MISSION_ACCEPTED
    got = s.obs.download_mission()
    assert len(got) == len(MAVSDK_ITEMS)
    for item, (frame, command, param2, lat, lon, alt) in zip(got, MAVSDK_ITEMS):
        assert (item.frame, item.command, item.x, item.y) == \
            (frame, command, round(lat * 1e7), round(lon * 1e7)), item
        assert item.z == pytest.approx(alt) and item.param2 == pytest.approx(param2)
