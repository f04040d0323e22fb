"""`formation sim SCENARIO`: fly a scenario in lockstep (one process, virtual clock)."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from gcs.avoidance import make_avoidance
from gcs.config import load_gcs_config
from gcs.controllers import make_controller
from gcs.metrics import compute_metrics
from gcs.recorder import Recorder, truth_series
from gcs.runner import RunResult, _rounded, metrics_record
from gcs.tlog import TlogWriter
from mission.atomicio import write_json_atomic
from mission.scenario import load_scenario

from tools.runtime.impairment import load_link_profiles
from tools.report.run_report import write_report
from tools.runtime.world import build_world, fly

TLOG_EPOCH_S = 1.7e9  # tlog timestamps in sim: a fixed epoch + simulation time (repeatable)


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "sim", help="fly a scenario in lockstep: vehicles + GCS in one process, virtual clock",
        description="Fly SCENARIO with the same vehicle and GCS code as `formation run`, in one "
                    "process on a virtual clock, with in-memory links carrying encoded MAVLink 2 "
                    "bytes. Deterministic for a seed; as fast as the CPU allows. Writes "
                    "metrics.json, series.npz and gcs.tlog to the run folder.")
    p.add_argument("scenario", help="scenario YAML (e.g. config/missions/paper_wedge.yaml)")
    p.add_argument("--controller", choices=("pid", "fc", "affc"),
                   help="follower controller (default: the scenario's)")
    p.add_argument("--apf", choices=("predictive", "lookahead", "paper", "off"),
                   help="obstacle avoidance (default: the scenario's)")
    p.add_argument("--seed", type=int, default=0, help="seed for turbulence and links (default 0)")
    p.add_argument("--link-profile", metavar="FILE",
                   help="link impairment profile (config/links/*.yaml or a bare name such as "
                        "latency_100ms_loss_5); default: the scenario's, else clean links")
    p.add_argument("--out", metavar="DIR",
                   help="run folder (default runs/<scenario>-<controller>-<time>)")
    p.add_argument("--duration", type=float, help="stop after this much simulation time (s)")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.add_argument("--no-report", action="store_true", help="skip report.md and the plots")
    p.set_defaults(func=run)
    return p


def make_world(scenario_path: str, controller: str | None = None, apf: str | None = None,
               seed: int = 0, link_profile=None, settings=None, controller_path=None):
    """The lockstep world of a scenario, its GCS flying ``controller`` with the ``apf`` mode
    (defaults: the scenario's), and the recorder its GCS feeds (with the plants' truth);
    arguments as :func:`simulate`."""
    scenario = load_scenario(scenario_path)
    kind = controller or scenario.guidance.controller
    mode = apf or scenario.guidance.apf_mode
    cfg = load_gcs_config()
    recorder = Recorder(tuple(sorted(a.sysid for a in scenario.aircraft)), scenario.leader().sysid)
    profiles = link_profile or scenario.links  # a LinkProfiles, a profile file/name, or None
    if isinstance(profiles, (str, Path)):
        profiles = load_link_profiles(profiles)
    world = build_world(scenario_path, seed, lambda n: make_controller(kind, n, controller_path), cfg, recorder,
                        None, profiles, settings)
    world.station.avoidance = make_avoidance(mode, world.station.knowledge, cfg)
    recorder.attach_truth(world.truth)
    return world, recorder


def simulate(scenario_path: str, controller: str | None = None, apf: str | None = None,
             seed: int = 0, out_dir: Path | None = None, duration_s: float | None = None,
             progress=None, report: bool = False, link_profile=None, settings=None,
             controller_path: str | Path | None = None) -> dict:
    """Fly one lockstep run; write the run folder if ``out_dir``; return metrics.json's dict.

    metrics.json's metrics are the GCS's (from its estimate of every aircraft); its ``truth``
    holds the same metrics from the JSBSim plants' true states (docs/tuning.md, "Truth and
    estimate"). ``controller_path``: the controller's YAML file (default
    config/controllers/<controller>.yaml).

    ``link_profile``: a :class:`tools.runtime.impairment.LinkProfiles`, a profile file or name under
    config/links/, or None (the scenario's ``links``, else clean links). ``settings``: the
    vehicles' :class:`vehicle_sim.config.VehicleSettings` (e.g. NDI model mismatch); default
    the project's config/.
    """
    wall0 = time.perf_counter()
    world, recorder = make_world(scenario_path, controller, apf, seed, link_profile, settings,
                                 controller_path)
    scenario = world.scenario
    kind = controller or scenario.guidance.controller
    tlog = None
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
        tlog = TlogWriter(out_dir / "gcs.tlog")
        tlog.start()
        world.station.tap = lambda msg, sysid, incoming: tlog.write(msg, TLOG_EPOCH_S + world.t_s)
    try:
        reason = fly(world, duration_s, progress)
    finally:
        if tlog is not None:
            tlog.close()
    result = RunResult(reason, world.t_s, time.perf_counter() - wall0)
    failsafes = [{"sysid": sysid, "t_s": round(t, 3),
                  "action": text.rsplit(" ", 1)[-1]}
                 for sysid, v in world.vehicles.items() for t, text in v.events
                 if text.startswith("Failsafe")]
    series = recorder.arrays()
    record = metrics_record(scenario, kind, "sim", seed, result, series, world.station,
                            sorted(failsafes, key=lambda e: (e["t_s"], e["sysid"])))
    record["truth"] = truth_metrics(series, scenario)
    if out_dir is not None:
        recorder.save(out_dir / "series.npz")
        write_json_atomic(out_dir / "metrics.json", record)
        if report:
            write_report(out_dir, scenario_path)
    return record


def truth_metrics(series: dict, scenario) -> dict | None:
    """The formation-change, slot, separation and obstacle metrics of the plants' truth."""
    truth = truth_series(series)
    if truth is None:
        return None
    m = compute_metrics(truth, scenario)
    return _rounded({k: m[k] for k in ("formation_change", "slot_error", "min_separation_m",
                                        "min_obstacle_distance_m", "safety_violations")})


def run(args) -> int:
    scenario = load_scenario(args.scenario)
    kind = args.controller or scenario.guidance.controller
    out = Path(args.out or f"runs/{scenario.name}-{kind}-{time.strftime('%Y%m%d-%H%M%S')}")
    limit = args.duration or scenario.route.time_limit_s
    progress = None
    bar = None
    if not args.quiet:
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        bar = Progress(TextColumn("[bold]sim[/] {task.fields[scn]}"), BarColumn(),
                       TextColumn("t={task.completed:6.1f}/{task.total:.0f} s"),
                       TextColumn("{task.fields[err]}"), TimeElapsedColumn())
        task = bar.add_task("sim", total=limit, scn=scenario.name, err="")
        bar.start()

        def progress(world):
            err = world.station.last_errors[:, :3]
            worst = float(np.nanmax(np.abs(err))) if np.isfinite(err).any() else 0.0
            bar.update(task, completed=world.t_s, err=f"max offset error {worst:6.1f} m")
    try:
        record = simulate(args.scenario, args.controller, args.apf, args.seed, out, args.duration,
                          progress, report=not args.no_report, link_profile=args.link_profile)
    finally:
        if bar is not None:
            bar.stop()
    rt = record["sim_time_s"] / max(record["wall_time_s"], 1e-9)
    print(f"{record['end_reason']} at t={record['sim_time_s']:.1f} s, {rt:.1f}x real time; "
          f"safety violations: {len(record['safety_violations'])}; run folder {out}")
    return 0
