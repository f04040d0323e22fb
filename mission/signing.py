"""MAVLink 2 message signing: keys, policy, and pymavlink's signing state shared per endpoint.

The cryptography is pymavlink's (``MAVLink.signing``: ``secret_key``, ``link_id``,
``sign_outgoing``, ``timestamp``, ``stream_timestamps``, ``allow_unsigned_callback``; frames are
signed in ``MAVLink_message.sign_packet`` and checked in ``MAVLink.check_signature``). This
module adds what an endpoint needs around it:

- keys: a 32-byte secret from a key file (32 raw bytes, or 64 hex characters with optional
  whitespace) or from a passphrase hashed with SHA-256 exactly as MAVProxy's ``signing setup``
  does (``sha256(passphrase.encode("ascii"))``); :class:`SigningKey` never shows its bytes in
  ``repr``/``str``, so it cannot leak into logs, tracebacks or argparse messages;
- :class:`SigningMAVLink`: pymavlink's parser with one fix in the order of the checks. The
  MAVLink spec updates a stream's timestamp only for a packet whose signature is valid;
  pymavlink 2.4 stores the timestamp *before* comparing signatures, so a forged packet with a
  far-future timestamp would lock the real sender out (every later packet looks like a
  replay). Here the signature is compared first and pymavlink's own timestamp logic (per
  ``(link_id, sysid, compid)`` stream; a new stream at most one minute behind our clock) runs
  only for authentic packets. Rejections are recorded per reason;
- the policy: which message ids a signing endpoint accepts unsigned (HEARTBEAT, ADSB_VEHICLE,
  RADIO_STATUS on a vehicle, as PX4 does; RADIO/RADIO_STATUS on the GCS, as MAVProxy does).

Timestamps are 10 us units since 2015-01-01 00:00 UTC (the MAVLink spec); the sender's
timestamp is kept at least the wall clock (``refresh``) so that a long-idle link is not
rejected as one minute stale.
"""

from __future__ import annotations

import hashlib
import hmac
import os
import re
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

KEY_LEN = 32
EPOCH_2015_S = 1420070400
REPLAY_WINDOW_TICKS = 6000 * 1000  # pymavlink's one minute, in 10 us units
MAX_STREAMS = 256  # authenticated (link_id, sysid, compid) streams remembered, oldest dropped
ENV_KEY = "FORMATION_SIGNING_KEY"  # 64 hex chars; how launchers hand the key to children

VEHICLE_UNSIGNED_OK = frozenset({mavlink2.MAVLINK_MSG_ID_HEARTBEAT,
                                 mavlink2.MAVLINK_MSG_ID_ADSB_VEHICLE,
                                 mavlink2.MAVLINK_MSG_ID_RADIO_STATUS})
GCS_UNSIGNED_OK = frozenset({mavlink2.MAVLINK_MSG_ID_RADIO, mavlink2.MAVLINK_MSG_ID_RADIO_STATUS})

# rejection reasons (counter names, ``rx_`` prefixed by the framing)
UNSIGNED = "unsigned"
BAD_SIGNATURE = "bad_signature"
REPLAY = "replay"  # timestamp not newer than the stream's last, or a new stream > 1 min old


class SigningKeyError(ValueError):
    """A key file or passphrase that cannot be used (the message never contains the key)."""


@dataclass(frozen=True)
class SigningKey:
    """A 32-byte MAVLink 2 signing secret; its bytes are never part of its repr."""

    secret: bytes = field(repr=False)
    source: str = "key"  # "file PATH", "passphrase", "environment", "SETUP_SIGNING"

    def __post_init__(self):
        if len(self.secret) != KEY_LEN:
            raise SigningKeyError(f"signing key from {self.source}: expected {KEY_LEN} bytes, "
                            f"got {len(self.secret)}")

    def __repr__(self) -> str:
        return f"SigningKey(<{KEY_LEN} bytes from {self.source}>)"

    __str__ = __repr__

    def hex(self) -> str:
        return self.secret.hex()

    @property
    def is_zero(self) -> bool:
        return not any(self.secret)


def key_from_passphrase(passphrase: str) -> SigningKey:
    """SHA-256 of the passphrase, as MAVProxy's ``signing setup PASSPHRASE`` computes it."""
    try:
        raw = passphrase.encode("ascii")
    except UnicodeEncodeError:
        raise SigningKeyError("signing passphrase: MAVProxy hashes ASCII passphrases only; "
                        "use ASCII characters") from None
    if not raw:
        raise SigningKeyError("signing passphrase is empty")
    return SigningKey(hashlib.sha256(raw).digest(), "passphrase")


_HEX64 = re.compile(rb"^[0-9a-fA-F]{64}$")


def key_from_bytes(data: bytes, source: str) -> SigningKey:
    """32 raw bytes, or 64 hex characters (surrounding whitespace ignored)."""
    if len(data) == KEY_LEN:
        return SigningKey(bytes(data), source)
    stripped = data.strip()
    if _HEX64.match(stripped):
        return SigningKey(bytes.fromhex(stripped.decode("ascii")), source)
    raise SigningKeyError(f"signing key from {source}: expected {KEY_LEN} raw bytes or 64 hex "
                    f"characters, got {len(data)} bytes")


def key_from_file(path: str | Path) -> SigningKey:
    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise SigningKeyError(f"signing key file {p}: {exc.strerror}") from None
    return key_from_bytes(data, f"file {p}")


def key_from_env(environ=os.environ) -> SigningKey | None:
    raw = environ.get(ENV_KEY)
    if not raw:
        return None
    return key_from_bytes(raw.encode("ascii", "replace"), f"environment {ENV_KEY}")


def key_from_args(key_file: str | None, passphrase: str | None,
                  environ=os.environ) -> SigningKey | None:
    """The key named on a command line (file or passphrase), else the environment's, else None."""
    if key_file and passphrase:
        raise SigningKeyError("give --signing-key or --signing-passphrase, not both")
    if key_file:
        return key_from_file(key_file)
    if passphrase is not None:
        return key_from_passphrase(passphrase)
    return key_from_env(environ)


def child_env(key: SigningKey | None, environ=os.environ) -> dict:
    """An environment for a child process that carries ``key`` (not its command line)."""
    env = dict(environ)
    if key is None:
        env.pop(ENV_KEY, None)
    else:
        env[ENV_KEY] = key.hex()
    return env


def add_signing_args(parser, who: str = "this endpoint") -> None:
    """``--signing-key FILE`` / ``--signing-passphrase TEXT`` (validated after parsing, so an
    argparse error can never echo a key)."""
    g = parser.add_argument_group("MAVLink 2 signing (docs/security.md)")
    g.add_argument("--signing-key", metavar="FILE",
                   help=f"sign {who}'s traffic and require signed traffic, with the 32-byte key "
                        "in FILE (32 raw bytes or 64 hex characters); default: the "
                        f"{ENV_KEY} environment variable (64 hex characters) if set")
    g.add_argument("--signing-passphrase", metavar="TEXT",
                   help="as --signing-key, with the key SHA-256(TEXT) as MAVProxy's "
                        "`signing setup TEXT` makes it (visible in ps: prefer a key file)")


def wall_timestamp(now_s: float) -> int:
    """MAVLink signing timestamp (10 us since 2015-01-01) for a Unix time."""
    return int((max(now_s, EPOCH_2015_S) - EPOCH_2015_S) * 100_000)


def signature_matches(secret: bytes, msgbuf) -> bool:
    h = hashlib.sha256()
    h.update(secret)
    h.update(msgbuf[:-6])
    return hmac.compare_digest(h.digest()[:6], bytes(msgbuf[-6:]))


class SigningMAVLink(mavlink2.MAVLink):
    """pymavlink's MAVLink with the signature compared before the stream timestamp is stored.

    ``self.signing`` may be shared by several instances (one parser per datagram peer, and
    the packer): then stream timestamps and our own timestamp are common to all of them.
    """

    on_reject: Callable[[str], None] | None = None
    last_reject: str | None = None

    def check_signature(self, msgbuf, srcSystem, srcComponent) -> bool:
        if not signature_matches(self.signing.secret_key, msgbuf):
            self.last_reject = BAD_SIGNATURE
            return False
        streams = self.signing.stream_timestamps
        key = (msgbuf[-13], srcSystem, srcComponent)
        ok = super().check_signature(msgbuf, srcSystem, srcComponent)
        if not ok:
            self.last_reject = REPLAY
            return False
        streams[key] = streams.pop(key)  # most recent last
        while len(streams) > MAX_STREAMS:
            del streams[next(iter(streams))]
        self.last_reject = None
        return True


class SigningPolicy:
    """Who may send unsigned, and the counting of what was refused.

    ``allow_unsigned_callback`` is pymavlink's hook: called for a frame that is unsigned or
    fails :meth:`SigningMAVLink.check_signature`; True lets it through.
    """

    def __init__(self, key: SigningKey, unsigned_ok: frozenset[int], link_id: int = 0,
                 clock: Callable[[], float] | None = None):
        import time

        self.key = key
        self.unsigned_ok = unsigned_ok
        self.link_id = link_id & 0xFF
        self.clock = clock or time.time
        self.counters: Counter[str] = Counter()  # the framing replaces it with its own
        self.state = mavlink2.MAVLinkSigning()
        self.install_key(key, None)

    def install_key(self, key: SigningKey, initial_timestamp: int | None) -> None:
        st = self.state
        self.key = key
        st.secret_key = key.secret
        st.link_id = self.link_id
        st.sign_outgoing = True
        st.allow_unsigned_callback = self._allow_unsigned
        st.timestamp = max(st.timestamp, wall_timestamp(self.clock()), initial_timestamp or 0)
        st.stream_timestamps.clear()

    def refresh(self) -> None:
        """Keep our timestamp at least the wall clock (MAVProxy does it every 10 s)."""
        now = wall_timestamp(self.clock())
        if now > self.state.timestamp:
            self.state.timestamp = now

    def attach(self, mav: mavlink2.MAVLink) -> None:
        mav.signing = self.state

    def _allow_unsigned(self, mav, msg_id: int) -> bool:
        reason = getattr(mav, "last_reject", None) or UNSIGNED
        if isinstance(mav, SigningMAVLink):
            mav.last_reject = None
        if msg_id in self.unsigned_ok:
            self.counters["rx_unsigned_allowed"] += 1
            return True
        self.counters[f"rx_{reason}"] += 1
        self.counters["rx_rejected_signing"] += 1
        return False


def attach_signing(conn, policy: SigningPolicy) -> None:
    """Sign and check a pymavlink ``mavutil`` connection's traffic with ``policy`` (for client
    tools that take any connection string pymavlink opens, e.g. ``formation mission``).

    The connection's MAVLink object becomes a :class:`SigningMAVLink` (the same class plus the
    signature-before-timestamp check order; it adds no state), sharing the policy's pymavlink
    signing state.
    """
    conn.mav.__class__ = SigningMAVLink
    policy.attach(conn.mav)
