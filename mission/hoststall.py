"""Telling a host stall from ordinary lateness in a paced real-time loop (docs/architecture.md,
"Time").

A process paused by its host (a virtual machine paused, a laptop under swap or suspend,
SIGSTOP) comes back to find the wall clock far ahead of where its loop expected to wake up.
Fast-forwarding the simulation through that gap would fly seconds without a single message
from the outside world; the paced loops of the vehicle (:func:`vehicle_sim.udp.run_realtime`)
and of the GCS (:func:`gcs.runner.fly_realtime`) instead *slip* their simulation clock by the
gap: the simulation pauses with the host. Small lateness (scheduler jitter, a slow step) stays
the loops' ordinary catch-up.

:class:`StallDetector` never reads a clock: the loop tells it when it expected to be back
(:meth:`StallDetector.expect`) and what the clock says now (:meth:`StallDetector.check`).
"""

from __future__ import annotations

from dataclasses import dataclass

# Wall seconds beyond its expected wake-up that a runnable process on a loaded host is
# routinely kept waiting (scheduler latency is tens of ms): later than this is a stall
MIN_STALL_WALL_S = 0.05


def stall_bound_s(sim_bound_s: float, speedup: float) -> float:
    """Wall seconds of lateness that count as a host stall: ``sim_bound_s`` of simulation
    time at ``speedup``, never below :data:`MIN_STALL_WALL_S`."""
    return max(sim_bound_s / max(speedup, 1e-6), MIN_STALL_WALL_S)


@dataclass
class StallDetector:
    """Counts the host stalls of one paced loop; all times are wall seconds."""

    bound_s: float
    count: int = 0
    stalled_s: float = 0.0  # wall time lost to stalls, summed
    max_s: float = 0.0  # the longest stall
    _expected_s: float | None = None

    def expect(self, wake_s: float) -> None:
        """The loop should be back by wall time ``wake_s`` (its sleep's end plus its work)."""
        self._expected_s = wake_s

    def check(self, now_s: float) -> float:
        """Wall seconds of stall (how late the loop is back), or 0.0 if within the bound."""
        if self._expected_s is None:
            return 0.0
        late = now_s - self._expected_s
        self._expected_s = None
        if late <= self.bound_s:
            return 0.0
        self.count += 1
        self.stalled_s += late
        self.max_s = max(self.max_s, late)
        return late
