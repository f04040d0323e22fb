"""One MAVLink link per aircraft: transport, framing, and link health.

A link sends pymavlink messages as the GCS (sysid 255, compid 190) and returns what arrived.
Two transports share the same framing and health code:

- :class:`UdpLink`: a pymavlink connection string (``udpout:127.0.0.1:14561`` by default, any
  ``udpin:``/``udpout:``/``tcp:`` that pymavlink takes) for real vehicles over UDP;
- :class:`BytesLink`: an in-memory pipe of encoded MAVLink 2 bytes for ``formation sim``, so the
  lockstep runner exercises exactly the same parser.

Health: heartbeat timeout, message counts, loss estimated from sequence-number gaps, and RTT
from TIMESYNC round trips (issue "Link loss and latency" builds on these).

Signing (docs/security.md): given a :class:`~mission.signing.SigningKey`, a link signs all it
sends (link id ``link_id``; distinct per tool so that several sysid-255 clients never share a
signing stream) and drops what is unsigned or wrongly signed except RADIO / RADIO_STATUS;
``signing_counters`` counts the refusals by reason.
"""

from __future__ import annotations

import os
from collections import deque
from dataclasses import dataclass
from typing import Callable

os.environ.setdefault("MAVLINK20", "1")
from mission.framing import Framing, mavlink2  # noqa: E402
from mission.signing import GCS_UNSIGNED_OK, SigningKey, SigningMAVLink, SigningPolicy  # noqa: E402

GCS_SYSID = 255
GCS_COMPID = 190
MAX_QUEUE = 4096  # incoming messages kept between polls; older ones are dropped (counted)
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
            # (docs/realtime.md); the round trip still counts, the offset does not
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


class _LinkBase:
    def __init__(self, sysid: int, signing_key: SigningKey | None = None,
                 link_id: int = LINK_ID_GCS):
        self.sysid = sysid
        self.health = LinkHealth()
        self._last_seq: int | None = None
        self.dropped_overflow = 0
        self.signing = (SigningPolicy(signing_key, GCS_UNSIGNED_OK, link_id)
                        if signing_key is not None else None)

    @property
    def signing_counters(self) -> dict[str, int]:
        return {} if self.signing is None else {k: int(v) for k, v in self.signing.counters.items()}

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


class BytesLink(_LinkBase):
    """In-memory link: ``write`` carries our frames to the vehicle; ``feed`` brings its frames."""

    def __init__(self, sysid: int, write: Callable[[bytes], None],
                 signing_key: SigningKey | None = None, link_id: int = LINK_ID_GCS):
        super().__init__(sysid, signing_key, link_id)
        self.framing = Framing(GCS_SYSID, GCS_COMPID, write, signing=self.signing)
        self._inbox: deque = deque()

    def feed(self, frame: bytes) -> None:
        if len(self._inbox) >= MAX_QUEUE:
            self._inbox.popleft()
            self.dropped_overflow += 1
        self._inbox.append(frame)

    def send(self, msg) -> None:
        self.framing.send(msg)
        self.health.sent += 1

    def poll(self, now_s: float) -> list:
        msgs = []
        for _ in range(min(MAX_POLL, len(self._inbox))):  # the rest waits (bounded inbox)
            msgs.extend(self.framing.parse(self._inbox.popleft(), "vehicle"))
        return self._account(msgs, now_s)


class UdpLink(_LinkBase):
    """A pymavlink connection to one vehicle."""

    def __init__(self, sysid: int, conn: str, signing_key: SigningKey | None = None,
                 link_id: int = LINK_ID_GCS):
        super().__init__(sysid, signing_key, link_id)
        self.conn_str = conn
        self.conn = None
        self._sent = 0

    def start(self) -> None:
        from pymavlink import mavutil

        self.conn = mavutil.mavlink_connection(self.conn_str, source_system=GCS_SYSID,
                                               source_component=GCS_COMPID,
                                               dialect="ardupilotmega")
        self.conn.mav.robust_parsing = True
        if self.signing is not None:
            attach_signing(self.conn, self.signing)

    def close(self) -> None:
        if self.conn is not None:
            self.conn.close()
            self.conn = None

    def fileno(self) -> int:
        return self.conn.port.fileno()

    def send(self, msg) -> None:
        if self.signing is not None:
            self._sent += 1
            if self._sent % 256 == 1:
                self.signing.refresh()
        try:
            self.conn.mav.send(msg)
            self.health.sent += 1
        except OSError:  # vehicle port closed: UDP send errors are link loss, not a crash
            pass

    def poll(self, now_s: float) -> list:
        msgs = []
        for _ in range(MAX_POLL):  # the rest stays in the (bounded) kernel socket buffer
            try:
                m = self.conn.recv_msg()
            except (OSError, mavlink2.MAVError):
                continue
            if m is None:
                break
            if m.get_type() not in ("BAD_DATA", "UNKNOWN"):
                msgs.append(m)
        return self._account(msgs, now_s)


def attach_signing(conn, policy: SigningPolicy) -> None:
    """Sign and check a pymavlink connection's traffic with ``policy``.

    The connection's MAVLink object becomes a :class:`~mission.signing.SigningMAVLink` (the same
    class plus the signature-before-timestamp check order; it adds no state), sharing the
    policy's pymavlink signing state.
    """
    conn.mav.__class__ = SigningMAVLink
    policy.attach(conn.mav)
