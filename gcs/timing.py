"""The ground station's two clocks of simulation time: the grid its avoidance runs on and the
time step each guidance step stands for (docs/architecture.md, "Time")."""

from __future__ import annotations

import math

# seconds a tick may fall before a grid instant of simulation time and still count as on it
# (rounding of the summed plant steps; far below one 1/120 s step)
GRID_SLACK_S = 1e-6
# a guidance step stands for at most this many periods (the GCS runner's stall bound,
# gcs.runner.STALL_TICKS: a longer gap is a host stall, handled there)
MAX_STEP_PERIODS = 25


class FixedGrid:
    """Instants origin + k * ``period_s`` (s), the origin being the first time asked.

    :meth:`due` is true at the first tick on or after each instant. The grid is fixed, not
    re-anchored on the tick that ran: over UDP the ticks come a few ms late, and an interval
    counted from each late tick drifts off lockstep's instants; in lockstep the ticks land on
    the grid, the same instants as an interval counted from each tick.
    """

    def __init__(self, period_s: float):
        self.period_s = period_s
        self._grid: tuple[float, int] | None = None  # (origin s, index of the next instant)

    def due(self, t_s: float) -> bool:
        """Whether an instant fell due at ``t_s`` (s); after a stall, one evaluation, no burst."""
        period = self.period_s
        if self._grid is None:
            self._grid = (t_s, 1)
            return True
        origin, k = self._grid
        if t_s < origin + k * period - GRID_SLACK_S:
            return False
        k = max(k + 1, int(math.floor((t_s - origin + GRID_SLACK_S) / period)) + 1)
        self._grid = (origin, k)
        return True


class StepTimer:
    """The time step (s) of each guidance step: the whole number of ``period_s`` periods since
    the previous one (at least 1, at most :data:`MAX_STEP_PERIODS`).

    In lockstep the ticks fall on plant steps 1/60 or 1/40 s apart, one period each; over UDP a
    GCS descheduled for 80 ms ticks once for 5 periods, and the controllers' derivatives,
    filters and integrators must see the 0.1 s that passed, not 0.02 s (docs/architecture.md,
    "Time").
    """

    def __init__(self, period_s: float):
        self.period_s = period_s
        self._last_s: float | None = None  # time of the previous guidance step (s)

    def step_s(self, t_s: float) -> float:
        """The step (s) of the guidance step at ``t_s`` (s)."""
        periods = 1
        if self._last_s is not None:
            periods = int(round((t_s - self._last_s) / self.period_s))
            periods = min(max(periods, 1), MAX_STEP_PERIODS)
        self._last_s = t_s
        return periods * self.period_s
