"""Helpers for the real-client tests (tests/test_clients.py): a pymavlink observer that keeps
its place in the vehicle's peer set, a recording UDP proxy (a sniffer between a client and the
vehicle), a scripted headless MAVProxy session, and a mission download over pymavlink."""

from __future__ import annotations

import os
import queue
import re
import select
import socket
import subprocess
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

os.environ.setdefault("MAVLINK20", "1")
from pymavlink import mavutil  # noqa: E402
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

from mission.items import MissionItem  # noqa: E402
from mission.protocol import MissionClient  # noqa: E402
from tests.udp_helpers import ROOT, connect  # noqa: E402

MAVPROXY = ROOT / ".venv" / "bin" / "mavproxy.py"
HEARTBEAT_PERIOD_S = 1.0


class Observer:
    """A pymavlink peer (sysid 255, compid 190) beside the client under test.

    The vehicle stops sending to peers silent for 10 s, so every wait here also sends our
    heartbeat once a second. Messages from ``sysid`` are kept per type (the last one).
    """

    def __init__(self, port: int, sysid: int):
        self.sysid = sysid
        self.conn = connect(port)
        self._next_beat = 0.0

    def close(self) -> None:
        self.conn.close()

    def _beat(self) -> None:
        now = time.monotonic()
        if now >= self._next_beat:
            self.conn.mav.heartbeat_send(mavlink2.MAV_TYPE_GCS, mavlink2.MAV_AUTOPILOT_INVALID,
                                         0, 0, mavlink2.MAV_STATE_ACTIVE)
            self._next_beat = now + HEARTBEAT_PERIOD_S

    def recv(self, timeout_s: float):
        """The next message (any source), or None after ``timeout_s``; heartbeats kept up."""
        self._beat()
        return self.conn.recv_match(blocking=True, timeout=max(0.001, min(timeout_s, 0.2)))

    def wait(self, kind: str, cond=lambda m: True, timeout_s: float = 5.0):
        """The first ``kind`` message from the vehicle satisfying ``cond``, or None."""
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            m = self.recv(end - time.monotonic())
            if m is not None and m.get_type() == kind and m.get_srcSystem() == self.sysid \
                    and cond(m):
                return m
        return None

    def idle(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.recv(end - time.monotonic())

    def heartbeat(self, timeout_s: float = 3.0):
        return self.wait("HEARTBEAT", timeout_s=timeout_s)

    def wait_mode(self, custom_mode: int, timeout_s: float = 8.0):
        return self.wait("HEARTBEAT", lambda m: m.custom_mode == custom_mode, timeout_s)

    def read_param(self, name: str, timeout_s: float = 6.0) -> float | None:
        """PARAM_REQUEST_READ by name (resent every 1 s); the PARAM_VALUE's value or None."""
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            self.conn.mav.param_request_read_send(self.sysid, 1, name.encode(), -1)
            m = self.wait("PARAM_VALUE", lambda m: m.param_id == name,
                          min(1.0, end - time.monotonic()))
            if m is not None:
                return m.param_value
        return None

    def download_mission(self, mission_type: int = mavlink2.MAV_MISSION_TYPE_MISSION
                         ) -> tuple[MissionItem, ...]:
        """The vehicle's stored list, downloaded with the mission protocol (REQUEST_LIST/_INT)."""
        client = MissionClient(self.conn.mav.send, self.recv, time.monotonic,
                               target_system=self.sysid, target_component=1, own_sysid=255)
        return client.download(mission_type)


# --- a recording proxy -------------------------------------------------------------------------

@dataclass
class Captured:
    t: float
    direction: str  # "up" (client -> vehicle) or "down" (vehicle -> client)
    msg: object


class SniffProxy:
    """UDP proxy on 127.0.0.1:``port``: forwards a client's datagrams to the vehicle and the
    vehicle's back to the client, and parses both directions with pymavlink (what the client
    sent, what the vehicle answered). Use as a context manager."""

    def __init__(self, vehicle_port: int):
        self.vehicle = ("127.0.0.1", vehicle_port)
        self.front = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.front.bind(("127.0.0.1", 0))
        self.port = self.front.getsockname()[1]
        self.back = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.back.bind(("127.0.0.1", 0))
        # room for ~1 s of a vehicle's telemetry at --speedup 20 (as tests/udp_helpers.connect):
        # the record must stay complete while this process is descheduled on a loaded machine
        for sock in (self.front, self.back):
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
        self.client: tuple | None = None
        self.captured: list[Captured] = []
        self._lock = threading.Lock()
        self._parsers = {d: mavlink2.MAVLink(None) for d in ("up", "down")}
        for p in self._parsers.values():
            p.robust_parsing = True
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="sniff-proxy", daemon=True)

    def __enter__(self) -> "SniffProxy":
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join(timeout=2)
        self.front.close()
        self.back.close()

    def _record(self, direction: str, data: bytes) -> None:
        try:
            msgs = self._parsers[direction].parse_buffer(data) or []
        except Exception:  # noqa: BLE001 - a sniffer must not die on a bad frame
            msgs = []
        now = time.monotonic()
        with self._lock:
            self.captured.extend(Captured(now, direction, m) for m in msgs
                                 if m.get_type() != "BAD_DATA")

    def _run(self) -> None:
        while not self._stop.is_set():
            ready, _, _ = select.select([self.front, self.back], [], [], 0.1)
            for sock in ready:
                try:
                    data, addr = sock.recvfrom(65535)
                except OSError:
                    continue
                # record before forwarding: once a client has acted on a reply, the reply
                # is already in ``captured``
                if sock is self.front:
                    self.client = addr
                    self._record("up", data)
                    self.back.sendto(data, self.vehicle)
                elif self.client is not None:
                    self._record("down", data)
                    self.front.sendto(data, self.client)

    def messages(self, direction: str, kind: str | None = None, cond=lambda m: True) -> list:
        with self._lock:
            return [c.msg for c in self.captured if c.direction == direction
                    and (kind is None or c.msg.get_type() == kind) and cond(c.msg)]

    def mark(self) -> int:
        """An index into the record: :meth:`wait` from here sees only later messages."""
        with self._lock:
            return len(self.captured)

    def wait(self, direction: str, kind: str, cond=lambda m: True, since: int = 0,
             timeout_s: float = 10.0, pump=None):
        """The first ``kind`` message recorded in ``direction`` from mark ``since`` on that
        satisfies ``cond``, waiting up to ``timeout_s``; ``pump(seconds)`` runs while waiting.
        What the vehicle answered a client, whether or not the client's own socket kept it."""
        end = time.monotonic() + timeout_s
        seen = since
        while True:
            with self._lock:
                fresh = self.captured[seen:]
            seen += len(fresh)
            for c in fresh:
                if c.direction == direction and c.msg.get_type() == kind and cond(c.msg):
                    return c.msg
            if time.monotonic() >= end:
                return None
            if pump is not None:
                pump(0.1)
            else:
                self._stop.wait(0.05)

    def summary(self, direction: str) -> dict[str, int]:
        counts: dict[str, int] = {}
        for m in self.messages(direction):
            counts[m.get_type()] = counts.get(m.get_type(), 0) + 1
        return counts


# --- MAVProxy -----------------------------------------------------------------------------------

@dataclass
class MavproxySession:
    """Headless MAVProxy fed commands on stdin, its output collected line by line.

    Facts about MAVProxy 1.8 that shape this: ``--daemon``/``--non-interactive`` stop it
    reading stdin at all, and ``--cmd`` runs before the first heartbeat, so commands are
    written to stdin as a user would type them, each once the previous one has shown its
    result; EOF on stdin makes it exit, with status 1 whatever happened, so it is judged by
    its output. HOME and the state/aircraft directories point into ``workdir``.
    """

    master: str
    workdir: Path
    proc: subprocess.Popen | None = None
    lines: list[str] = field(default_factory=list)
    transcript: list[str] = field(default_factory=list)
    _q: queue.Queue = field(default_factory=queue.Queue)
    _t0: float = 0.0

    def start(self) -> "MavproxySession":
        home = self.workdir / "home"
        state = self.workdir / "state"
        home.mkdir(parents=True, exist_ok=True)
        state.mkdir(parents=True, exist_ok=True)
        env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
        env.update(HOME=str(home), PYTHONUNBUFFERED="1", MAVLINK20="1")
        cmd = [str(MAVPROXY), f"--master={self.master}", f"--state-basedir={state}",
               "--aircraft=clienttest", "--source-system=255"]
        self._t0 = time.monotonic()
        self.proc = subprocess.Popen(cmd, cwd=self.workdir, env=env, text=True, bufsize=1,
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT)
        threading.Thread(target=self._read, name="mavproxy-out", daemon=True).start()
        return self

    def _read(self) -> None:
        assert self.proc is not None and self.proc.stdout is not None
        for line in self.proc.stdout:
            self._q.put(line.rstrip("\n"))
        self._q.put(None)

    def _stamp(self, text: str) -> None:
        self.transcript.append(f"{time.monotonic() - self._t0:7.2f} {text}")

    def _drain(self, timeout_s: float) -> bool:
        """Move output into ``lines``; False once MAVProxy's output has ended."""
        try:
            line = self._q.get(timeout=timeout_s)
        except queue.Empty:
            return True
        while True:
            if line is None:
                return False
            self.lines.append(line)
            self._stamp(f"| {line}")
            try:
                line = self._q.get_nowait()
            except queue.Empty:
                return True

    def mark(self) -> int:
        """An index into ``lines``: ``expect`` from here sees only later output."""
        self._drain(0.0)
        return len(self.lines)

    def send(self, command: str) -> int:
        """Type ``command``; returns the mark from which its output starts."""
        start = self.mark()
        assert self.proc is not None and self.proc.stdin is not None
        self._stamp(f">> {command}")
        self.proc.stdin.write(command + "\n")
        self.proc.stdin.flush()
        return start

    def expect(self, pattern: str, since: int = 0, timeout_s: float = 10.0,
               pump=None) -> re.Match | None:
        """The first match of ``pattern`` in a line from ``since`` on, waiting up to
        ``timeout_s``; ``pump(seconds)`` (e.g. an Observer's idle) runs while waiting."""
        rx = re.compile(pattern)
        end = time.monotonic() + timeout_s
        seen = since
        alive = True
        while True:
            for i in range(seen, len(self.lines)):
                m = rx.search(self.lines[i])
                if m is not None:
                    return m
            seen = len(self.lines)
            if not alive or time.monotonic() >= end:
                return None
            if pump is not None:
                pump(0.1)
                alive = self._drain(0.0)
            else:
                alive = self._drain(0.1)

    def output(self, since: int = 0) -> list[str]:
        self._drain(0.0)
        return self.lines[since:]

    def stop(self, timeout_s: float = 10.0) -> int | None:
        """Close stdin (MAVProxy exits on EOF); terminate, then kill, if it lingers."""
        if self.proc is None:
            return None
        try:
            if self.proc.stdin and not self.proc.stdin.closed:
                self.proc.stdin.close()
        except OSError:
            pass
        try:
            self.proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        while self._drain(0.05):
            pass
        return self.proc.returncode


def plane_mode_number(name: str) -> int:
    """ArduPlane's number for mode ``name`` from pymavlink's map (the one MAVProxy uses)."""
    return mavutil.mode_mapping_byname(mavlink2.MAV_TYPE_FIXED_WING)[name]
