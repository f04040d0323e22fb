"""Host stalls with real processes (docs/architecture.md, "Time"): `formation run` whose every
process is SIGSTOPped for 3 s flies on without a failsafe; one whose GCS alone is stopped for
3 s sees every vehicle hold course on time and the formation taken back after SIGCONT."""

from __future__ import annotations

import json
import os
import random
import signal
import socket
import subprocess
import time
from pathlib import Path

import pytest

from tests.udp_helpers import ROOT, formation_cmd

pytestmark = [pytest.mark.slow, pytest.mark.udp]
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}
SPEEDUP = 2.0
STOP_WALL_S = 3.0  # how long the processes are stopped (the stall itself: a wall time)
STOP_AT_S = 8.0  # stopped at the first GCS progress line at or after this simulated time
DURATION_S = 40.0
SHORT_TIMEOUT_S = 1.5  # config/failsafe.yaml
MARGIN_S = 0.2  # a plant step, a telemetry period and the loop's wake-up, with room


def _free_base_port() -> int:
    """A base port whose vehicle ports (+1..+3) are free: concurrent runs on the default
    ports would cross-talk with this one."""
    for _ in range(50):
        base = random.randrange(20000, 40000)
        socks = []
        try:
            for k in (1, 2, 3):
                s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                socks.append(s)
                s.bind(("127.0.0.1", base + k))
            return base
        except OSError:
            continue
        finally:
            for s in socks:
                s.close()
    raise RuntimeError("no free UDP ports")


def _children(pid: int) -> list[int]:
    with open(f"/proc/{pid}/task/{pid}/children") as f:
        return [int(p) for p in f.read().split()]


def _is_gcs(pid: int) -> bool:
    with open(f"/proc/{pid}/cmdline", "rb") as f:
        return b"\0gcs\0" in f.read()


def _stats(out: Path) -> dict[int, dict]:
    return {s: json.loads((out / f"vehicle{s}_stats.json").read_text()) for s in (1, 2, 3)}


def _fly_with_a_stop(tmp_path, stop_gcs_only: bool) -> tuple[Path, str, dict[int, dict]]:
    """`formation run` of quick_trio; at STOP_AT_S SIGSTOP (every process, or the GCS) for
    STOP_WALL_S. Returns the run folder, the output, and the stats files read while stopped."""
    out = tmp_path / "run"
    proc = subprocess.Popen(formation_cmd("run", "config/missions/quick_trio.yaml", "--speedup",
                                          str(SPEEDUP), "--duration", str(DURATION_S), "--out",
                                          str(out), "--base-port", str(_free_base_port())),
                            cwd=ROOT, env=ENV, text=True, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT)
    lines, during = [], {}
    try:
        end = time.monotonic() + 120
        stopped = False
        while time.monotonic() < end:
            line = proc.stdout.readline()
            if not line:
                break
            lines.append(line)
            if not stopped and line.startswith("gcs: t=") and \
                    float(line.split("=", 1)[1].split()[0]) >= STOP_AT_S:
                kids = _children(proc.pid)
                gcs = [p for p in kids if _is_gcs(p)]
                # a host resumes every process at once; signalled one by one, the vehicles stop
                # first and resume last, so that this (possibly descheduled) test process cannot
                # leave them running without their GCS
                targets = gcs if stop_gcs_only else [*(p for p in kids if p not in gcs), *gcs,
                                                     proc.pid]
                assert len(gcs) == 1 and len(targets) == (1 if stop_gcs_only else 5), kids
                for p in targets:
                    os.kill(p, signal.SIGSTOP)
                time.sleep(STOP_WALL_S)  # the stall itself: wall time is what is under test
                if stop_gcs_only:
                    during = _stats(out)
                for p in reversed(targets):
                    os.kill(p, signal.SIGCONT)
                stopped = True
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            proc.wait(timeout=30)
    text = "".join(lines)
    assert proc.returncode == 0, text
    assert stopped, text
    return out, text, during


def test_every_process_stopped_3_s_no_failsafe_and_the_run_completes(tmp_path):
    out, text, _ = _fly_with_a_stop(tmp_path, stop_gcs_only=False)
    m = json.loads((out / "metrics.json").read_text())
    assert m["end_reason"] == "time_limit" and m["sim_time_s"] >= DURATION_S - 0.5
    assert m["failsafe_events"] == [], text
    stalls = m["host_stalls"]
    assert stalls["gcs"]["count"] >= 1 and stalls["gcs"]["max_s"] >= STOP_WALL_S - 0.5
    for sysid, s in _stats(out).items():
        # in the flight (once the GCS ends at DURATION_S the vehicles, still running until the
        # launcher stops them, may hold course on a loaded host, as they should)
        in_flight = [e for e in s["failsafe_events"] if e["t_s"] <= DURATION_S]
        assert in_flight == [], (sysid, s)
        assert s["slips"] >= 1 and s["slipped_wall_s"] >= STOP_WALL_S - 0.5, (sysid, s)
        assert stalls["vehicles"][str(sysid)]["count"] == s["slips"]
        assert s["mode"] == "GUIDED" or s["failsafe_events"], (sysid, s)
    assert "0 failsafe events; host stalls" in text


def test_gcs_alone_stopped_3_s_vehicles_hold_course_then_rejoin(tmp_path):
    out, text, during = _fly_with_a_stop(tmp_path, stop_gcs_only=True)
    after = _stats(out)
    m = json.loads((out / "metrics.json").read_text())
    assert m["end_reason"] == "time_limit"
    for sysid in (1, 2, 3):
        # the vehicles' clocks ran on: each held course (CRUISE) on time, once ... (in the
        # flight: once the GCS ends at DURATION_S the vehicles, still running until the
        # launcher stops them, hold course again on a loaded host, as they should)
        events = [e for e in after[sysid]["failsafe_events"] if e["t_s"] <= DURATION_S]
        assert [e["action"] for e in events] == ["hold_course"], (sysid, events)
        assert SHORT_TIMEOUT_S <= events[0]["silent_s"] <= SHORT_TIMEOUT_S + MARGIN_S
        assert during[sysid]["mode"] == "CRUISE", (sysid, during[sysid])
        # ... and the GCS took it back: GUIDED again, flying its setpoints (unless, the GCS
        # gone at DURATION_S, the vehicle held course again before the launcher stopped it)
        held_after_end = any(e["t_s"] > DURATION_S for e in after[sysid]["failsafe_events"])
        assert after[sysid]["mode"] == "GUIDED" or held_after_end, (sysid, after[sysid])
        assert after[sysid]["setpoint_ok"] > during[sysid]["setpoint_ok"] + 100
    # the GCS saw the vehicles' failsafes (genuine ones), and its own stall as a stall
    assert sorted(e["sysid"] for e in m["failsafe_events"]) == [1, 2, 3]
    assert m["host_stalls"]["gcs"]["count"] >= 1
    assert "LOST" not in text
