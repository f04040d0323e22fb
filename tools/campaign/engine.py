"""`formation campaign CAMPAIGN.yaml`: many `formation sim` runs on dask.distributed.

Each run is one :func:`tools.runtime.lockstep.simulate` in a Dask worker *process* (JSBSim and
the GIL: threads would not run in parallel). By default a :class:`distributed.LocalCluster` with one
single-threaded worker process per core is started for the campaign; ``--scheduler
tcp://HOST:8786`` submits to a running cluster (`dask scheduler` / `dask worker`) instead.

Rows are appended to ``OUT/rows.jsonl`` as runs finish and materialised as ``results.parquet``
and ``results.csv`` (:mod:`tools.campaign.results`). A run that raises or times out is a row with
status ``failed`` / ``timeout``; a worker that dies has its runs rescheduled by the Dask scheduler
on the remaining workers (up to ``distributed.scheduler.allowed-failures`` deaths per run, then a
``failed`` row naming KilledWorker). Resuming: a run whose key (inputs + project fingerprint, see
:mod:`tools.campaign.spec`) already has a row in OUT is not flown again (``--retry-failed`` flies
the failed and timed-out ones again). Docs: docs/campaigns.md.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import logging
import os
import shutil
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from mission.cliargs import add_flight_args

from tools.campaign.results import ResultStore, read_rows
from tools.campaign.spec import RunSpec, campaign_file, expand, load_campaign
from tools.campaign.worker import execute_run
from tools.runtime.executor import Backend, Executor

log = logging.getLogger(__name__)
MATERIALISE_EVERY_S = 5.0


@dataclass
class CampaignSummary:
    """What one invocation did."""

    out_dir: Path
    planned: int = 0
    skipped: int = 0  # done before (resumed)
    flown: int = 0
    ok: int = 0
    failed: int = 0
    timeout: int = 0
    wall_time_s: float = 0.0
    phases: list[dict] = field(default_factory=list)


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive whole number, got {text!r}")
    return value


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "campaign", help="fly many `formation sim` runs on dask.distributed (grid + random)",
        description="Expand CAMPAIGN.yaml (scenario, controllers, parameter grids, random "
                    "distributions, seeds) into runs and fly each as one lockstep sim in a Dask "
                    "worker process. Rows go to OUT/rows.jsonl, results.parquet and results.csv "
                    "as runs finish; runs already in OUT are not flown again. --apf sets the "
                    "avoidance mode of every run instead of the file's `apf`, with the same "
                    "draws (a paired comparison; default folder runs/campaigns/<name>-<apf>).")
    p.add_argument("campaign", help="campaign YAML (e.g. config/campaigns/small.yaml) or a bare "
                                    "name under config/campaigns/")
    p.add_argument("--scheduler", metavar="ADDR",
                   help="submit to a running Dask scheduler (tcp://HOST:8786) instead of "
                        "starting a LocalCluster")
    p.add_argument("--workers", type=int, metavar="N",
                   help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--out", metavar="DIR", help="results folder (default runs/campaigns/<name>)")
    p.add_argument("--retry-failed", action="store_true",
                   help="fly runs whose earlier row is failed or timeout again")
    p.add_argument("--limit", type=int, metavar="N", help="fly at most N of the pending runs")
    p.add_argument("--draws", type=_positive_int, metavar="N",
                   help="fly only the first N random draws of each grid point (the same draws "
                        "as the whole campaign's: a paired subset, e.g. for a second --apf)")
    p.add_argument("--one-worker-first", type=int, metavar="N",
                   help="scaling check: fly the first N pending runs on one worker only, then the "
                        "rest on all workers; writes OUT/throughput.json (runs/s of each phase)")
    add_flight_args(p, "apf")
    p.add_argument("--dry-run", action="store_true", help="list the runs and exit")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    camp = load_campaign(args.campaign)
    apf = getattr(args, "apf", None)
    out = Path(args.out or f"runs/campaigns/{camp.name}" + (f"-{apf}" if apf else ""))
    camp = _overridden(camp, apf, args.draws)
    if args.dry_run:
        runs = expand(camp, campaign_file(args.campaign))
        done = {r["key"] for r in read_rows(out)}
        for spec in runs:
            mark = "done" if spec.key in done else "todo"
            print(f"{spec.index:5d} {spec.key} {mark} {json.dumps(spec.inputs(), default=str)}")
        print(f"{len(runs)} runs, {sum(s.key in done for s in runs)} done in {out}")
        return 0
    s = run_campaign(args.campaign, out, scheduler=args.scheduler, workers=args.workers,
                     retry_failed=args.retry_failed, limit=args.limit, apf=apf, draws=args.draws,
                     one_worker_first=args.one_worker_first, show_progress=not args.quiet)
    print(f"campaign {camp.name}: {s.planned} runs planned, {s.skipped} done before, "
          f"{s.flown} flown now ({s.ok} ok, {s.failed} failed, {s.timeout} timeout) in "
          f"{s.wall_time_s:.1f} s; results in {out}")
    for ph in s.phases:
        print(f"  phase {ph['name']}: {ph['runs']} runs on {ph['workers']} worker(s) in "
              f"{ph['wall_time_s']:.1f} s = {ph['runs_per_s']:.3f} runs/s")
    if len(s.phases) == 2 and s.phases[0]["runs_per_s"] > 0:
        print(f"  speed-up {s.phases[1]['runs_per_s'] / s.phases[0]['runs_per_s']:.2f}x")
    return 0


def _overridden(camp, apf: str | None, draws: int | None):
    """``camp`` with the command line's avoidance mode and number of random draws."""
    if apf:
        camp = dataclasses.replace(camp, apf=apf)
    if draws is not None:
        if draws < 1:
            raise ValueError(f"--draws: expected a positive number of draws, got {draws}")
        camp = dataclasses.replace(camp, random=dataclasses.replace(
            camp.random, draws=min(draws, camp.random.draws)))
    return camp


@contextmanager
def dask_client(scheduler: str | None, workers: int | None):
    """A distributed Client: to ``scheduler``, or to a fresh process-based LocalCluster."""
    from distributed import Client, LocalCluster

    if not log.isEnabledFor(logging.DEBUG):  # dask's INFO chatter would bury the progress bar
        logging.getLogger("distributed").setLevel(logging.WARNING)
    if scheduler:
        client = Client(scheduler, timeout="30s")
        try:
            yield client
        finally:
            client.close()
        return
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=logging.WARNING)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


def failed_row(spec: RunSpec, exc: BaseException) -> dict:
    """The row of a run whose task never returned (its worker died too often, cancelled...)."""
    return {**spec.inputs(), "status": "failed", "error": f"{type(exc).__name__}: {exc}"[:2000],
            "worker": "", "wall_time_s": None, "finished_at": time.time(), **spec.fingerprint}


def warm_up(scenario_data: dict, name: str) -> str:
    """Import the simulator and fly one second, so a worker's first timed run is not its first."""
    from mission.scenario import scenario_from_mapping

    from tools.runtime.lockstep import simulate

    simulate(scenario_from_mapping(scenario_data, name), duration_s=1.0)
    return "warm"


def run_campaign(campaign_path, out_dir: Path, *, scheduler: str | None = None,
                 workers: int | None = None, retry_failed: bool = False, limit: int | None = None,
                 one_worker_first: int | None = None, show_progress: bool = False,
                 on_row=None, apf: str | None = None,
                 draws: int | None = None, skip=None) -> CampaignSummary:
    """Fly the campaign's pending runs; returns a :class:`CampaignSummary` (see module doc).

    ``on_row(row)`` is called on the client after each row is stored (tests use it); ``apf``
    replaces the file's avoidance mode; ``draws`` keeps the first that many random draws;
    ``skip(spec)`` true: the run is not flown (its row is kept elsewhere, e.g.
    :mod:`tools.compare.reuse`).
    """
    campaign_path = campaign_file(campaign_path)
    camp = _overridden(load_campaign(campaign_path), apf, draws)
    runs = expand(camp, campaign_path)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if campaign_path.resolve() != (out_dir / "campaign.yaml").resolve():
        shutil.copyfile(campaign_path, out_dir / "campaign.yaml")
    done = {r["key"]: r for r in read_rows(out_dir)}
    todo = [s for s in runs if s.key not in done
            or (retry_failed and done[s.key].get("status") != "ok")]
    if skip is not None:
        todo = [s for s in todo if not skip(s)]
    if limit is not None:
        todo = todo[:limit]
    summary = CampaignSummary(out_dir, planned=len(runs), skipped=len(runs) - len(todo))
    store = ResultStore(out_dir)
    store.start()
    t0 = time.perf_counter()
    try:
        if todo:
            with dask_client(scheduler, workers) as client:
                _fly(client, camp.name, todo, store, summary, one_worker_first, show_progress,
                     on_row)
    finally:
        store.close()
        store.materialise()
    summary.wall_time_s = time.perf_counter() - t0
    if summary.phases:
        (out_dir / "throughput.json").write_text(json.dumps(summary.phases, indent=2) + "\n")
    return summary


def _fly(client, name, todo, store, summary, one_worker_first, show_progress, on_row) -> None:
    bar = task = None
    if show_progress:
        from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                                   TimeElapsedColumn, TimeRemainingColumn)

        bar = Progress(TextColumn(f"[bold]campaign[/] {name}"), BarColumn(), MofNCompleteColumn(),
                       TextColumn("failed {task.fields[failed]}"), TimeElapsedColumn(),
                       TextColumn("ETA"), TimeRemainingColumn())
        task = bar.add_task("runs", total=len(todo), failed=0)
        bar.start()
    last = time.monotonic()
    rows: list[dict] = []

    def record(_k: int, row: dict) -> None:
        nonlocal last
        store.append(row)
        rows.append(row)
        summary.flown += 1
        status = row.get("status")
        if status == "ok":
            summary.ok += 1
        elif status == "timeout":
            summary.timeout += 1
        else:
            summary.failed += 1
        if bar is not None:
            bar.update(task, advance=1, failed=summary.failed + summary.timeout)
        if on_row is not None:
            on_row(row)
        if time.monotonic() - last > MATERIALISE_EVERY_S:
            store.materialise()
            last = time.monotonic()

    executor = Executor(Backend.DASK, client=client)

    def fly(specs, **submit_options) -> None:
        # a task that never returned (KilledWorker, CancelledError...) is still a row
        executor.map(execute_run, specs, on_result=record, on_error=failed_row,
                     key=lambda s: f"formation-run-{s.key}", **submit_options)

    try:
        if one_worker_first:
            _scaling(client, todo, one_worker_first, summary, fly, rows)
        else:
            fly(todo)
    finally:
        if bar is not None:
            bar.stop()


def _scaling(client, todo, n_first, summary, fly, summary_rows) -> None:
    """Phase 1: the first runs pinned to one worker; phase 2: the rest on every worker.

    Every worker flies a one-second warm-up first (imports, JSBSim load, fuzzy tables), so
    neither phase pays start-up costs the other does not. Each phase's throughput is its runs
    over the wall time from its first submission to its last result."""
    spec0 = todo[0]
    addrs = sorted(client.scheduler_info()["workers"])
    client.run(warm_up, spec0.scenario_data, spec0.scenario_name)  # on every worker
    for name, specs, kw in (("one-worker", todo[:n_first],
                             {"workers": addrs[:1], "allow_other_workers": False}),
                            ("all-workers", todo[n_first:], {})):
        if not specs:
            continue
        t = time.perf_counter()
        load0 = os.getloadavg()[0]
        n0 = len(summary_rows)
        fly(specs, **kw)
        dt = time.perf_counter() - t
        cpu = [r.get("cpu_time_s") for r in summary_rows[n0:] if r.get("cpu_time_s")]
        summary.phases.append({"load_avg_1min_start": load0,
                               "load_avg_1min_end": os.getloadavg()[0],
                               "mean_run_cpu_time_s": round(sum(cpu) / len(cpu), 3) if cpu else None,
                               "mean_run_wall_time_s": round(sum(
                                   r.get("wall_time_s") or 0 for r in summary_rows[n0:])
                                   / max(len(summary_rows) - n0, 1), 3),"name": name, "workers": 1 if kw else len(addrs),
                               "runs": len(specs), "wall_time_s": round(dt, 3),
                               "runs_per_s": round(len(specs) / dt, 4)})
