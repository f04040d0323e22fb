"""The UDP part of `formation bench`: how many vehicle processes keep real time here.

N vehicle processes are started at speed-up 1, each with a pymavlink peer receiving its
telemetry; over a measurement window each vehicle's simulation time (ATTITUDE.time_boot_ms)
must advance at >= 90 % of wall time. N ramps until one lags.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

os.environ.setdefault("MAVLINK20", "1")
from pymavlink import mavutil  # noqa: E402

from tools.runtime.fleet import ROOT  # noqa: E402

BASE = 15600


def _realtime_ratios(n: int, window_s: float = 8.0) -> list[float]:
    """Each vehicle's simulation seconds per wall second over the window, from its own
    --stats-file (written every wall second). A cheap peer per vehicle keeps its telemetry
    flowing (heartbeats in, datagrams drained unparsed) so the load is the real one."""
    import json
    import socket
    import tempfile

    procs, socks = [], []
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    from mission.framing import mavlink2

    packer = mavlink2.MAVLink(None, 255, 190)
    hb_bytes = bytes(mavlink2.MAVLink_heartbeat_message(6, 8, 0, 0, 0, 3).pack(packer))
    with tempfile.TemporaryDirectory(prefix="bench-udp-") as tmp:
        stats = [os.path.join(tmp, f"v{k}.json") for k in range(n)]
        try:
            for k in range(n):
                procs.append(subprocess.Popen(
                    [sys.executable, "-m", "tools.cli", "vehicle", "--sysid", str(k + 1),
                     "--link", f"udpin:127.0.0.1:{BASE + k}", "--stats-file", stats[k]],
                    cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                    text=True))
            for p in procs:
                p.stdout.readline()
            for k in range(n):
                sk = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                sk.setblocking(False)
                sk.sendto(hb_bytes, ("127.0.0.1", BASE + k))
                socks.append(sk)

            def drain_and_beat(seconds: float) -> None:
                end = time.monotonic() + seconds
                next_hb = 0.0
                while time.monotonic() < end:
                    for k, sk in enumerate(socks):
                        if time.monotonic() > next_hb:
                            sk.sendto(hb_bytes, ("127.0.0.1", BASE + k))
                        try:
                            while True:
                                sk.recv(65535)
                        except (BlockingIOError, OSError):
                            pass
                    if time.monotonic() > next_hb:
                        next_hb = time.monotonic() + 1.0
                    time.sleep(0.02)

            def snapshot() -> list[tuple[float, float]]:
                out = []
                for path in stats:
                    try:
                        with open(path) as f:
                            d = json.load(f)
                        out.append((d["sim_s"], d["wall_s"]))
                    except (OSError, ValueError, KeyError):
                        out.append((0.0, 0.0))
                return out

            drain_and_beat(3.0)  # start-up transient
            a = snapshot()
            drain_and_beat(window_s)
            b = snapshot()
            return [((s1 - s0) / (w1 - w0)) if w1 > w0 else 0.0
                    for (s0, w0), (s1, w1) in zip(a, b)]
        finally:
            for p in procs:
                p.send_signal(signal.SIGTERM)
            for p in procs:
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
            for sk in socks:
                sk.close()


def max_realtime_aircraft(start: int = 5, step: int = 5, limit: int = 60) -> int:
    best = 0
    n = start
    while n <= limit:
        ratios = _realtime_ratios(n)
        if min(ratios) < 0.9:
            break
        best = n
        n += step
    return best


def _cpu_s(pid: int) -> float:
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def vehicle_cost(speedup: float, window_s: float = 10.0) -> dict:
    """One vehicle process at ``speedup`` with a peer taking its telemetry: CPU share of one
    core (from /proc utime+stime) and simulation time per wall time (from time_boot_ms)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen([sys.executable, "-m", "tools.cli", "vehicle", "--sysid", "1",
                             "--link", f"udpin:127.0.0.1:{BASE}", "--speedup", str(speedup)],
                            cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                            text=True)
    c = None
    try:
        proc.stdout.readline()
        c = mavutil.mavlink_connection(f"udpout:127.0.0.1:{BASE}", source_system=255)
        c.mav.heartbeat_send(6, 8, 0, 0, 0)
        time.sleep(2.0)
        while c.recv_match(blocking=False) is not None:
            pass
        cpu0, wall0 = _cpu_s(proc.pid), time.monotonic()
        first = last = None
        next_hb = wall0
        while time.monotonic() - wall0 < window_s:
            if time.monotonic() > next_hb:
                c.mav.heartbeat_send(6, 8, 0, 0, 0)
                next_hb += 1.0
            m = c.recv_match(type="ATTITUDE", blocking=True, timeout=0.2)
            if m is not None:
                now = time.monotonic()
                first = first or (m.time_boot_ms, now)
                last = (m.time_boot_ms, now)
        wall = time.monotonic() - wall0
        cpu = _cpu_s(proc.pid) - cpu0
        pace = ((last[0] - first[0]) / 1000.0 / (last[1] - first[1])) if first and last else 0.0
        return {"speedup": speedup, "cpu_pct_of_core": round(100 * cpu / wall, 1),
                "sim_per_wall": round(pace, 2)}
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=10)
        if c is not None:
            c.close()
