"""UDP endpoints: the connection strings and the port convention every process shares.

A connection string is pymavlink's ``udpin:HOST:PORT`` (bind and serve whoever sends),
``udpout:HOST:PORT`` (send there) or ``udp:HOST:PORT`` (= udpin). Vehicle ``N`` listens on
``udpin:127.0.0.1:BASE_PORT + N`` and the ground station reaches it with ``udpout:`` to the
same port.
"""

from __future__ import annotations

import socket
from dataclasses import dataclass
from typing import Literal

BASE_PORT = 14560   # vehicle N listens on BASE_PORT + N
LOOPBACK = "127.0.0.1"
SCHEMES = ("udpin", "udpout", "udp")


class EndpointError(ValueError):
    """A connection string that is not one of the accepted ``SCHEME:HOST:PORT`` forms."""


@dataclass(frozen=True)
class UdpEndpoint:
    """``mode`` "in" (bind ``host:port``) or "out" (send to it)."""

    mode: Literal["in", "out"]
    host: str
    port: int

    @classmethod
    def parse(cls, conn: str, schemes: tuple[str, ...] = SCHEMES) -> "UdpEndpoint":
        """``udpin:0.0.0.0:14561`` -> UdpEndpoint("in", "0.0.0.0", 14561), for a scheme in
        ``schemes``; an empty host is the loopback. Raises :class:`EndpointError` saying what
        was expected and what was given."""
        scheme, _, rest = conn.partition(":")
        host, _, port = rest.rpartition(":")
        if scheme not in schemes or not rest or not port.isdigit() or not 0 < int(port) < 65536:
            expected = " or ".join(f"{s}:HOST:PORT" for s in schemes)
            raise EndpointError(f"expected {expected} (PORT 1..65535), got {conn!r}")
        return cls("out" if scheme == "udpout" else "in", host or LOOPBACK, int(port))

    @property
    def address(self) -> tuple[str, int]:
        return self.host, self.port

    def open_socket(self, rcvbuf_bytes: int = 1 << 20) -> tuple[socket.socket, tuple | None]:
        """A non-blocking UDP socket for this endpoint and the fixed peer it sends to: "in"
        binds ``host:port`` (peer None: whoever sends), "out" binds an ephemeral port and
        sends to ``host:port``."""
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf_bytes)
        peer = None
        if self.mode == "in":
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            sock.bind(self.address)
        else:
            sock.bind(("0.0.0.0", 0))
            peer = (socket.gethostbyname(self.host), self.port)
        sock.setblocking(False)
        return sock, peer


def vehicle_listen(sysid: int, base_port: int = BASE_PORT) -> str:
    """The connection string vehicle ``sysid`` serves on by default."""
    return f"udpin:{LOOPBACK}:{base_port + sysid}"


def vehicle_target(sysid: int, base_port: int = BASE_PORT) -> str:
    """The connection string a ground station reaches vehicle ``sysid`` with."""
    return f"udpout:{LOOPBACK}:{base_port + sysid}"
