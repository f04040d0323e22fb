"""Real processes on loopback for UDP tests: free ports, a vehicle process, a pymavlink peer."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

os.environ.setdefault("MAVLINK20", "1")
from pymavlink import mavutil  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def formation_cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "tools.cli", *args]


@contextmanager
def vehicle_process(sysid: int = 1, port: int | None = None, *extra: str, speedup: float = 1.0,
                    held: bool = False):
    """Start `formation vehicle` on udpin:127.0.0.1:PORT; yields (proc, port); always stops it.
    ``held``: with --hold-clock, the clock starts on :func:`start_clock` (the aircraft waits at
    its initial state while a client sets it up, however long a loaded machine takes)."""
    port = port or free_udp_port()
    cmd = formation_cmd("vehicle", "--sysid", str(sysid), "--link", f"udpin:127.0.0.1:{port}",
                        "--speedup", str(speedup), *extra, *(["--hold-clock"] if held else []))
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            stdin=subprocess.PIPE if held else None,
                            text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        line = proc.stdout.readline()  # "vehicle sysid=N link=..." once the socket is open
        if not line.startswith("vehicle "):
            proc.kill()
            raise RuntimeError(f"vehicle did not start: {line!r} {proc.stderr.read()}")
        yield proc, port
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


def start_clock(proc: subprocess.Popen) -> None:
    """Start the clock of a vehicle started with ``held=True``."""
    proc.stdin.write("start\n")
    proc.stdin.flush()


def connect(port: int, timeout_s: float = 10.0):
    """A pymavlink peer (sysid 255) talking to the vehicle at PORT; waits for its heartbeat."""
    m = mavutil.mavlink_connection(f"udpout:127.0.0.1:{port}", source_system=255,
                                   source_component=190, dialect="ardupilotmega")
    # room for ~1 s of a vehicle's telemetry at --speedup 20: a test process descheduled for
    # 100 ms on a loaded 2-core machine must not lose datagrams to a full default buffer
    # (212 kB, ~60 ms of it; the kernel caps the request at net.core.rmem_max)
    m.port.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        m.mav.heartbeat_send(mavutil.mavlink.MAV_TYPE_GCS, mavutil.mavlink.MAV_AUTOPILOT_INVALID,
                             0, 0, 0)
        hb = m.recv_match(type="HEARTBEAT", blocking=True, timeout=0.5)
        if hb is not None and hb.get_srcSystem() != 255:
            return m
    raise TimeoutError(f"no heartbeat from a vehicle on udp port {port}")


def wait_for(conn, kind: str, cond=lambda m: True, timeout_s: float = 5.0):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        m = conn.recv_match(type=kind, blocking=True, timeout=0.2)
        if m is not None and cond(m):
            return m
    return None
