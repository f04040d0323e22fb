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

The envelope (``config/aircraft/<model>_envelope.yaml``, one per aircraft type) is measured by
``formation envelope --model M`` (tools/dev/envelope.py); a formation of several types flies the
most limited member's (:meth:`Envelope.most_limited`: a speed is inside where every member trims,
the acceleration is the smallest, the deceleration the weakest).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from mission.angles import G0_M_S2
from mission.configio import ConfigError, config_path, load_yaml, rng
from mission.flightmech import bank_for_radius_rad
from mission.scenario import DEFAULT_MODEL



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
    trim_alpha_deg: float | None = field(default=None, metadata=rng(-10.0, 45.0))
    drag_rise: float | None = field(default=None, metadata=rng(0.0, 5.0))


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

    @classmethod
    def most_limited(cls, tables: list[EnvelopeTable]) -> "Envelope":
        """The envelope of a formation of these aircraft (module doc): on their common grid, a
        point inside only where every member trims; the smallest full-power acceleration, the
        weakest idle deceleration; the trims are the first table's."""
        if len(tables) == 1:
            return cls(tables[0])
        first = tables[0]
        alts = []
        for k, a in enumerate(first.altitudes):
            pts = []
            for j, p in enumerate(a.points):
                members = [t.altitudes[k].points[j] if k < len(t.altitudes)
                           and j < len(t.altitudes[k].points) else None for t in tables]
                if any(m is None or m.speed_m_s != p.speed_m_s or t.altitudes[k].alt_m != a.alt_m
                       for m, t in zip(members, tables)):
                    raise ValueError("the envelopes of a formation must share one grid")
                inside = all(m.trim_throttle is not None for m in members)
                pts.append(dataclasses.replace(
                    p, trim_throttle=p.trim_throttle if inside else None,
                    accel_max_m_s2=min(m.accel_max_m_s2 for m in members) if inside else None,
                    accel_min_m_s2=max(m.accel_min_m_s2 for m in members) if inside else None))
            alts.append(EnvelopeAltitude(alt_m=a.alt_m, points=tuple(pts)))
        return cls(EnvelopeTable(aircraft="+".join(t.aircraft for t in tables),
                                 alpha_max_deg=min(t.alpha_max_deg for t in tables),
                                 altitudes=tuple(alts)))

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
        # the level 1-g trims: alpha (rad) and MAVLink thrust (0..1); NaN outside or unmeasured
        self.trim = np.array([[(np.nan if p.trim_alpha_deg is None or p.trim_throttle is None
                                else math.radians(p.trim_alpha_deg),
                                np.nan if p.trim_throttle is None else p.trim_throttle)
                               for p in a.points] for a in table.altitudes], dtype=float)
        # the drag's rise with load factor, (D(n) / D(1) - 1) / (n^2 - 1); NaN where unmeasured
        self.drag = np.array([[np.nan if p.drag_rise is None or p.trim_throttle is None
                               else p.drag_rise for p in a.points] for a in table.altitudes],
                             dtype=float)
        inside = np.isfinite(self.accel[..., 0])
        self.v_min_m_s = np.array([self.speeds[row].min() if row.any() else np.inf
                                   for row in inside])
        self.v_max_m_s = np.array([self.speeds[row].max() if row.any() else -np.inf
                                   for row in inside])

    def speed_range(self, alt_m: float) -> tuple[float, float]:
        """(lowest, highest) level 1-g speed (m/s) inside the envelope at ``alt_m``."""
        return (float(np.interp(alt_m, self.alt_m, self.v_min_m_s)),
                float(np.interp(alt_m, self.alt_m, self.v_max_m_s)))

    def trims(self, alt_m: float, speed_m_s: float) -> tuple[float, float]:
        """(1-g alpha rad, thrust 0..1) of a level trim at (alt_m, speed_m_s), bilinear over
        the grid; NaN where a neighbouring point is outside or unmeasured."""
        return (self._bilinear(self.trim[..., 0], alt_m, speed_m_s),
                self._bilinear(self.trim[..., 1], alt_m, speed_m_s))

    def drag_rise(self, alt_m: float, speed_m_s: float) -> float:
        """The drag's rise with load factor at (alt_m, speed_m_s): a level turn or pull at load
        factor ``n`` has the drag ``D(1) (1 + drag_rise (n^2 - 1))`` (measured by
        tools/dev/envelope.py; docs/turns.md, "Envelope"), bilinear over the grid; NaN where a
        neighbouring point is outside or unmeasured."""
        return self._bilinear(self.drag, alt_m, speed_m_s)

    def _bilinear(self, grid: np.ndarray, alt_m: float, speed_m_s: float) -> float:
        """``grid`` (n_alt, n_speed) at (alt_m, speed_m_s): linear in speed, then in altitude
        (clipped to the measured altitudes); NaN beside a NaN point."""
        i = int(np.clip(np.searchsorted(self.alt_m, alt_m), 1, max(len(self.alt_m) - 1, 1)))
        rows = [grid[k] for k in ((i - 1, i) if len(self.alt_m) > 1 else (0, 0))]
        vals = [float(np.interp(speed_m_s, self.speeds, r, left=np.nan, right=np.nan))
                for r in rows]
        if len(self.alt_m) == 1:
            return vals[0]
        a0, a1 = self.alt_m[i - 1], self.alt_m[i]
        w = float(np.clip((alt_m - a0) / (a1 - a0), 0.0, 1.0))
        return (1 - w) * vals[0] + w * vals[1]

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


def envelope_path(model: str = DEFAULT_MODEL) -> Path:
    """config/aircraft/<model>_envelope.yaml."""
    return config_path("aircraft") / f"{model}_envelope.yaml"


def load_envelope_table(model: str = DEFAULT_MODEL, path: str | Path | None = None) -> EnvelopeTable:
    """The measured envelope table of aircraft ``model`` (ConfigError: none measured, or one
    of another aircraft)."""
    p = Path(path or envelope_path(model))
    if not p.exists():
        raise ConfigError(str(p), "", f"the envelope of {model}: run `formation envelope "
                                      f"--model {model}`")
    table = load_yaml(EnvelopeTable, p)
    if path is None and table.aircraft != model:
        raise ConfigError(str(p), "aircraft", f"{model} (the file is {table.aircraft}'s)")
    return table


def load_envelope(path: str | Path | None = None, models: tuple[str, ...] = (DEFAULT_MODEL,)
                  ) -> Envelope:
    """The envelope of ``path``, else the most limited of the ``models``' measured ones."""
    try:
        if path is not None:
            return Envelope(load_envelope_table(path=path))
        return Envelope.most_limited([load_envelope_table(m) for m in dict.fromkeys(models)])
    except ConfigError:
        raise
    except ValueError as exc:
        where = str(path or envelope_path(models[0]))
        raise ConfigError(where, "altitudes", str(exc)) from None


@dataclass(frozen=True)
class FormationTurnConfig:
    """Margins of the formation-turn limits (config/gcs.yaml ``formation_turns``)."""

    speed_margin: float = field(metadata=rng(0.0, 0.9))     # share of the envelope kept clear
    accel_share: float = field(metadata=rng(0.01, 1.0))     # share of a follower's accel used
    max_roll_rate_deg_s: float = field(metadata=rng(1.0, 360.0))  # the leader alone


@dataclass(frozen=True)
class RadiusBinding:
    """The smallest turn radius of a formation and what sets it: ``slot`` (an index into the
    slots given; None if none binds), ``side`` ("fast": the slot would exceed ``k_max`` V,
    "slow": it would fall below ``k_min`` V) and ``turn`` (+1 right, -1 left)."""

    radius_m: float
    slot: int | None = None
    side: str = ""
    turn: int = 0


def min_turn_radius_binding(slots: list[tuple[float, float]], k_min: float,
                            k_max: float) -> RadiusBinding:
    """Smallest radius (m) at which every slot (dx, dy) m, turning either way, moves at
    between ``k_min`` and ``k_max`` times the leader's speed (module doc), and the slot, side
    and direction that set it; radius 0 if none binds, infinite if the speed range itself
    excludes the leader's speed."""
    best = RadiusBinding(0.0)
    a_out = k_max * k_max - 1.0
    a_in = 1.0 - k_min * k_min
    if not (a_out > 0.0 and a_in > 0.0):
        return RadiusBinding(math.inf)
    for i, (dx, dy) in enumerate(slots):
        c = dx * dx + dy * dy
        for s in (1.0, -1.0):
            # outside: (k_max^2 - 1) R^2 + 2 s dy R - c >= 0
            b = 2.0 * s * dy
            r = (-b + math.sqrt(b * b + 4.0 * a_out * c)) / (2.0 * a_out)
            if r > best.radius_m:
                best = RadiusBinding(r, i, "fast", int(s))
            # inside: (1 - k_min^2) R^2 - 2 s dy R + c >= 0
            disc = dy * dy - a_in * c
            if disc >= 0.0:
                r = (s * dy + math.sqrt(disc)) / a_in
                if r > best.radius_m:
                    best = RadiusBinding(r, i, "slow", int(s))
    return best


def min_turn_radius_m(slots: list[tuple[float, float]], k_min: float, k_max: float) -> float:
    """:func:`min_turn_radius_binding`'s radius (m)."""
    return min_turn_radius_binding(slots, k_min, k_max).radius_m


@dataclass(frozen=True)
class TurnLimitsBasis:
    """:func:`turn_limits` with what set them: the speed factors ``k_min``/``k_max`` (of the
    leader's speed), the radius ``binding`` (:class:`RadiusBinding`; the bank is the
    aircraft's own limit where ``bank_by_aircraft``), and the slot (index) farthest from the
    leader with the acceleration ``accel_m_s2`` its turn-rate changes may ask of it."""

    limits: TurnLimits
    k_min: float = math.nan
    k_max: float = math.nan
    binding: RadiusBinding = RadiusBinding(0.0)
    bank_by_aircraft: bool = True
    far_slot: int | None = None
    accel_m_s2: float = math.nan


def turn_limits_basis(cfg: FormationTurnConfig, envelope: Envelope,
                      aircraft_max_bank_rad: float, slots: list[tuple[float, float]],
                      speed_m_s: float, alt_m: float) -> TurnLimitsBasis:
    """The leader's bank and turn-rate acceleration limits for a formation with ``slots``
    (dx, dy) m flying at ``speed_m_s`` and ``alt_m`` (module doc), and what set them."""
    v = max(speed_m_s, 1.0)
    alone = math.radians(cfg.max_roll_rate_deg_s) * G0_M_S2 / v
    if not slots:
        return TurnLimitsBasis(TurnLimits(aircraft_max_bank_rad, alone))
    v_lo, v_hi = envelope.speed_range(alt_m)
    n_turn = 1.0 / math.cos(aircraft_max_bank_rad)  # the inner slot flies banked too
    k_min = v_lo * math.sqrt(n_turn) * (1.0 + cfg.speed_margin) / v
    k_max = v_hi * (1.0 - cfg.speed_margin) / v
    if not k_min < 1.0 < k_max:  # the formation's own speed is at the envelope's edge
        return TurnLimitsBasis(TurnLimits(0.0, alone), k_min, k_max, RadiusBinding(math.inf),
                               False)
    binding = min_turn_radius_binding(slots, k_min, k_max)
    by_slot = binding.radius_m > 0.0 and bank_for_radius_rad(v, binding.radius_m) < \
        aircraft_max_bank_rad
    bank = bank_for_radius_rad(v, binding.radius_m) if by_slot else aircraft_max_bank_rad
    acc, dec = envelope.accelerations(alt_m, v)
    a = cfg.accel_share * min(acc, -dec)
    dist = [math.hypot(dx, dy) for dx, dy in slots]
    far = int(np.argmax(dist))
    basis = dict(k_min=k_min, k_max=k_max, binding=binding, bank_by_aircraft=not by_slot,
                 far_slot=far, accel_m_s2=a)
    if not (a > 0.0 and dist[far] > 0.0):
        return TurnLimitsBasis(TurnLimits(bank, alone), **basis)
    return TurnLimitsBasis(TurnLimits(bank, min(a / dist[far], alone)), **basis)


def turn_limits(cfg: FormationTurnConfig, envelope: Envelope, aircraft_max_bank_rad: float,
                slots: list[tuple[float, float]], speed_m_s: float, alt_m: float) -> TurnLimits:
    """The leader's bank and turn-rate acceleration limits (:func:`turn_limits_basis`)."""
    return turn_limits_basis(cfg, envelope, aircraft_max_bank_rad, slots, speed_m_s,
                             alt_m).limits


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
