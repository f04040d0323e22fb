"""One MAVLink link per aircraft: framing, link health and signing over a datagram transport.

A :class:`Link` sends pymavlink messages as the GCS (sysid 255, compid 190) and returns what
arrived. It is one class whatever carries its datagrams, so ``formation sim`` exercises the
code a UDP run uses, minus the socket:

- :class:`UdpSocket`: a UDP socket for a connection string (``udpout:HOST:PORT``, the default
  ``udpout:127.0.0.1:14560+SYSID``, sends to a vehicle and takes its replies; ``udpin:HOST:PORT``
  binds and answers whoever sent last, as pymavlink's ``udpin`` does);
- :class:`MemoryPipe`: datagrams handed over in memory (``feed``) for the lockstep runner.

Each datagram is parsed on its own by :class:`mission.framing.Framing` (no half frame carried
into the next datagram; bad frames counted in ``framing.counters``, never raised).

Health: heartbeat timeout, message counts, loss estimated from sequence-number gaps, and RTT
and clock offset from TIMESYNC round trips.

Signing (docs/security.md): given a :class:`~mission.signing.SigningKey`, a link signs all it
sends (link id ``link_id``; distinct per tool so that several sysid-255 clients never share a
signing stream) and drops what is unsigned or wrongly signed except RADIO / RADIO_STATUS;
``signing_counters`` counts the refusals by reason.
"""

from __future__ import annotations

import socket
from collections import deque
from dataclasses import dataclass
from typing import Callable

from mission.endpoints import UdpEndpoint
from mission.framing import Framing
from mission.signing import GCS_UNSIGNED_OK, SigningKey, SigningPolicy

GCS_SYSID = 255
GCS_COMPID = 190
MAX_QUEUE = 4096  # datagrams a MemoryPipe keeps between polls; older ones are dropped (counted)
MAX_TIMESYNC_OPEN = 8  # TIMESYNC requests awaiting their reply, per link
MAX_POLL = 256  # datagrams parsed per link per poll: a flood cannot stall the 50 Hz guidance loop
LINK_ID_GCS = 1  # signing link ids: formation gcs
LINK_ID_MISSION_CLI = 2  # formation mission
LINK_ID_UPLOADER = 3  # formation run's mission upload before the GCS starts
# a TIMESYNC offset this far (simulation s) from the others, measured over a round trip
# shorter than this, is a clock that slipped over a host stall (docs/architecture.md, "Time");
# the vehicles slip by half a second or more, and loopback round trips are ~1 ms
CLOCK_STEP_S = 0.05


@dataclass
class LinkHealth:
    """Counters and timings of one link; times are the GCS's simulation-time estimate (s)."""

    sent: int = 0
    received: int = 0
    lost: int = 0  # sequence gaps
    last_heartbeat_s: float | None = None
    last_message_s: float | None = None
    rtt_s: list = None  # recent TIMESYNC round trips (s)
    clock_offsets_s: list = None  # recent TIMESYNC estimates of (vehicle clock - ours), s

    def __post_init__(self):
        self.rtt_s = deque(maxlen=64)
        self.clock_offsets_s = deque(maxlen=32)
        self.timesync_sent: dict[int, float] = {}  # ts1 (ns) of our open requests -> sent at (s)
        self.clock_steps = 0  # times the offsets were restarted after a clock slip
        self._stalled = False

    def timesync_request(self, now_s: float) -> int:
        """Register a TIMESYNC request sent at ``now_s``; returns its ts1 (ns). The last
        ``MAX_TIMESYNC_OPEN`` stay open."""
        ts1 = max(1, int(now_s * 1e9))
        self.timesync_sent[ts1] = now_s
        while len(self.timesync_sent) > MAX_TIMESYNC_OPEN:
            del self.timesync_sent[next(iter(self.timesync_sent))]
        return ts1

    def timesync_reply(self, ts1: int, tc1: int, now_s: float) -> bool:
        """A reply to one of our open requests: record the round trip and the clock offset
        (vehicle minus ours, s). Replies to requests we did not send (another GCS's, or ours
        from before :meth:`restart_clock`) are ignored: False."""
        sent = self.timesync_sent.pop(ts1, None)
        if sent is None:
            return False
        rtt = now_s - sent
        if not 0.0 <= rtt < 30.0:
            return False
        self.rtt_s.append(rtt)
        offset = tc1 * 1e-9 - (sent + 0.5 * rtt)
        usual = sorted(self.rtt_s)[len(self.rtt_s) // 2]
        if self.clock_offsets_s and rtt > max(CLOCK_STEP_S, 2.0 * usual):
            # a round trip far longer than the link's usual one (the vehicle, or we, were
            # descheduled in between) dates the vehicle's clock only to half of it: a leader
            # that answered 150 ms late moved the median offset 75 ms, its track 15-30 m
            # (docs/architecture.md, "Time"); the round trip still counts, the offset does not
            return True
        if self.clock_offsets_s and rtt < CLOCK_STEP_S and (
                self._stalled or abs(offset - self.clock_offset_s) > CLOCK_STEP_S):
            # a clock slipped over a host stall (every process by its own measure of it, a
            # few ms apart; or one alone, a step far larger than this round trip's
            # uncertainty): the old offsets no longer hold
            self.clock_offsets_s.clear()
            self.clock_steps += 1
            self._stalled = False
        self.clock_offsets_s.append(offset)
        return True

    def host_stalled(self) -> None:
        """Our process was stalled: round trips open across the stall are not measurements,
        and the next reply over a short round trip starts the offsets afresh (each process
        slipped its clock by its own measure of the stall; at 200 m/s 5 ms is 1 m)."""
        self.timesync_sent.clear()
        self._stalled = True

    def restart_clock(self) -> None:
        """Our clock was (re)started: what was measured on the old one no longer holds."""
        self.timesync_sent.clear()
        self.rtt_s.clear()
        self.clock_offsets_s.clear()

    @property
    def clock_offset_s(self) -> float:
        """Median of the recent TIMESYNC offsets (vehicle clock minus ours, s); 0 before any."""
        if not self.clock_offsets_s:
            return 0.0
        vals = sorted(self.clock_offsets_s)
        return vals[len(vals) // 2]

    @property
    def loss_pct(self) -> float:
        total = self.received + self.lost
        return 100.0 * self.lost / total if total else 0.0

    def rtt_ms_median(self) -> float | None:
        if not self.rtt_s:
            return None
        vals = sorted(self.rtt_s)
        return 1000.0 * vals[len(vals) // 2]


class MemoryPipe:
    """Datagrams in memory: ``write`` carries ours to the vehicle, :meth:`feed` brings its own
    (at most ``MAX_QUEUE`` kept between polls; the oldest are dropped and counted)."""

    description = "in-memory"

    def __init__(self, write: Callable[[bytes], None]):
        self.write = write
        self._inbox: deque[bytes] = deque()
        self.dropped_overflow = 0

    def feed(self, frame: bytes) -> None:
        if len(self._inbox) >= MAX_QUEUE:
            self._inbox.popleft()
            self.dropped_overflow += 1
        self._inbox.append(frame)

    @property
    def queued(self) -> int:
        return len(self._inbox)

    def receive(self, limit: int) -> list[bytes]:
        return [self._inbox.popleft() for _ in range(min(limit, len(self._inbox)))]

    def start(self) -> None:
        pass

    def close(self) -> None:
        pass


class UdpSocket:
    """A non-blocking UDP socket for connection string ``conn`` (module doc). Send errors
    (the vehicle's port closed) are link loss, not a crash: counted in ``send_errors``."""

    def __init__(self, conn: str):
        self.endpoint = UdpEndpoint.parse(conn)
        self.description = conn
        self.sock: socket.socket | None = None
        self.peer: tuple[str, int] | None = None
        self.send_errors = 0

    def start(self) -> None:
        self.sock, self.peer = self.endpoint.open_socket()

    def close(self) -> None:
        if self.sock is not None:
            self.sock.close()
            self.sock = None

    def fileno(self) -> int:
        return self.sock.fileno()

    def write(self, frame: bytes) -> None:
        if self.peer is None:  # udpin before anyone has sent to us
            return
        try:
            self.sock.sendto(frame, self.peer)
        except OSError:
            self.send_errors += 1

    def receive(self, limit: int) -> list[bytes]:
        """Up to ``limit`` datagrams waiting; the rest stays in the (bounded) socket buffer."""
        out = []
        for _ in range(limit):
            try:
                data, addr = self.sock.recvfrom(65535)
            except BlockingIOError:
                break
            except OSError:  # e.g. ICMP port unreachable after a send: nothing to read
                continue
            if self.endpoint.mode == "in":
                self.peer = addr
            out.append(data)
        return out


class Link:
    """One aircraft's link over ``transport`` (a :class:`UdpSocket` or a :class:`MemoryPipe`)."""

    def __init__(self, sysid: int, transport: UdpSocket | MemoryPipe,
                 signing_key: SigningKey | None = None, link_id: int = LINK_ID_GCS):
        self.sysid = sysid
        self.transport = transport
        self.health = LinkHealth()
        self._last_seq: int | None = None
        self.signing = (SigningPolicy(signing_key, GCS_UNSIGNED_OK, link_id)
                        if signing_key is not None else None)
        self.framing = Framing(GCS_SYSID, GCS_COMPID, transport.write, signing=self.signing)

    @classmethod
    def udp(cls, sysid: int, conn: str, **kw) -> "Link":
        return cls(sysid, UdpSocket(conn), **kw)

    @classmethod
    def in_memory(cls, sysid: int, write: Callable[[bytes], None], **kw) -> "Link":
        return cls(sysid, MemoryPipe(write), **kw)

    @property
    def description(self) -> str:
        return self.transport.description

    @property
    def signing_counters(self) -> dict[str, int]:
        return {} if self.signing is None else {k: int(v) for k, v in self.signing.counters.items()}

    def start(self) -> None:
        self.transport.start()

    def close(self) -> None:
        self.transport.close()

    def fileno(self) -> int:
        return self.transport.fileno()

    def send(self, msg) -> None:
        self.framing.send(msg)
        self.health.sent += 1

    def send_frame(self, frame: bytes) -> None:
        """Pass a frame on as it is (another client's, forwarded: its own sysid and seq)."""
        self.transport.write(frame)

    def poll(self, now_s: float) -> list:
        msgs = []
        for data in self.transport.receive(MAX_POLL):
            msgs.extend(self.framing.parse(data, "vehicle"))
        return self._account(msgs, now_s)

    def _account(self, msgs: list, now_s: float) -> list:
        out = []
        for m in msgs:
            if m.get_srcSystem() != self.sysid:
                continue  # another system on a shared port (e.g. MAVProxy forwarding)
            seq = m.get_seq()
            if self._last_seq is not None:
                gap = (seq - self._last_seq - 1) % 256
                if gap < 128:  # larger jumps are reordering or a restart, not loss
                    self.health.lost += gap
            self._last_seq = seq
            self.health.received += 1
            self.health.last_message_s = now_s
            if m.get_type() == "HEARTBEAT":
                self.health.last_heartbeat_s = now_s
            out.append(m)
        return out
