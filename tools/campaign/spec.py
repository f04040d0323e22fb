"""Campaign files: what to fly, expanded into runs with stable keys (`formation campaign`).

A campaign file (``config/campaigns/*.yaml``) is validated by :mod:`mission.configio` (unknown
keys rejected, types and ranges checked)::

    name: small
    scenario: quick_trio            # a path, or a bare name under config/missions/
    duration_s: 40                  # optional: stop each run at this simulation time
    timeout_s: 120                  # wall-clock limit of one run (then status "timeout")
    seeds: [0, 1]                   # every grid point is flown once per seed (and per draw)
    fixed: {jitter_s: 0.01}         # run parameters shared by every run
    grid:                           # cartesian product, in file order
      controller: [pid, fc, affc]
      latency_s: [0.0, 0.2]
    random:                         # drawn per run from (seed, draw): the same for every grid point
      draws: 2                      # random draws per grid point and seed
      params:
        wind_east_m_s: {dist: normal, mean: 0, std: 5}
        turbulence: {dist: choice, values: [none, light, moderate]}
        effectiveness_scale: {dist: uniform, low: 0.8, high: 1.2}
    bursts:                         # named Gilbert-Elliott models the ``burst`` parameter may name
      bursty: {p_good_to_bad: 0.0132, p_bad_to_good: 0.25}

Run parameters (:class:`RunParams`) are the inputs of one run; every row of the results holds
them. A run's key is a hash of its resolved inputs (parameters, scenario content, duration, APF
mode) and the project fingerprint (installed formation-sitl version + a hash of ``config/`` minus
``config/campaigns/``), so a finished run is never flown twice while neither changes.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import subprocess
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Literal

import numpy as np

from mission.configio import CONFIG_DIR, ConfigError, from_mapping, read_yaml, rng, to_mapping
from mission.adsb_emitter import DEFAULT_EMITTER, emitter_type
from mission.scenario import resolve_scenario_path, scenario_from_mapping
from mission.sensorsel import sensors_choice
from tools.runtime.impairment import GilbertElliott

Turbulence = Literal["none", "light", "moderate", "severe"]
ObstacleCase = Literal["none", "slot_line", "gap_pair", "crossing"]


@dataclass(frozen=True)
class RunParams:
    """The varied inputs of one run (SI units). ``None`` keeps the scenario's own value.

    Links: ``latency_s`` / ``jitter_s`` / ``loss_prob`` / ``burst`` (a name in the campaign's
    ``bursts``) build one profile for both directions of every aircraft; ``link_profile`` (a file or
    a name under config/links/) is used instead when set (then the others must stay 0 / none).
    Initial dispersion: every aircraft's start is shifted by normal draws with these standard
    deviations (seeded by ``seed``), keeping the scenario's minimum separation. Model mismatch:
    the onboard NDI model's control effectiveness and lift scales (config/ndi.yaml). Sensors:
    ``sensors`` puts every aircraft on ``ideal``, ``default`` or a sensors file
    (:mod:`mission.sensorsel`, as ``formation sim --sensors``); None keeps the scenario's.
    Formation and obstacles on the path: ``formation`` and ``obstacle_*``
    (:mod:`tools.campaign.obstacles`).
    """

    controller: Literal["pid", "fc", "affc", "affc_t2"] | None = None
    seed: int = field(default=0, metadata=rng(0, 2**31 - 1))
    latency_s: float = field(default=0.0, metadata=rng(0.0, 60.0))
    jitter_s: float = field(default=0.0, metadata=rng(0.0, 60.0))
    loss_prob: float = field(default=0.0, metadata=rng(0.0, 1.0))
    burst: str = "none"
    link_profile: str | None = None
    wind_north_m_s: float | None = field(default=None, metadata=rng(-60.0, 60.0))
    wind_east_m_s: float | None = field(default=None, metadata=rng(-60.0, 60.0))
    wind_down_m_s: float | None = field(default=None, metadata=rng(-20.0, 20.0))
    turbulence: Turbulence | None = None
    dispersion_pos_m: float = field(default=0.0, metadata=rng(0.0, 5_000.0))
    dispersion_alt_m: float = field(default=0.0, metadata=rng(0.0, 1_000.0))
    dispersion_speed_m_s: float = field(default=0.0, metadata=rng(0.0, 50.0))
    dispersion_heading_deg: float = field(default=0.0, metadata=rng(0.0, 45.0))
    effectiveness_scale: float = field(default=1.0, metadata=rng(0.5, 2.0))
    lift_scale: float = field(default=1.0, metadata=rng(0.5, 2.0))
    sensors: str | None = None
    formation: str | None = None
    obstacle_case: ObstacleCase = "none"
    obstacle_pick: float = field(default=0.0, metadata=rng(0.0, 1.0))
    obstacle_ahead_m: float = field(default=10_000.0, metadata=rng(0.0, 200_000.0, lo_open=True))
    obstacle_offset_m: float = field(default=0.0, metadata=rng(-10_000.0, 10_000.0))
    obstacle_radius_m: float = field(default=200.0, metadata=rng(0.0, 10_000.0, lo_open=True))
    obstacle_top_m: float = field(default=1_000.0, metadata=rng(-20_000.0, 20_000.0))
    obstacle_gap_m: float = field(default=300.0, metadata=rng(0.0, 20_000.0, lo_open=True))
    obstacle_speed_m_s: float = field(default=50.0, metadata=rng(0.0, 1_000.0))
    obstacle_bearing_deg: float = field(default=90.0, metadata=rng(-360.0, 360.0))
    obstacle_detect_s: float | None = field(default=None, metadata=rng(0.0, 600.0))
    obstacle_emitter: str = DEFAULT_EMITTER

    def __post_init__(self):
        if self.link_profile is not None and (self.latency_s or self.jitter_s or self.loss_prob
                                              or self.burst != "none"):
            raise ValueError("link_profile replaces latency_s/jitter_s/loss_prob/burst: "
                             "set one or the other")
        if self.sensors is not None:
            sensors_choice(self.sensors)  # ValueError naming what was looked for
        emitter_type(self.obstacle_emitter)  # ValueError naming the categories


PARAM_NAMES = tuple(f.name for f in dataclasses.fields(RunParams))


@dataclass(frozen=True)
class Distribution:
    """A random parameter: ``uniform`` on [low, high], ``normal`` (mean, std, clipped to
    [low, high] when given), ``loguniform`` on [low, high] (low > 0), or ``choice`` of values."""

    dist: Literal["uniform", "normal", "loguniform", "choice"]
    low: float | None = None
    high: float | None = None
    mean: float = 0.0
    std: float = field(default=0.0, metadata=rng(0.0))
    values: tuple[float | str | None, ...] = ()

    def __post_init__(self):
        if self.dist in ("uniform", "loguniform") and (self.low is None or self.high is None
                                                       or self.high < self.low):
            raise ValueError(f"{self.dist}: low <= high, both given")
        if self.dist == "loguniform" and self.low <= 0:
            raise ValueError("loguniform: low > 0")
        if self.dist == "choice" and not self.values:
            raise ValueError("choice: a non-empty values list")

    def draw(self, gen: np.random.Generator) -> Any:
        if self.dist == "uniform":
            return float(gen.uniform(self.low, self.high))
        if self.dist == "loguniform":
            return float(np.exp(gen.uniform(np.log(self.low), np.log(self.high))))
        if self.dist == "normal":
            v = float(gen.normal(self.mean, self.std))
            lo = -np.inf if self.low is None else self.low
            hi = np.inf if self.high is None else self.high
            return float(np.clip(v, lo, hi))
        v = self.values[int(gen.integers(len(self.values)))]
        return v


@dataclass(frozen=True)
class RandomParams:
    """Random draws: ``draws`` samples per grid point and seed of the ``params`` distributions."""

    draws: int = field(default=1, metadata=rng(1, 100_000))
    params: dict[str, Distribution] = field(default_factory=dict)


@dataclass(frozen=True)
class Campaign:
    """A validated campaign file (see the module docstring)."""

    name: str
    scenario: str
    seeds: tuple[int, ...] = (0,)
    duration_s: float | None = field(default=None, metadata=rng(0.0, 86_400.0, lo_open=True))
    timeout_s: float = field(default=600.0, metadata=rng(0.0, 86_400.0, lo_open=True))
    apf: Literal["predictive", "lookahead", "paper", "off"] | None = None
    description: str = ""
    fixed: dict[str, Any] = field(default_factory=dict)
    grid: dict[str, tuple[Any, ...]] = field(default_factory=dict)
    random: RandomParams = field(default_factory=RandomParams)
    bursts: dict[str, GilbertElliott] = field(default_factory=dict)

    def __post_init__(self):
        if not self.name.strip():
            raise ValueError("a non-blank campaign name")
        if not self.seeds:
            raise ValueError("at least one seed")
        for section, names in (("fixed", self.fixed), ("grid", self.grid),
                               ("random.params", self.random.params)):
            for k in names:
                if k not in PARAM_NAMES or k == "seed":
                    raise ValueError(f"{section}.{k}: one of the run parameters "
                                     + ", ".join(n for n in PARAM_NAMES if n != "seed"))
        for k, vals in self.grid.items():
            if not vals:
                raise ValueError(f"grid.{k}: a non-empty list")
        overlap = (set(self.fixed) & set(self.grid)) | (set(self.fixed) & set(self.random.params)) \
            | (set(self.grid) & set(self.random.params))
        if overlap:
            raise ValueError(f"parameter {sorted(overlap)[0]} set in more than one of fixed, "
                             "grid, random")
        if "none" in self.bursts:
            raise ValueError("bursts.none: 'none' is reserved (no burst loss)")


@dataclass(frozen=True)
class RunSpec:
    """One run to fly: its key, resolved parameters and everything a worker needs."""

    key: str
    index: int
    campaign: str
    scenario_name: str
    scenario_data: dict  # the scenario YAML's content, validated (workers need no shared disk)
    params: RunParams
    burst: GilbertElliott | None
    duration_s: float | None
    timeout_s: float
    apf: str | None
    fingerprint: dict
    # candidate controller configs (file name -> YAML text) flown instead of
    # config/controllers/ (`formation tune`'s evaluations); empty: the project's
    controller_files: tuple[tuple[str, str], ...] = ()

    def inputs(self) -> dict:
        """The row's input columns."""
        return {"key": self.key, "index": self.index, "campaign": self.campaign,
                "scenario": self.scenario_name, "duration_s": self.duration_s,
                "apf": self.apf, **to_mapping(self.params)}


def _sha(data: Any) -> str:
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()


@lru_cache(maxsize=4)
def _config_hash(config_dir: str) -> str:
    h = hashlib.sha256()
    base = Path(config_dir)
    for p in sorted(base.rglob("*")):
        rel = p.relative_to(base)
        if p.is_file() and rel.parts[0] != "campaigns" and not p.name.startswith("."):
            h.update(str(rel).encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def project_fingerprint(config_dir: Path = CONFIG_DIR) -> dict:
    """The installed formation-sitl version and a hash of config/ (campaign files excluded)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        ver = version("formation-sitl")
    except PackageNotFoundError:
        ver = "unknown"
    return {"project_version": ver, "config_hash": _config_hash(str(config_dir))}


@lru_cache(maxsize=1)
def source_commit() -> str:
    """The checkout's commit (``+dirty`` with uncommitted changes to tracked files), or
    ``unknown`` where there is no git: the code a run was flown with (a row records it)."""
    root = Path(__file__).resolve().parents[2]
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=root, capture_output=True, text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return sha + ("+dirty" if dirty else "")


def campaign_file(path: str | Path) -> Path:
    """A campaign path as given, or a bare name (``small``) under ``config/campaigns/``."""
    p = Path(path)
    if not p.exists() and not p.suffix and len(p.parts) == 1:
        p = CONFIG_DIR / "campaigns" / f"{p.name}.yaml"
    return p


def load_campaign(path: str | Path) -> Campaign:
    """Load and validate a campaign file (raises ConfigError naming file and key)."""
    p = campaign_file(path)
    data = read_yaml(p)
    camp = from_mapping(Campaign, data, str(p))
    # every parameter value must make a valid RunParams on its own
    for section, values in (("fixed", {k: [v] for k, v in camp.fixed.items()}), ("grid", camp.grid)):
        for k, vals in values.items():
            for i, v in enumerate(vals):
                _params({k: v}, str(p), f"{section}.{k}" + (f"[{i}]" if section == "grid" else ""))
    for k, d in camp.random.params.items():
        if d.dist == "choice":
            for i, v in enumerate(d.values):
                _params({k: v}, str(p), f"random.params.{k}.values[{i}]")
    return camp


def _params(values: dict, source: str, where: str) -> RunParams:
    try:
        return from_mapping(RunParams, values, source)
    except ConfigError as exc:
        raise ConfigError(source, where, exc.expected) from None


def _scenario_file(camp: Campaign, campaign_path: Path | None) -> Path:
    p = Path(camp.scenario)
    if campaign_path is not None and not p.is_absolute() and not p.exists():
        alt = campaign_path.parent / p
        if alt.exists():
            return alt
    return resolve_scenario_path(p)


def expand(camp: Campaign, campaign_path: Path | None = None,
           fingerprint: dict | None = None) -> list[RunSpec]:
    """Every run of the campaign, in a stable order, each with its key."""
    scen_path = _scenario_file(camp, campaign_path)
    data = read_yaml(scen_path)
    scenario = scenario_from_mapping(data, str(scen_path))
    fp = fingerprint or project_fingerprint()
    names = list(camp.grid)
    runs: list[RunSpec] = []
    seen: set[str] = set()
    for point in itertools.product(*(camp.grid[n] for n in names)):
        grid_vals = dict(zip(names, point))
        for seed in camp.seeds:
            for draw in range(camp.random.draws if camp.random.params else 1):
                values = {**camp.fixed, **grid_vals, "seed": seed}
                if camp.random.params:
                    # common random numbers: every grid point (controller...) sees the same draws
                    entropy = int(_sha([seed, draw, camp.name])[:16], 16)
                    gen = np.random.default_rng(entropy)
                    for k, d in camp.random.params.items():
                        values[k] = d.draw(gen)
                where = f"run {len(runs)} ({values})"
                params = _params(values, campaign_path and str(campaign_path) or camp.name, where)
                if params.burst != "none" and params.burst not in camp.bursts:
                    raise ConfigError(str(campaign_path or camp.name), where,
                                      f"burst one of none, {', '.join(camp.bursts)}", params.burst)
                burst = camp.bursts.get(params.burst)
                ident = {"params": to_mapping(params), "burst": to_mapping(burst),
                         "scenario": _sha(data), "duration_s": camp.duration_s, "apf": camp.apf,
                         **fp}
                key = _sha(ident)[:16]
                if key in seen:  # a duplicate (e.g. a repeated grid value): fly it once
                    continue
                seen.add(key)
                runs.append(RunSpec(key, len(runs), camp.name, scenario.name, data, params,
                                    burst, camp.duration_s, camp.timeout_s, camp.apf, fp))
    return runs
