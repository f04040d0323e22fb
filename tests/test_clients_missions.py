"""Missions through the real MAVProxy client (docs/vehicle.md, docs/missions.md).

AUTO flies a 4-waypoint mission that MAVProxy's ``wp load`` put on the vehicle: every
waypoint passed within its acceptance radius, and the altitude within +-20 m of the commanded one
between waypoints. Judged from the vehicle's own telemetry (GLOBAL_POSITION_INT at 50 Hz of
simulation time, MISSION_ITEM_REACHED, MISSION_CURRENT) seen by an independent pymavlink peer;
the closest approaches are computed here from the position samples, not taken from the vehicle.
MAVProxy talks to the vehicle through a recording proxy: the vehicle's answers to it (MISSION_ACK,
COMMAND_ACK) are judged from that record, since at --speedup 20 the vehicle's telemetry can
overflow MAVProxy's socket and a reply printed once would be lost with its datagram.

A WPL file exported by ``formation mission export`` and loaded with MAVProxy's
``wp load`` (and its fence file with ``fence load``) is the same mission as the scenario uploaded
by ``formation mission upload``: both vehicles' lists are downloaded and compared item by item.

MAVProxy quirks that shape these sessions are in tests/client_helpers.py (commands on stdin,
always exit 1). One more matters here: stream rates are global on our vehicle (as on an ArduPilot
link), and MAVProxy asks for MAV_DATA_STREAM_ALL at its ``streamrate`` (4 Hz) at connect and
again every 15 s. The flight test types ``set streamrate -1`` (MAVProxy stops re-requesting) and
then asks, as the observer, for GLOBAL_POSITION_INT at 50 Hz with SET_MESSAGE_INTERVAL, so the
position samples are 4 m apart at 200 m/s.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import time
from types import SimpleNamespace

import pytest

from mission.formats import read_wpl
from mission.geodesy import GeoOrigin
from mission.items import MISSION_TYPE_FENCE, MISSION_TYPE_MISSION
from tests.client_helpers import (MAVPROXY, MavproxySession, Observer, SniffProxy,
                                  plane_mode_number)
from tests.udp_helpers import ROOT, start_clock, vehicle_process

pytestmark = [pytest.mark.slow, pytest.mark.clients, pytest.mark.udp, pytest.mark.timeout(240)]

NAV_WAYPOINT = 16
FRAME_GLOBAL = 0
FRAME_GLOBAL_RELATIVE_ALT = 3
MAV_CMD_SET_MESSAGE_INTERVAL = 511
MSG_ID_GLOBAL_POSITION_INT = 33
MSG_ID_MISSION_CURRENT = 42
MAV_RESULT_ACCEPTED = 0
MAV_CMD_DO_SET_MODE = 176
MAV_MISSION_ACCEPTED = 0


def _formation(*args: str, timeout_s: float = 60.0) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "tools.cli", *args], cwd=ROOT, text=True,
                          capture_output=True, timeout=timeout_s,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})


def _set_interval(obs: Observer, msg_id: int, hz: float, timeout_s: float = 5.0) -> bool:
    """SET_MESSAGE_INTERVAL from the observer; True once the vehicle has ACCEPTED it."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        obs.conn.mav.command_long_send(obs.sysid, 1, MAV_CMD_SET_MESSAGE_INTERVAL, 0, msg_id,
                                       1e6 / hz, 0, 0, 0, 0, 0)
        ack = obs.wait("COMMAND_ACK", lambda m: m.command == MAV_CMD_SET_MESSAGE_INTERVAL,
                       min(1.0, end - time.monotonic()))
        if ack is not None:
            return ack.result == MAV_RESULT_ACCEPTED
    return False


# === AUTO flies a mission loaded with `wp load` ================================================

AUTO_SYSID = 21
AUTO_SPEEDUP = 20.0
ORIGIN = GeoOrigin()  # 31.2 N, 121.5 E, 0 m: the vehicle's default start and home
# tests/test_auto.py's geometry (north, east in m; >= 15 km legs, turns of 56-90 deg), 3000 m
# relative to home; radii 500/400/500 m and 0 (-> the vehicle's WP_RADIUS).
ROUTE = [(20000.0, 0.0, 500.0), (30000.0, 15000.0, 400.0), (15000.0, 30000.0, 500.0),
         (0.0, 15000.0, 0.0)]
ALT_M = 3000.0
ALT_TOL_M = 20.0
# One position sample every 20 ms of simulation time, 4 m at 200 m/s: the closest sample can be
# up to half a sample spacing along track from the true closest point.
MAX_SAMPLE_SPACING_M = 10.0
SIM_BUDGET_S = 480.0   # the route is about 80 km, about 410 s at 200 m/s
WALL_BUDGET_S = 75.0   # at --speedup 20 about 21 s; a loaded machine gets a margin


def _answers(reply, request) -> bool:
    """``reply`` is addressed to the sender of ``request`` (not to the observer beside it)."""
    return (reply.target_system, reply.target_component) == (request.get_srcSystem(),
                                                             request.get_srcComponent())


def _upload_ack(sniff: SniffProxy, at: int, mission_type: int, pump):
    """The vehicle's MISSION_ACK to the client's upload (MISSION_COUNT) of ``mission_type``
    recorded after mark ``at``, or None."""
    count = sniff.wait("up", "MISSION_COUNT", lambda m: m.mission_type == mission_type, at, 10,
                       pump)
    return count and sniff.wait(
        "down", "MISSION_ACK", lambda m: _answers(m, count) and m.mission_type == mission_type,
        at, 20, pump)


def write_route_wpl(path) -> list[tuple[float, float]]:
    """QGC WPL 110 as MAVProxy's `wp save` writes it; returns the waypoints' (lat, lon)."""
    lines = ["QGC WPL 110",
             f"0\t1\t{FRAME_GLOBAL}\t{NAV_WAYPOINT}\t0\t0\t0\t0\t{ORIGIN.lat_deg:.7f}"
             f"\t{ORIGIN.lon_deg:.7f}\t{ORIGIN.alt_m:.6f}\t1"]
    latlon = []
    for seq, (x, y, radius) in enumerate(ROUTE, start=1):
        lat, lon, _ = ORIGIN.to_geodetic(x, y, 0.0)
        latlon.append((lat, lon))
        lines.append(f"{seq}\t0\t{FRAME_GLOBAL_RELATIVE_ALT}\t{NAV_WAYPOINT}\t0\t{radius:g}\t0\t0"
                     f"\t{lat:.7f}\t{lon:.7f}\t{ALT_M:.6f}\t1")
    path.write_text("\n".join(lines) + "\n")
    return latlon


@pytest.fixture(scope="module")
def auto_flight(tmp_path_factory):
    """MAVProxy loads the route with `wp load` and switches to AUTO; a pymavlink peer records
    the flight until the last waypoint is reached (bounded in simulation and wall time)."""
    assert MAVPROXY.exists(), f"MAVProxy not installed at {MAVPROXY}: run `make install`"
    workdir = tmp_path_factory.mktemp("mavproxy_auto")
    wpl = workdir / "route.waypoints"
    run = SimpleNamespace(latlon=write_route_wpl(wpl), samples=[], reached=[], current=[],
                          statustext=[])
    # the clock held until AUTO: at 20x, a setup slowed by a loaded machine would otherwise
    # leave the aircraft, flying north, already at waypoint 1 when AUTO begins
    with vehicle_process(AUTO_SYSID, None, speedup=AUTO_SPEEDUP, held=True) as (proc, port), \
            SniffProxy(port) as sniff:
        obs = Observer(port, AUTO_SYSID)
        mp = MavproxySession(f"udpout:127.0.0.1:{sniff.port}", workdir).start()
        pump = obs.idle
        try:
            run.detected = mp.expect(rf"Detected vehicle {AUTO_SYSID}:1", 0, 20, pump)
            mp.send("set streamrate -1")  # no more REQUEST_DATA_STREAM ALL every 15 s
            run.params = mp.expect(r"Received (\d+) parameters", 0, 30, pump)
            run.wp_radius = obs.read_param("WP_RADIUS")
            run.gpi_interval_ok = _set_interval(obs, MSG_ID_GLOBAL_POSITION_INT, 50.0)
            run.mc_interval_ok = _set_interval(obs, MSG_ID_MISSION_CURRENT, 10.0)

            at = sniff.mark()
            since = mp.send(f"wp load {wpl}")
            run.wp_loaded = mp.expect(r"Loaded (\d+) waypoints from", since, 10, pump)
            run.wp_ack = _upload_ack(sniff, at, MISSION_TYPE_MISSION, pump)
            run.downloaded = obs.download_mission()

            start_clock(proc)
            at = sniff.mark()
            since = mp.send("mode AUTO")
            run.mode_cmd = sniff.wait("up", "COMMAND_LONG",
                                      lambda m: m.command == MAV_CMD_DO_SET_MODE, at, 10, pump)
            run.mode_ack = run.mode_cmd and sniff.wait(
                "down", "COMMAND_ACK",
                lambda m: m.command == MAV_CMD_DO_SET_MODE and _answers(m, run.mode_cmd),
                at, 10, pump)
            hb = obs.wait_mode(plane_mode_number("AUTO"), timeout_s=10)
            run.auto_hb = hb
            run.mark_auto = since

            # record the flight: every GLOBAL_POSITION_INT, MISSION_ITEM_REACHED (stamped with
            # the last position's time_boot_ms), MISSION_CURRENT changes and STATUSTEXT
            wall0 = time.monotonic()
            t_last_ms = None
            t_done_ms = None
            while time.monotonic() - wall0 < WALL_BUDGET_S:
                m = obs.recv(0.2)
                if m is None or m.get_srcSystem() != AUTO_SYSID:
                    continue
                kind = m.get_type()
                if kind == "GLOBAL_POSITION_INT":
                    t_last_ms = m.time_boot_ms
                    run.samples.append((m.time_boot_ms, m.lat, m.lon, m.alt, m.relative_alt,
                                        time.monotonic()))
                    if run.samples[0][0] + SIM_BUDGET_S * 1e3 < t_last_ms:
                        break
                    if t_done_ms is not None and t_last_ms >= t_done_ms:
                        break
                elif kind == "MISSION_ITEM_REACHED":
                    if m.seq not in [s for s, _ in run.reached]:
                        run.reached.append((m.seq, t_last_ms))
                    if m.seq == len(ROUTE) and t_done_ms is None and t_last_ms is not None:
                        t_done_ms = t_last_ms + 2000  # a little of the loiter after it
                elif kind == "MISSION_CURRENT":
                    if not run.current or run.current[-1][0] != m.seq:
                        run.current.append((m.seq, t_last_ms))
                elif kind == "STATUSTEXT":
                    run.statustext.append((t_last_ms, m.text))
                mp.mark()  # keep MAVProxy's output moving into mp.lines
            run.wall_s = time.monotonic() - wall0
            obs.idle(0.5)
        finally:
            run.rc = mp.stop()
            run.output = mp.output()
            run.output_auto = mp.output(run.mark_auto) if hasattr(run, "mark_auto") else []
            run.transcript = mp.transcript
            obs.close()
    run.xy = [(ORIGIN.to_local(lat * 1e-7, lon * 1e-7, 0.0)[:2]) for _, lat, lon, *_ in run.samples]
    return run


def _explain(run) -> str:
    return "MAVProxy transcript:\n" + "\n".join(run.transcript[-60:])


def _radius(run, r: float) -> float:
    return r if r > 0 else run.wp_radius


def test_wp_load_puts_the_route_on_the_vehicle(auto_flight):
    run = auto_flight
    assert run.detected and run.params, _explain(run)
    assert run.gpi_interval_ok and run.mc_interval_ok
    assert run.wp_loaded and int(run.wp_loaded.group(1)) == 1 + len(ROUTE), _explain(run)
    assert run.wp_ack is not None, _explain(run)
    assert run.wp_ack.type == MAV_MISSION_ACCEPTED, run.wp_ack
    got = run.downloaded
    assert len(got) == 1 + len(ROUTE)
    for item, (lat, lon), (_x, _y, radius) in zip(got[1:], run.latlon, ROUTE):
        assert (item.command, item.frame) == (NAV_WAYPOINT, FRAME_GLOBAL_RELATIVE_ALT), item
        assert abs(item.x - lat * 1e7) <= 1.5 and abs(item.y - lon * 1e7) <= 1.5, item
        assert item.z == pytest.approx(ALT_M) and item.param2 == pytest.approx(radius)


def test_mavproxy_switches_to_auto(auto_flight):
    run = auto_flight
    assert run.mode_cmd is not None, _explain(run)   # MAVProxy sent DO_SET_MODE ...
    assert run.mode_ack is not None and run.mode_ack.result == MAV_RESULT_ACCEPTED, run.mode_ack
    assert run.auto_hb is not None, "no AUTO heartbeat"  # ... and the vehicle flies AUTO
    # MAVProxy's prompt follows the heartbeat, which repeats (an ack line, printed once, can be
    # lost with the datagram when MAVProxy's socket overflows at --speedup 20)
    assert any("AUTO>" in line for line in run.output_auto), _explain(run)


def test_auto_reaches_every_waypoint_in_order(auto_flight):
    run = auto_flight
    seqs = [s for s, _ in run.reached]
    assert seqs == [1, 2, 3, 4], (seqs, run.statustext[-10:])
    reached_text = [t for _, t in run.statustext if t.startswith("Reached waypoint")]
    assert reached_text == [f"Reached waypoint #{s}" for s in (1, 2, 3, 4)], run.statustext
    # after each MISSION_ITEM_REACHED, MISSION_CURRENT names the next waypoint
    cur = [s for s, _ in run.current]
    assert cur[-3:] == [2, 3, 4], run.current


def test_mission_current_names_the_first_waypoint_while_flying_to_it(auto_flight):
    run = auto_flight
    t_first = dict(run.reached)[1]
    during_leg_1 = {s for s, t in run.current if t is None or t < t_first - 1000}  # None: at AUTO entry
    assert during_leg_1 == {1}, run.current


def test_auto_passes_each_waypoint_within_its_acceptance_radius(auto_flight):
    run = auto_flight
    assert len(run.samples) > 1000
    report = []
    for i, ((wx, wy, r), (lat, lon)) in enumerate(zip(ROUTE, run.latlon), start=1):
        px, py, _ = ORIGIN.to_local(lat, lon, 0.0)
        d = [math.hypot(x - px, y - py) for x, y in run.xy]
        k = min(range(len(d)), key=d.__getitem__)
        # the spacing of the samples either side of the closest one bounds the sampling error
        nb = [run.xy[j] for j in (k - 1, k, k + 1) if 0 <= j < len(run.xy)]
        spacing = max(math.dist(a, b) for a, b in zip(nb, nb[1:]))
        radius = _radius(run, r)
        # where the vehicle was (last position sample) when it announced the waypoint reached:
        # at the acceptance radius, not past the waypoint by the "passed the line" rule
        t_reached = dict(run.reached)[i]
        j = max(n for n, s in enumerate(run.samples) if s[0] <= t_reached)
        at_reached = d[j]
        report.append((i, round(d[k], 1), round(at_reached, 1), radius, round(spacing, 1)))
        assert spacing <= MAX_SAMPLE_SPACING_M, report
        assert d[k] <= radius + spacing / 2, report
        assert at_reached <= radius + MAX_SAMPLE_SPACING_M, report
    print("waypoints (seq, closest approach m, distance when reached m, radius m, "
          "sample spacing m):", report)


def test_auto_holds_the_commanded_altitude_between_waypoints(auto_flight):
    run = auto_flight
    t_end = dict(run.reached).get(len(ROUTE))
    assert t_end is not None
    # every sample from the first one after the mode change to the last waypoint: none excluded
    span = [s for s in run.samples if s[0] <= t_end]
    assert span and span[-1][0] - span[0][0] > 300_000  # about 400 s of flight
    gaps = [b[0] - a[0] for a, b in zip(span, span[1:])]
    # the record is dense: at 20x over loopback a loaded machine may drop a few datagrams, but no
    # hole may hide more than 1 s of simulated flight (200 m) from the altitude check
    assert max(gaps) <= 1000, max(gaps)
    err_msl = max(abs(s[3] * 1e-3 - ALT_M) for s in span)   # alt: MSL, home at 0 m MSL
    err_rel = max(abs(s[4] * 1e-3 - ALT_M) for s in span)   # relative_alt: above home
    print(f"altitude: max |error| {err_msl:.1f} m (MSL), {err_rel:.1f} m (relative), "
          f"{len(span)} samples over {(span[-1][0] - span[0][0]) / 1e3:.0f} s")
    assert err_msl <= ALT_TOL_M and err_rel <= ALT_TOL_M


def test_vehicle_pace_and_mavproxy_output(auto_flight):
    """Informational: the speed-up achieved, and what MAVProxy printed during the flight."""
    run = auto_flight
    (t0, *_, w0), (t1, *_, w1) = run.samples[0], run.samples[-1]
    pace = (t1 - t0) / 1e3 / (w1 - w0)
    wp_lines = [line for line in run.output_auto
                if line.startswith("waypoint ") or "Reached" in line or "reached" in line]
    print(f"pace: {pace:.1f}x real time (asked {AUTO_SPEEDUP:g}x) over {run.wall_s:.1f} s wall; "
          f"MAVProxy printed: {wp_lines}")
    # MAVProxy announces each MISSION_CURRENT change ("waypoint N"); it prints no line of its
    # own for MISSION_ITEM_REACHED, but shows our STATUSTEXT "Reached waypoint #N"
    assert any(line.startswith("waypoint 4") for line in wp_lines), _explain(run)
    assert pace > 1.0


# === exported WPL via `wp load` == scenario via `formation mission upload` ======================

SCENARIO = ROOT / "config" / "missions" / "paper_wedge.yaml"
SYSID_A, SYSID_B = 11, 12


@pytest.fixture(scope="module")
def two_uploads(tmp_path_factory):
    """Vehicle A gets the exported WPL (mission and fence) from MAVProxy, vehicle B the scenario
    from our CLI; both lists are downloaded from both by a pymavlink peer."""
    assert MAVPROXY.exists(), f"MAVProxy not installed at {MAVPROXY}: run `make install`"
    workdir = tmp_path_factory.mktemp("mavproxy_wpl")
    wpl = workdir / "paper_wedge.waypoints"
    run = SimpleNamespace(export=_formation("mission", "export", str(SCENARIO), "--format", "wpl",
                                            "-o", str(wpl)))
    run.wpl, run.fence_wpl = wpl, workdir / "paper_wedge.fence.waypoints"
    assert run.export.returncode == 0, run.export.stderr
    with vehicle_process(SYSID_A) as (_pa, port_a), vehicle_process(SYSID_B) as (_pb, port_b), \
            SniffProxy(port_a) as sniff:
        obs_a, obs_b = Observer(port_a, SYSID_A), Observer(port_b, SYSID_B)
        mp = MavproxySession(f"udpout:127.0.0.1:{sniff.port}", workdir).start()

        def pump(seconds):
            obs_a.idle(seconds / 2)
            obs_b.idle(seconds / 2)

        try:
            run.detected = mp.expect(rf"Detected vehicle {SYSID_A}:1", 0, 20, pump)
            run.params = mp.expect(r"Received (\d+) parameters", 0, 30, pump)
            at = sniff.mark()
            since = mp.send(f"wp load {wpl}")
            run.wp_loaded = mp.expect(r"Loaded (\d+) waypoints from", since, 10, pump)
            run.wp_ack = _upload_ack(sniff, at, MISSION_TYPE_MISSION, pump)
            if run.fence_wpl.exists():
                at = sniff.mark()
                since = mp.send(f"fence load {run.fence_wpl}")
                run.fence_loaded = mp.expect(r"Loaded (\d+) (?:geo-fence|fence)", since, 10, pump)
                run.fence_ack = _upload_ack(sniff, at, MISSION_TYPE_FENCE, pump)
                run.fence_output = mp.output(since)

            # our CLI, a separate process, while the observers keep their heartbeats going
            cli = subprocess.Popen([sys.executable, "-m", "tools.cli", "mission", "upload",
                                    str(SCENARIO), "--to", f"udpout:127.0.0.1:{port_b}"],
                                   cwd=ROOT, text=True, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE,
                                   env={**os.environ, "PYTHONPATH": str(ROOT)})
            end = time.monotonic() + 60
            while cli.poll() is None and time.monotonic() < end:
                pump(0.2)
            if cli.poll() is None:
                cli.kill()
            out, err = cli.communicate()
            run.upload = SimpleNamespace(returncode=cli.returncode, stdout=out, stderr=err)

            run.mission_a = obs_a.download_mission(MISSION_TYPE_MISSION)
            run.mission_b = obs_b.download_mission(MISSION_TYPE_MISSION)
            run.fence_a = obs_a.download_mission(MISSION_TYPE_FENCE)
            run.fence_b = obs_b.download_mission(MISSION_TYPE_FENCE)
        finally:
            run.rc = mp.stop()
            run.output = mp.output()
            run.transcript = mp.transcript
            run.up = sniff.messages("up")
            obs_a.close()
            obs_b.close()
    return run


FIELDS = ("seq", "frame", "command", "current", "autocontinue", "param1", "param2", "param3",
          "param4", "z", "mission_type")


def _differences(a_items, b_items) -> list[str]:
    """Every field that differs between the two lists (x/y: more than 1 degE7 apart)."""
    diffs = []
    if len(a_items) != len(b_items):
        diffs.append(f"lengths {len(a_items)} != {len(b_items)}")
    for a, b in zip(a_items, b_items):
        for f in FIELDS:
            va, vb = getattr(a, f), getattr(b, f)
            if not (va == vb or (isinstance(va, float) and math.isnan(va) and math.isnan(vb))):
                diffs.append(f"seq {a.seq} {f}: {va!r} != {vb!r}")
        for f in ("x", "y"):
            if abs(getattr(a, f) - getattr(b, f)) > 1:
                diffs.append(f"seq {a.seq} {f}: {getattr(a, f)} != {getattr(b, f)}")
    return diffs


def test_mavproxy_loads_the_exported_wpl(two_uploads):
    run = two_uploads
    assert run.detected, _explain(run)
    assert run.wp_loaded, _explain(run)
    assert run.wp_ack is not None, _explain(run)
    assert run.wp_ack.type == MAV_MISSION_ACCEPTED, run.wp_ack
    # it sent the items as MISSION_ITEM_INT, with the file's frames
    items = [m for m in run.up if m.get_type() in ("MISSION_ITEM", "MISSION_ITEM_INT")
             and m.mission_type == MISSION_TYPE_MISSION]
    assert items and all(m.get_type() == "MISSION_ITEM_INT" for m in items)
    assert int(run.wp_loaded.group(1)) == len(run.mission_a)


def test_our_cli_uploads_the_scenario(two_uploads):
    run = two_uploads
    assert run.upload.returncode == 0, (run.upload.stdout, run.upload.stderr)
    assert f"to system {SYSID_B}" in run.upload.stdout


def test_wp_load_and_formation_upload_give_the_same_mission(two_uploads):
    run = two_uploads
    a, b = run.mission_a, run.mission_b
    # vehicle A holds what the file says (read by our parser), vehicle B the same list
    assert len(b) >= 2, b
    # (except "current": a download marks the vehicle's current item, seq 0 here, as ArduPilot
    # does; the file has no current item)
    assert [d for d in _differences(read_wpl(run.wpl), a)
            if d != "seq 0 current: 0 != 1"] == []
    assert _differences(a, b) == []
    assert [i.x for i in a] == [i.x for i in b] and [i.y for i in a] == [i.y for i in b]  # exact
    home = a[0]
    assert home.seq == 0 and home.command == NAV_WAYPOINT
    assert abs(home.x - 31.2e7) <= 1 and abs(home.y - 121.5e7) <= 1
    print(f"mission: {len(a)} items identical, (frame, command) "
          f"{sorted({(i.frame, i.command) for i in a})}")


def test_fence_load_and_formation_upload_give_the_same_fence(two_uploads):
    run = two_uploads
    assert run.fence_wpl.exists(), "the export wrote no fence file for a scenario with obstacles"
    assert run.fence_ack is not None and run.fence_ack.type == MAV_MISSION_ACCEPTED, (
        run.fence_ack, run.fence_output, _explain(run))
    assert len(run.fence_b) >= 1
    assert _differences(run.fence_a, run.fence_b) == []
    print(f"fence: {len(run.fence_a)} items identical; MAVProxy: {run.fence_output}")
