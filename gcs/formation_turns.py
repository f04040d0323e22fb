"""How hard the leader may turn so that every follower can stay on its slot (docs/turns.md).

A formation turning at rate omega about a point R from the leader moves each slot (dx, dy) of
the leader's track frame as a rigid body: the slot's speed is ``omega * rho`` with
``rho = hypot(dx, dy - s R)`` its distance from the turn centre (``s`` = +1 right, -1 left),
i.e. ``V rho / R`` (``V (R + dy) / R`` for a slot abeam on the outside). Two limits follow:

- **bank**: every slot's speed must stay inside the aircraft's speed envelope at the
  formation's altitude, less ``speed_margin`` on either side: ``k_min V <= V rho / R <= k_max V``.
  For each slot and direction that is a quadratic in R; the largest root over all slots and
  both directions is the smallest radius, and ``tan(mu_max) = V^2 / (g R_min)``.
- **turn-rate acceleration** (the leader's roll rate): a change of omega changes a slot's
  velocity by ``d(omega) * |r|`` (``|r| = hypot(dx, dy)``), which the follower has to fly by
  accelerating or decelerating. ``d(omega)/dt <= accel_share * a / |r|_max``, with ``a`` the
  smaller of the aircraft's measured acceleration at full power and deceleration at idle at
  the formation's speed and altitude. (With ``omega = g tan(mu) / V`` the leader's roll rate
  is ``d(omega)/dt V cos^2(mu) / g``; alone, it is ``max_roll_rate_deg_s`` at wings level.)

The envelope (``config/aircraft/f15_envelope.yaml``) is measured by ``formation envelope``
(tools/dev/envelope.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from mission.angles import G0_M_S2
from mission.configio import ConfigError, config_path, load_yaml, rng
from mission.flightmech import bank_for_radius_rad



@dataclass(frozen=True)
class TurnLimits:
    """What the formation allows the leader: bank (rad) and turn-rate acceleration (rad/s^2)."""

    max_bank_rad: float
    max_turn_accel_rad_s2: float


@dataclass(frozen=True, kw_only=True)
class EnvelopePoint:
    speed_m_s: float = field(metadata=rng(0.0, 2000.0, lo_open=True))
    trim_throttle: float | None = field(default=None, metadata=rng(0.0, 1.0))
    accel_max_m_s2: float | None = None
    accel_min_m_s2: float | None = None


@dataclass(frozen=True, kw_only=True)
class EnvelopeAltitude:
    alt_m: float = field(metadata=rng(-500.0, 30000.0))
    points: tuple[EnvelopePoint, ...]


@dataclass(frozen=True, kw_only=True)
class EnvelopeTable:
    aircraft: str
    alpha_max_deg: float = field(metadata=rng(0.0, 45.0, lo_open=True))
    altitudes: tuple[EnvelopeAltitude, ...]


class Envelope:
    """The measured envelope, interpolated linearly in altitude and speed."""

    def __init__(self, table: EnvelopeTable):
        alts = [a.alt_m for a in table.altitudes]
        if len(alts) < 1 or alts != sorted(alts):
            raise ValueError("altitudes must be listed in increasing order")
        self.alt_m = np.array(alts)
        self.speeds = np.array([p.speed_m_s for p in table.altitudes[0].points])
        grid = []
        for a in table.altitudes:
            if [p.speed_m_s for p in a.points] != self.speeds.tolist():
                raise ValueError("every altitude must list the same speeds")
            grid.append([(np.nan if p.trim_throttle is None else p.accel_max_m_s2,
                          np.nan if p.trim_throttle is None else p.accel_min_m_s2)
                         for p in a.points])
        self.accel = np.array(grid, dtype=float)  # (n_alt, n_speed, 2); NaN outside
        inside = np.isfinite(self.accel[..., 0])
        self.v_min_m_s = np.array([self.speeds[row].min() if row.any() else np.inf
                                   for row in inside])
        self.v_max_m_s = np.array([self.speeds[row].max() if row.any() else -np.inf
                                   for row in inside])

    def speed_range(self, alt_m: float) -> tuple[float, float]:
        """(lowest, highest) level 1-g speed (m/s) inside the envelope at ``alt_m``."""
        return (float(np.interp(alt_m, self.alt_m, self.v_min_m_s)),
                float(np.interp(alt_m, self.alt_m, self.v_max_m_s)))

    def accelerations(self, alt_m: float, speed_m_s: float) -> tuple[float, float]:
        """(full-power acceleration > 0, idle deceleration < 0) m/s^2 at (alt_m, speed_m_s),
        from the nearest measured speeds inside the envelope."""
        i = int(np.clip(np.searchsorted(self.alt_m, alt_m), 1, max(len(self.alt_m) - 1, 1)))
        out = []
        for j in (0, 1):
            vals = []
            for k in {i - 1, i} if len(self.alt_m) > 1 else {0}:
                row = self.accel[k, :, j]
                ok = np.isfinite(row)
                vals.append(np.interp(speed_m_s, self.speeds[ok], row[ok]) if ok.any() else np.nan)
            if len(vals) == 2:
                a0, a1 = self.alt_m[i - 1], self.alt_m[i]
                w = float(np.clip((alt_m - a0) / (a1 - a0), 0.0, 1.0))
                out.append((1 - w) * vals[0] + w * vals[1])
            else:
                out.append(vals[0])
        return float(out[0]), float(out[1])


def load_envelope(path: str | Path | None = None) -> Envelope:
    p = Path(path or config_path("aircraft") / "f15_envelope.yaml")
    try:
        return Envelope(load_yaml(EnvelopeTable, p))
    except ValueError as exc:
        raise ConfigError(str(p), "altitudes", str(exc)) from None


@dataclass(frozen=True)
class FormationTurnConfig:
    """Margins of the formation-turn limits (config/gcs.yaml ``formation_turns``)."""

    speed_margin: float = field(metadata=rng(0.0, 0.9))     # share of the envelope kept clear
    accel_share: float = field(metadata=rng(0.01, 1.0))     # share of a follower's accel used
    max_roll_rate_deg_s: float = field(metadata=rng(1.0, 360.0))  # the leader alone


def min_turn_radius_m(slots: list[tuple[float, float]], k_min: float, k_max: float) -> float:
    """Smallest radius (m) at which every slot (dx, dy) m, turning either way, moves at
    between ``k_min`` and ``k_max`` times the leader's speed (module doc); 0 if none binds."""
    r_min = 0.0
    a_out = k_max * k_max - 1.0
    a_in = 1.0 - k_min * k_min
    for dx, dy in slots:
        c = dx * dx + dy * dy
        for s in (1.0, -1.0):
            # outside: (k_max^2 - 1) R^2 + 2 s dy R - c >= 0
            if a_out > 0.0:
                b = 2.0 * s * dy
                r_min = max(r_min, (-b + math.sqrt(b * b + 4.0 * a_out * c)) / (2.0 * a_out))
            else:
                return math.inf
            # inside: (1 - k_min^2) R^2 - 2 s dy R + c >= 0
            if a_in > 0.0:
                disc = dy * dy - a_in * c
                if disc >= 0.0:
                    r_min = max(r_min, (s * dy + math.sqrt(disc)) / a_in)
            else:
                return math.inf
    return r_min


def turn_limits(cfg: FormationTurnConfig, envelope: Envelope, aircraft_max_bank_rad: float,
                slots: list[tuple[float, float]], speed_m_s: float, alt_m: float) -> TurnLimits:
    """The leader's bank and turn-rate acceleration limits for a formation with ``slots``
    (dx, dy) m flying at ``speed_m_s`` and ``alt_m`` (module doc)."""
    v = max(speed_m_s, 1.0)
    alone = math.radians(cfg.max_roll_rate_deg_s) * G0_M_S2 / v
    if not slots:
        return TurnLimits(aircraft_max_bank_rad, alone)
    v_lo, v_hi = envelope.speed_range(alt_m)
    n_turn = 1.0 / math.cos(aircraft_max_bank_rad)  # the inner slot flies banked too
    k_min = v_lo * math.sqrt(n_turn) * (1.0 + cfg.speed_margin) / v
    k_max = v_hi * (1.0 - cfg.speed_margin) / v
    if not k_min < 1.0 < k_max:  # the formation's own speed is at the envelope's edge
        return TurnLimits(0.0, alone)
    r_min = min_turn_radius_m(slots, k_min, k_max)
    bank = aircraft_max_bank_rad if r_min <= 0.0 else min(
        aircraft_max_bank_rad, bank_for_radius_rad(v, r_min))
    acc, dec = envelope.accelerations(alt_m, v)
    a = cfg.accel_share * min(acc, -dec)
    r_far = max(math.hypot(dx, dy) for dx, dy in slots)
    if not (a > 0.0 and r_far > 0.0):
        return TurnLimits(bank, alone)
    return TurnLimits(bank, min(a / r_far, alone))


class FormationTurnLimits:
    """:func:`turn_limits` of the formation in force, re-derived when the formation, the
    leader's altitude (per 100 m) or its speed (per m/s) changes.

    ``formations``: formation id -> follower sysid -> slot (with ``dx_m``, ``dy_m``);
    ``follower_ids``: the followers the station flies, whose slots count.
    """

    def __init__(self, cfg: FormationTurnConfig, envelope: Envelope,
                 aircraft_max_bank_rad: float, formations: dict, follower_ids: tuple[int, ...]):
        self.cfg = cfg
        self.envelope = envelope
        self.aircraft_max_bank_rad = aircraft_max_bank_rad
        self.formations = formations
        self.follower_ids = follower_ids
        self._limits: tuple[tuple, TurnLimits] | None = None  # (key, limits) in force

    def at(self, fid: int, speed_m_s: float, alt_m: float) -> TurnLimits:
        """The limits of formation ``fid`` at the leader's ``speed_m_s`` and ``alt_m``."""
        key = (fid, round(alt_m / 100.0), round(speed_m_s))
        if self._limits is None or self._limits[0] != key:
            slots = self.formations[fid]
            self._limits = key, turn_limits(
                self.cfg, self.envelope, self.aircraft_max_bank_rad,
                [(slots[s].dx_m, slots[s].dy_m) for s in self.follower_ids], speed_m_s, alt_m)
        return self._limits[1]
