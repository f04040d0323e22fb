"""`formation run` and `formation gcs` with real processes over UDP on loopback."""

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from tests.udp_helpers import ROOT, connect, formation_cmd, free_udp_port, wait_for

pytestmark = [pytest.mark.slow, pytest.mark.udp]
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}


# vehicle 3 is killed at the first GCS progress line (one per 5 s of wall time: ~15 s of
# flight at --speedup 3) at or after this simulated time
KILL_AT_S = 9.0


def _flight_s(progress_line: str) -> float:
    """The simulated time of a GCS progress line ("gcs: t=   12.3 s  max offset ...")."""
    return float(progress_line.split("=", 1)[1].split()[0])


def _vehicle_pid(parent_pid: int, sysid: int) -> int:
    """The pid of the `formation vehicle --sysid SYSID` process that ``parent_pid`` started."""
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            ppid = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            argv = (entry / "cmdline").read_bytes().split(b"\0")
        except (OSError, IndexError, ValueError):
            continue  # exited meanwhile
        if ppid == parent_pid and b"vehicle" in argv and b"--sysid" in argv and \
                argv[argv.index(b"--sysid") + 1] == str(sysid).encode():
            return int(entry.name)
    raise AssertionError(f"no vehicle --sysid {sysid} under pid {parent_pid}")


def test_run_survives_a_killed_vehicle_and_writes_its_folder(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.Popen(formation_cmd("run", "config/missions/quick_trio.yaml", "--speedup", "3",
                                          "--out", str(out)), cwd=ROOT, env=ENV, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    lines = []
    try:
        end = time.monotonic() + 150
        killed = False
        while time.monotonic() < end:
            line = proc.stdout.readline()
            if not line:
                break
            lines.append(line)
            if line.startswith("gcs: t=") and not killed and _flight_s(line) >= KILL_AT_S:
                os.kill(_vehicle_pid(proc.pid, 3), signal.SIGKILL)
                killed = True
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            proc.wait(timeout=30)
    text = "".join(lines)
    assert proc.returncode == 0, text
    assert "vehicle 3 exited" in text and "3:LOST" in text
    m = json.loads((out / "metrics.json").read_text())
    assert m["mode"] == "run" and m["end_reason"] == "target_reached"
    assert (out / "gcs.tlog").stat().st_size > 0 and (out / "vehicle1.log").exists()
    # the other follower kept flying its slot through the formation change
    assert m["formation_change"]["2"]["dy"]["rise_time_s"] is not None
    assert not [v for v in m["safety_violations"] if "3" not in v["who"]]
    # no process left behind
    left = subprocess.run(["pgrep", "-f", f"--out {out}"], capture_output=True, text=True)
    assert left.stdout.strip() == ""


def test_gcs_without_vehicles_fails_clearly(tmp_path):
    r = subprocess.run(formation_cmd("gcs", "--scenario", "config/missions/quick_trio.yaml",
                                     "--vehicle", "1=udpout:127.0.0.1:9", "--vehicle",
                                     "2=udpout:127.0.0.1:9", "--vehicle", "3=udpout:127.0.0.1:9",
                                     "--timeout", "1", "--log", str(tmp_path / "g")),
                       cwd=ROOT, env=ENV, capture_output=True, text=True, timeout=60)
    assert r.returncode == 1
    assert "no heartbeat within 1 s from sysid 1 on udpout:127.0.0.1:9" in r.stderr


def test_held_vehicle_answers_at_t0_and_flies_from_the_start_instant():
    """`formation vehicle --hold-clock` (what `formation run` starts): over real UDP it
    heartbeats and answers TIMESYNC at t = 0 but sends no position while held; after the start
    line its telemetry is stamped from t = 0. The default (no option) flies from the start:
    every other UDP test uses it."""
    port = free_udp_port()
    proc = subprocess.Popen(formation_cmd("vehicle", "--sysid", "1", "--link",
                                          f"udpin:127.0.0.1:{port}", "--hold-clock"),
                            cwd=ROOT, env=ENV, text=True, stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    try:
        assert proc.stdout.readline().startswith("vehicle ")
        m = connect(port)
        for request in (11, 12):
            m.mav.timesync_send(0, request)
            reply = wait_for(m, "TIMESYNC", lambda r, q=request: r.ts1 == q)
            assert reply is not None and reply.tc1 == 1  # the held clock: t = 0
        assert wait_for(m, "GLOBAL_POSITION_INT", timeout_s=1.0) is None
        proc.stdin.write("start\n")
        proc.stdin.flush()
        first = wait_for(m, "GLOBAL_POSITION_INT", timeout_s=10.0)
        # held for over a second above: a clock that ran from the process start would be past 1 s
        assert first is not None and first.time_boot_ms < 1000
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=10)
