"""The tuning and evaluation protocol: training sets, the held-out family, and their separation.

A **training set** (``config/training/*.yaml``, read by :func:`load_training_set`) is what
``formation tune`` flies for every candidate gain set::

    name: default
    apf: "off"                    # avoidance during training (the scenarios have no obstacles)
    runs:                         # one flight each: a scenario and its run parameters
      - {scenario: trio_east_3800, seed: 101, wind_north_m_s: 3.0, turbulence: light}

``scenario`` is a bare name under ``config/training/scenarios/`` or a path; every other key is a
:class:`tools.campaign.spec.RunParams` field (seed, wind, turbulence, initial dispersion...) but
``controller``, which the tuning sets.

The **held-out family** (``config/evaluation/*.yaml``, :func:`load_family`) is what
``formation compare --family`` flies with every controller over many seeds::

    name: heldout
    seeds: 20                     # seeds 0 .. 19, the same draws for every controller
    scenarios: [paper_wedge, high_diamond, ...]     # names under config/missions/ or paths
    controllers: [pid, fc, affc, affc_t2]           # default pid, fc, affc (mission/cliargs.py)
    random: {params: {...}}       # as a campaign file's ``random`` (tools.campaign.spec)
    conditions:                   # each flown with the same seeds (default: one, clean: {})
      clean: {sensors: ideal}
      robust: {sensors: default, effectiveness_scale: [0.9, 1.1], lift_scale: [0.9, 1.1]}

A :class:`Condition` sets the sensors of every aircraft and the onboard NDI model's mismatch; a
list of scales is drawn per seed (one value of it, seeded, the same for every controller).

:func:`check_disjoint` refuses a training set that holds an evaluation scenario: the same name,
the same flight (aircraft, formations and their changes, route and obstacles equal: a copy
under another name), or a near-copy (:mod:`tools.tuning.nearcopy`: one of its formation steps,
or its obstacle course, up to a shift, rotation or mirror of the whole scenario, at its flight
condition within 10 %). The paper scenario is always an evaluation scenario. docs/tuning.md,
"Protocol".
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from mission.cliargs import CONTROLLER_CHOICES, CONTROLLERS
from mission.configio import CONFIG_DIR, ConfigError, from_mapping, read_yaml, rng, to_mapping
from mission.scenario import Scenario, load_scenario, resolve_scenario_path
from mission.sensorsel import sensors_choice

from tools.campaign.spec import RandomParams, RunParams
from tools.tuning.nearcopy import near_copy

TRAINING_DIR = CONFIG_DIR / "training"
FAMILY_DIR = CONFIG_DIR / "evaluation"
PAPER_SCENARIO = "paper_wedge"
DEFAULT_TRAINING = TRAINING_DIR / "training.yaml"
DEFAULT_FAMILY = FAMILY_DIR / "heldout.yaml"


@dataclass(frozen=True)
class TrainingRun:
    """One training flight: a scenario file and the run parameters it is flown with."""

    scenario: str
    path: Path
    params: RunParams


@dataclass(frozen=True)
class TrainingSet:
    name: str
    source: Path
    runs: tuple[TrainingRun, ...]
    apf: Literal["predictive", "lookahead", "paper", "off"] = "off"
    duration_s: float | None = None
    description: str = ""


@dataclass(frozen=True)
class _TrainingFile:
    name: str
    runs: tuple[dict[str, Any], ...]
    apf: Literal["predictive", "lookahead", "paper", "off"] = "off"
    duration_s: float | None = field(default=None, metadata=rng(0.0, 86_400.0, lo_open=True))
    description: str = ""


CONDITION_NAME = re.compile(r"[a-z][a-z0-9_]*")
MISMATCH = ("effectiveness_scale", "lift_scale")


@dataclass(frozen=True)
class Condition:
    """How every scenario of a family is flown in this condition (the family's seeds).

    ``sensors``: every aircraft's sensor models (``ideal``, ``default`` or a sensors file;
    :mod:`mission.sensorsel`), None: each scenario's own. ``effectiveness_scale`` and
    ``lift_scale`` (ratios, config/ndi.yaml ``fast.effectiveness_scale`` and
    ``very_slow.lift_scale``): the onboard NDI model's mismatch; one number is flown as it is, a
    list is a draw of one of its values per scenario and seed, independently for the two scales
    (the campaign's common random numbers: the same for every controller).
    """

    sensors: str | None = None
    effectiveness_scale: float | tuple[float, ...] = field(default=1.0, metadata=rng(0.5, 2.0))
    lift_scale: float | tuple[float, ...] = field(default=1.0, metadata=rng(0.5, 2.0))

    def __post_init__(self):
        if self.sensors is not None:
            sensors_choice(self.sensors)
        for name in MISMATCH:
            if getattr(self, name) == ():
                raise ValueError(f"{name}: a number or a non-empty list")

    def campaign_params(self) -> tuple[dict[str, Any], dict[str, dict]]:
        """(fixed run parameters, drawn ones as campaign ``random.params`` entries)."""
        fixed: dict[str, Any] = {} if self.sensors is None else {"sensors": self.sensors}
        drawn: dict[str, dict] = {}
        for name in MISMATCH:
            v = getattr(self, name)
            values = tuple(dict.fromkeys(v)) if isinstance(v, tuple) else (v,)
            if len(values) > 1:
                drawn[name] = {"dist": "choice", "values": list(values)}
            elif values[0] != 1.0:
                fixed[name] = values[0]
        return fixed, drawn


@dataclass(frozen=True)
class Family:
    """A validated held-out family file (see the module docstring)."""

    name: str
    scenarios: tuple[str, ...]
    seeds: int = field(default=20, metadata=rng(1, 10_000))
    apf: Literal["predictive", "lookahead", "paper", "off"] | None = None
    duration_s: float | None = field(default=None, metadata=rng(0.0, 86_400.0, lo_open=True))
    timeout_s: float = field(default=900.0, metadata=rng(0.0, 86_400.0, lo_open=True))
    description: str = ""
    random: RandomParams = field(default_factory=RandomParams)
    conditions: dict[str, Condition] = field(default_factory=lambda: {"clean": Condition()})
    controllers: tuple[str, ...] = CONTROLLERS

    def __post_init__(self):
        if not self.scenarios:
            raise ValueError("at least one scenario")
        for c in self.controllers:
            if c not in CONTROLLER_CHOICES:
                raise ValueError(f"controllers: {c!r} is not one of {', '.join(CONTROLLER_CHOICES)}")
        if len(set(self.controllers)) != len(self.controllers) or not self.controllers:
            raise ValueError("controllers: a non-empty list without repeats")
        if not self.conditions:
            raise ValueError("conditions: at least one")
        for name, cond in self.conditions.items():
            if not CONDITION_NAME.fullmatch(name):
                raise ValueError(f"conditions.{name}: a name of lower-case letters, digits, _")
            fixed, drawn = cond.campaign_params()
            both = sorted((set(fixed) | set(drawn)) & set(self.random.params))
            if both:
                raise ValueError(f"conditions.{name}.{both[0]}: set by random.params too")


def _training_scenario_path(name: str, source: Path) -> Path:
    p = Path(name)
    if not p.suffix and len(p.parts) == 1:
        p = TRAINING_DIR / "scenarios" / f"{name}.yaml"
    elif not p.is_absolute() and not p.exists():
        p = source.parent / p
    if not p.exists():
        raise ConfigError(str(source), f"runs.scenario {name!r}",
                          "a scenario under config/training/scenarios/ or a file path")
    return p


def load_training_set(path: str | Path = DEFAULT_TRAINING) -> TrainingSet:
    """Load and validate a training set (ConfigError naming the file and key)."""
    src = Path(path)
    f = from_mapping(_TrainingFile, read_yaml(src), str(src))
    if not f.runs:
        raise ConfigError(str(src), "runs", "at least one run")
    runs = []
    for i, r in enumerate(f.runs):
        r = dict(r)
        if "scenario" not in r:
            raise ConfigError(str(src), f"runs[{i}].scenario", "a scenario name or path")
        if "controller" in r:
            raise ConfigError(str(src), f"runs[{i}].controller",
                              "no controller: the tuning sets it")
        name = str(r.pop("scenario"))
        scen = _training_scenario_path(name, src)
        load_scenario(scen)  # valid?
        try:
            params = from_mapping(RunParams, r, str(src))
        except ConfigError as exc:
            raise ConfigError(str(src), f"runs[{i}].{exc.key_path}", exc.expected) from None
        runs.append(TrainingRun(name, scen, params))
    return TrainingSet(f.name, src, tuple(runs), f.apf, f.duration_s, f.description)


def load_family(path: str | Path = DEFAULT_FAMILY) -> Family:
    """Load and validate a held-out family file; every scenario must load."""
    src = Path(path)
    fam = from_mapping(Family, read_yaml(src), str(src))
    for i, s in enumerate(fam.scenarios):
        try:
            load_scenario(resolve_scenario_path(s))
        except (OSError, ConfigError) as exc:
            raise ConfigError(str(src), f"scenarios[{i}]", f"a loadable scenario ({exc})") from None
    return fam


def flight_of(scenario: Scenario) -> dict:
    """What makes two scenario files the same flight: everything but the name, the world
    (wind, turbulence), the guidance defaults and the links."""
    m = to_mapping(scenario)
    return {k: v for k, v in m.items() if k not in ("name", "world", "guidance", "links")}


def evaluation_scenarios(family: Family | None) -> dict[str, Scenario]:
    """name -> scenario of the paper scenario and every scenario of ``family``."""
    names = [PAPER_SCENARIO, *(family.scenarios if family else ())]
    out = {}
    for n in names:
        sc = load_scenario(resolve_scenario_path(n))
        out[sc.name] = sc
    return out


class ProtocolError(ValueError):
    """A training set that shares a scenario with the evaluation."""


def check_disjoint(training: TrainingSet, family: Family | None) -> None:
    """Raise :class:`ProtocolError` if a training run flies an evaluation scenario: by name,
    as the same flight under another name, or as a near-copy (the error names the evaluation
    scenario and the test that matched)."""
    evaluation = evaluation_scenarios(family)
    flights = {n: flight_of(sc) for n, sc in evaluation.items()}
    for run in training.runs:
        sc = load_scenario(run.path)
        if sc.name in evaluation or Path(run.scenario).stem in evaluation:
            raise ProtocolError(f"{training.source}: training run {run.scenario!r} is the "
                                f"evaluation scenario {sc.name!r}: tune on other flights")
        fl = flight_of(sc)
        for n, other in flights.items():
            if fl == other:
                raise ProtocolError(f"{training.source}: training run {run.scenario!r} flies "
                                    f"the same flight as the evaluation scenario {n!r} "
                                    "under another name")
        for n, other in evaluation.items():
            why = near_copy(sc, other)
            if why:
                raise ProtocolError(f"{training.source}: training run {run.scenario!r} is a "
                                    f"near-copy of the evaluation scenario {n!r}: {why}; "
                                    "tune on other flights")


def training_dict(training: TrainingSet) -> dict:
    """The training set as plain data (the tuning folder records it)."""
    return {"name": training.name, "source": str(training.source), "apf": training.apf,
            "duration_s": training.duration_s,
            "runs": [{"scenario": r.scenario, "path": str(r.path),
                      **{k: v for k, v in to_mapping(r.params).items()
                         if v != getattr(RunParams(), k)}} for r in training.runs]}


__all__ = ["Condition", "DEFAULT_FAMILY", "DEFAULT_TRAINING", "Family", "PAPER_SCENARIO",
           "ProtocolError", "TrainingRun", "TrainingSet", "check_disjoint", "evaluation_scenarios",
           "flight_of", "load_family", "load_training_set", "training_dict"]
