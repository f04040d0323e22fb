"""One link-impairment model for the UDP proxy (`formation linkem`) and `formation sim`'s links.

An :class:`Impairment` is ONE direction of a link. It is transport-agnostic and never reads a
clock: the caller passes ``now_s`` (any monotonic time base: ``time.monotonic() - t0`` in linkem,
simulation time in `formation sim`); scheduled outages are expressed in that same time base.

    imp = Impairment(DirectionProfile(delay_s=0.1, loss_prob=0.05), seed=1)
    imp.submit(datagram, now_s)         # hand a datagram to the link
    for d in imp.due(now_s): ...        # datagrams whose delivery time has come, in order
    imp.next_due_s()                    # when to look again (None: nothing in flight)

What happens to a submitted datagram, in this order:

1. dropped ("cut") during a runtime cut (:meth:`Impairment.cut` .. :meth:`Impairment.restore`),
   or ("outage") inside a scheduled outage window ``[start_s, start_s + duration_s)``;
2. bandwidth (``rate_bps``): a serialisation queue. The datagram waits until the link is free,
   then takes ``(len + overhead_bytes) * 8 / rate_bps`` seconds to send. At most
   ``queue_packets`` datagrams may be waiting or sending; more are tail-dropped ("queue");
3. Gilbert-Elliott burst loss ("burst"): a two-state Markov chain stepped once per datagram
   (good -> bad with ``p_good_to_bad``, bad -> good with ``p_bad_to_good``), then the datagram
   is lost with ``loss_good`` or ``loss_bad``. Lost datagrams did use their airtime;
4. Bernoulli loss ("loss") with ``loss_prob``;
5. latency: ``max(0, delay_s + jitter)`` after its serialisation ends. Jitter is uniform on
   ``[-jitter_s, +jitter_s]`` (``jitter_dist: uniform``, the default, as tc netem) or normal
   with standard deviation ``jitter_s`` (``normal``); the sum is truncated (clamped) at 0.
   Unless ``jitter_reorders`` is true, the link keeps order: a datagram never leaves before
   the one submitted before it (delivery = max(own time, previous in-order delivery)), as a
   radio modem does; so jitter alone does not reorder;
6. reordering: with ``reorder_prob`` a datagram is held back ``reorder_extra_s`` more and is
   exempt from the ordering rule, so datagrams sent after it within that time overtake it;
7. duplication: with ``duplicate_prob`` a second copy is delivered right after the original
   (the copy uses no extra bandwidth: it is made at the receiving end);
8. at delivery time a datagram still in flight is dropped ("cut"/"outage") if its delivery
   falls in a cut or outage: the link is dead at both ends.

Each direction has its own parameters and its own seeded ``numpy`` Generator; every datagram
consumes the same number of random draws whatever the parameters, so a seed gives the same
sequence of fates for every setting. Directions: ``up`` = GCS -> vehicle, ``down`` =
vehicle -> GCS (:class:`LinkProfile`, :class:`LinkImpairment`).

Link profile files (``config/links/*.yaml``, :func:`load_link_profiles`)::

    description: free text
    default:            # a LinkProfile: the link of every aircraft not listed below
      up:   {delay_s: 0.1, loss_prob: 0.05}
      down: {delay_s: 0.1, loss_prob: 0.05}
    aircraft:           # optional: sysid -> LinkProfile, REPLACING the default for that one
      3: {up: {...}, down: {...}}

Unknown keys are rejected. Use YAML anchors (``up: &d {...}`` / ``down: *d``) to share settings.

CLI-style settings (:func:`parse_setting`, used by `formation linkem` and its control socket):
``delay 100ms`` / ``jitter 20ms`` (durations: ``us``, ``ms``, ``s``, or a bare ``0``);
``loss 5%`` / ``duplicate 1%`` / ``reorder 1%`` (a percentage, or a fraction in [0, 1]);
``rate 64kbit`` (``bit``, ``kbit``, ``mbit``, ``gbit``, optional ``/s``, SI multiples; ``off``);
``outage 120s+30s`` (start + duration); ``burst P,R[,K,H]`` where P = p_good_to_bad,
R = p_bad_to_good, and, as in Gilbert-Elliott's papers, K = probability a datagram gets
through in the good state (default 100 %) and H = probability it gets through in the bad state
(default 0 %): loss_good = 1 - K, loss_bad = 1 - H. Each is a percentage or fraction; ``off``
disables. Example: ``--burst 1.3%,25%`` gives a mean loss of P/(P+R) = 4.9 % in bursts averaging
1/R = 4 datagrams.
"""

from __future__ import annotations

import dataclasses
import heapq
import math
import re
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from mission.configio import config_path, from_mapping, read_yaml, rng

_DRAWS = 7  # uniforms per datagram: ge step, ge loss, loss, jitter x2, reorder, duplicate
_BATCH = 1024


def _check_ranges(obj: Any) -> None:
    """Range metadata (configio's ``rng``) enforced for objects built in code, too."""
    for f in dataclasses.fields(obj):
        lo, hi, lo_open, hi_open = f.metadata.get("range", (None, None, False, False))
        v = getattr(obj, f.name)
        if v is None or not isinstance(v, (int, float)):
            continue
        if not math.isfinite(v) or (lo is not None and (v <= lo if lo_open else v < lo)) or (
                hi is not None and (v >= hi if hi_open else v > hi)):
            want = " and ".join(x for x in (
                f"{'>' if lo_open else '>='} {lo}" if lo is not None else "",
                f"{'<' if hi_open else '<='} {hi}" if hi is not None else "") if x)
            raise ValueError(f"{f.name}: expected a number {want}, got {v!r}")


@dataclass(frozen=True)
class GilbertElliott:
    """Two-state burst-loss chain, stepped once per datagram; probabilities are fractions."""

    p_good_to_bad: float = field(metadata=rng(0.0, 1.0))
    p_bad_to_good: float = field(metadata=rng(0.0, 1.0, lo_open=True))
    loss_good: float = field(default=0.0, metadata=rng(0.0, 1.0))
    loss_bad: float = field(default=1.0, metadata=rng(0.0, 1.0))

    def __post_init__(self):
        _check_ranges(self)

    def mean_loss(self) -> float:
        """Stationary loss probability: pi_bad = p / (p + r)."""
        p, r = self.p_good_to_bad, self.p_bad_to_good
        pi_bad = p / (p + r)
        return (1.0 - pi_bad) * self.loss_good + pi_bad * self.loss_bad


@dataclass(frozen=True)
class DirectionProfile:
    """The impairment of one direction (see the module docstring for the order applied)."""

    delay_s: float = field(default=0.0, metadata=rng(0.0, 600.0))
    jitter_s: float = field(default=0.0, metadata=rng(0.0, 600.0))
    jitter_dist: Literal["uniform", "normal"] = "uniform"
    jitter_reorders: bool = False
    loss_prob: float = field(default=0.0, metadata=rng(0.0, 1.0))
    burst: GilbertElliott | None = None
    duplicate_prob: float = field(default=0.0, metadata=rng(0.0, 1.0))
    reorder_prob: float = field(default=0.0, metadata=rng(0.0, 1.0))
    reorder_extra_s: float = field(default=0.05, metadata=rng(0.0, 600.0))
    rate_bps: float | None = field(default=None, metadata=rng(0.0, None, lo_open=True))
    overhead_bytes: int = field(default=0, metadata=rng(0, 65535))
    queue_packets: int = field(default=100, metadata=rng(1, 1_000_000))
    outages_s: tuple[tuple[float, float], ...] = ()  # (start_s, duration_s), caller's clock

    def __post_init__(self):
        _check_ranges(self)
        for i, (start, dur) in enumerate(self.outages_s):
            if not (math.isfinite(start) and math.isfinite(dur) and start >= 0 and dur > 0):
                raise ValueError(f"outages_s[{i}]: expected [start_s >= 0, duration_s > 0], "
                                 f"got {[start, dur]!r}")

    def with_changes(self, **changes: Any) -> DirectionProfile:
        """A validated copy with some fields replaced."""
        return dataclasses.replace(self, **changes)


@dataclass(frozen=True)
class LinkProfile:
    """Both directions of one vehicle link: up = GCS -> vehicle, down = vehicle -> GCS."""

    up: DirectionProfile = DirectionProfile()
    down: DirectionProfile = DirectionProfile()


@dataclass(frozen=True)
class LinkProfiles:
    """A link profile file: a default link plus optional per-sysid replacements."""

    description: str = ""
    default: LinkProfile = LinkProfile()
    aircraft: dict[int, LinkProfile] = field(default_factory=dict)

    def for_sysid(self, sysid: int | None) -> LinkProfile:
        if sysid is not None and sysid in self.aircraft:
            return self.aircraft[sysid]
        return self.default


def profile_path(name: str | Path) -> Path:
    """A profile file: an existing path, or a name under config/links/ (``.yaml`` optional)."""
    p = Path(name)
    if p.exists() or p.is_absolute() or len(p.parts) > 1:
        return p
    return config_path("links", p.name if p.suffix else f"{p.name}.yaml")


def load_link_profiles(name: str | Path) -> LinkProfiles:
    """Load and validate a link profile file (raises ``ConfigError`` naming file and key)."""
    path = profile_path(name)
    return from_mapping(LinkProfiles, read_yaml(path), str(path))


@dataclass
class Counters:
    submitted: int = 0
    delivered: int = 0
    duplicated: int = 0
    reordered: int = 0
    dropped: dict[str, int] = field(default_factory=dict)

    def drop(self, reason: str) -> None:
        self.dropped[reason] = self.dropped.get(reason, 0) + 1

    @property
    def dropped_total(self) -> int:
        return sum(self.dropped.values())


def _in_windows(windows, t: float) -> bool:
    return any(start <= t < start + dur for start, dur in windows)


class Impairment:
    """One direction of an impaired link; the caller owns the clock (see module docstring)."""

    def __init__(self, params: DirectionProfile,
                 seed: int | np.random.SeedSequence | None = 0, *, max_in_flight: int = 100_000):
        self._params = params
        self._rng = np.random.default_rng(seed)
        self._u = np.empty((0, _DRAWS))
        self._ui = 0
        self.max_in_flight = max_in_flight
        self.counters = Counters()
        self._bad = False  # Gilbert-Elliott state
        self._heap: list[tuple[float, int, bytes]] = []
        self._seq = 0
        self._link_free_s = -math.inf
        self._tx_ends: deque[float] = deque()
        self._last_inorder_s = -math.inf
        self._cuts: list[list[float]] = []  # [start_s, end_s]; end inf while cut

    # --- parameters and runtime control -------------------------------------------------
    @property
    def params(self) -> DirectionProfile:
        return self._params

    def set_params(self, params: DirectionProfile) -> None:
        """Change the parameters; datagrams in flight keep their delivery times."""
        if params.rate_bps is None:
            self._tx_ends.clear()
        self._params = params

    def update(self, **changes: Any) -> None:
        """``set_params(params.with_changes(**changes))``."""
        self.set_params(self._params.with_changes(**changes))

    def cut(self, now_s: float) -> None:
        """Indefinite outage from ``now_s`` until :meth:`restore`."""
        if not self.is_cut:
            self._cuts.append([now_s, math.inf])

    def restore(self, now_s: float) -> None:
        if self.is_cut:
            self._cuts[-1][1] = now_s

    @property
    def is_cut(self) -> bool:
        return bool(self._cuts) and self._cuts[-1][1] == math.inf

    # --- datagrams ----------------------------------------------------------------------
    def _draw(self) -> np.ndarray:
        if self._ui >= len(self._u):
            self._u = self._rng.random((_BATCH, _DRAWS))
            self._ui = 0
        self._ui += 1
        return self._u[self._ui - 1]

    def _dead(self, t: float) -> str | None:
        if any(a <= t < b for a, b in self._cuts):
            return "cut"
        if _in_windows(self._params.outages_s, t):
            return "outage"
        return None

    def _push(self, t: float, datagram: bytes) -> None:
        heapq.heappush(self._heap, (t, self._seq, datagram))
        self._seq += 1

    def submit(self, datagram: bytes, now_s: float) -> None:
        """Hand ``datagram`` to the link at time ``now_s``."""
        c, p = self.counters, self._params
        c.submitted += 1
        dead = self._dead(now_s)
        if dead:
            c.drop(dead)
            return
        if len(self._heap) >= self.max_in_flight:
            c.drop("overflow")
            return
        u = self._draw()  # always drawn: the same seed gives the same fates for any setting
        sent_s = now_s
        if p.rate_bps is not None:
            while self._tx_ends and self._tx_ends[0] <= now_s:
                self._tx_ends.popleft()
            if len(self._tx_ends) >= p.queue_packets:
                c.drop("queue")
                return
            start = max(now_s, self._link_free_s)
            sent_s = start + (len(datagram) + p.overhead_bytes) * 8.0 / p.rate_bps
            self._link_free_s = sent_s
            self._tx_ends.append(sent_s)
        if p.burst is not None:
            g = p.burst
            self._bad = (u[0] >= g.p_bad_to_good) if self._bad else (u[0] < g.p_good_to_bad)
            if u[1] < (g.loss_bad if self._bad else g.loss_good):
                c.drop("burst")
                return
        if u[2] < p.loss_prob:
            c.drop("loss")
            return
        jitter = 0.0
        if p.jitter_s > 0.0:
            if p.jitter_dist == "uniform":
                jitter = (2.0 * u[3] - 1.0) * p.jitter_s
            else:  # Box-Muller from two uniforms
                jitter = p.jitter_s * math.sqrt(-2.0 * math.log1p(-u[3])) * math.cos(
                    2.0 * math.pi * u[4])
        t = sent_s + max(0.0, p.delay_s + jitter)
        if u[5] < p.reorder_prob:
            t += p.reorder_extra_s
            c.reordered += 1
        elif not p.jitter_reorders:
            t = max(t, self._last_inorder_s)
            self._last_inorder_s = t
        self._push(t, datagram)
        if u[6] < p.duplicate_prob:
            self._push(t, datagram)
            c.duplicated += 1

    def due(self, now_s: float) -> list[bytes]:
        """Datagrams whose delivery time is <= ``now_s``, in delivery order."""
        out = []
        heap = self._heap
        while heap and heap[0][0] <= now_s:
            t, _, datagram = heapq.heappop(heap)
            dead = self._dead(t)
            if dead:
                self.counters.drop(dead)
            else:
                out.append(datagram)
        self.counters.delivered += len(out)
        if not heap and len(self._cuts) > 1:  # closed cuts no longer matter to anyone
            self._cuts = [w for w in self._cuts if w[1] > now_s]
        return out

    def next_due_s(self) -> float | None:
        return self._heap[0][0] if self._heap else None

    @property
    def in_flight(self) -> int:
        return len(self._heap)

    def stats(self) -> dict[str, Any]:
        """Counters as a JSON-able dict."""
        c = self.counters
        return {"submitted": c.submitted, "delivered": c.delivered,
                "dropped": dict(sorted(c.dropped.items())), "dropped_total": c.dropped_total,
                "duplicated": c.duplicated, "reordered": c.reordered,
                "in_flight": len(self._heap), "cut": self.is_cut}


Direction = Literal["up", "down", "both"]


class LinkImpairment:
    """Both directions of one link; their Generators come from ``SeedSequence(seed)`` with
    spawn keys ``(stream, 0)`` (up) and ``(stream, 1)`` (down): independent and repeatable.
    Use ``stream`` = the vehicle's sysid when several links share one seed."""

    def __init__(self, profile: LinkProfile, seed: int = 0, stream: int = 0, **kw: Any):
        self.up = Impairment(profile.up, np.random.SeedSequence(seed, spawn_key=(stream, 0)), **kw)
        self.down = Impairment(profile.down, np.random.SeedSequence(seed, spawn_key=(stream, 1)),
                               **kw)

    def directions(self, which: Direction = "both") -> list[Impairment]:
        if which not in ("up", "down", "both"):
            raise ValueError(f"direction: expected up, down or both, got {which!r}")
        return {"up": [self.up], "down": [self.down], "both": [self.up, self.down]}[which]

    def cut(self, now_s: float, which: Direction = "both") -> None:
        for d in self.directions(which):
            d.cut(now_s)

    def restore(self, now_s: float, which: Direction = "both") -> None:
        for d in self.directions(which):
            d.restore(now_s)

    def update(self, which: Direction = "both", **changes: Any) -> None:
        """Validate against both before changing either, so a bad value changes nothing."""
        new = [(d, d.params.with_changes(**changes)) for d in self.directions(which)]
        for d, params in new:
            d.set_params(params)

    def stats(self) -> dict[str, Any]:
        return {"up": self.up.stats(), "down": self.down.stats()}


# --- CLI-style settings ------------------------------------------------------------------
class SettingError(ValueError):
    """A setting string did not parse; the message says what was expected."""


_NUM = r"(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?"
_DURATION_UNITS = {"us": 1e-6, "ms": 1e-3, "s": 1.0}
_RATE_UNITS = {"": 1.0, "k": 1e3, "m": 1e6, "g": 1e9}


def parse_duration_s(text: str) -> float:
    """``100ms`` -> 0.1; units us, ms, s; a bare number only for 0."""
    m = re.fullmatch(rf"\s*({_NUM})\s*(us|ms|s)?\s*", text)
    if not m or (m.group(2) is None and float(m.group(1)) != 0.0):
        raise SettingError(f"expected a duration like 100ms, 1.5s or 250us, got {text!r}")
    return float(m.group(1)) * _DURATION_UNITS[m.group(2) or "s"]


def parse_fraction(text: str) -> float:
    """``5%`` -> 0.05; ``0.05`` -> 0.05; must end in [0, 1]."""
    m = re.fullmatch(rf"\s*({_NUM})\s*(%?)\s*", text)
    value = round(float(m.group(1)) / (100.0 if m.group(2) else 1.0), 15) if m else math.nan
    if not 0.0 <= value <= 1.0:
        raise SettingError(f"expected a percentage like 5% (0-100 %) or a fraction in [0, 1], "
                           f"got {text!r}")
    return value


def parse_rate_bps(text: str) -> float | None:
    """``64kbit`` -> 64000.0 bit/s (SI multiples, as tc); ``off`` / ``0`` -> None (unlimited)."""
    if text.strip().lower() in ("off", "none", "0"):
        return None
    m = re.fullmatch(rf"\s*({_NUM})\s*([kmg]?)bit(?:/s)?\s*", text, re.IGNORECASE)
    if not m or float(m.group(1)) <= 0:
        raise SettingError(f"expected a bit rate like 64kbit, 1.5mbit or 9600bit (or off), "
                           f"got {text!r}")
    return float(m.group(1)) * _RATE_UNITS[m.group(2).lower()]


def parse_outage(text: str) -> tuple[float, float]:
    """``120s+30s`` -> (120.0, 30.0): start + duration, durations as :func:`parse_duration_s`."""
    parts = text.split("+")
    try:
        if len(parts) != 2:
            raise SettingError("")
        start, dur = parse_duration_s(parts[0]), parse_duration_s(parts[1])
    except SettingError:
        raise SettingError(f"expected START+DURATION like 120s+30s, got {text!r}") from None
    if dur <= 0:
        raise SettingError(f"expected a positive outage duration, got {text!r}")
    return start, dur


def parse_burst(text: str) -> GilbertElliott | None:
    """``P,R[,K,H]`` (see the module docstring) -> :class:`GilbertElliott`; ``off`` -> None."""
    if text.strip().lower() in ("off", "none"):
        return None
    parts = text.split(",")
    want = ("expected P,R[,K,H]: P = good->bad, R = bad->good transition probabilities, K / H = "
            "probability of delivery in the good / bad state, e.g. 1.3%,25% or 1%,20%,100%,10%")
    if len(parts) not in (2, 3, 4):
        raise SettingError(f"{want}; got {text!r}")
    try:
        vals = [parse_fraction(s) for s in parts]
    except SettingError:
        raise SettingError(f"{want}; got {text!r}") from None
    p, r, k, h = (vals + [1.0, 0.0][len(vals) - 2:])[:4]
    if r <= 0:
        raise SettingError(f"expected R (bad->good) > 0 so bursts end; got {text!r}")
    return GilbertElliott(p, r, loss_good=round(1.0 - k, 12), loss_bad=round(1.0 - h, 12))


# setting name -> (DirectionProfile field, parser)
SETTINGS = {
    "delay": ("delay_s", parse_duration_s),
    "jitter": ("jitter_s", parse_duration_s),
    "loss": ("loss_prob", parse_fraction),
    "burst": ("burst", parse_burst),
    "duplicate": ("duplicate_prob", parse_fraction),
    "reorder": ("reorder_prob", parse_fraction),
    "rate": ("rate_bps", parse_rate_bps),
    "outage": ("outages_s", lambda t: () if t.strip().lower() in ("off", "none")
               else tuple(parse_outage(s) for s in t.split(","))),
}


def parse_setting(name: str, text: str) -> dict[str, Any]:
    """``("delay", "100ms")`` -> ``{"delay_s": 0.1}``: a change for ``with_changes``."""
    if name not in SETTINGS:
        raise SettingError(f"expected a setting among {', '.join(SETTINGS)}, got {name!r}")
    key, parser = SETTINGS[name]
    return {key: parser(text)}
