"""`formation linktest SCENARIO [--matrix FILE]`: fly a matrix of link impairments.

Each case is one `formation sim` run (lockstep, seeded) with every link, or one aircraft's,
impaired by the same model as `formation linkem` (tools/runtime/impairment.py).
With ``--udp`` each case is a `formation run` instead: real vehicle processes, one
`formation linkem` proxy per impaired link (its clock on the vehicles' simulation time, so the
outages fall at the same moments) and the GCS, over UDP. Per case:
Follower 2's (sysid 3) settling time and steady-state error in dx/dy; RMS and max offset error
of all followers over the tracking window (from 60 s after the formation change to the end,
aircraft whose link is down excluded); minimum separation and obstacle distance; safety
violations; failsafe events; and, for outages, the time to rejoin (all followers' offset errors
below 10 m after the link is back). Writes linktest.md, linktest.json and plots.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from gcs.runfolder import METRICS_JSON, read_metrics, read_series
from mission.atomicio import write_text_atomic
from mission.cliargs import add_flight_args
from mission.configio import config_path, load_yaml, rng, to_mapping
from mission.scenario import load_scenario

from tools.runtime.impairment import DirectionProfile, LinkProfile, LinkProfiles, load_link_profiles
from tools.runtime.executor import Backend, Executor
from tools.runtime.outcome import flatten_metrics, measured_follower_of

REJOIN_M = 10.0
TRACK_AFTER_CHANGE_S = 60.0


@dataclass(frozen=True)
class OutageAxis:
    durations_s: tuple[float, ...] = ()
    who: tuple[str, ...] = ()
    phases: tuple[str, ...] = ()

    def __post_init__(self):
        for w in self.who:
            if w not in ("follower2", "leader", "all"):
                raise ValueError(f"who: expected follower2, leader or all, got {w!r}")
        for p in self.phases:
            if p not in ("formation_change", "obstacles"):
                raise ValueError(f"phases: expected formation_change or obstacles, got {p!r}")


@dataclass(frozen=True)
class Combined:
    latency_s: float = field(default=0.0, metadata=rng(0.0, 60.0))
    loss: float = field(default=0.0, metadata=rng(0.0, 1.0))


@dataclass(frozen=True)
class Matrix:
    latency_s: tuple[float, ...] = ()
    loss: tuple[float, ...] = ()
    burst: tuple[str, ...] = ()
    outages: OutageAxis = OutageAxis()
    combined: tuple[Combined, ...] = ()


@dataclass(frozen=True)
class Case:
    name: str
    kind: str  # latency | loss | burst | outage | combined
    profiles: LinkProfiles
    outage: tuple[str, float, float] | None = None  # (who, start_s, duration_s)
    value: float = 0.0  # the swept quantity (s or fraction) for the plots


def load_matrix(name_or_path: str) -> Matrix:
    p = Path(name_or_path)
    if not p.exists():
        p = config_path("linktest", p.name if p.suffix else f"{p.name}.yaml")
    return load_yaml(Matrix, p)


def _both(d: DirectionProfile) -> LinkProfile:
    return LinkProfile(up=d, down=d)


def phase_time_s(scenario, phase: str) -> float:
    if phase == "formation_change":
        return scenario.formation_changes[0].t_s if scenario.formation_changes else 30.0
    if scenario.static_obstacles:  # 20 s before the leader reaches the first obstacle
        o = min(scenario.static_obstacles, key=lambda o: o.x_m)
        return max(0.0, o.x_m / scenario.route.speed_m_s - 20.0)
    return 120.0


def build_cases(matrix: Matrix, scenario) -> list[Case]:
    cases = []
    for lat in matrix.latency_s:
        cases.append(Case(f"latency {lat * 1000:.0f} ms", "latency",
                          LinkProfiles(default=_both(DirectionProfile(delay_s=lat))), value=lat))
    for loss in matrix.loss:
        cases.append(Case(f"loss {loss * 100:.0f} %", "loss",
                          LinkProfiles(default=_both(DirectionProfile(loss_prob=loss))), value=loss))
    for name in matrix.burst:
        prof = load_link_profiles(name)
        cases.append(Case(f"burst ({name})", "burst", prof,
                          value=prof.default.down.burst.mean_loss() if prof.default.down.burst else 0))
    leader = scenario.leader().sysid
    f2 = scenario.measured_follower()
    for who in matrix.outages.who:
        for phase in matrix.outages.phases:
            t0 = phase_time_s(scenario, phase)
            for dur in matrix.outages.durations_s:
                cut = _both(DirectionProfile(outages_s=((t0, dur),)))
                if who == "all":
                    prof = LinkProfiles(default=cut)
                else:
                    prof = LinkProfiles(aircraft={f2 if who == "follower2" else leader: cut})
                cases.append(Case(f"outage {dur:g} s {who} at {phase}", "outage", prof,
                                  (who, t0, dur), value=dur))
    for c in matrix.combined:
        cases.append(Case(f"{c.latency_s * 1000:.0f} ms + {c.loss * 100:.0f} % loss", "combined",
                          LinkProfiles(default=_both(DirectionProfile(delay_s=c.latency_s,
                                                                      loss_prob=c.loss))),
                          value=c.latency_s))
    return cases


def case_metrics(record: dict, series: dict, scenario, case: Case) -> dict:
    flat = flatten_metrics(record)
    fc = record["formation_change"].get(measured_follower_of(record), {})
    t = series["t"]
    e = np.sqrt(series["e_x"] ** 2 + series["e_y"] ** 2 + series["e_z"] ** 2)
    t_c = scenario.formation_changes[0].t_s if scenario.formation_changes else 0.0
    win = t >= t_c + TRACK_AFTER_CHANGE_S
    ew = e[win]
    finite = ew[np.isfinite(ew)]
    out = {
        "case": case.name, "kind": case.kind, "value": case.value,
        "f2_dx_settling_s": fc.get("dx", {}).get("settling_time_s"),
        "f2_dy_settling_s": fc.get("dy", {}).get("settling_time_s"),
        "f2_dx_ess_m": fc.get("dx", {}).get("steady_state_error_m"),
        "f2_dy_ess_m": fc.get("dy", {}).get("steady_state_error_m"),
        "rms_offset_error_m": float(np.sqrt(np.mean(finite ** 2))) if finite.size else None,
        "max_offset_error_m": float(finite.max()) if finite.size else None,
        "min_separation_m": flat["min_separation_overall_m"],
        "min_obstacle_distance_m": flat["min_obstacle_distance_overall_m"],
        "safety_violations": flat["n_safety_violations"],
        "failsafe_events": flat["n_failsafe_events"],
        "rejoin_s": None,
        "end_reason": flat["end_reason"],
    }
    if case.outage is not None:
        _, start, dur = case.outage
        back = start + dur
        after = t >= back
        ok = np.all(np.nan_to_num(e, nan=1e9) < REJOIN_M, axis=1)
        idx = np.nonzero(after & ok)[0]
        out["rejoin_s"] = float(t[idx[0]] - back) if idx.size else None
    return out


def write_profile(profiles: LinkProfiles, path: Path) -> Path:
    """A case's link profile as a `config/links`-style YAML file (what `formation run` and
    linkem read); it also documents the case in its folder."""
    import yaml


    write_text_atomic(path, yaml.safe_dump(to_mapping(profiles), sort_keys=False))
    return path


def fly_case_sim(scenario_path: str, case: Case, run_dir: Path, controller: str, seed: int,
                 duration_s: float | None) -> dict:
    """One case in `formation sim` (lockstep); returns metrics.json's dict."""
    from tools.runtime.lockstep import simulate

    write_profile(case.profiles, run_dir / "link_profile.yaml")
    return simulate(scenario_path, controller, None, seed, run_dir, duration_s,
                    link_profile=case.profiles)


def fly_case_udp(scenario_path: str, case: Case, run_dir: Path, controller: str, seed: int,
                 duration_s: float | None, speedup: float) -> dict:
    """One case with `formation run`: vehicle processes, linkem proxies and the GCS over UDP."""
    prof = write_profile(case.profiles, run_dir / "link_profile.yaml")
    cmd = [sys.executable, "-m", "tools.cli", "run", scenario_path, "--controller", controller,
           "--seed", str(seed), "--speedup", f"{speedup:g}", "--out", str(run_dir),
           "--link-profile", str(prof)]
    if duration_s is not None:
        cmd += ["--duration", f"{duration_s:g}"]
    with open(run_dir / "run.log", "w") as log:
        subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, check=False)
    if not (run_dir / METRICS_JSON).exists():
        raise RuntimeError(f"linktest --udp: {case.name}: no metrics.json, see {run_dir / 'run.log'}")
    return read_metrics(run_dir)


METRIC_KEYS = ("f2_dx_settling_s", "f2_dy_settling_s", "f2_dx_ess_m", "f2_dy_ess_m",
               "rms_offset_error_m", "max_offset_error_m", "min_separation_m",
               "min_obstacle_distance_m", "safety_violations", "failsafe_events", "rejoin_s",
               "end_reason")


def _fly_and_measure(args: tuple) -> dict:
    """One case's row; a case that cannot be flown (e.g. the mission never gets through a
    50 % lossy link) is a row with its ``error``, never the end of the matrix."""
    scenario_path, case, run_dir, controller, seed, duration_s, udp, speedup = args
    run_dir.mkdir(parents=True, exist_ok=True)
    try:
        if udp:
            record = fly_case_udp(scenario_path, case, run_dir, controller, seed, duration_s,
                                  speedup)
        else:
            record = fly_case_sim(scenario_path, case, run_dir, controller, seed, duration_s)
        series = read_series(run_dir)
        row = case_metrics(record, series, load_scenario(scenario_path), case)
        row["error"] = ""
        return row
    except Exception as exc:  # noqa: BLE001 - reported in the table, the matrix goes on
        row = {"case": case.name, "kind": case.kind, "value": case.value}
        row.update({k: None for k in METRIC_KEYS})
        row["error"] = f"{type(exc).__name__}: {exc}"
        return row


def run_matrix(scenario_path: str, matrix: Matrix, out_dir: Path, controller: str = "affc",
               seed: int = 0, duration_s: float | None = None, show_progress: bool = True,
               udp: bool = False, speedup: float = 1.0, jobs: int = 1) -> list[dict]:
    """Fly every case; ``jobs`` lockstep cases at a time in worker processes (``udp``: one at a
    time, as the vehicles' UDP ports are fixed)."""
    scenario = load_scenario(scenario_path)
    cases = build_cases(matrix, scenario)
    out_dir.mkdir(parents=True, exist_ok=True)
    work = [(scenario_path, case, out_dir / f"case{k:02d}", controller, seed, duration_s, udp,
             speedup) for k, case in enumerate(cases, start=1)]
    rows: list[dict | None] = [None] * len(cases)
    t0 = time.monotonic()

    def done(k: int, row: dict) -> None:
        rows[k] = row
        if show_progress:
            n = sum(r is not None for r in rows)
            what = (f"FAILED ({row['error']})" if row["error"] else
                    f"{row['safety_violations']} violations, F2 e_ss dx "
                    f"{_fmt(row['f2_dx_ess_m'])} m")
            print(f"linktest [{n}/{len(cases)}] {cases[k].name}: {what} "
                  f"({time.monotonic() - t0:.0f} s)", flush=True)

    parallel = jobs > 1 and not udp
    Executor(Backend.PROCESSES if parallel else Backend.SERIAL, workers=jobs).map(
        _fly_and_measure, work, on_result=done)
    _write(out_dir, scenario_path, controller, seed, rows, "udp" if udp else "sim")
    _timelines(out_dir, cases, rows)
    return rows


def _fmt(v) -> str:
    if v is None:
        return "—"
    if isinstance(v, float):
        return f"{v:.2f}" if abs(v) < 1000 else f"{v:.0f}"
    return str(v)


def _write(out_dir: Path, scenario_path: str, controller: str, seed: int, rows: list[dict],
           mode: str = "sim") -> None:

    cols = ["case", "f2_dx_settling_s", "f2_dy_settling_s", "f2_dx_ess_m", "f2_dy_ess_m",
            "rms_offset_error_m", "max_offset_error_m", "min_separation_m",
            "min_obstacle_distance_m", "safety_violations", "failsafe_events", "rejoin_s"]
    head = ["case", "F2 t_s dx (s)", "F2 t_s dy (s)", "F2 e_ss dx (m)", "F2 e_ss dy (m)",
            "RMS err (m)", "max err (m)", "min sep (m)", "min obst (m)", "violations",
            "failsafes", "rejoin (s)"]
    lines = [f"# Link test: {Path(scenario_path).name}, {controller}, seed {seed}, "
             f"{'formation run over UDP through linkem' if mode == 'udp' else 'formation sim'}",
             "",
             "Tracking window: from 60 s after the formation change to the end; rejoin: all "
             f"followers within {REJOIN_M:g} m of their slots after the link is back.", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        lines.append("| " + " | ".join(_fmt(r[c]) for c in cols) + " |")
    failed = [r for r in rows if r.get("error")]
    if failed:
        lines += ["", "Cases that could not be flown:", ""]
        lines += [f"- {r['case']}: {r['error']}" for r in failed]
    write_text_atomic(out_dir / "linktest.md", "\n".join(lines) + "\n")
    write_text_atomic(out_dir / "linktest.json", json.dumps(rows, indent=2) + "\n")
    _plots(out_dir, rows)


def _plots(out_dir: Path, rows: list[dict]) -> None:
    from matplotlib.figure import Figure

    from tools.report.plots import save_figure

    fig = Figure(figsize=(11, 4))
    for ax, kind, label in ((fig.add_subplot(1, 2, 1), "latency", "one-way latency (ms)"),
                            (fig.add_subplot(1, 2, 2), "loss", "loss (%)")):
        sel = [r for r in rows if r["kind"] == kind and r["rms_offset_error_m"] is not None]
        if not sel:
            ax.set_visible(False)
            continue
        scale = 1000.0 if kind == "latency" else 100.0
        xs = [r["value"] * scale for r in sel]
        ax.plot(xs, [r["rms_offset_error_m"] for r in sel], "o-", label="RMS offset error")
        ax.plot(xs, [r["max_offset_error_m"] for r in sel], "s--", label="max offset error")
        ax.set_xlabel(label)
        ax.set_ylabel("offset error (m)")
        ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.suptitle("Formation offset error vs link quality (tracking window)")
    save_figure(fig, out_dir / "linktest_error.png")


def _timelines(out_dir: Path, cases: list[Case], rows: list[dict]) -> None:
    """Event timelines of the outage cases: each follower's offset error, the outage shaded,
    the failsafe events and the rejoin marked."""
    from matplotlib.figure import Figure

    from tools.report.plots import save_figure

    outages = [(k, c) for k, c in enumerate(cases, start=1)
               if c.outage is not None and not rows[k - 1].get("error")]
    if not outages:
        return
    cols = 3
    nrows = (len(outages) + cols - 1) // cols
    fig = Figure(figsize=(5 * cols, 2.8 * nrows))
    for n, (k, case) in enumerate(outages):
        ax = fig.add_subplot(nrows, cols, n + 1)
        d = read_series(out_dir / f"case{k:02d}")
        t = d["t"]
        e = np.sqrt(d["e_x"] ** 2 + d["e_y"] ** 2 + d["e_z"] ** 2)
        for j, sysid in enumerate(d["follower_ids"]):
            ax.plot(t, e[:, j], lw=0.9, label=f"sysid {sysid}")
        _, start, dur = case.outage
        ax.axvspan(start, start + dur, color="red", alpha=0.15, label="outage")
        m = read_metrics(out_dir / f"case{k:02d}")
        for ev in m["failsafe_events"]:
            ax.axvline(ev["t_s"], color="orange", ls=":", lw=1)
        rejoin = rows[k - 1]["rejoin_s"]
        if rejoin is not None:
            ax.axvline(start + dur + rejoin, color="green", ls="--", lw=1, label="rejoined")
        ax.set_yscale("symlog", linthresh=10.0)
        ax.set_xlim(max(0.0, start - 20), min(t[-1], start + dur + 120))
        ax.set_title(case.name, fontsize=9)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("offset error (m)")
        ax.grid(True, alpha=0.3)
        if n == 0:
            ax.legend(fontsize=7)
    fig.suptitle("Outage timelines (failsafe events dotted orange)")
    fig.tight_layout()
    save_figure(fig, out_dir / "linktest_timelines.png")


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("linktest", help="fly a matrix of link latency/loss/outage cases",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenario", help="scenario YAML")
    p.add_argument("--matrix", default="matrix",
                   help="matrix file or name under config/linktest/ (default: matrix; quick: small)")
    add_flight_args(p, "controller", "seed", "duration", "speedup", defaults={"controller": "affc"})
    p.add_argument("--out", metavar="DIR", default=None, help="output folder (default runs/linktest-<scenario>)")
    p.add_argument("--jobs", type=int, default=1,
                   help="lockstep cases flown at once, one process each (default 1; at most "
                        "one per core helps)")
    p.add_argument("--udp", action="store_true",
                   help="fly each case with `formation run`: vehicle processes, one linkem "
                        "proxy per impaired link and the GCS over UDP (real time unless "
                        "--speedup; one case at a time)")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    scenario = load_scenario(args.scenario)
    out = Path(args.out or f"runs/linktest-{scenario.name}")
    if args.jobs < 1 or not args.speedup > 0.0:
        print("formation linktest: --jobs must be >= 1 and --speedup > 0", file=sys.stderr)
        return 2
    rows = run_matrix(args.scenario, load_matrix(args.matrix), out, args.controller, args.seed,
                      args.duration, udp=args.udp, speedup=args.speedup, jobs=args.jobs)
    bad = [r["case"] for r in rows if r["safety_violations"]]
    failed = [r["case"] for r in rows if r.get("error")]
    print(f"linktest: {len(rows)} cases, {len(bad)} with safety violations, {len(failed)} not "
          f"flown; {out / 'linktest.md'}")
    if failed:
        print("  not flown: " + "; ".join(failed))
    if bad:
        print("  violations in: " + "; ".join(bad))
    return 0
