"""`formation compare SCENARIO`: fly PID, FC and AFFC and set Table 7 beside the paper's.

Each controller is flown with :func:`tools.runtime.lockstep.simulate` (lockstep, same seed), one after
another, into ``DIR/<controller>/`` with its own report; then ``DIR/compare.md`` gets Table 7 for
Follower 2 (ours for pid/fc/affc beside the paper's, the best of ours per metric marked), the
other followers' values, safety per controller, and ``DIR/compare_follower2_response.png``
overlays the three Follower 2 dx/dy error responses.

``--family FILE`` flies a held-out family instead (:mod:`tools.compare.family`); ``--tuning
DIRS --data DATA_DIR`` alone writes a data set of tunings only, flying nothing; ``--from
DATA_DIR`` renders a committed data set's tables and figures without flying
(:mod:`tools.compare.evidence`).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from matplotlib.figure import Figure

from mission.atomicio import write_text_atomic
from mission.cliargs import CONTROLLERS, add_flight_args

from tools.report import plots
from tools.report.run_report import safety_verdict, write_report
from tools.report.data import (CONTROLLER_NAMES, METRICS, PAPER_TABLE7, RunData, fmt, load_run,
                          md_table)

WINNER = "🏆"


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "compare", help="fly pid, fc and affc on a scenario and compare them with the paper",
        description="Fly SCENARIO in lockstep with each follower controller (pid, fc, affc; same "
                    "seed), write each run folder with its report under DIR/<controller>/, and "
                    "DIR/compare.md with Table 7 for Follower 2 beside the paper's values. Or: "
                    "--family FILE flies a held-out family; --tuning DIR... --data DATA_DIR "
                    "writes a data set of tunings only (the in-sample record), flying nothing; "
                    "--from DATA_DIR renders a data set.")
    p.add_argument("scenario", nargs="?",
                   help="scenario YAML (e.g. config/missions/paper_wedge.yaml); or --family, "
                        "--tuning or --from")
    p.add_argument("--family", metavar="FILE",
                   help="instead of one scenario: fly every condition and scenario of a "
                        "held-out family (config/evaluation/heldout.yaml) with each controller "
                        "over many seeds on the campaign engine into DIR/<condition>/<scenario>/, "
                        "write the data set (DIR/data/ or --data) and render from it the "
                        "statistics (medians with bootstrap intervals, paired differences, "
                        "Wilcoxon and Holm-adjusted p, success rates, the verdict over "
                        "scenarios) to DIR/compare.md, DIR/stats.json and the figures")
    p.add_argument("--from", dest="from_data", metavar="DATA_DIR",
                   help="instead of flying: render compare.md, stats.json and the figures of a "
                        "data set (docs/results/data/<family>/) into --out, deterministically")
    p.add_argument("--data", metavar="DATA_DIR",
                   help="with --family: where the data set goes (default DIR/data); with "
                        "--tuning alone: the tuning set's folder (required)")
    p.add_argument("--publish", action="store_true",
                   help="with --from: also write the rendered section into the page and the "
                        "figures into the folder the data set's manifest names (outputs)")
    p.add_argument("--seeds", type=int, metavar="N",
                   help="with --family: seeds 0..N-1 (default: the family file's)")
    p.add_argument("--limit", type=int, metavar="N",
                   help="with --family: fly at most N runs now, in the family's order, and write "
                        "the data set with what is flown; the runs of an existing --data set "
                        "flown with this checkout's flight code are kept, not flown again "
                        "(docs/tuning.md, \"Evidence\"), so a family can be flown over several "
                        "sittings")
    p.add_argument("--workers", type=int, metavar="N",
                   help="with --family: LocalCluster worker processes (default one per core)")
    p.add_argument("--scheduler", metavar="ADDR",
                   help="with --family: a running Dask scheduler (tcp://HOST:8786)")
    p.add_argument("--tuning", nargs="+", metavar="DIR",
                   help="tuning folders (formation tune, searches or --score-only): with "
                        "--family their training-set figures go beside the held-out ones; "
                        "without it they make a data set of tunings only in --data DATA_DIR "
                        "(no run flown; its page, by default docs/results/<DATA_DIR's name>.md, "
                        "gets the in-sample section with --from DATA_DIR --publish), rendered "
                        "into --out if given")
    add_flight_args(p, "seed", "duration", "apf")
    p.add_argument("--out", metavar="DIR",
                   help="output folder (default runs/compare-<scenario>-<time>)")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    from mission.scenario import load_scenario

    if args.from_data:
        return render_data(args)
    if args.family:
        from tools.compare.family import compare_family
        from tools.tuning.protocol import load_family

        fam = load_family(args.family)
        out = Path(args.out or f"runs/compare-{fam.name}-{time.strftime('%Y%m%d-%H%M%S')}")
        path = compare_family(args.family, out, seeds=args.seeds, workers=args.workers,
                              scheduler=args.scheduler, show_progress=not args.quiet,
                              tune_dirs=args.tuning or (), data_dir=args.data,
                              limit=args.limit)
        print(f"comparison: {path}")
        return 0
    if args.tuning:
        return write_tuning_data(args)
    if not args.scenario:
        print("formation compare: a SCENARIO, --family FILE, --tuning DIR... --data DATA_DIR "
              "or --from DATA_DIR")
        return 2

    scenario = load_scenario(args.scenario)
    out = Path(args.out or f"runs/compare-{scenario.name}-{time.strftime('%Y%m%d-%H%M%S')}")
    path = compare(args.scenario, out, seed=args.seed, duration_s=args.duration, apf=args.apf,
                   show_progress=not args.quiet)
    print(f"comparison: {path}")
    return 0


def write_tuning_data(args) -> int:
    """``--tuning DIR... --data DATA_DIR`` (no --family): write a data set of the tunings alone,
    flying nothing (and render it into ``--out`` if given)."""
    from tools.compare.evidence import render_from, write_tuning_set

    if args.scenario or not args.data:
        print("formation compare --tuning DIR...: with --family FILE, or alone with --data "
              "DATA_DIR (no SCENARIO)")
        return 2
    try:
        data = write_tuning_set(Path(args.data), [Path(d) for d in args.tuning])
    except (ValueError, FileNotFoundError) as exc:
        print(f"formation compare: {exc}")
        return 2
    print(f"data set: {data} (tunings only); render it with formation compare --from {data}")
    if args.out:
        print(f"comparison: {render_from(data, Path(args.out))}")
    return 0


def render_data(args) -> int:
    """``--from DATA_DIR``: render a data set into ``--out`` (and its pages with --publish)."""
    from tools.compare.evidence import publish, render_from

    if not (args.out or args.publish):
        print("formation compare --from DATA_DIR: --out OUT and/or --publish")
        return 2
    if args.out:
        print(f"comparison: {render_from(Path(args.from_data), Path(args.out))}")
    if args.publish:
        print(f"published: {publish(Path(args.from_data))}")
    return 0


def compare(scenario_path: str | Path, out_dir: str | Path, seed: int = 0,
            duration_s: float | None = None, apf: str | None = None,
            show_progress: bool = True, controllers=CONTROLLERS) -> Path:
    """Fly every controller, write the run folders, reports and compare.md; return its path."""
    from mission.scenario import load_scenario

    from tools.runtime.executor import Backend, Executor
    from tools.runtime.lockstep import simulate

    scenario = load_scenario(scenario_path)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    limit = duration_s or scenario.route.time_limit_s
    bar = None
    if show_progress:
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        bar = Progress(TextColumn("[bold]{task.fields[ctrl]:>4}[/]"), BarColumn(),
                       TextColumn("t={task.completed:6.1f}/{task.total:.0f} s"),
                       TextColumn("{task.fields[note]}"), TimeElapsedColumn())
        tasks = {c: bar.add_task(c, total=limit, ctrl=c, note="waiting", start=False)
                 for c in controllers}
        bar.start()
    runs: dict[str, RunData] = {}

    def fly(c: str) -> dict:
        progress = None
        if bar is not None:
            task = tasks[c]
            bar.start_task(task)
            bar.update(task, note="flying")

            def progress(world, task=task):
                bar.update(task, completed=world.t_s)

        record = simulate(scenario, c, apf, seed, out_dir / c, duration_s, progress)
        if bar is not None:
            bar.update(tasks[c], note="writing report")
        write_report(out_dir / c, scenario)
        runs[c] = load_run(out_dir / c, scenario)
        if bar is not None:
            bar.update(tasks[c], total=record["sim_time_s"], completed=record["sim_time_s"],
                       note=f"{record['end_reason']}, {safety_verdict(record).split()[0]}")
            bar.stop_task(tasks[c])
        return record

    try:  # serially: the three flights share the progress display
        Executor(Backend.SERIAL).map(fly, controllers)
    finally:
        if bar is not None:
            bar.stop()
    figure = overlay_figure(runs, out_dir / "compare_follower2_response.png")
    text = render_compare(runs, scenario_path, seed, duration_s, apf, figure)
    return write_text_atomic(out_dir / "compare.md", text)


def overlay_figure(runs: dict[str, RunData], path: Path) -> Path | None:
    """The three Follower 2 dx/dy responses on one figure."""
    fig = Figure(figsize=(13, 8), layout="constrained")
    axs = fig.subplots(2, 2, sharex=True)
    drawn = False
    label = None
    for i, (c, r) in enumerate(runs.items()):
        sysid = r.focus()
        if sysid is None:
            continue
        label = r.label(sysid)
        m = (r.metrics.get("formation_change") or {}).get(str(sysid), {})
        tags = "; ".join(f"{ax} t_r {fmt(m.get(ax, {}).get('rise_time_s'), 1)}, "
                         f"t_s {fmt(m.get(ax, {}).get('settling_time_s'), 1)}"
                         for ax in ("dx", "dy"))
        drawn |= plots.draw_response(axs, r, sysid, plots.CONTROLLER_COLORS.get(c, f"C{i}"),
                                     f"{CONTROLLER_NAMES.get(c, c)} ({tags} s)", guides=not drawn,
                                     marker_labels=False)
    if not drawn:
        return None
    plots.finish_response_axes(fig, axs, f"{label}: offset error after the formation change, "
                                         "PID vs FC vs AFFC (dotted: t_r, dashed: t_s)")
    return plots.save_figure(fig, path)


def _best(values: list[float | None]) -> set[int]:
    """Indices of the smallest defined value(s) (all four metrics: lower is better)."""
    ok = [(abs(v) if v is not None else None) for v in values]
    defined = [v for v in ok if v is not None]
    if not defined:
        return set()
    low = min(defined)
    best = {i for i, v in enumerate(ok) if v is not None and abs(v - low) <= 1e-9 + 1e-6 * low}
    return set() if len(best) == len(values) > 1 else best  # a tie across all: no winner


def _fc(r: RunData, sysid) -> dict:
    return (r.metrics.get("formation_change") or {}).get(str(sysid), {})


def render_compare(runs: dict[str, RunData], scenario_path, seed, duration_s, apf,
                   figure: Path | None) -> str:
    ctrls = list(runs)
    names = [CONTROLLER_NAMES.get(c, c) for c in ctrls]
    first = next(iter(runs.values()))
    focus = first.focus()
    out = [f"# Controller comparison: {first.metrics.get('scenario', scenario_path)}",
           md_table(["", ""], [["scenario", f"`{scenario_path}`"], ["seed", str(seed)],
                               ["duration", fmt(duration_s, 0, " s") if duration_s else
                                "scenario's end condition"],
                               ["APF", apf or "scenario's"],
                               ["runs", ", ".join(f"[{c}]({c}/report.md)" for c in ctrls)]], "ll")]
    if focus is None:
        out.append("No followers: nothing to compare.")
        return "\n\n".join(out) + "\n"
    rows = []
    for axis in ("dx", "dy"):
        for key, label in METRICS:
            vals = [_fc(runs[c], focus).get(axis, {}).get(key) for c in ctrls]
            best = _best(vals)
            row = [label, axis]
            for i, c in enumerate(ctrls):
                cell = fmt(vals[i])
                row.append(f"**{cell}** {WINNER}" if i in best and len(ctrls) > 1 else cell)
                p = PAPER_TABLE7.get(c, {}).get(axis, {}).get(key)
                row.append(f"*{fmt(p)}*" if p is not None else "n/a")
            rows.append(row)
    heads = ["metric", "axis"]
    for n in names:
        heads += [f"{n} ours", f"{n} paper"]
    note = ""
    if first.metrics.get("scenario") != "paper_wedge":
        note = ("\n\n*The paper's columns are for its own scenario (paper_wedge); here they are "
                "for orientation only.*")
    out.append(f"## Table 7: {first.label(focus)} after the formation change\n\nOurs beside the "
               f"paper's for each controller; {WINNER} marks the best of ours per metric (lower is "
               "better for all four). A dash: undefined (no step, never reached, not settled "
               "within 100 s, or the run too short)." + note + "\n\n"
               + md_table(heads, rows, "ll" + "r" * (len(heads) - 2)))
    others = [s for s in sorted(first.followers) if s != focus]
    if others:
        rows = []
        for s in others:
            for axis in ("dx", "dy", "dh"):
                for key, label in METRICS:
                    vals = [_fc(runs[c], s).get(axis, {}).get(key) for c in ctrls]
                    if all(v is None for v in vals):
                        continue
                    best = _best(vals)
                    rows.append([first.label(s), axis, label] + [
                        f"**{fmt(v)}**" if i in best and len(ctrls) > 1 else fmt(v)
                        for i, v in enumerate(vals)])
        out.append("## Other followers\n\nBold: the best of ours per row. Rows where every "
                   "controller is undefined are left out.\n\n"
                   + (md_table(["follower", "axis", "metric"] + names, rows, "lll" + "r" * len(names))
                      if rows else "Every metric undefined (run too short?)."))
    rows = []
    for c, n in zip(ctrls, names):
        m = runs[c].metrics
        sep = m.get("min_separation_m") or {}
        dmin = [d for per in (m.get("min_obstacle_distance_m") or {}).values()
                for d in per.values() if d is not None]
        rows.append([n, f"`{m.get('end_reason')}`", fmt(m.get("sim_time_s"), 1),
                     safety_verdict(m), fmt(min([v for v in sep.values() if v is not None],
                                                default=None), 0),
                     fmt(min(dmin, default=None), 0), str(len(m.get("failsafe_events") or []))])
    out.append("## Safety per controller\n\n" + md_table(
        ["controller", "end reason", "sim time (s)", "safety", "min separation (m)",
         "min obstacle distance (m)", "failsafes"], rows, "llrlrrr"))
    if figure is not None:
        out.append(f"## Follower 2 responses\n\n![Follower 2 responses]({figure.name})")
    return "\n\n".join(out) + "\n"
