"""A run folder: what every flight writes, and how a run ended.

`formation gcs` (over UDP), `formation sim` (lockstep) and `formation run` (which starts the
GCS and adds the vehicles' figures) write the same folder (docs/model.md, "metrics.json"):

- ``metrics.json``: :func:`metrics_record` (the GCS's metrics, links, failsafes, the vehicles'
  degraded-navigation intervals as the GCS judged them, end);
- ``series.npz``: the GCS recorder's arrays (:class:`gcs.recorder.Recorder`);
- ``gcs.tlog``: every MAVLink message the GCS sent or received, MAVProxy's tlog format.

How a run ended is an :class:`ExitStatus`, written to metrics.json as its string value.
"""

from __future__ import annotations

import enum
import json
from dataclasses import dataclass, field
from pathlib import Path

from mission.atomicio import write_json_atomic
from mission.failsafe_event import FailsafeEvent, failsafe_records

from .metrics import compute_metrics

METRICS_JSON = "metrics.json"
SERIES_NPZ = "series.npz"
TLOG = "gcs.tlog"


class ExitStatus(str, enum.Enum):
    """Why a flight ended (``str``: metrics.json holds the value)."""

    TARGET_REACHED = "target_reached"  # the leader inside the route's target radius
    TIME_LIMIT = "time_limit"          # the scenario's time limit or the requested duration
    STOPPED = "stopped"                # SIGINT/SIGTERM (real time only)
    TIMEOUT = "timeout"                # a batch run's wall-time budget ran out

    def __str__(self) -> str:
        return self.value


@dataclass
class RunResult:
    """How a flight ended: its :class:`ExitStatus`, simulation and wall time (s), extras (the
    GCS's host stalls over UDP)."""

    end_reason: ExitStatus
    sim_time_s: float
    wall_time_s: float
    extra: dict = field(default_factory=dict)


def rounded(obj, digits: int = 4):
    """``obj`` with every float rounded to ``digits`` (metrics.json's precision)."""
    if isinstance(obj, float):
        return round(obj, digits)
    if isinstance(obj, dict):
        return {k: rounded(v, digits) for k, v in obj.items()}
    if isinstance(obj, list):
        return [rounded(v, digits) for v in obj]
    return obj


def metrics_record(scenario, controller: str, mode: str, seed: int, result: RunResult,
                   series: dict, station, failsafes: list[FailsafeEvent] | None = None) -> dict:
    """metrics.json's content. ``failsafes``: the vehicles' own records where the vehicles are
    at hand (sim); by default those the GCS decoded from the vehicles' STATUSTEXTs (the same
    records: :mod:`mission.failsafe_event`).
    ``host_stalls``: the GCS's own (real time only; `formation run` adds the vehicles').
    ``nav_events``: sysid -> the intervals its navigation was degraded ({"start_s", "end_s"
    (null: still degraded at the end), "reasons"}: :mod:`gcs.nav_health`); only vehicles that
    had one, so {} on ideal sensors."""
    m = compute_metrics(series, scenario)
    links = {}
    for sysid, link in station.links.items():
        h = link.health
        links[str(sysid)] = {"sent": h.sent, "received": h.received,
                             "loss_pct": round(h.loss_pct, 3), "rtt_ms_median": h.rtt_ms_median()}
    failsafes = failsafe_records(station.failsafes if failsafes is None else failsafes)
    nav = getattr(station, "nav", None)
    return rounded({"scenario": scenario.name, "controller": controller, "mode": mode,
                    "seed": seed, "measured_follower": scenario.measured_follower(),
                    "sim_time_s": result.sim_time_s, "wall_time_s": result.wall_time_s,
                    "end_reason": ExitStatus(result.end_reason).value, **m,
                    "failsafe_events": failsafes, "links": links,
                    "nav_events": nav.records() if nav is not None else {},
                    "fuzzy_activity": _activity(station),
                    **({"host_stalls": {"gcs": result.extra["host_stalls"]}}
                       if "host_stalls" in result.extra else {})})


def _activity(station) -> dict | None:
    controller = getattr(station, "controller", None)
    return controller.activity() if controller is not None else None


def write_metrics(run_dir: Path, record: dict) -> Path:
    """metrics.json, atomically."""
    path = Path(run_dir) / METRICS_JSON
    write_json_atomic(path, record)
    return path


def read_metrics(run_dir: Path) -> dict:
    """metrics.json of a run folder (FileNotFoundError naming the folder)."""
    path = Path(run_dir) / METRICS_JSON
    if not path.exists():
        raise FileNotFoundError(f"{run_dir}: no {METRICS_JSON} (not a run folder?)")
    return json.loads(path.read_text())


def read_series(run_dir: Path) -> dict:
    """series.npz of a run folder as {name: array}; {} if the folder has none."""
    import numpy as np

    path = Path(run_dir) / SERIES_NPZ
    if not path.is_file():
        return {}
    with np.load(path, allow_pickle=False) as d:
        return {k: d[k] for k in d.files}


def save_run(run_dir: Path, record: dict, recorder) -> None:
    """series.npz from ``recorder``, then metrics.json (last: a folder with metrics.json is
    complete)."""
    recorder.save(Path(run_dir) / SERIES_NPZ)
    write_metrics(run_dir, record)
