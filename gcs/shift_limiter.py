"""Slot shifts flown at rates an aircraft can fly: a second-order limiter per follower and axis.

The avoidance asks for a shift of each follower's slot (along track, right, up; m). Handed to
the controller as asked, a new side or a new threat steps the slot by hundreds of metres in
one guidance tick, and the follower's error steps with it. :class:`ShiftLimiter` moves each
commanded shift towards the asked one as a time-optimal double integrator would: at most
``speed_m_s`` (per axis) and ``accel_m_s2``, braking in time so that it arrives at rest
(``v_des = sign(d) min(v_max, v_stop)``, ``v_stop`` the speed that still stops within ``|d|``
braking at ``a_max`` in steps of ``dt``; then the speed changes towards ``v_des`` by at most
``a_max dt``). It takes ``dt_s`` and never reads a clock; state is (n, 3) arrays.

The limits are the aircraft's, as the avoidance's own reach has them
(:meth:`ShiftLimits.from_reach`, docs/avoidance.md, "Shifts flown at the aircraft's rates"):
sideways, the lateral acceleration of its bank limit ``V^2 / R`` and the lateral speed of
the intercept angle ``V sin(intercept_max)``, at most ``sqrt((V + b)^2 - V^2)``: a slot moving
sideways at ``v`` moves at ``sqrt(V^2 + v^2)``, which may exceed ``V`` by no more than the speed
bias ``b`` the avoidance may ask; up, the climb rate of its climb-angle limit and
the pull-up of the bank limit's load factor, ``g (n - 1)`` with ``n = sqrt(1 + (V^2 / (R g))^2)``;
along track, the speed bias the avoidance may ask and the envelope's along-track acceleration.
These are the manoeuvres the field's reach assumes, so a shift the field projects as flyable
before an encounter is one the limiter delivers in time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mission.angles import G0_M_S2


@dataclass(frozen=True)
class ShiftLimits:
    """Per-axis limits (along, right, up): ``speed_m_s`` (3,) m/s and ``accel_m_s2`` (3,)
    m/s^2, each > 0."""

    speed_m_s: tuple[float, float, float]
    accel_m_s2: tuple[float, float, float]

    def __post_init__(self) -> None:
        if len(self.speed_m_s) != 3 or len(self.accel_m_s2) != 3:
            raise ValueError("speed_m_s and accel_m_s2 need one value per axis (along, right, up)")
        for v in (*self.speed_m_s, *self.accel_m_s2):
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"shift limits must be finite and > 0, got {v}")

    @classmethod
    def from_reach(cls, reach, max_intercept_rad: float, max_speed_bias_m_s: float) -> ShiftLimits:
        """The limits of the aircraft whose capability ``reach`` (:class:`gcs.apf_field.Reach`:
        speed m/s, turn radius m, along-track acceleration m/s^2, climb rate m/s) gives, with
        the leader's largest intercept angle (rad) and the avoidance's largest speed bias (m/s)
        (module doc). Zero capabilities become a tiny positive limit: nothing is asked there."""
        tiny = 1e-3
        v = max(float(reach.speed_m_s), 1.0)
        lat_a = v * v / max(float(reach.turn_radius_m), 1.0)
        n_load = math.hypot(1.0, lat_a / G0_M_S2)
        b = max(max_speed_bias_m_s, tiny)
        lat_v = min(v * math.sin(max_intercept_rad), math.sqrt((v + b) ** 2 - v * v))
        return cls((b, lat_v,
                    max(float(reach.climb_m_s), tiny)),
                   (max(float(reach.accel_m_s2), tiny), lat_a,
                    max(G0_M_S2 * (n_load - 1.0), tiny)))


class ShiftLimiter:
    """``n`` followers' commanded slot shifts (n, 3), moved towards the asked ones within
    :class:`ShiftLimits` (module doc)."""

    def __init__(self, n: int):
        self.shift_m = np.zeros((n, 3))
        self.rate_m_s = np.zeros((n, 3))

    def reset(self, rows: np.ndarray | None = None) -> None:
        """Put the shifts of ``rows`` (bool (n,); default all) back on the slot, at rest."""
        r = slice(None) if rows is None else np.asarray(rows, dtype=bool)
        self.shift_m[r] = 0.0
        self.rate_m_s[r] = 0.0

    def update(self, asked_m: np.ndarray, limits: ShiftLimits, dt_s: float) -> np.ndarray:
        """The commanded shifts (n, 3) after ``dt_s`` (s) towards ``asked_m`` (n, 3; a non-finite
        entry asks for no shift). Returns a copy."""
        if not dt_s > 0.0:
            raise ValueError("dt_s must be > 0")
        asked = np.asarray(asked_m, dtype=np.float64)
        if asked.shape != self.shift_m.shape:
            raise ValueError(f"asked_m must have shape {self.shift_m.shape}, got {asked.shape}")
        asked = np.where(np.isfinite(asked), asked, 0.0)
        v_max = np.asarray(limits.speed_m_s)
        a_max = np.asarray(limits.accel_m_s2)
        d = asked - self.shift_m
        # the speed that still stops on the target braking at a_max in steps of dt_s:
        # v^2 / (2 a) + v dt / 2 = |d|
        h = 0.5 * dt_s
        v_stop = a_max * (np.sqrt(h * h + 2.0 * np.abs(d) / a_max) - h)
        v_des = np.sign(d) * np.minimum(v_max, v_stop)
        dv = np.clip(v_des - self.rate_m_s, -a_max * dt_s, a_max * dt_s)
        v_new = self.rate_m_s + dv
        step = 0.5 * (self.rate_m_s + v_new) * dt_s
        # never past the target: arriving within a step lands on it, at rest
        over = (np.sign(step) == np.sign(d)) & (np.abs(step) >= np.abs(d))
        self.shift_m = np.where(over, asked, self.shift_m + step)
        self.rate_m_s = np.where(over, 0.0, v_new)
        return self.shift_m.copy()
