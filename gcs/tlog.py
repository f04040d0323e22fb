"""Telemetry log in pymavlink's .tlog format: each frame prefixed by its receive time as a
big-endian uint64 of microseconds since the Unix epoch (what MAVProxy writes and
mavlogdump.py / MAVExplorer read). Frames are written as they went over the link.
"""

from __future__ import annotations

import struct
from pathlib import Path

_TS = struct.Struct(">Q")


class TlogWriter:
    def __init__(self, path: str | Path):
        self.path = Path(path)
        self._f = None
        self.frames = 0

    def start(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._f = open(self.path, "wb")  # noqa: SIM115 - closed in close()

    def write(self, msg, t_unix_s: float) -> None:
        """Append one message (its original bytes when it was received, else re-packed)."""
        if self._f is None:
            return
        buf = msg.get_msgbuf()
        if not buf:
            return
        self._f.write(_TS.pack(int(t_unix_s * 1e6)) + bytes(buf))
        self.frames += 1

    def close(self) -> None:
        if self._f is not None:
            self._f.close()
            self._f = None
