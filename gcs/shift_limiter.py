"""Slot shifts flown at rates an aircraft can fly: a second-order limiter per follower and axis.

The avoidance asks for a shift of each follower's slot (along track, right, up; m). Handed to
the controller as asked, a new side or a new threat steps the slot by hundreds of metres in
one guidance tick, and the follower's error steps with it. :class:`ShiftLimiter` moves each
commanded shift towards the asked one as a time-optimal double integrator would: at most
``speed_m_s`` (per axis) and ``accel_m_s2``, braking in time so that it arrives at rest
(``v_des = sign(d) min(v_max, v_stop)``, ``v_stop`` the speed that still stops within ``|d|``
braking at ``a_max`` in steps of ``dt``; then the speed changes towards ``v_des`` by at most
``a_max dt``). It takes ``dt_s`` and never reads a clock; state is (n, 3) arrays.

The limits come from the aircraft (:meth:`ShiftLimits.from_aircraft`): sideways, the lateral
acceleration of its bank limit, ``share g tan(mu_max)``, and the lateral speed of its
intercept angle, ``V sin(intercept_max)``; up, the climb angle's ``V sin(gamma_max)`` and
``share g (n_max - 1)``; along track, the speed bias the avoidance may ask and the smaller of
the envelope's acceleration and deceleration. ``share`` leaves the rest of each for the
follower's own position corrections.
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
    def from_aircraft(cls, speed_m_s: float, max_bank_rad: float, max_intercept_rad: float,
                      max_gamma_rad: float, max_load_factor: float, along_speed_m_s: float,
                      along_accel_m_s2: float, share: float) -> ShiftLimits:
        """The limits of an aircraft at ``speed_m_s`` (module doc); ``share`` in (0, 1]."""
        if not 0.0 < share <= 1.0:
            raise ValueError("share must be in (0, 1]")
        v = max(speed_m_s, 1.0)
        lat_a = share * G0_M_S2 * math.tan(max_bank_rad)
        up_a = share * G0_M_S2 * max(max_load_factor - 1.0, 1e-3)
        return cls((along_speed_m_s, v * math.sin(max_intercept_rad), v * math.sin(max_gamma_rad)),
                   (share * along_accel_m_s2, lat_a, up_a))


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
