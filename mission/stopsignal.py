"""Ctrl-C and SIGTERM as a flag that a process's main loop polls (no exception mid-step)."""

from __future__ import annotations

import signal


class StopSignal:
    """``stop = StopSignal.install()``; ``stop()`` is True once SIGINT or SIGTERM arrived;
    ``stop.clear()`` re-arms it (a supervisor that passed the signal on)."""

    def __init__(self) -> None:
        self.requested = False

    @classmethod
    def install(cls) -> "StopSignal":
        stop = cls()
        for sig in (signal.SIGTERM, signal.SIGINT):
            signal.signal(sig, stop._on_signal)
        return stop

    def _on_signal(self, signum, frame) -> None:
        self.requested = True

    def clear(self) -> None:
        self.requested = False

    def __call__(self) -> bool:
        return self.requested
