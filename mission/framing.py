"""MAVLink 2 framing for a datagram endpoint: one parser per peer, one packer for all.

Each UDP datagram is parsed on its own (whole unsigned MAVLink 2 frames by
:mod:`mission.fastdecode`, everything else by pymavlink's parser): a truncated or corrupt
datagram cannot leave half a frame in the parser to swallow the next one (the parser's buffer
is dropped after every datagram). Bad frames are counted, never raised. Unsigned frames are
packed by :mod:`mission.fastencode`. Both fast codecs are used only when the import-time
self-check finds them giving pymavlink's bytes (:mod:`mission.fastcheck`; environment
``FORMATION_FAST_CODECS=0`` turns them off): otherwise pymavlink packs and parses everything.

Signing (:mod:`mission.signing`): with a :class:`~mission.signing.SigningPolicy` the packer
signs every frame and every parser checks signatures against ONE pymavlink signing state shared
by the packer and all per-peer parsers (stream timestamps per (link id, sysid, compid), our
own timestamp). Frames refused by the policy are counted as ``rx_unsigned``,
``rx_bad_signature`` or ``rx_replay`` (and ``rx_rejected_signing``), not as bad data.

Counters: rx_ok, rx_bad_crc, rx_bad_data, rx_unknown_id, rx_malformed, rx_truncated (a
datagram that ended inside a frame) and the signing ones above.
"""

from __future__ import annotations

import os
from collections import Counter, OrderedDict
from typing import TYPE_CHECKING, Callable, Hashable

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

from .fastcheck import fast_codecs_enabled  # noqa: E402
from .fastdecode import decode_datagram  # noqa: E402
from .fastencode import encode, encode_args  # noqa: E402
from .signing import SigningMAVLink  # noqa: E402

if TYPE_CHECKING:
    from .signing import SigningPolicy

Peer = Hashable
# the fast codecs only where they give pymavlink's bytes (checked here, mission/fastcheck.py)
FAST_CODECS = fast_codecs_enabled()


class _Writer:
    """File-like sink the pymavlink packer writes finished frames to."""

    def __init__(self, write: Callable[[bytes], None]):
        self.write = write


class Framing:
    """Packs outgoing messages (shared sequence number) and parses incoming datagrams."""

    def __init__(self, sysid: int, compid: int, write: Callable[[bytes], None], max_peers: int = 16,
                 signing: "SigningPolicy | None" = None):
        self.sysid = sysid
        self.compid = compid
        self.mav = mavlink2.MAVLink(_Writer(write), sysid, compid)
        self.mav.robust_parsing = True
        self._parsers: OrderedDict[Peer, mavlink2.MAVLink] = OrderedDict()
        self.max_peers = max_peers
        self.counters: Counter[str] = Counter()
        self.signing: "SigningPolicy | None" = None
        self._sent = 0
        self.set_signing(signing)

    def set_signing(self, policy: "SigningPolicy | None") -> None:
        """Start (policy) or stop (None) signing on the packer and every parser."""
        self.signing = policy
        if policy is not None:
            policy.counters = self.counters
            state = policy.state
        else:
            state = mavlink2.MAVLinkSigning()
        self.mav.signing = state
        for p in self._parsers.values():
            p.signing = state

    @property
    def signing_required(self) -> bool:
        return self.signing is not None

    def send(self, msg) -> None:
        self.mav.file.write(self.pack(msg))

    def send_args(self, cls, *args) -> None:
        """Send ``cls(*args)``; on an unsigned link without building the message object
        (the same bytes: :func:`mission.fastencode.encode_args`)."""
        if self.signing is not None or not FAST_CODECS:
            self.send(cls(*args))
            return
        mav = self.mav
        frame = encode_args(cls, args, mav.seq, mav.srcSystem, mav.srcComponent)
        mav.seq = (mav.seq + 1) % 256
        mav.file.write(frame)

    def pack(self, msg) -> bytes:
        """Frame ``msg`` with the next sequence number (signed when signing is on)."""
        mav = self.mav
        if self.signing is None and FAST_CODECS:
            buf = encode(msg, mav.seq, mav.srcSystem, mav.srcComponent)  # pymavlink's bytes
        elif self.signing is None:
            buf = bytes(msg.pack(mav))
        else:
            self._sent += 1
            if self._sent % 256 == 1:
                self.signing.refresh()
            buf = bytes(msg.pack(mav))
        mav.seq = (mav.seq + 1) % 256
        return buf

    def _parser(self, peer: Peer) -> mavlink2.MAVLink:
        p = self._parsers.get(peer)
        if p is None:
            p = SigningMAVLink(None, self.sysid, self.compid)
            p.robust_parsing = True
            p.signing = self.mav.signing  # one signing state per endpoint, shared by all peers
            self._parsers[peer] = p
            if len(self._parsers) > self.max_peers:
                self._parsers.popitem(last=False)
        else:
            self._parsers.move_to_end(peer)
        return p

    def parse(self, data: bytes, peer: Peer) -> list:
        """All valid messages in one datagram; everything else is counted and dropped."""
        if self.signing is None and FAST_CODECS:
            # whole unsigned frames: decoded directly (mission.fastdecode), ~3x faster
            msgs = decode_datagram(data)
            if msgs is not None:
                self.counters["rx_ok"] += len(msgs)
                return msgs
        p = self._parser(peer)
        out = []
        try:
            msgs = p.parse_buffer(data) or []
        except (mavlink2.MAVError, ValueError, TypeError, IndexError, KeyError) as exc:
            self.counters["rx_malformed"] += 1
            self.counters[f"rx_malformed:{type(exc).__name__}"] += 1
            msgs = []
        for m in msgs:
            kind = m.get_type()
            if kind == "BAD_DATA":
                reason = getattr(m, "reason", "")
                if reason == "Invalid signature":
                    continue  # counted by the signing policy, per reason
                self.counters["rx_bad_crc" if "CRC" in reason.upper() else "rx_bad_data"] += 1
            elif kind == "UNKNOWN" or kind.startswith("UNKNOWN"):
                self.counters["rx_unknown_id"] += 1
            else:
                self.counters["rx_ok"] += 1
                out.append(m)
        # drop any partial frame left by a truncated datagram
        if p.buf_len() > 0:
            self.counters["rx_truncated"] += 1
        p.buf = bytearray()
        p.buf_index = 0
        p.expected_length = mavlink2.HEADER_LEN_V1 + 2
        p.have_prefix_error = False
        return out
