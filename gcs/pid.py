"""Vectorised bank of PID channels summed into a few outputs (simple-pid style).

:class:`PIDBank` holds ``n`` rows (followers) x ``m`` channels. Channel ``j`` produces
``p + i + d`` (clipped to its own limits) and adds into output ``out_index[j]``; each output is
``bias + sum(channels)`` clipped to the output limits. It takes ``dt_s`` and never reads a clock.

- Integrator: forward Euler on the I-term itself, ``I += ki * e * dt`` *after* the output is
  formed (so the I-term is in output units: gain changes by a fuzzy scheduler never make the
  output jump, and a hand-over is exact on the next step).
- Anti-windup: conditional integration. An increment is refused when it would push further
  into a saturated channel, a saturated output, or past ``|I| <= i_limit``, and while the
  error moves faster than the integral's own time scale, ``|ec| * T_i > |e|`` with
  ``T_i = kp / ki`` of the gains in force, as read on either of two rates: the slow rate
  ``ec_slow`` (first-order low-pass over a tenth of the channel's base integral time
  ``kp0 / ki0``), or the rate of this tick less three standard deviations of its noise (the
  RMS, over the same time, of ``ec`` less its mean over the derivative filter's
  ``d_filter_tau_s``: a smooth transient adds little to it, noise most of its variance). A
  sustained transient is caught by the first, a fast one at once by the second, while the
  noise of a measured rate (GNSS, 0.1-0.3 m/s) is caught by neither -- read raw, it exceeded
  ``|e| / T_i`` (0.04 m/s for a 3 m error at ``T_i`` = 69 s) on 9 ticks in 10, froze the
  integrator, and left a steady offset in place. A steady error (``ec`` ~ 0) of any size is
  always integrated away; a transient -- an error opening in a manoeuvre, or closing under the
  proportional action -- does not charge the integrator, so it does not overshoot afterwards
  (docs/turns.md, "Integral action"). A moving error may still *unwind* it (an increment of
  the opposite sign to the I-term): a charge left by a disturbance is worked off while the
  error it causes closes, not only once that error has stopped moving. No zone in error units:
  a bound in metres would belong to one flight condition.
- Set-point steps: ``begin_approach(mask)`` marks channels whose set-point has just stepped
  (a formation change). At the onset of a step the error is large and not yet moving (the
  aircraft has not responded), so the rule above would read it as steady and charge the
  integrator with the step itself; the overshoot this leaves decays only at ``T_i``. A marked
  channel therefore does not integrate until its first approach ends: the error has closed
  faster than ``T_i`` (moving on the slow rate, and ``e * ec_slow < 0``) and then stops doing
  so -- no longer moving, or its slow rate down to ``APPROACH_END_FRACTION`` of its peak in
  this approach (the slow rate of a channel with a long ``T_i`` decays over minutes, long after
  the approach itself) -- at the latest after one integral time ``kp / ki`` of the base gains
  (a channel that cannot close still gets its integral action). ``begin_approach(mask,
  coupled)`` may also name channels of the same rows whose set-points did not step but which
  the manoeuvre disturbs (a follower dropping back in x swings a metre or more in y): they do
  not integrate while any marked channel of their row is still approaching, so the coupling
  is not taken for a trim.
- Holds: ``set_hold(mask)`` holds channels from the next step on, until set again: they do
  not integrate (the followers' position channels while the leader flies a planned turn:
  docs/turns.md, "Integral action").
- Derivative: of the error rate ``ec``, either supplied by the caller (derivative on
  measurement, e.g. relative velocities: no set-point kick) or estimated by a first-order
  filtered difference (time constant ``d_filter_tau_s``); the raw difference is clipped to
  ``+-rate_limit`` first, so a set-point step gives a bounded kick.
- ``reset(mask)`` clears integrators, derivative and slow-rate state; ``handover(target,
  ...)`` sets the integrators so that the outputs equal ``target`` for the current errors
  (bumpless transfer).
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

from mission.configio import rng
from mission.jit import kernel

#: the slow rate of the anti-windup test is averaged over this fraction of the channel's base
#: integral time (module doc): short against T_i, so a transient within T_i reads as moving
SLOW_RATE_FRACTION = 0.1
#: a tick's rate counts as moving only beyond this many standard deviations of its noise
NOISE_SIGMAS = 3.0
#: an approach has ended once its slow closing rate is down to this share of its peak (1/e)
APPROACH_END_FRACTION = float(np.exp(-1.0))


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
        self._dt_s = None  # the step the per-step constants below were computed for
        self._alpha = self._slow_alpha = self._decay = None
        self.out_min = np.asarray(out_min, dtype=np.float64)
        self.out_max = np.asarray(out_max, dtype=np.float64)
        self.handover_order = tuple(tuple(int(j) for j in o) for o in handover_order)
        self._sum = np.zeros((self.m, self.k))  # channel -> output summation (hand-over)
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
        self.coupled = np.zeros((self.n, self.m), dtype=bool)  # held while the row approaches
        self.hold = np.zeros((self.n, self.m), dtype=bool)     # held by the caller (set_hold)
        self.approach_peak = np.zeros((self.n, self.m))  # largest slow closing rate so far
        self.approach_max_s = np.divide(self.kp0, self.ki0, out=np.full(self.m, np.inf),
                                        where=self.ki0 > 0.0)   # one base integral time T_i
        # the anti-windup's rates (module doc): the slow one, averaged over SLOW_RATE_FRACTION
        # of T_i, and the noise of the tick's one
        self.ec_slow = np.zeros((self.n, self.m))
        self.ec_mid = np.zeros((self.n, self.m))        # ec over d_filter_tau_s
        self.ec_noise_var = np.zeros((self.n, self.m))  # mean square of ec - ec_mid
        self.slow_tau_s = SLOW_RATE_FRACTION * self.approach_max_s

    # -- state -------------------------------------------------------------------------------
    def reset(self, mask: np.ndarray | Sequence[bool] | None = None) -> None:
        """Clear integrators and derivative state of the rows in ``mask`` (all by default)."""
        m = _mask(mask, self.n)
        self.integ[m] = 0.0
        self.xfer[m] = 0.0
        self.ec_filt[m] = 0.0
        self.ec_slow[m] = 0.0
        self.ec_noise_var[m] = 0.0
        self.ec_mid[m] = 0.0
        self.e_prev[m] = 0.0
        self.primed[m] = False
        self.approach[m] = False
        self.coupled[m] = False

    def set_hold(self, mask: np.ndarray) -> None:
        """Hold the channels in ``mask`` (n, m bool) from the next step on, until set again:
        they do not integrate (module doc, "Holds")."""
        m = np.asarray(mask, dtype=bool)
        if m.shape != (self.n, self.m):
            raise ValueError(f"mask must have shape ({self.n}, {self.m})")
        self.hold[...] = m

    def begin_approach(self, mask: np.ndarray, coupled: np.ndarray | None = None,
                       restart: bool = True) -> None:
        """Mark the channels in ``mask`` (n, m bool) as just given a set-point step: they do
        not integrate until their first approach ends; the channels in ``coupled`` (n, m)
        do not integrate until every marked channel of their row has ended its approach
        (module doc, "Set-point steps"). ``restart=False`` leaves a channel already
        approaching as it is (a set-point that keeps moving does not hold it for ever)."""
        m = np.asarray(mask, dtype=bool)
        c = np.zeros_like(m) if coupled is None else np.asarray(coupled, dtype=bool)
        if m.shape != (self.n, self.m) or c.shape != (self.n, self.m):
            raise ValueError(f"mask and coupled must have shape ({self.n}, {self.m})")
        if not restart:
            m = m & ~self.approach
        self.approach |= m
        self.approach_closed[m] = False
        self.approach_age_s[m] = 0.0
        self.approach_peak[m] = 0.0
        self.coupled |= c & ~m

    def _state(self) -> tuple[np.ndarray, ...]:
        return (self.integ, self.e_prev, self.ec_filt, self.primed, self.xfer, self.approach,
                self.approach_closed, self.approach_age_s, self.ec_slow, self.ec_noise_var,
                self.coupled, self.ec_mid, self.approach_peak)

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
        rates = _NO_RATES if error_rates is None else _rows(
            np.asarray(error_rates, dtype=np.float64))
        ec = np.empty((self.n, self.m))
        rate_step(_rows(np.asarray(e, dtype=np.float64)), self.e_prev, self.ec_filt,
                  self.primed, self._alpha, self.rate_limit, dt_s, rates, ec)
        return ec

    def _constants(self, dt_s: float) -> None:
        """The derivative filter's weight and the hand-over decay factor for steps of ``dt_s``
        (computed once per step size, not every call)."""
        if dt_s != self._dt_s:
            self._dt_s = dt_s
            self._alpha = dt_s / (self.tau_s + dt_s)
            self._slow_alpha = dt_s / (self.slow_tau_s + dt_s)  # 0 where T_i is infinite
            self._decay = np.exp(-dt_s / self.decay_s)

    def prime(self, e: np.ndarray, rows: np.ndarray) -> None:
        """Restart the derivative estimate of ``rows`` at errors ``e`` with zero rate."""
        self.e_prev[rows] = e[rows]
        self.ec_filt[rows] = 0.0
        self.ec_slow[rows] = 0.0
        self.ec_noise_var[rows] = 0.0
        self.ec_mid[rows] = 0.0
        self.primed[rows] = True

    # -- output ------------------------------------------------------------------------------
    def channel_raw(self, e: np.ndarray, ec: np.ndarray, kp: np.ndarray,
                    kd: np.ndarray) -> np.ndarray:
        """Unclipped channel values ``kp e + I + X + kd ec`` (n, m), X the hand-over offsets."""
        return kp * e + self.integ + self.xfer + kd * ec

    def compute(self, e: np.ndarray, ec: np.ndarray, kp: np.ndarray, ki: np.ndarray,
                kd: np.ndarray, bias: np.ndarray, dt_s: float) -> np.ndarray:
        """Outputs (n, k) for errors ``e`` and rates ``ec``; then integrate (anti-windup).
        Gains are (n, m) or (m,) (one row for all), ``bias`` (n, k) or (k,)."""
        self._constants(dt_s)
        out = np.empty((self.n, self.k))
        pid_step(_rows(e), _rows(ec), _rows(kp), _rows(ki), _rows(kd), _rows(bias), dt_s,
                 self.ch_min, self.ch_max, self.out_index, self.out_min, self.out_max,
                 self.i_bound, self.approach_max_s, self._alpha, self._slow_alpha, self._decay,
                 self._any_decay, self.integ, self.xfer, self.approach, self.approach_closed,
                 self.approach_age_s, self.approach_peak, self.ec_slow, self.ec_mid,
                 self.ec_noise_var, self.coupled, self.hold, out)
        return out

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


def _rows(a: np.ndarray) -> np.ndarray:
    """``a`` as rows: a (m,) vector (one row for every follower) becomes (1, m)."""
    return a if a.ndim == 2 else a.reshape(1, -1)


_NO_RATES = np.empty((0, 0))  # ``error_rates`` not given


def _example_rate():
    n, m = 2, 3
    return (np.zeros((n, m)), np.zeros((n, m)), np.zeros((n, m)), np.zeros(n, dtype=np.bool_),
            np.full(m, 0.1), np.ones(m), 0.02, _NO_RATES, np.zeros((n, m)))


@kernel(_example_rate)
def rate_step(e, e_prev, ec_filt, primed, alpha, rate_limit, dt_s, rates, ec):
    """The derivative estimate, one step (module doc, "Derivative"), in place.

    ``e`` (n, m) errors; ``e_prev``, ``ec_filt`` (n, m) and ``primed`` (n,) the bank's state,
    updated; ``alpha`` (m,) the filter weight ``dt / (tau + dt)``; ``rate_limit`` (m,) error
    units/s; ``rates`` (n, m) or (1, m) supplied rates (NaN: not known) or (0, 0) for none;
    ``ec`` (n, m) receives the rates used. The first sample of an unprimed row gives 0."""
    n, m = e_prev.shape
    er = e.shape[0] > 1
    rr = rates.shape[0] > 1
    for i in range(n):
        p = primed[i]
        for j in range(m):
            lim = rate_limit[j]
            ei = e[i if er else 0, j]
            raw = (ei - e_prev[i, j]) / dt_s
            if raw < -lim:
                raw = -lim
            if raw > lim:
                raw = lim
            f = ec_filt[i, j] + alpha[j] * (raw - ec_filt[i, j]) if p else 0.0
            ec_filt[i, j] = f
            e_prev[i, j] = ei
            if rates.shape[0] > 0:
                r = rates[i if rr else 0, j]
                if np.isfinite(r):
                    f = -lim if r < -lim else (lim if r > lim else r)
            ec[i, j] = f
        primed[i] = True


def _example_pid():
    n, m, k = 2, 3, 2
    z = np.zeros((n, m))
    return (z, z, z, z, z, np.zeros((1, k)), 0.02, -np.ones(m), np.ones(m),
            np.array([0, 1, 1], dtype=np.intp), -np.ones(k), np.ones(k), np.ones(m),
            np.full(m, np.inf), np.ones(m), np.zeros(m), np.ones(m), False, np.zeros((n, m)),
            np.zeros((n, m)), np.zeros((n, m), dtype=np.bool_),
            np.zeros((n, m), dtype=np.bool_), np.zeros((n, m)), np.zeros((n, m)),
            np.zeros((n, m)), np.zeros((n, m)), np.zeros((n, m)),
            np.zeros((n, m), dtype=np.bool_), np.zeros((n, m), dtype=np.bool_),
            np.zeros((n, k)))


@kernel(_example_pid)
def pid_step(e, ec, kp, ki, kd, bias, dt_s, ch_min, ch_max, out_index, out_min, out_max,
             i_bound, approach_max_s, mid_alpha, slow_alpha, decay, any_decay, integ, xfer,
             approach, approach_closed, approach_age_s, approach_peak, ec_slow, ec_mid,
             ec_noise_var, coupled, hold, out):
    """One step of the bank (module doc): outputs into ``out`` (n, k), then the integration
    with its anti-windup, the set-point-step approaches and the hand-over decay, in place.

    ``e``, ``ec``, the gains ``kp``/``ki``/``kd`` (n, m) or (1, m) for every row, ``bias``
    (n, k) or (1, k); the channel limits (m,), ``out_index`` (m,) the output of each channel,
    the output limits (k,), ``i_bound`` (m,) |I| bounds, ``approach_max_s`` (m,) one base
    integral time (s), ``mid_alpha`` and ``slow_alpha`` (m,) the weights for one step of the
    filters over ``d_filter_tau_s`` and over a tenth of ``T_i``,
    ``decay`` (m,) the hand-over offsets' factor for one step; the state ``integ``, ``xfer``,
    ``approach``, ``approach_closed``, ``approach_age_s``, ``approach_peak``, ``ec_slow``,
    ``ec_mid``, ``ec_noise_var``, ``coupled`` (n, m); ``hold`` (n, m) the channels the
    caller holds."""
    n, m = integ.shape
    k = out.shape[1]
    ch_raw = np.empty(m)
    out_raw = np.empty(k)
    for i in range(n):
        ie = i if e.shape[0] > 1 else 0
        iec = i if ec.shape[0] > 1 else 0
        ip = i if kp.shape[0] > 1 else 0
        ii = i if ki.shape[0] > 1 else 0
        idd = i if kd.shape[0] > 1 else 0
        ib = i if bias.shape[0] > 1 else 0
        for o in range(k):
            out_raw[o] = 0.0
        for j in range(m):
            r = kp[ip, j] * e[ie, j] + integ[i, j] + xfer[i, j] + kd[idd, j] * ec[iec, j]
            ch_raw[j] = r
            c = r
            if c < ch_min[j]:
                c = ch_min[j]
            if c > ch_max[j]:
                c = ch_max[j]
            out_raw[out_index[j]] += c
        for o in range(k):
            v = bias[ib, o] + out_raw[o]
            out_raw[o] = v
            if v < out_min[o]:
                v = out_min[o]
            if v > out_max[o]:
                v = out_max[o]
            out[i, o] = v
        row_approaching = False
        for j in range(m):
            if approach[i, j]:
                row_approaching = True
        for j in range(m):
            ej, ecj = e[ie, j], ec[iec, j]
            a = slow_alpha[j]
            slow = ec_slow[i, j] + a * (ecj - ec_slow[i, j])
            mid = ec_mid[i, j] + mid_alpha[j] * (ecj - ec_mid[i, j])
            dev = ecj - mid
            var = ec_noise_var[i, j] + a * (dev * dev - ec_noise_var[i, j])
            ec_slow[i, j] = slow
            ec_mid[i, j] = mid
            ec_noise_var[i, j] = var
            # the tick's rate beyond its noise (module doc), and the slow rate
            fast = abs(ecj) - NOISE_SIGMAS * np.sqrt(var)
            d_i = ki[ii, j] * ej * dt_s
            o = out_index[j]
            hi = ch_raw[j] >= ch_max[j] or out_raw[o] >= out_max[o]
            lo = ch_raw[j] <= ch_min[j] or out_raw[o] <= out_min[o]
            new = integ[i, j] + d_i
            # moving faster than the integral's time scale, |ec| T_i > |e| with T_i = kp / ki,
            # on the slow rate or on the tick's rate beyond its noise
            moving_slow = kp[ip, j] * abs(slow) > ki[ii, j] * abs(ej)
            moving_fast = kp[ip, j] * fast > ki[ii, j] * abs(ej)
            moving = moving_slow or moving_fast
            # moving: no charge; an increment that unwinds the integrator is let through
            blocked = ((d_i > 0 and (hi or new > i_bound[j]))
                       or (d_i < 0 and (lo or new < -i_bound[j]))
                       or (moving and d_i * integ[i, j] >= 0.0))
            if approach[i, j]:  # a set-point step: hold until the first approach ends
                if moving_slow and ej * slow < 0.0:  # closed: on the rate that lasts
                    approach_closed[i, j] = True
                    if abs(slow) > approach_peak[i, j]:
                        approach_peak[i, j] = abs(slow)
                approach_age_s[i, j] += dt_s
                if ((approach_closed[i, j]
                     and (not moving or abs(slow) < APPROACH_END_FRACTION * approach_peak[i, j]))
                        or approach_age_s[i, j] > approach_max_s[j]):
                    approach[i, j] = False
                else:
                    blocked = True
            else:
                approach_age_s[i, j] = 0.0
            if hold[i, j]:  # held by the caller from this step on (a planned turn)
                blocked = True
            if coupled[i, j]:  # disturbed by the row's approach: hold until it has ended
                if row_approaching:
                    blocked = True
                else:
                    coupled[i, j] = False
            if not blocked:
                integ[i, j] = new
            if any_decay:
                xfer[i, j] *= decay[j]
