"""`formation sim SCENARIO`: fly a scenario in lockstep (one process, virtual clock); the run
itself is :func:`tools.runtime.lockstep.simulate`."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from mission.cliargs import add_flight_args
from mission.scenario import load_scenario, with_sensors

from tools.report.run_report import write_report
from tools.route_gate import refuse_route
from tools.runtime.lockstep import simulate


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "sim", help="fly a scenario in lockstep: vehicles + GCS in one process, virtual clock",
        description="Fly SCENARIO with the same vehicle and GCS code as `formation run`, in one "
                    "process on a virtual clock, with in-memory links carrying encoded MAVLink 2 "
                    "bytes. Deterministic for a seed; as fast as the CPU allows. Writes "
                    "metrics.json, series.npz and gcs.tlog to the run folder.")
    p.add_argument("scenario", help="scenario YAML (e.g. config/missions/paper_wedge.yaml)")
    add_flight_args(p, "controller", "apf", "seed", "link_profile", "duration", "sensors")
    p.add_argument("--out", metavar="DIR",
                   help="run folder (default runs/<scenario>-<controller>-<time>)")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.add_argument("--no-report", action="store_true", help="skip report.md and the plots")
    p.add_argument("--force", action="store_true",
                   help="fly a route this formation cannot fly as written (the turns of two "
                        "corners overlap; docs/turns.md, \"Routes\") instead of refusing it")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    scenario = with_sensors(load_scenario(args.scenario), args.sensors)
    if refuse_route(scenario, args.scenario, args.force, "formation sim"):
        return 2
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
        record = simulate(scenario, args.controller, args.apf, args.seed, out, args.duration,
                          progress, link_profile=args.link_profile)
    finally:
        if bar is not None:
            bar.stop()
    if not args.no_report:
        write_report(out, scenario)
    rt = record["sim_time_s"] / max(record["wall_time_s"], 1e-9)
    print(f"{record['end_reason']} at t={record['sim_time_s']:.1f} s, {rt:.1f}x real time; "
          f"safety violations: {len(record['safety_violations'])}; run folder {out}")
    return 0
