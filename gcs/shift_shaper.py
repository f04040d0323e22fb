"""Slot shifts flown as trajectories an aircraft can fly: a jerk-limited shaper per follower and
axis.

The avoidance asks for a shift of each follower's slot (along track, right, up; m). Handed to
the controller as asked, a new side or a new threat steps the slot by hundreds of metres in
one guidance tick. :class:`ShiftShaper` moves each commanded shift towards the asked one on
the time-optimal profile of bounded rate, acceleration and jerk (Ruckig's online trajectory
generation, re-planned every guidance step from the shaper's own state, arriving at rest), and
hands the controller the shift's rate and acceleration with it: the slot's velocity and its
sideways acceleration (as bank) are fed forward, so the follower flies the profile rather than
chasing it. A second-order profile (bounded acceleration, unbounded jerk) switches its
acceleration from full one way to full the other at once, which no aircraft can (it rolls
through wings level first): fed forward, the follower overshot its arrival
(docs/avoidance.md, "Shifts flown as trajectories").

The limits are the followers' (:meth:`ShiftLimits.of`), since they fly the shifts: their load
factor ``n`` is the smaller of the controller's bank limit's ``1 / cos(bank)`` and its alpha
limit over the formation's 1-g alpha (lift linear in alpha, zero at zero alpha); sideways, the
acceleration ``g sqrt(n^2 - 1)`` of the bank that load factor holds level, reached over the
roll-in ``tau = bank / roll rate`` at the formation's roll rate (jerk ``a / tau``), and the
lateral speed of the leader's largest intercept angle, at most ``sqrt((V + b)^2 - V^2)`` (a
slot moving sideways at ``v`` moves at ``sqrt(V^2 + v^2)``, which may exceed ``V`` by no more
than the speed bias ``b`` the avoidance may ask); up, the climb rate the field plans with and
the pull-up ``g (n - 1)``; along track, the speed bias and the envelope's along-track
acceleration; up and along reached over the same ``tau``. The sideways acceleration is also
bounded so that the slot's speed, ``sqrt(V^2 + v^2)``, changes at the lateral speed limit
``v_max`` by no more than the share ``s`` of that along-track acceleration ``a_x`` that a
formation turn's roll-in may use (``formation_turns.accel_share``, docs/turns.md):
``a <= s a_x sqrt(V^2 + v_max^2) / v_max``. A follower flies both with one thrust, and its x loop
keeps the rest to hold its slot; a sideways profile faster than that opens an along-track
error the x loop closes only after the shift has arrived (docs/avoidance.md, "Shifts flown as
trajectories"). It takes ``dt_s`` and never reads a
clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Synchronization, Trajectory

from mission.angles import G0_M_S2

from .leader_ride import Ride

N_AXES = 3  # along track, right, up


@dataclass(frozen=True)
class ShiftLimits:
    """Per-axis limits (along, right, up): ``speed_m_s`` m/s, ``accel_m_s2`` m/s^2 and
    ``jerk_m_s3`` m/s^3, three finite values > 0 each."""

    speed_m_s: tuple[float, float, float]
    accel_m_s2: tuple[float, float, float]
    jerk_m_s3: tuple[float, float, float]

    def __post_init__(self) -> None:
        for name in ("speed_m_s", "accel_m_s2", "jerk_m_s3"):
            vals = getattr(self, name)
            if len(vals) != N_AXES:
                raise ValueError(f"{name} needs one value per axis (along, right, up)")
            for v in vals:
                if not (math.isfinite(v) and v > 0.0):
                    raise ValueError(f"shift limit {name} must be finite and > 0, got {v}")

    @classmethod
    def of(cls, reach, max_intercept_rad: float, max_speed_bias_m_s: float, max_bank_rad: float,
           max_alpha_rad: float, alpha_1g_rad: float | None,
           roll_rate_rad_s: float, accel_share: float | None = None) -> ShiftLimits:
        """The limits of followers at the formation's capability ``reach``
        (:class:`gcs.apf_field.Reach`: speed m/s, along-track acceleration m/s^2, climb rate
        m/s), with the leader's largest intercept angle (rad), the avoidance's largest speed
        bias (m/s), the followers' command limits of bank and alpha (rad), the formation's 1-g
        alpha (rad; None or <= 0: unknown, the bank limit alone), its roll rate (rad/s) and
        the share (0..1] of the along-track acceleration the sideways motion's speed change may
        use (None: not bounded so; module doc). A zero capability becomes a tiny positive limit: nothing is asked there."""
        tiny = 1e-3
        v = max(float(reach.speed_m_s), 1.0)
        n_load = 1.0 / max(math.cos(min(abs(max_bank_rad), math.radians(89.0))), tiny)
        if alpha_1g_rad is not None and alpha_1g_rad > 0.0:
            n_load = min(n_load, max_alpha_rad / alpha_1g_rad)
        n_load = max(n_load, 1.0 + tiny)
        b = max(max_speed_bias_m_s, tiny)
        lat_v = min(v * math.sin(max_intercept_rad), math.sqrt((v + b) ** 2 - v * v))
        along_a = max(float(reach.accel_m_s2), tiny)
        # the slot's speed sqrt(V^2 + v^2) changes at v a / sqrt(V^2 + v^2): at the lateral
        # speed limit by no more than its share of the along-track acceleration limit
        lat_a = G0_M_S2 * math.sqrt(n_load * n_load - 1.0)
        if accel_share is not None:
            lat_a = min(lat_a, accel_share * along_a * math.hypot(v, lat_v) / max(lat_v, tiny))
        accel = (along_a, lat_a, G0_M_S2 * (n_load - 1.0))
        tau = max(math.atan(lat_a / G0_M_S2) / roll_rate_rad_s, 1e-3)
        return cls((b, lat_v, max(float(reach.climb_m_s), tiny)), accel,
                   tuple(a / tau for a in accel))


@dataclass(frozen=True)
class ShiftLimitSet:
    """The limits a shift moves away from its slot with (``outward``: the followers' envelope,
    what avoiding a threat may take) and back towards it with (``inward``: within the share of
    the along-track acceleration, so that the follower re-forms on its slot as it arrives;
    module doc)."""

    outward: ShiftLimits
    inward: ShiftLimits

    @classmethod
    def of(cls, reach, max_intercept_rad: float, max_speed_bias_m_s: float, max_bank_rad: float,
           max_alpha_rad: float, alpha_1g_rad: float | None, roll_rate_rad_s: float,
           accel_share: float) -> ShiftLimitSet:
        """Both from the same arguments as :meth:`ShiftLimits.of`, the inward ones with the
        along-track ``accel_share`` (0..1]."""
        args = (reach, max_intercept_rad, max_speed_bias_m_s, max_bank_rad, max_alpha_rad,
                alpha_1g_rad, roll_rate_rad_s)
        return cls(ShiftLimits.of(*args), ShiftLimits.of(*args, accel_share=accel_share))


class ShiftShaper:
    """``n`` followers' commanded slot shifts (n, 3) with their rates and accelerations, moved
    towards the asked ones within :class:`ShiftLimits` (module doc)."""

    def __init__(self, n: int):
        self.n = n
        self.shift_m = np.zeros((n, N_AXES))
        self.rate_m_s = np.zeros((n, N_AXES))
        self.accel_m_s2 = np.zeros((n, N_AXES))
        self.slot_rate_m_s = np.zeros((n, N_AXES))
        self.slot_accel_m_s2 = np.zeros((n, N_AXES))
        self._ride: np.ndarray | None = None
        self._inward = np.zeros((n, N_AXES), dtype=bool)  # axes coming back (ShiftLimitSet)
        self.failures = 0  # profiles Ruckig could not plan (the shift then taken as asked)
        if n:
            self._otg = Ruckig(n * N_AXES)
            self._inp = InputParameter(n * N_AXES)
            self._inp.synchronization = Synchronization.No
            self._traj = Trajectory(n * N_AXES)

    def reset(self, rows: np.ndarray | None = None) -> None:
        """Put the shifts of ``rows`` (bool (n,); default all) back on the slot, at rest."""
        r = slice(None) if rows is None else np.asarray(rows, dtype=bool)
        self.shift_m[r] = 0.0
        self.rate_m_s[r] = 0.0
        self.accel_m_s2[r] = 0.0
        self._inward[r] = False

    def update(self, asked_m: np.ndarray, limits: ShiftLimits | ShiftLimitSet, dt_s: float,
               ride: Ride | None = None) -> np.ndarray:
        """The commanded shifts (n, 3) after ``dt_s`` (s) towards ``asked_m`` (n, 3; a
        non-finite entry asks for no shift), in the frame of the slots, which ride on the
        leader; with a :class:`ShiftLimitSet`, each follower's axis moves within the inward
        limits from when its asked shift is nearer its slot than its commanded one (coming back,
        on either side), it is no longer moving away from its slot and its profile within the
        inward limits, planned then, does not pass the asked shift (too fast to stop on it so,
        it is braked within the outward ones), until the asked shift is again farther from the
        slot than the commanded one; every other axis within the outward ones (so an outward
        motion, or a side change farther out than the shift is now, has the envelope's
        authority, and a return that has come within the inward limits keeps them).
        ``ride`` (:class:`gcs.leader_ride.Ride`; None: none): the part of the leader's
        own planned shift it has flown, which moves the slots already; the shaper then moves
        each shift off the leader's route line (the asked one plus the ride) and sends it less
        the ride, and a ride that moves faster than the leader flies (``Ride.speed_m_s``) has moved
        with the line or the plan (the leader resumed its leg), not with the slots. The slots'
        own motion, fed forward, is in ``slot_rate_m_s`` (m/s) and ``slot_accel_m_s2``
        (m/s^2): the shaper's less the ride's. Returns a copy."""
        if not dt_s > 0.0:
            raise ValueError("dt_s must be > 0")
        asked = np.asarray(asked_m, dtype=np.float64)
        if asked.shape != self.shift_m.shape:
            raise ValueError(f"asked_m must have shape {self.shift_m.shape}, got {asked.shape}")
        if not self.n:
            return self.shift_m.copy()
        zero = np.zeros(N_AXES)
        off, rate, accel = ((zero, zero, zero) if ride is None
                            else (ride.offset_m, ride.rate_m_s, ride.accel_m_s2))
        if self._ride is not None and ride is not None:
            jump = off - self._ride
            moved = np.abs(jump) > max(ride.speed_m_s, 1.0) * dt_s
            self.shift_m[:, moved] += jump[moved]
        self._ride = np.array(off, dtype=float)
        asked = np.where(np.isfinite(asked), asked, 0.0)
        target = asked + off
        if isinstance(limits, ShiftLimitSet):
            now = self.shift_m - off
            back = (np.abs(asked) < np.abs(now)) & ((self.rate_m_s - rate) * now <= 0.0)
            away = np.abs(asked) > np.abs(now)
            entering = back & ~self._inward & ~away
            self._inward = (self._inward | back) & ~away
            ok = self._calculate(target, *self._limits(limits))
            passes = self._passes(target) & entering if ok else np.zeros_like(entering)
            if passes.any():  # too fast to stop on it within the inward limits: not yet
                self._inward &= ~passes
                ok = self._calculate(target, *self._limits(limits))
        else:
            ok = self._calculate(target, *(np.broadcast_to(np.array(getattr(limits, k)),
                                                           target.shape)
                                           for k in ("speed_m_s", "accel_m_s2", "jerk_m_s3")))
        self._advance(target, ok, dt_s)
        self.slot_rate_m_s = self.rate_m_s - rate
        self.slot_accel_m_s2 = self.accel_m_s2 - accel
        return self.shift_m - off

    def _limits(self, limits: ShiftLimitSet) -> list[np.ndarray]:
        """Per axis (n, 3 each) the speed, acceleration and jerk limits: the inward ones for an
        axis coming back, the outward ones for every other."""
        return [np.where(self._inward, np.array(getattr(limits.inward, k))[None, :],
                         np.array(getattr(limits.outward, k))[None, :])
                for k in ("speed_m_s", "accel_m_s2", "jerk_m_s3")]

    def _calculate(self, target: np.ndarray, speed_m_s: np.ndarray, accel_m_s2: np.ndarray,
                   jerk_m_s3: np.ndarray) -> bool:
        """Plan the time-optimal profile from the state to ``target`` (n, 3) at rest within
        the per-axis limits (n, 3 each); False if Ruckig could not."""
        per_dof = (speed_m_s, accel_m_s2, jerk_m_s3)
        inp = self._inp
        inp.current_position = self.shift_m.ravel().tolist()
        inp.current_velocity = self.rate_m_s.ravel().tolist()
        inp.current_acceleration = self.accel_m_s2.ravel().tolist()
        inp.target_position = target.ravel().tolist()
        inp.target_velocity = [0.0] * (self.n * N_AXES)
        inp.target_acceleration = [0.0] * (self.n * N_AXES)
        inp.max_velocity = per_dof[0].ravel().tolist()
        inp.max_acceleration = per_dof[1].ravel().tolist()
        inp.max_jerk = per_dof[2].ravel().tolist()
        return self._otg.calculate(inp, self._traj) in (Result.Working, Result.Finished)

    def _passes(self, target: np.ndarray) -> np.ndarray:
        """Per axis (bool (n, 3)): whether the planned profile goes past ``target`` (n, 3),
        beyond where it starts from (by more than a millimetre)."""
        ext = self._traj.position_extrema
        lo = np.array([b.min for b in ext]).reshape(self.n, N_AXES)
        hi = np.array([b.max for b in ext]).reshape(self.n, N_AXES)
        tol = 1e-3
        down = self.shift_m > target
        return np.where(down, lo < target - tol, hi > target + tol)

    def _advance(self, target: np.ndarray, ok: bool, dt_s: float) -> None:
        """Move the state ``dt_s`` (s) along the planned profile; where Ruckig could not plan
        one, onto ``target`` (n, 3) at rest."""
        if not ok:
            self.failures += 1
            self.shift_m = target.copy()
            self.rate_m_s = np.zeros_like(target)
            self.accel_m_s2 = np.zeros_like(target)
            return
        pos, vel, acc = self._traj.at_time(min(dt_s, self._traj.duration))
        self.shift_m = np.asarray(pos, dtype=float).reshape(self.n, N_AXES)
        self.rate_m_s = np.asarray(vel, dtype=float).reshape(self.n, N_AXES)
        self.accel_m_s2 = np.asarray(acc, dtype=float).reshape(self.n, N_AXES)
