"""`formation mission` against a MissionServer behind a real UDP socket on 127.0.0.1."""

from __future__ import annotations

import socket
import threading
import time
from pathlib import Path

import pytest
from pymavlink.dialects.v20 import ardupilotmega as mavlink2

from mission.formats import read_mission_file, write_wpl
from mission.items import MISSION_TYPE_FENCE, MISSION_TYPE_MISSION, MissionItem
from mission.protocol import MissionServer
from tools.cli import main

pytestmark = pytest.mark.udp

REPO = Path(__file__).resolve().parents[1]
SCENARIO = REPO / "config" / "missions" / "quick_trio.yaml"
LIFETIME_S = 60.0  # the vehicle thread stops by itself after this, whatever happens


class UdpVehicle:
    """A minimal vehicle: heartbeats and a MissionServer on a UDP socket (udpin-style)."""

    def __init__(self, sysid: int = 1, **server_kwargs) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(0.005)
        self.port = self.sock.getsockname()[1]
        self.mav = mavlink2.MAVLink(None, srcSystem=sysid, srcComponent=1)
        self.parser = mavlink2.MAVLink(None)
        self.peer = None
        self.lock = threading.Lock()
        self.server = MissionServer(self._send, time.monotonic, own_sysid=sysid, **server_kwargs)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def __enter__(self) -> "UdpVehicle":
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)
        self.sock.close()

    def _send(self, msg) -> None:
        if self.peer is not None:
            buf = msg.pack(self.mav)
            self.mav.seq = (self.mav.seq + 1) % 256
            self.sock.sendto(buf, self.peer)

    def _heartbeat(self) -> None:
        self._send(mavlink2.MAVLink_heartbeat_message(
            mavlink2.MAV_TYPE_FIXED_WING, mavlink2.MAV_AUTOPILOT_ARDUPILOTMEGA, 0, 15,
            mavlink2.MAV_STATE_ACTIVE, 3))

    def _run(self) -> None:
        end = time.monotonic() + LIFETIME_S
        next_beat = 0.0
        while not self._stop.is_set() and time.monotonic() < end:
            try:
                data, addr = self.sock.recvfrom(4096)
            except socket.timeout:
                data = b""
            with self.lock:
                if data:
                    self.peer = addr
                    for msg in self.parser.parse_buffer(data) or ():
                        if msg.get_type() == "HEARTBEAT":
                            self._heartbeat()  # answer at once: the CLI is waiting for it
                        self.server.handle(msg)
                self.server.tick()
                if self.peer is not None and time.monotonic() >= next_beat:
                    self._heartbeat()
                    next_beat = time.monotonic() + 1.0

    def items(self, mission_type: int = MISSION_TYPE_MISSION):
        with self.lock:
            return self.server.items(mission_type)

    @property
    def conn(self) -> str:
        return f"udpout:127.0.0.1:{self.port}"


def route(n: int) -> list[MissionItem]:
    return [MissionItem(seq=i, frame=mavlink2.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                        command=mavlink2.MAV_CMD_NAV_WAYPOINT, x=312000000 + 1000 * i,
                        y=1215000000 - 700 * i, z=3000.0 + i) for i in range(n)]


def assert_same(got, want) -> None:
    assert len(got) == len(want)
    for a, b in zip(got, want):
        assert a.same_content(b), (a, b)


def test_upload_download_clear_round_trip(tmp_path, capsys):
    wpl = tmp_path / "route.waypoints"
    write_wpl(route(30), wpl)
    expected = read_mission_file(wpl)
    with UdpVehicle() as vehicle:
        assert main(["mission", "upload", str(wpl), "--to", vehicle.conn, "--timeout", "5"]) == 0
        assert "uploaded 30 mission items to system 1" in capsys.readouterr().out
        assert_same(vehicle.items(), expected.mission)

        out = tmp_path / "back.waypoints"
        assert main(["mission", "download", "--to", vehicle.conn, "-o", str(out)]) == 0
        assert_same(read_mission_file(out).mission, expected.mission)

        plan = tmp_path / "back.plan"
        assert main(["mission", "download", "--to", vehicle.conn, "-o", str(plan)]) == 0
        back = read_mission_file(plan).mission  # .plan holds item 0 as plannedHomePosition
        assert_same(back[1:], expected.mission[1:])
        assert (back[0].x, back[0].y) == (expected.mission[0].x, expected.mission[0].y)

        capsys.readouterr()
        assert main(["mission", "download", "--to", vehicle.conn]) == 0
        table = capsys.readouterr().out
        assert "NAV_WAYPOINT" in table and "31.2029000" in table

        assert main(["mission", "clear", "--to", vehicle.conn]) == 0
        assert vehicle.items() == ()


def test_scenario_upload_sends_mission_and_fence(capsys):
    expected = read_mission_file(SCENARIO)
    assert expected.fence, "the quick scenario has a static obstacle"
    with UdpVehicle() as vehicle:
        assert main(["mission", "upload", str(SCENARIO), "--to", vehicle.conn,
                     "--target-system", "1"]) == 0
        assert_same(vehicle.items(MISSION_TYPE_MISSION), expected.mission)
        assert_same(vehicle.items(MISSION_TYPE_FENCE), expected.fence)
        assert "and 1 fence items" in capsys.readouterr().out or len(expected.fence) != 1
        assert main(["mission", "clear", "--fence", "--to", vehicle.conn]) == 0
        assert vehicle.items(MISSION_TYPE_FENCE) == ()
        assert_same(vehicle.items(MISSION_TYPE_MISSION), expected.mission)


def test_refusal_is_exit_1_with_the_mission_result(tmp_path, capsys):
    wpl = tmp_path / "long.waypoints"
    write_wpl(route(12), wpl)
    with UdpVehicle(max_items=10) as vehicle:
        assert main(["mission", "upload", str(wpl), "--to", vehicle.conn]) == 1
        err = capsys.readouterr().err
        assert "upload to system 1" in err and "MAV_MISSION_NO_SPACE" in err
        assert vehicle.items() == ()


def test_dead_port_fails_fast_with_a_clear_message(tmp_path, capsys):
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    probe.bind(("127.0.0.1", 0))
    port = probe.getsockname()[1]
    probe.close()  # nothing listens there now
    start = time.monotonic()
    code = main(["mission", "clear", "--to", f"udpout:127.0.0.1:{port}", "--timeout", "0.5"])
    assert code == 1
    assert time.monotonic() - start < 3.0
    err = capsys.readouterr().err
    assert "no heartbeat" in err and str(port) in err and "0.5 s" in err


def test_show_and_export(tmp_path, capsys):
    assert main(["mission", "show", str(SCENARIO)]) == 0
    out = capsys.readouterr().out
    assert "FORMATION_SLOT" in out and "NAV_FENCE_CIRCLE_EXCLUSION" in out
    target = tmp_path / "trio.waypoints"
    assert main(["mission", "export", str(SCENARIO), "--format", "wpl", "-o", str(target)]) == 0
    assert_same(read_mission_file(target).mission, read_mission_file(SCENARIO).mission)
    assert main(["mission", "export", str(SCENARIO), "--format", "plan"]) == 0
    assert '"fileType": "Plan"' in capsys.readouterr().out
    assert main(["mission", "show", str(tmp_path / "missing.waypoints")]) == 2
