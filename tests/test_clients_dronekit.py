"""DroneKit (``dronekit2``) against `formation vehicle` over real loopback UDP, as a new user
would drive an ArduPlane SITL: ``connect(wait_ready=True)``, mode changes, ``commands``
download (empty and full) and upload, and ``simple_goto``; plus the mission-server case a
lossy relay and a silent second connection make (docs/vehicle.md).

Every effect is checked by a pymavlink observer on the same vehicle port (the vehicle answers
several peers at once). Waits are bounded; none is a fixed sleep (DroneKit's own
``wait_ready`` polls at 10 Hz inside the library).
"""

from __future__ import annotations

import math
import os
import subprocess
import time
from types import SimpleNamespace

import pytest

from mission.formats import read_wpl
from mission.items import MissionItem
from mission.protocol import MissionClient
from tests.client_helpers import Observer, plane_mode_number
from tests.udp_helpers import ROOT, connect, formation_cmd, free_udp_port, vehicle_process

pytestmark = [pytest.mark.slow, pytest.mark.clients, pytest.mark.udp, pytest.mark.timeout(120)]

NAV_WAYPOINT = 16
FRAME_GLOBAL_RELATIVE_ALT = 3
DK_SYSID = 11
GOTO_SYSID = 12
LOSSY_SYSID = 13
GOTO_SPEEDUP = 10.0
M_PER_DEG = 111320.0  # metres per degree of latitude (spherical; enough for a 30 km test)
MODES = ("LOITER", "RTL", "CIRCLE", "GUIDED")
# 5 waypoints (lat, lon, alt above home m, acceptance radius m) near the default origin
WAYPOINTS = [(31.25, 121.5, 3000.0, 500.0), (31.25, 121.55, 3100.0, 450.0),
             (31.2, 121.55, 3000.0, 400.0), (31.2123456, 121.5234567, 2900.0, 600.0),
             (31.23, 121.51, 3050.0, 500.0)]


def _dronekit():
    import dronekit  # installed by `make install` (extra "clients"): a missing client is a failure
    return dronekit


@pytest.fixture(scope="module")
def dk():
    """A vehicle at real time, a DroneKit connection to it and a pymavlink observer."""
    dronekit = _dronekit()
    with vehicle_process(DK_SYSID) as (_proc, port):
        obs = Observer(port, DK_SYSID)
        t0 = time.monotonic()
        vehicle = dronekit.connect(f"udpout:127.0.0.1:{port}", wait_ready=True, timeout=30,
                                   heartbeat_timeout=15, source_system=240)
        connect_s = time.monotonic() - t0
        try:
            yield SimpleNamespace(dronekit=dronekit, vehicle=vehicle, obs=obs,
                                  connect_s=connect_s)
        finally:
            vehicle.close()
            obs.close()


def test_connect_wait_ready_in_under_10_s(dk):
    print(f"\nDroneKit connect(wait_ready=True): {dk.connect_s:.2f} s")
    assert dk.connect_s < 10.0
    v = dk.vehicle
    assert v.gps_0.fix_type == 3 and v.gps_0.satellites_visible > 0
    assert v.mode.name == "GUIDED" and v.armed
    assert v.location.global_frame.lat == pytest.approx(31.2, abs=0.1)
    assert v.ekf_ok
    assert "WP_RADIUS" in v.parameters


def test_mode_changes(dk):
    for name in MODES:
        dk.vehicle.mode = dk.dronekit.VehicleMode(name)
        hb = dk.obs.wait_mode(plane_mode_number(name), timeout_s=8)
        assert hb is not None, f"the vehicle did not enter {name}"


def _download(dk):
    cmds = dk.vehicle.commands
    cmds.download()
    cmds.wait_ready(timeout=15)
    return cmds


def test_download_of_the_empty_mission_gives_home(dk):
    t0 = time.monotonic()
    cmds = _download(dk)
    print(f"\nDroneKit commands.download() of the empty mission: {time.monotonic() - t0:.2f} s")
    assert len(cmds) == 0  # DroneKit hides item 0, the home
    home = dk.vehicle.home_location
    assert home is not None and home.lat == pytest.approx(31.2, abs=1e-5)


def test_upload_of_5_waypoints_downloads_back_equal(dk):
    dronekit = dk.dronekit
    cmds = _download(dk)
    cmds.clear()
    for lat, lon, alt, radius in WAYPOINTS:
        cmds.add(dronekit.Command(0, 0, 0, FRAME_GLOBAL_RELATIVE_ALT, NAV_WAYPOINT, 0, 1,
                                  0, radius, 0, 0, lat, lon, alt))
    t0 = time.monotonic()
    cmds.upload(timeout=20)
    up_s = time.monotonic() - t0
    # the vehicle holds home + 5, seen independently
    stored = dk.obs.download_mission()
    assert len(stored) == 6
    t0 = time.monotonic()
    cmds = _download(dk)
    down_s = time.monotonic() - t0
    print(f"\nDroneKit commands.upload() of 5 waypoints: {up_s:.2f} s; download of the full "
          f"mission (home + 5): {down_s:.2f} s")
    assert len(cmds) == 5
    for cmd, (lat, lon, alt, radius) in zip(cmds, WAYPOINTS):
        assert (cmd.command, cmd.frame, cmd.param2) == (NAV_WAYPOINT, FRAME_GLOBAL_RELATIVE_ALT,
                                                          radius)
        # float32 degrees both ways, exact through the vehicle's degE7
        assert cmd.x == pytest.approx(lat, abs=1e-5) and cmd.y == pytest.approx(lon, abs=1e-5)
        assert cmd.z == pytest.approx(alt)
    uploaded = [(c.x, c.y, c.z) for c in cmds]
    cmds2 = _download(dk)
    assert [(c.x, c.y, c.z) for c in cmds2] == uploaded  # a second download: the same floats


# --- simple_goto ------------------------------------------------------------------------------

def _track(obs, target, duration_s: float, speedup: float):
    """(t_s sim, north_m, east_m of ``target`` (lat, lon), course deg) from the observer's
    GLOBAL_POSITION_INT for ``duration_s`` of simulation time (bounded in wall time)."""
    out = []
    t_first = None
    coslat = math.cos(math.radians(target[0]))
    end = time.monotonic() + duration_s / speedup + 20.0
    while time.monotonic() < end:
        m = obs.wait("GLOBAL_POSITION_INT", timeout_s=2.0)
        if m is None:
            continue
        t_first = m.time_boot_ms if t_first is None else t_first
        t = (m.time_boot_ms - t_first) / 1000.0
        north = (m.lat * 1e-7 - target[0]) * M_PER_DEG
        east = (m.lon * 1e-7 - target[1]) * M_PER_DEG * coslat
        out.append((t, north, east, math.degrees(math.atan2(m.vy, m.vx)) % 360.0))
        if t >= duration_s:
            break
    return out


def _bearing_error_deg(sample) -> float:
    """Angle between the ground track and the bearing to the target (at 0, 0), degrees."""
    _t, north, east, course = sample
    want = math.degrees(math.atan2(-east, -north)) % 360.0
    return abs((course - want + 180.0) % 360.0 - 180.0)


def test_simple_goto_30_km_east_turns_and_loiters_there():
    dronekit = _dronekit()
    with vehicle_process(GOTO_SYSID, None, speedup=GOTO_SPEEDUP) as (_proc, port):
        obs = Observer(port, GOTO_SYSID)
        v = dronekit.connect(f"udpout:127.0.0.1:{port}", wait_ready=True, timeout=30,
                             heartbeat_timeout=15, source_system=240)
        try:
            radius_m = v.parameters["WP_LOITER_RAD"]
            v.mode = dronekit.VehicleMode("GUIDED")
            assert obs.wait_mode(plane_mode_number("GUIDED"), timeout_s=8) is not None
            here = v.location.global_frame
            target = (here.lat, here.lon + 30000.0 / (M_PER_DEG * math.cos(math.radians(here.lat))))
            v.simple_goto(dronekit.LocationGlobalRelative(target[0], target[1], 3000.0))
            ack = obs.wait("MISSION_ACK", timeout_s=5)  # the vehicle answers every peer
            assert ack is not None and ack.type == 0, ack
            track = _track(obs, target, 330.0, GOTO_SPEEDUP)
        finally:
            v.close()
            obs.close()
    assert track and track[-1][0] >= 300.0, "no position record"
    turned = min(_bearing_error_deg(s) for s in track if s[0] <= 10.0)
    start_err = _bearing_error_deg(track[0])
    print(f"\nsimple_goto 30 km east: course {track[0][3]:.0f} deg at the start, track-to-"
          f"bearing error {start_err:.0f} -> {turned:.0f} deg within 10 s (simulation time)")
    assert turned < start_err - 10.0, "the track did not turn towards the point within 10 s"
    dist = [(s[0], math.hypot(s[1], s[2])) for s in track]
    arrived = next((t for t, d in dist if d < 1.5 * radius_m), None)
    assert arrived is not None, f"never within {1.5 * radius_m:.0f} m of the point"
    loiter = [d for t, d in dist if t >= arrived + 60.0]
    assert loiter, "no record after arrival"
    print(f"simple_goto: within {1.5 * radius_m:.0f} m of the point at t = {arrived:.0f} s; "
          f"from t = {arrived + 60:.0f} s to {track[-1][0]:.0f} s it stays "
          f"{min(loiter):.0f}..{max(loiter):.0f} m from it (WP_LOITER_RAD {radius_m:.0f} m)")
    assert all(0.5 * radius_m < d < 1.5 * radius_m for d in loiter)


# --- 200 items through a lossy relay, then a download on a silent connection -----------------

def _wpl_200(path) -> list[tuple[float, float, float]]:
    lines = ["QGC WPL 110", "0\t1\t0\t16\t0\t0\t0\t0\t31.2000000\t121.5000000\t0.000000\t1"]
    points = []
    for seq in range(1, 200):
        lat, lon, alt = 31.2 + 0.001 * seq, 121.5 + 0.0007 * (seq % 37), 3000.0 + seq
        points.append((lat, lon, alt))
        lines.append(f"{seq}\t0\t3\t16\t0\t500\t0\t0\t{lat:.7f}\t{lon:.7f}\t{alt:.6f}\t1")
    path.write_text("\n".join(lines) + "\n")
    return points


def test_200_items_through_20_percent_loss_then_a_download_after_20_s_of_silence(tmp_path):
    wpl = tmp_path / "route200.waypoints"
    _wpl_200(wpl)
    want = read_wpl(wpl)
    assert len(want) == 200
    with vehicle_process(LOSSY_SYSID) as (_proc, port):
        quiet = connect(port)  # heartbeats until it sees the vehicle, then says nothing
        lport = free_udp_port()
        relay = subprocess.Popen(
            formation_cmd("linkem", "--listen", f"udpin:127.0.0.1:{lport}",
                          "--to", f"udpout:127.0.0.1:{port}", "--loss", "20%", "--seed", "5"),
            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            env={**os.environ, "PYTHONPATH": str(ROOT)})
        try:
            assert relay.stdout.readline().startswith("linkem ")
            silent_from = time.monotonic()
            t0 = time.monotonic()
            up = subprocess.run(
                formation_cmd("mission", "upload", str(wpl), "--to", f"udpout:127.0.0.1:{lport}",
                              "--target-system", str(LOSSY_SYSID)),
                cwd=ROOT, capture_output=True, text=True, timeout=100,
                env={**os.environ, "PYTHONPATH": str(ROOT)})
            up_s = time.monotonic() - t0
            assert up.returncode == 0, up.stdout + up.stderr
            assert "uploaded 200 mission items" in up.stdout
            # the quiet connection stays silent for 20 s in all (it only drains its socket)
            while time.monotonic() - silent_from < 20.0:
                quiet.recv_match(blocking=True, timeout=min(0.5, 20.0 - (time.monotonic()
                                                                       - silent_from)))
            silent_s = time.monotonic() - silent_from
            sent = []

            def send(msg):
                sent.append(msg.get_type())
                quiet.mav.send(msg)

            def recv(timeout_s):
                return quiet.recv_match(blocking=True, timeout=max(0.001, min(timeout_s, 0.2)))

            client = MissionClient(send, recv, time.monotonic, target_system=LOSSY_SYSID,
                                   own_sysid=255)
            t0 = time.monotonic()
            got = client.download()
            down_s = time.monotonic() - t0
        finally:
            relay.terminate()
            relay.wait(timeout=10)
            quiet.close()
    print(f"\n200 items through linkem 20 % loss both ways: upload {up_s:.1f} s; after "
          f"{silent_s:.1f} s of silence the download took {down_s:.1f} s, "
          f"{sent.count('MISSION_REQUEST_LIST')} MISSION_REQUEST_LIST, "
          f"{sent.count('MISSION_REQUEST_INT')} item requests for 200 items")
    assert sent.count("MISSION_REQUEST_LIST") == 1, "MISSION_COUNT did not answer the first ask"
    assert sent.count("MISSION_REQUEST_INT") == 200  # no item asked twice: first try
    assert len(got) == 200
    for a, b in zip(got, want):
        assert isinstance(a, MissionItem) and a.same_content(b), (a, b)
