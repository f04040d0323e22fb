"""Vectorised bank of PID channels summed into a few outputs (simple-pid style).

:class:`PIDBank` holds ``n`` rows (followers) x ``m`` channels. Channel ``j`` produces
``p + i + d`` (clipped to its own limits) and adds into output ``out_index[j]``; each output is
``bias + sum(channels)`` clipped to the output limits. It takes ``dt_s`` and never reads a clock.

- Integrator: forward Euler on the I-term itself, ``I += ki * e * dt`` *after* the output is
  formed (so the I-term is in output units: gain changes by a fuzzy scheduler never make the
  output jump, and a hand-over is exact on the next step).
- Anti-windup: conditional integration. An increment is refused when it would push further
  into a saturated channel, a saturated output, or past ``|I| <= i_limit``, and while the
  error moves faster than the integral's own time scale: ``|ec| * T_i > |e|`` with
  ``T_i = kp / ki`` of the gains in force. A steady error (``ec`` ~ 0) of any size is always
  integrated away; a transient -- an error opening in a manoeuvre, or closing under the
  proportional action -- does not charge the integrator, so it does not overshoot afterwards
  (docs/turns.md, "Integral action"). No zone in error units: a bound in metres would belong
  to one flight condition.
- Set-point steps: ``begin_approach(mask)`` marks channels whose set-point has just stepped
  (a formation change). At the onset of a step the error is large and not yet moving (the
  aircraft has not responded), so the rule above would read it as steady and charge the
  integrator with the step itself; the overshoot this leaves decays only at ``T_i``. A marked
  channel therefore does not integrate until its first approach ends: the error has closed
  faster than ``T_i`` (moving, and ``e * ec < 0``) and then stops doing so; at the latest after
  one integral time ``kp / ki`` of the base gains (a channel that cannot close still gets its
  integral action).
- Derivative: of the error rate ``ec``, either supplied by the caller (derivative on
  measurement, e.g. relative velocities: no set-point kick) or estimated by a first-order
  filtered difference (time constant ``d_filter_tau_s``); the raw difference is clipped to
  ``+-rate_limit`` first, so a set-point step gives a bounded kick.
- ``reset(mask)`` clears integrators and derivative state; ``handover(target, ...)`` sets the
  integrators so that the outputs equal ``target`` for the current errors (bumpless transfer).
- Hand-over offset decay (``handover_decay_s``, per channel): a channel with it set takes its
  hand-over residual into a separate *transfer* term that decays exponentially with that time
  constant (after each output is formed, so the first output is still exact), instead of into
  the integrator. A hand-over residual is not a trim estimate: put into an integrator that is
  frozen (or has ki = 0) it would cancel the proportional action for good
  and hold the aircraft off its slot by the take-over error (a follower taken over 30 m low
  stayed ~28 m low). Decaying, it fades the old command out smoothly.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from mission.clipping import clip_array
from mission.configio import rng


@dataclass(frozen=True, kw_only=True)
class PIDChannelConfig:
    """One channel. Units: output unit per error unit (kp), per error unit-second (ki), per
    error unit/s (kd); limits and ``i_limit`` in output units; ``rate_limit`` in error
    units/s."""

    kp: float = field(metadata=rng(0.0, None))
    ki: float = field(default=0.0, metadata=rng(0.0, None))
    kd: float = field(default=0.0, metadata=rng(0.0, None))
    out_min: float
    out_max: float
    i_limit: float | None = field(default=None, metadata=rng(0.0, None))
    d_filter_tau_s: float = field(default=0.2, metadata=rng(0.0, None))
    rate_limit: float = field(metadata=rng(0.0, None, lo_open=True))
    handover_decay_s: float | None = field(default=None, metadata=rng(0.0, None, lo_open=True))

    def __post_init__(self) -> None:
        if not self.out_min < self.out_max:
            raise ValueError("out_min must be < out_max")

    @property
    def i_bound(self) -> float:
        """|I-term| bound (output units): ``i_limit`` or the larger output limit."""
        if self.i_limit is not None:
            return self.i_limit
        return max(abs(self.out_min), abs(self.out_max))


def _mask(mask: np.ndarray | Sequence[bool] | None, n: int) -> np.ndarray:
    if mask is None:
        return np.ones(n, dtype=bool)
    m = np.asarray(mask, dtype=bool)
    if m.shape != (n,):
        raise ValueError(f"mask must have shape ({n},)")
    return m


class PIDBank:
    """``n`` x ``m`` vectorised PID channels summed into ``k`` outputs (see module doc)."""

    def __init__(self, n_rows: int, channels: Sequence[PIDChannelConfig],
                 out_index: Sequence[int], out_min: Sequence[float], out_max: Sequence[float],
                 handover_order: Sequence[Sequence[int]]):
        self.n = int(n_rows)
        self.m = len(channels)
        self.k = len(out_min)
        self.out_index = np.asarray(out_index, dtype=np.intp)
        if self.out_index.shape != (self.m,) or self.out_index.max() >= self.k:
            raise ValueError("out_index must map every channel to an output")
        self.kp0 = np.array([c.kp for c in channels])
        self.ki0 = np.array([c.ki for c in channels])
        self.kd0 = np.array([c.kd for c in channels])
        self.ch_min = np.array([c.out_min for c in channels])
        self.ch_max = np.array([c.out_max for c in channels])
        self.i_bound = np.array([c.i_bound for c in channels])
        self.tau_s = np.array([c.d_filter_tau_s for c in channels])
        self.rate_limit = np.array([c.rate_limit for c in channels])
        self.decay_s = np.array([np.inf if c.handover_decay_s is None else c.handover_decay_s
                                 for c in channels])
        self.has_decay = np.isfinite(self.decay_s)
        self._any_decay = bool(self.has_decay.any())
        self._neg_i_bound = -self.i_bound
        self._neg_rate_limit = -self.rate_limit
        self._dt_s = None  # the step the per-step constants below were computed for
        self._alpha = self._decay = None
        self.out_min = np.asarray(out_min, dtype=np.float64)
        self.out_max = np.asarray(out_max, dtype=np.float64)
        self.handover_order = tuple(tuple(int(j) for j in o) for o in handover_order)
        self._sum = np.zeros((self.m, self.k))
        self._sum[np.arange(self.m), self.out_index] = 1.0
        self.integ = np.zeros((self.n, self.m))
        self.xfer = np.zeros((self.n, self.m))        # decaying hand-over offsets
        self.e_prev = np.zeros((self.n, self.m))
        self.ec_filt = np.zeros((self.n, self.m))
        self.primed = np.zeros(self.n, dtype=bool)
        # set-point steps: waiting for the approach to end, it has closed, time since the step
        self.approach = np.zeros((self.n, self.m), dtype=bool)
        self.approach_closed = np.zeros((self.n, self.m), dtype=bool)
        self.approach_age_s = np.zeros((self.n, self.m))
        self.approach_max_s = np.divide(self.kp0, self.ki0, out=np.full(self.m, np.inf),
                                        where=self.ki0 > 0.0)   # one base integral time T_i

    # -- state -------------------------------------------------------------------------------
    def reset(self, mask: np.ndarray | Sequence[bool] | None = None) -> None:
        """Clear integrators and derivative state of the rows in ``mask`` (all by default)."""
        m = _mask(mask, self.n)
        self.integ[m] = 0.0
        self.xfer[m] = 0.0
        self.ec_filt[m] = 0.0
        self.e_prev[m] = 0.0
        self.primed[m] = False
        self.approach[m] = False

    def begin_approach(self, mask: np.ndarray) -> None:
        """Mark the channels in ``mask`` (n, m bool) as just given a set-point step: they do
        not integrate until their first approach ends (module doc, "Set-point steps")."""
        m = np.asarray(mask, dtype=bool)
        if m.shape != (self.n, self.m):
            raise ValueError(f"mask must have shape ({self.n}, {self.m})")
        self.approach |= m
        self.approach_closed[m] = False
        self.approach_age_s[m] = 0.0

    def _state(self) -> tuple[np.ndarray, ...]:
        return (self.integ, self.e_prev, self.ec_filt, self.primed, self.xfer, self.approach,
                self.approach_closed, self.approach_age_s)

    def snapshot(self) -> tuple[np.ndarray, ...]:
        return tuple(a.copy() for a in self._state())

    def restore_rows(self, snap: tuple[np.ndarray, ...], rows: np.ndarray) -> None:
        """Put rows ``rows`` (bool mask) back to the state in ``snap``."""
        for arr, old in zip(self._state(), snap):
            arr[rows] = old[rows]

    # -- derivative --------------------------------------------------------------------------
    def update_rate(self, e: np.ndarray, dt_s: float,
                    error_rates: np.ndarray | None = None) -> np.ndarray:
        """Advance the derivative estimate with errors ``e`` (n, m); returns ``ec`` (n, m).

        Finite entries of ``error_rates`` are used as they are (clipped to ``rate_limit``);
        the filtered difference is used elsewhere. The first sample after a reset gives 0.
        """
        if not dt_s > 0.0:
            raise ValueError("dt_s must be > 0")
        self._constants(dt_s)
        raw = clip_array((e - self.e_prev) / dt_s, self._neg_rate_limit, self.rate_limit)
        if self.primed.all():  # the usual case: no row restarts
            self.ec_filt = self.ec_filt + self._alpha * (raw - self.ec_filt)
        else:
            raw[~self.primed] = 0.0
            self.ec_filt = np.where(self.primed[:, None],
                                    self.ec_filt + self._alpha * (raw - self.ec_filt), 0.0)
            self.primed[:] = True
        self.e_prev = e.copy()
        ec = self.ec_filt
        if error_rates is not None:
            r = np.asarray(error_rates, dtype=np.float64)
            ec = np.where(np.isfinite(r), clip_array(r, self._neg_rate_limit, self.rate_limit), ec)
        return ec

    def _constants(self, dt_s: float) -> None:
        """The derivative filter's weight and the hand-over decay factor for steps of ``dt_s``
        (computed once per step size, not every call)."""
        if dt_s != self._dt_s:
            self._dt_s = dt_s
            self._alpha = dt_s / (self.tau_s + dt_s)
            self._decay = np.exp(-dt_s / self.decay_s)

    def prime(self, e: np.ndarray, rows: np.ndarray) -> None:
        """Restart the derivative estimate of ``rows`` at errors ``e`` with zero rate."""
        self.e_prev[rows] = e[rows]
        self.ec_filt[rows] = 0.0
        self.primed[rows] = True

    # -- output ------------------------------------------------------------------------------
    def channel_raw(self, e: np.ndarray, ec: np.ndarray, kp: np.ndarray,
                    kd: np.ndarray) -> np.ndarray:
        """Unclipped channel values ``kp e + I + X + kd ec`` (n, m), X the hand-over offsets."""
        return kp * e + self.integ + self.xfer + kd * ec

    def compute(self, e: np.ndarray, ec: np.ndarray, kp: np.ndarray, ki: np.ndarray,
                kd: np.ndarray, bias: np.ndarray, dt_s: float) -> np.ndarray:
        """Outputs (n, k) for errors ``e`` and rates ``ec``; then integrate (anti-windup)."""
        self._constants(dt_s)
        ch_raw = self.channel_raw(e, ec, kp, kd)
        ch = clip_array(ch_raw, self.ch_min, self.ch_max)
        out_raw = bias + ch @ self._sum
        out = clip_array(out_raw, self.out_min, self.out_max)
        d_i = ki * e * dt_s
        hi = (ch_raw >= self.ch_max) | (out_raw >= self.out_max)[:, self.out_index]
        lo = (ch_raw <= self.ch_min) | (out_raw <= self.out_min)[:, self.out_index]
        new = self.integ + d_i
        # moving faster than the integral's time scale: |ec| T_i > |e| with T_i = kp/ki,
        # i.e. ki |e| < kp |ec| (ki = 0 never integrates anyway)
        moving = kp * np.abs(ec) > ki * np.abs(e)
        blocked = ((d_i > 0) & (hi | (new > self.i_bound))) | (
            (d_i < 0) & (lo | (new < self._neg_i_bound))) | moving
        if self.approach.any():
            self._advance_approach(e, ec, moving, dt_s)
            blocked |= self.approach
        self.integ = np.where(blocked, self.integ, new)
        if self._any_decay:
            self.xfer = self.xfer * self._decay
        return out

    def _advance_approach(self, e: np.ndarray, ec: np.ndarray, moving: np.ndarray,
                          dt_s: float) -> None:
        """End the approaches that have closed and stopped, or outlived one integral time."""
        a = self.approach
        self.approach_closed |= a & moving & (e * ec < 0.0)
        self.approach_age_s = np.where(a, self.approach_age_s + dt_s, 0.0)
        done = (self.approach_closed & ~moving) | (self.approach_age_s > self.approach_max_s)
        self.approach = a & ~done

    def handover(self, target: np.ndarray, e: np.ndarray, ec: np.ndarray, kp: np.ndarray,
                 kd: np.ndarray, bias: np.ndarray, rows: np.ndarray) -> None:
        """Set the I-terms of ``rows`` so that the outputs for (e, ec) equal ``target``.

        The residual of each output goes into its channels in ``handover_order`` (each takes
        what its limits allow). Exact unless ``target`` is outside what the limits can reach.
        """
        target = np.clip(target, self.out_min, self.out_max)
        p_d = kp * e + kd * ec
        held = self.integ + self.xfer
        ch = np.clip(p_d + held, self.ch_min, self.ch_max)
        resid = target - (bias + ch @ self._sum)
        held = held.copy()
        for o, order in enumerate(self.handover_order):
            r = resid[:, o].copy()
            for j in order:
                new = np.clip(ch[:, j] + r, self.ch_min[j], self.ch_max[j])
                take = r != 0.0
                held[take, j] = new[take] - p_d[take, j]
                r = np.where(take, r - (new - ch[:, j]), r)
        # channels with a decay keep their integrator and take the change as a transfer term
        xfer = np.where(self.has_decay, held - self.integ, 0.0)
        integ = np.where(self.has_decay, self.integ, held)
        self.integ[rows] = integ[rows]
        self.xfer[rows] = xfer[rows]
