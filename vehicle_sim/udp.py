"""Real-time UDP transport for a :class:`~vehicle_sim.vehicle.Vehicle`.

Connection strings as pymavlink/MAVProxy take them: ``udpin:HOST:PORT`` (bind and answer every
peer that talks to us: a peer set, not pymavlink's last-sender-only), ``udpout:HOST:PORT``
(send to that address, answer it from an ephemeral port), ``udp:`` = ``udpin:``. A sender becomes a peer (gets telemetry) once
it has sent a message the vehicle accepted (a signed one when signing is required), before
that message is handled, so the answer to it reaches the sender; peers
silent for ``peer_timeout_s`` stop receiving telemetry; at most ``max_peers`` are kept.

Pacing: simulation time advances at ``speedup`` times wall time; the loop sleeps in select()
until the next step is due or a datagram arrives. If the CPU cannot keep up the runner steps
as fast as it can and counts the lag (``stats``); if the host stalled the process, the
simulation clock slips instead (:func:`run_realtime`).

Held start (:func:`hold_clock`, ``formation vehicle --hold-clock``): a launcher that starts
several vehicles and a GCS holds every vehicle's simulation clock at its initial time (the plant
frozen at its initial state, as an ArduPilot SITL waits for its first connection) while the
mission is uploaded and the GCS gets ready, then starts all the clocks at one wall instant
(docs/architecture.md, "Time"). A lone vehicle's clock runs from its start.
"""

from __future__ import annotations

import logging
import os
import select
import socket
import struct
import sys
import time
from collections import OrderedDict
from dataclasses import dataclass
from typing import Callable

from mission.endpoints import UdpEndpoint
from mission.framing import mavlink2
from mission.hoststall import StallDetector, stall_bound_s

MAV_SEVERITY_DEBUG = mavlink2.MAV_SEVERITY_DEBUG
log = logging.getLogger("vehicle.udp")
MAX_DATAGRAMS_PER_WAKE = 256
MAX_CATCHUP_STEPS = 240
HOLD_POLL_S = 0.02  # wall seconds between two looks at the start line while the clock is held
HOLD_HEARTBEAT_S = 1.0  # wall seconds between two HEARTBEATs while the clock is held
# back later than expected by this fraction of FS_SHORT_TIMEOUT of simulation time (and at
# least MIN_STALL_WALL_S of wall time): a host stall. A catch-up burst that long flies without
# setpoints for a third of the failsafe's timeout at most; shorter lateness (a descheduled
# process on a loaded host: 0.1-0.3 s measured) is caught up, which keeps every vehicle's clock
# on wall time and so in step with the others' (docs/architecture.md, "Time")
STALL_FRACTION_OF_FS = 1.0 / 3.0
# kernel receive time stamps of datagrams (Linux: SO_TIMESTAMPNS, not exported by Python's
# socket module); None where unavailable, and then every stall is slipped
SO_TIMESTAMPNS = getattr(socket, "SO_TIMESTAMPNS", 35 if sys.platform.startswith("linux") else None)
_TIMESPEC = struct.Struct("@ll")


@dataclass
class RunStats:
    wall_s: float = 0.0
    sim_s: float = 0.0
    steps: int = 0
    max_lag_s: float = 0.0  # worst simulation-time lag behind the real-time target
    lagging_steps: int = 0
    datagrams_in: int = 0
    datagrams_out: int = 0
    slips: int = 0  # host stalls the simulation clock slipped over (docs/architecture.md, "Time")
    slipped_wall_s: float = 0.0  # wall time of those stalls, summed
    slipped_sim_s: float = 0.0  # simulation time not flown because of them (wall x speedup)
    lone_stalls: int = 0  # stalls of this process alone (the GCS ran on), caught up, not slipped
    lone_stalled_wall_s: float = 0.0  # wall time of those, summed


class UdpTransport:
    """The socket and the peer set; ``send`` fans a frame out to every live peer."""

    def __init__(self, link: UdpEndpoint, max_peers: int = 8, peer_timeout_s: float = 10.0):
        self.link = link
        self.max_peers = max_peers
        self.peer_timeout_s = peer_timeout_s
        self.sock: socket.socket | None = None
        self.peers: OrderedDict[tuple, float] = OrderedDict()
        self.fixed_peer: tuple | None = None
        self.sent = 0
        # the arrival time (time.monotonic() seconds) of each datagram of the last receive(),
        # from the kernel's time stamps; None for each if the socket has none
        self.arrivals_s: list[float | None] = []
        self._stamped = False

    def start(self) -> None:
        sock, self.fixed_peer = self.link.open_socket()
        if SO_TIMESTAMPNS is not None:
            try:
                sock.setsockopt(socket.SOL_SOCKET, SO_TIMESTAMPNS, 1)
                self._stamped = True
            except OSError:
                self._stamped = False
        self.sock = sock

    def close(self) -> None:
        if self.sock is not None:
            self.sock.close()
            self.sock = None

    def send(self, frame: bytes) -> None:
        now = time.monotonic()
        targets = [p for p, seen in self.peers.items() if now - seen < self.peer_timeout_s]
        if self.fixed_peer is not None and self.fixed_peer not in self.peers:
            targets.append(self.fixed_peer)
        for peer in targets:
            try:
                self.sock.sendto(frame, peer)
                self.sent += 1
            except OSError:  # peer gone (ICMP unreachable) or buffer full: UDP drops
                pass

    def receive(self) -> list[tuple[bytes, tuple]]:
        """Every queued datagram (at most MAX_DATAGRAMS_PER_WAKE) as (data, sender);
        :attr:`arrivals_s` gets their arrival times."""
        out = []
        self.arrivals_s = []
        mono_minus_real = time.monotonic() - time.time()
        for _ in range(MAX_DATAGRAMS_PER_WAKE):
            arrival = None
            try:
                if self._stamped:
                    data, anc, _, addr = self.sock.recvmsg(65535, socket.CMSG_SPACE(_TIMESPEC.size))
                    for level, kind, payload in anc:
                        if level == socket.SOL_SOCKET and kind == SO_TIMESTAMPNS \
                                and len(payload) >= _TIMESPEC.size:
                            sec, nsec = _TIMESPEC.unpack_from(payload)
                            arrival = sec + nsec * 1e-9 + mono_minus_real
                else:
                    data, addr = self.sock.recvfrom(65535)
            except (BlockingIOError, InterruptedError):
                break
            except OSError:
                continue
            out.append((data, addr))
            self.arrivals_s.append(arrival)
        return out

    def add_peer(self, addr: tuple) -> None:
        """Send telemetry to ``addr`` from now on (it sent a message the vehicle accepted)."""
        self.peers[addr] = time.monotonic()
        self.peers.move_to_end(addr)
        while len(self.peers) > self.max_peers:
            self.peers.popitem(last=False)


def _select_wait(sock, timeout_s: float) -> bool:
    """Sleep until ``sock`` is readable or ``timeout_s`` (wall) passed; True if readable."""
    try:
        ready, _, _ = select.select([sock], [], [], timeout_s)
    except InterruptedError:
        return False
    return bool(ready)


class StartLine:
    """The start of a held clock, read from a file descriptor (the vehicle's standard input):
    one line ``start MONOTONIC_S`` (the ``time.monotonic()`` instant, CLOCK_MONOTONIC seconds,
    which every process of one host shares, at which the simulation clock starts) or ``start``
    (now). End of file also means now: a held vehicle nobody can release would never fly.

    Calling it never blocks; it returns the start instant once the line has arrived, else None.
    Other lines are ignored (logged).
    """

    def __init__(self, fd: int, clock: Callable[[], float] = time.monotonic):
        self.fd = fd
        self.clock = clock
        self._buf = b""
        self.start_s: float | None = None

    def __call__(self) -> float | None:
        while self.start_s is None:
            try:
                ready, _, _ = select.select([self.fd], [], [], 0.0)
            except InterruptedError:
                return None
            if not ready:
                return None
            chunk = os.read(self.fd, 4096)
            if not chunk:
                self.start_s = self.clock()
                break
            self._buf += chunk
            while b"\n" in self._buf and self.start_s is None:
                line, self._buf = self._buf.split(b"\n", 1)
                self.start_s = parse_start_line(line.decode("ascii", "replace"), self.clock)
        return self.start_s


def parse_start_line(line: str, clock: Callable[[], float] = time.monotonic) -> float | None:
    """``start`` -> now; ``start T`` -> T (monotonic seconds); anything else -> None."""
    words = line.split()
    if not words or words[0] != "start" or len(words) > 2:
        if words:
            log.warning("ignored %r on the start line (expected 'start [MONOTONIC_S]')", line)
        return None
    if len(words) == 1:
        return clock()
    try:
        t = float(words[1])
    except ValueError:
        log.warning("ignored %r: %r is not a time", line, words[1])
        return None
    return t if t == t and abs(t) != float("inf") else None


def hold_clock(vehicle, transport: UdpTransport, release: Callable[[], float | None],
               should_stop: Callable[[], bool], clock: Callable[[], float] = time.monotonic,
               wait: Callable[[object, float], bool] = _select_wait) -> float | None:
    """Hold ``vehicle``'s simulation clock at its initial time until ``release()`` gives the
    wall instant (``clock`` seconds) at which it starts; returns that instant (None if told to
    stop first). Pass it to :func:`run_realtime` as ``start_wall_s``.

    Meanwhile the plant is not stepped (the aircraft is frozen at its initial state) and the
    vehicle answers what arrives as it always does (heartbeats of a GCS, the mission protocol,
    parameters, commands such as SET_MESSAGE_INTERVAL, TIMESYNC: at its initial time), and
    sends a HEARTBEAT every :data:`HOLD_HEARTBEAT_S` of wall time so that a GCS finds it; no
    other telemetry (a GLOBAL_POSITION_INT would date a clock that does not run). Timeouts on
    simulation time (the mission server's) do not run while held.
    """
    next_heartbeat = clock()
    while not should_stop():
        start = release()
        if start is not None:
            return start
        now = clock()
        if now >= next_heartbeat:
            for cls, args in vehicle.telemetry.stream(mavlink2.MAVLINK_MSG_ID_HEARTBEAT):
                vehicle.framing.send_args(cls, *args)
            next_heartbeat = now + HOLD_HEARTBEAT_S
        if wait(transport.sock, min(HOLD_POLL_S, max(0.0, next_heartbeat - now))):
            for data, addr in transport.receive():
                vehicle.receive(data, addr, transport.add_peer)
        vehicle.params.pump()  # a PARAM_REQUEST_LIST is answered while held too
    return None


def sender_ran_during(arrivals_s, gap_start_s: float, gap_end_s: float) -> bool:
    """Whether a datagram arrived in the middle half of a gap (wall seconds) of our loop: its
    sender ran while we did not, so the gap was a stall of our process alone, not of the host.
    When the host pauses every process (a VM paused, SIGSTOP of them all) nothing is sent
    meanwhile: what was sent before the pause arrived before it, what the others sent on
    resuming arrives at its end."""
    quarter = 0.25 * (gap_end_s - gap_start_s)
    lo, hi = gap_start_s + quarter, gap_end_s - quarter
    return any(a is not None and lo < a < hi for a in arrivals_s)


def run_realtime(vehicle, transport: UdpTransport, speedup: float,
                 should_stop: Callable[[], bool], duration_s: float | None = None,
                 on_tick: Callable[[RunStats], None] | None = None,
                 clock: Callable[[], float] = time.monotonic,
                 wait: Callable[[object, float], bool] = _select_wait,
                 start_wall_s: float | None = None) -> RunStats:
    """Step ``vehicle`` at ``speedup`` x real time, feeding it datagrams, until told to stop.

    The simulation clock runs continuously with wall time (``target``); a plant step for time
    T is taken once the clock has reached T, never before, so every sample leaves at or after
    its own time stamp. ``vehicle.clock_s`` is set to that continuous clock, and TIMESYNC
    answers with it (as ArduPilot answers with its microsecond clock), not with the last
    step's time, which lags it by up to one 1/120 s step and would put a step's worth of noise
    in the GCS's clock offset.

    Host stalls (docs/architecture.md, "Time"): when the loop comes back later than it expected
    to by more than :data:`STALL_FRACTION_OF_FS` of FS_SHORT_TIMEOUT of simulation time (at least
    :data:`~mission.hoststall.MIN_STALL_WALL_S` of wall time), the process was not running for
    longer than a catch-up can safely cover: the simulation clock slips
    by the gap (the simulation paused with the host) instead of fast-forwarding through it,
    which would fly that long without a setpoint and trip the GCS-link failsafe. Each slip is
    counted in the stats and announced by a STATUSTEXT at debug severity. Smaller lateness is
    caught up as before, at most :data:`MAX_CATCHUP_STEPS` steps per wake-up. ``clock`` (wall
    seconds) and ``wait(sock, timeout_s) -> readable`` are injectable for tests.

    ``start_wall_s``: the ``clock`` instant at which the simulation clock reads its initial
    time (a held start, :func:`hold_clock`; default: now). Before it no step is taken; a loop
    that gets there late catches up to it as to any lateness, so vehicles released at one
    instant keep one clock.
    """
    stats = RunStats()
    dt = vehicle.plant.dt_s
    wall0 = clock() if start_wall_s is None else start_wall_s
    sim0 = vehicle.t_s
    origin = {"wall_s": wall0}  # wall time at which the (slipping) simulation clock read sim0
    vehicle.clock_s = lambda: sim0 + (clock() - origin["wall_s"]) * speedup
    stalls = StallDetector(stall_bound_s(
        STALL_FRACTION_OF_FS * vehicle.settings.failsafe.short_timeout_s, speedup))
    step_cost_s = 0.0  # wall time one plant step takes (running mean), part of the expected wake
    handling_s = 0.0  # wall time from the wake-up to the next pass (running mean)
    next_tick = wall0 + 1.0

    # datagrams of a stall of this process alone, each with the simulation time it arrived at:
    # handled in order as the catch-up reaches that time (as they would have been)
    backlog: list[tuple[float, bytes, tuple]] = []

    def handle(data: bytes, addr) -> None:
        stats.datagrams_in += 1
        # the sender is (re)registered before its messages are handled: a first request, or
        # one after a silence > peer_timeout_s, gets its answer
        vehicle.receive(data, addr, transport.add_peer)

    def slip(gap_s: float) -> None:
        origin["wall_s"] += gap_s
        stats.slips += 1
        stats.slipped_wall_s += gap_s
        stats.slipped_sim_s += gap_s * speedup
        vehicle.statustext(MAV_SEVERITY_DEBUG, f"Host stall {gap_s:.2f}s: clock slipped "
                                               f"{gap_s * speedup:.2f}s")

    def slip_over_stall(now_s: float) -> None:
        gap_s = stalls.check(now_s)
        if gap_s > 0.0:
            slip(gap_s)

    while not should_stop():
        now = clock()
        slip_over_stall(now)  # stalled while handling what arrived (or writing the stats)
        target = sim0 + (now - origin["wall_s"]) * speedup
        if duration_s is not None and vehicle.t_s - sim0 >= duration_s:
            break
        n = 0
        while vehicle.t_s + dt <= target and n < MAX_CATCHUP_STEPS:
            while backlog and backlog[0][0] <= vehicle.t_s:
                handle(*backlog.pop(0)[1:])
            vehicle.step()
            n += 1
        if backlog and vehicle.t_s + dt > target:  # caught up: what is left is due now
            for _, data, addr in backlog:
                handle(data, addr)
            backlog.clear()
        stats.steps += n
        busy_s = clock() - now
        if n and busy_s <= stalls.bound_s:  # a stall while stepping is not the steps' cost
            step_cost_s += 0.05 * (busy_s / n - step_cost_s)
        lag = target - vehicle.t_s
        if lag > stats.max_lag_s:
            stats.max_lag_s = lag
        if n >= 2:
            stats.lagging_steps += n - 1
        timeout = max(0.0, (vehicle.t_s + dt - target) / speedup)
        stalls.expect(now + n * step_cost_s + timeout)
        readable = wait(transport.sock, timeout)
        # a stall is slipped before anything that arrived meanwhile is handled: a TIMESYNC
        # answered on the unslipped clock would tell the GCS the stall's length as an offset
        woke = clock()
        gap_s = stalls.check(woke)
        batch = transport.receive() if readable or gap_s > 0.0 else []
        arrivals = list(getattr(transport, "arrivals_s", ()))
        alone = gap_s > 0.0 and sender_ran_during(arrivals, woke - gap_s, woke)
        if alone:
            # stalled alone (the GCS's datagrams kept arriving): the others' clocks ran on, so
            # ours catches up instead of slipping, and what arrived meanwhile is handled at
            # the simulation time it arrived at (docs/architecture.md, "Time")
            stats.lone_stalls += 1
            stats.lone_stalled_wall_s += gap_s
            vehicle.statustext(MAV_SEVERITY_DEBUG, f"Process stall {gap_s:.2f}s, the GCS ran "
                                                   "on: clock caught up")
        elif gap_s > 0.0:
            slip(gap_s)
        stalls.expect(woke + handling_s)
        if alone or backlog:  # behind the backlog, in the order they arrived
            for (data, addr), a in zip(batch, arrivals + [None] * (len(batch) - len(arrivals))):
                at = vehicle.t_s if a is None else sim0 + (a - origin["wall_s"]) * speedup
                backlog.append((max(at, backlog[-1][0] if backlog else at), data, addr))
        else:
            for data, addr in batch:
                handle(data, addr)
        if on_tick is not None and now >= next_tick:
            next_tick = now + 1.0
            stats.wall_s, stats.sim_s = now - wall0, vehicle.t_s - sim0
            on_tick(stats)
        handled_s = clock() - woke
        if handled_s <= stalls.bound_s:  # a stall while handling is not the handling's cost
            handling_s += 0.05 * (handled_s - handling_s)
    stats.wall_s = clock() - wall0
    stats.sim_s = vehicle.t_s - sim0
    stats.datagrams_out = transport.sent
    return stats
