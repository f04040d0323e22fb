"""One lockstep run on objects: a :class:`~mission.scenario.Scenario` in, metrics.json's
record (and, with ``out_dir``, the run folder of :mod:`gcs.runfolder`) out.

`formation sim`, compare, linktest, campaign workers and tune all fly through
:func:`simulate`; :func:`make_world` is the world it flies (tools/runtime/world.py) with the
GCS's controller, avoidance and recorder attached.
"""

from __future__ import annotations

import time
from pathlib import Path

from gcs.config import load_gcs_config
from gcs.controllers import make_controller
from gcs.metrics import compute_metrics
from gcs.recorder import Recorder, truth_series
from gcs.runfolder import TLOG, RunResult, metrics_record, rounded, save_run
from gcs.tlog import TlogWriter
from mission.scenario import Scenario, as_scenario

from tools.runtime.impairment import load_link_profiles
from tools.runtime.world import build_world, fly

TLOG_EPOCH_S = 1.7e9  # tlog timestamps in sim: a fixed epoch + simulation time (repeatable)


def make_world(scenario: Scenario | str | Path, controller: str | None = None,
               apf=None, seed: int = 0, link_profile=None, settings=None,
               controller_path=None, controller_files=None, tap=None):
    """The lockstep world of a scenario, its GCS flying ``controller`` with the ``apf``
    avoidance (a mode name or an avoider object; defaults: the scenario's), and the recorder
    its GCS feeds (with the plants' truth); arguments as :func:`simulate`, ``tap`` as
    :func:`tools.runtime.world.build_world`'s."""
    scenario = as_scenario(scenario)
    kind = controller or scenario.guidance.controller
    recorder = Recorder(tuple(sorted(a.sysid for a in scenario.aircraft)), scenario.leader().sysid)
    profiles = link_profile or scenario.links  # a LinkProfiles, a profile file/name, or None
    if isinstance(profiles, (str, Path)):
        profiles = load_link_profiles(profiles)
    world = build_world(scenario, seed,
                        lambda n: make_controller(kind, n, controller_path, controller_files),
                        load_gcs_config(), recorder, apf or scenario.guidance.apf_mode, profiles,
                        settings, tap)
    recorder.attach_truth(world.truth)
    return world, recorder


def simulate(scenario: Scenario | str | Path, controller: str | None = None,
             apf=None, seed: int = 0, out_dir: Path | None = None,
             duration_s: float | None = None, progress=None, link_profile=None, settings=None,
             controller_path: str | Path | None = None, controller_files=None,
             wall_budget_s: float | None = None) -> dict:
    """Fly one lockstep run; write the run folder if ``out_dir``; return metrics.json's dict.

    metrics.json's metrics are the GCS's (from its estimate of every aircraft); its ``truth``
    holds the same metrics from the JSBSim plants' true states (docs/tuning.md, "Truth and
    estimate"). ``apf``: an avoidance mode name (:func:`gcs.avoidance.make_avoider`) or an
    object with its ``update(snapshot)``; default the scenario's. ``controller_path``: the
    controller's YAML file (default config/controllers/<controller>.yaml);
    ``controller_files``: controller files held in memory instead (name -> YAML text,
    :func:`gcs.controllers.make_controller`).

    ``link_profile``: a :class:`tools.runtime.impairment.LinkProfiles`, a profile file or name
    under config/links/, or None (the scenario's ``links``, else clean links). ``settings``: the
    vehicles' :class:`vehicle_sim.config.VehicleSettings` (e.g. NDI model mismatch); default
    the project's config/. ``wall_budget_s``: a batch run's wall-time budget (the flight
    ends ``timeout``, :class:`gcs.runfolder.ExitStatus`).
    """
    wall0 = time.perf_counter()
    scenario = as_scenario(scenario)
    kind = controller or scenario.guidance.controller
    tlog = tap = None
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
        tlog = TlogWriter(out_dir / TLOG)
        tlog.start()
        tap = lambda msg, sysid, incoming, t_s: tlog.write(msg, TLOG_EPOCH_S + t_s)  # noqa: E731
    try:
        world, recorder = make_world(scenario, controller, apf, seed, link_profile, settings,
                                     controller_path, controller_files, tap)
        reason = fly(world, duration_s, progress, wall_budget_s=wall_budget_s)
    finally:
        if tlog is not None:
            tlog.close()
    result = RunResult(reason, world.t_s, time.perf_counter() - wall0)
    failsafes = [e for v in world.vehicles.values() for e in v.failsafe_events]
    series = recorder.arrays()
    record = metrics_record(scenario, kind, "sim", seed, result, series, world.station, failsafes)
    record["truth"] = truth_metrics(series, scenario)
    if out_dir is not None:
        save_run(out_dir, record, recorder)
    return record


def truth_metrics(series: dict, scenario) -> dict | None:
    """The formation-change, slot, separation and obstacle metrics of the plants' truth."""
    truth = truth_series(series)
    if truth is None:
        return None
    m = compute_metrics(truth, scenario)
    return rounded({k: m[k] for k in ("formation_change", "formation_change_censored_at_s",
                                       "slot_error", "avoidance_deviation", "min_separation_m",
                                       "min_obstacle_distance_m", "safety_violations")})
