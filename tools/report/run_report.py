"""`formation report RUN_DIR`: report.md with the paper's Tables 7-9 beside ours, and the plots.

Reads a run folder (docs/model.md, "metrics.json": series.npz), finds its scenario (``--scenario``,
``RUN_DIR/scenario.yaml``, or the scenario name under ``config/missions/``) and writes
``RUN_DIR/report.md`` and the PNGs of :mod:`tools.report.plots` (the paper's Figures 7-14). Tables come
from metrics.json (computed by :mod:`gcs.metrics`); a dash marks a null metric. Every file is
written atomically. ``formation sim``/``run`` call :func:`write_report` at the end of a run.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from mission.atomicio import write_text_atomic

from tools.report import plots
from tools.report.data import (CONTROLLER_NAMES, METRICS, PAPER_OBSTACLE, PAPER_SEPARATION,
                          PAPER_TABLE7, RECOMPUTED_KEYS, RunData, fmt, load_run, md_table)

AXES = ("dx", "dy", "dh")


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "report", help="write report.md and plots for a run folder",
        description="Write RUN_DIR/report.md (header, the paper's Tables 7, 8 and 9 beside ours, "
                    "safety, failsafes, link statistics) and PNG plots matching the paper's "
                    "Figures 7-14, from RUN_DIR/metrics.json and series.npz.")
    p.add_argument("run_dir", metavar="RUN_DIR", help="run folder of `formation sim` or `run`")
    p.add_argument("--scenario", metavar="FILE",
                   help="scenario YAML the run flew (default: RUN_DIR/scenario.yaml, else the "
                        "scenario name in metrics.json under config/missions/)")
    p.add_argument("--recompute", action="store_true",
                   help="report the formation-change, separation and obstacle metrics "
                        "recomputed from series.npz by the current gcs.metrics instead of "
                        "metrics.json's (metrics.json is left as it is)")
    p.add_argument("--against", metavar="SIM_DIR",
                   help="also write RUN_DIR/against.md: the run's agreement with `formation sim` "
                        "of the same scenario in SIM_DIR over the whole flight (per follower: "
                        "RMS difference of the slot-error series, bank-command sign changes per "
                        "minute, formation-change t_r / t_s)")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    try:
        path = write_report(args.run_dir, args.scenario, recompute=args.recompute)
    except FileNotFoundError as exc:
        print(f"formation report: {exc}", file=sys.stderr)
        return 2
    print(f"report: {path}")
    if args.against:
        from tools.report.against import after_join_s, agreement, write_against

        try:
            path = write_against(args.run_dir, args.against, args.scenario)
            windows = [("whole flight", None)]
            start = after_join_s(load_run(args.run_dir, args.scenario))
            if start is not None:
                windows.append((f"from t={start:g} s", start))
            for name, t0 in windows:
                for sysid, f in agreement(args.run_dir, args.against, args.scenario, t0).items():
                    print(f"against sim, {name}: sysid {sysid}: slot-error RMS difference "
                          f"{fmt(f['rms_3d_m'])} m (x {fmt(f['rms_e_x_m'])}, y "
                          f"{fmt(f['rms_e_y_m'])}, z {fmt(f['rms_e_z_m'])}); bank sign "
                          f"changes/min run {fmt(f['bank_sign_changes_per_min_run'], 1)}, "
                          f"sim {fmt(f['bank_sign_changes_per_min_sim'], 1)}")
        except (FileNotFoundError, ValueError) as exc:
            print(f"formation report: {exc}", file=sys.stderr)
            return 2
        print(f"against: {path}")
    return 0


def write_report(run_dir: str | Path, scenario=None, recompute: bool = False) -> Path:
    """Write ``run_dir/report.md`` and its PNGs; return the report's path.

    ``scenario``: the scenario (path or :class:`~mission.scenario.Scenario`) if it is not found
    from the run folder. ``recompute``: tables from :mod:`gcs.metrics` run again on the series
    rather than from metrics.json; without it, a mismatch is noted in the header.
    """
    data = load_run(run_dir, scenario)
    fresh = data.recomputed()
    stale = data.stale_keys(fresh)
    if recompute and fresh is not None:
        data.metrics.update({k: fresh[k] for k in RECOMPUTED_KEYS})
        note = "tables recomputed from series.npz by the current `gcs.metrics`" + (
            f" (metrics.json differs in {', '.join(stale)})" if stale else "")
    elif stale:
        note = (f"metrics.json differs from `gcs.metrics` recomputed on series.npz in "
                f"{', '.join(stale)} (written by an older version?); tables show metrics.json, "
                "`formation report --recompute` shows the recomputed values")
    else:
        note = ""
    figures = plots.all_figures(data, data.run_dir)
    text = render_markdown(data, figures, note)
    return write_text_atomic(data.run_dir / "report.md", text)


# -- markdown -----------------------------------------------------------------------------------
def render_markdown(run: RunData, figures: list[tuple[str, Path]], note: str = "") -> str:
    parts = [header(run, note), table7_focus(run), table7_all(run), table8(run), table9(run),
             safety(run), failsafes(run), links(run), figures_section(run, figures)]
    return "\n\n".join(p for p in parts if p) + "\n"


def safety_verdict(m: dict) -> str:
    v = m.get("safety_violations") or []
    if not v:
        return "PASS (no separation or obstacle violation)"
    kinds = sorted({x.get("kind", "?") for x in v})
    return f"FAIL ({len(v)} violation{'s' * (len(v) != 1)}: {', '.join(kinds)})"


def header(run: RunData, note: str = "") -> str:
    m = run.metrics
    ctrl = m.get("controller")
    sim, wall = m.get("sim_time_s"), m.get("wall_time_s")
    rt = f" ({sim / wall:.1f}× real time)" if sim and wall else ""
    rows = [["scenario", f"`{m.get('scenario', '?')}`"],
            ["controller", CONTROLLER_NAMES.get(ctrl, str(ctrl))],
            ["mode", str(m.get("mode", "?"))], ["seed", str(m.get("seed", "?"))],
            ["simulation time", fmt(sim, 1, " s")], ["wall time", fmt(wall, 1, " s") + rt],
            ["end reason", f"`{m.get('end_reason', '?')}`"],
            ["safety", f"**{safety_verdict(m)}**"]]
    if m.get("apf_mode") or m.get("apf"):
        rows.insert(2, ["APF mode", str(m.get("apf_mode") or m.get("apf"))])
    if run.scenario is None:
        rows.append(["note", "scenario file not found: no obstacles or nominal slots in the plots"])
    if note:
        rows.append(["metrics", note])
    if run.scenario is not None and run.scenario.formation_changes:
        ch = run.scenario.formation_changes[0]
        rows.append(["formation change", f"{run.scenario.initial_formation} → {ch.formation} at "
                                         f"t = {ch.t_s:g} s"])
    return (f"# Formation flight report: {m.get('scenario', '?')}, {CONTROLLER_NAMES.get(ctrl, ctrl)}"
            "\n\n" + md_table(["", ""], rows, "ll"))


def _paper_note(run: RunData) -> str:
    if run.metrics.get("scenario") != "paper_wedge":
        return (f"\n\n*The paper's values are for its scenario (`paper_wedge`, Follower 2 stepping "
                f"+500 m in dx and −500 m in dy at t = 50 s); this run flew "
                f"`{run.metrics.get('scenario')}`, so they are shown for orientation only.*")
    return ""


def _censored_s(run: RunData) -> float | None:
    return run.metrics.get("formation_change_censored_at_s")


def _cell(m: dict, key: str, censored_s: float | None) -> str:
    """A Table 7 cell: the value; a null the censoring left undetermined says so (a metric of
    an axis with a step, or an e_ss), any other null is a dash."""
    v = m.get(key)
    if v is None and censored_s is not None and (key == "steady_state_error_m"
                                                 or m.get("overshoot_pct") is not None):
        return "censored"
    return fmt(v)


def _censor_note(run: RunData) -> str:
    c = _censored_s(run)
    if c is None:
        return ""
    return (f"\n\n**Censored at t = {c:.1f} s:** the avoidance started moving slots (or the "
            "leader) inside the measurement window, so only the samples before it count; a cell "
            "they cannot establish reads *censored* (docs/model.md, \"Formation-change "
            "metrics\").")


def table7_focus(run: RunData) -> str:
    """Table 7 for Follower 2: ours beside the paper's for the same controller."""
    sysid = run.focus()
    if sysid is None:
        return "## Table 7: formation-change response\n\nNo followers in this run."
    ctrl = run.metrics.get("controller")
    paper = PAPER_TABLE7.get(ctrl)
    name = CONTROLLER_NAMES.get(ctrl, str(ctrl))
    fc = (run.metrics.get("formation_change") or {}).get(str(sysid), {})
    headers = ["metric", "ours dx", f"paper {name} dx", "ours dy", f"paper {name} dy"]
    rows = []
    for key, label in METRICS:
        row = [label]
        for axis in ("dx", "dy"):
            row.append(f"**{_cell(fc.get(axis, {}), key, _censored_s(run))}**")
            row.append(fmt(paper[axis][key]) if paper else "n/a")
        rows.append(row)
    return (f"## Table 7: {run.label(sysid)} after the formation change\n\n"
            "Measured from the change command on the offset in the formation's frame: t_r = "
            "first reach of 90 % of the step, t_s = stays within ±2 % of the step, overshoot in % "
            "of the step, e_ss = mean |error| 90-100 s after the change (the paper's [140, 150] s). "
            "A dash: undefined (no step on that axis, never reached, not settled within 100 s, or "
            "the run too short)." + _censor_note(run) + "\n\n" + md_table(headers, rows)
            + _paper_note(run))


def table7_all(run: RunData) -> str:
    fcs = run.metrics.get("formation_change") or {}
    if not fcs:
        return "### Table 7, all followers\n\nNo formation change measured in this run."
    ctrl = run.metrics.get("controller")
    paper = PAPER_TABLE7.get(ctrl)
    focus = run.focus()
    rows = []
    for sysid in sorted(fcs, key=int):
        bold = int(sysid) == focus
        for axis in AXES:
            m = fcs[sysid].get(axis)
            if m is None:
                continue
            cells = [_cell(m, k, _censored_s(run)) for k, _ in METRICS]
            who = run.label(sysid)
            if bold:
                who, cells = f"**{who}**", [f"**{c}**" for c in cells]
            rows.append([who, axis] + cells)
            if bold and paper and axis in paper:
                rows.append([f"*paper, {CONTROLLER_NAMES[ctrl]}, Follower 2*", axis]
                            + [f"*{fmt(paper[axis][k])}*" for k, _ in METRICS])
    return ("### Table 7, all followers (Follower 2 in bold, the paper's row beside it)\n\n"
            + md_table(["follower", "axis"] + [lab for _, lab in METRICS], rows, "llrrrr"))


def _pair_label(run: RunData, pair: str) -> str:
    a, b = pair.split("-")
    return f"{run.label(a, short=True)}–{run.label(b, short=True)} ({pair})"


def table8(run: RunData) -> str:
    sep = run.metrics.get("min_separation_m") or {}
    if not sep:
        return "## Table 8: minimum inter-UAV separation\n\nNo pairs recorded."
    limit = run.scenario.min_separation_m if run.scenario else 100.0
    pairs = sorted(sep, key=lambda p: tuple(int(x) for x in p.split("-")))
    smallest = min(sep, key=lambda p: sep[p] if sep[p] is not None else float("inf"))
    rows = []
    for p in pairs:
        d = sep[p]
        ours = fmt(d, 0)
        if p == smallest:
            ours = f"**{ours}** (smallest)"
        ok = "—" if d is None else ("yes" if d >= limit else "**NO**")
        paper = f"{PAPER_SEPARATION[1]:.0f} (paper's smallest)" if p == PAPER_SEPARATION[0] else ""
        rows.append([_pair_label(run, p), ours, ok, paper])
    return (f"## Table 8: minimum inter-UAV separation (m, 3-D)\n\nLimit {limit:g} m. The paper "
            f"reports its smallest pair, F2–F4, at {PAPER_SEPARATION[1]:.0f} m; ours is "
            f"{_pair_label(run, smallest)} at {fmt(sep[smallest], 0)} m.\n\n"
            + md_table(["pair", "ours", f"≥ {limit:g} m", "paper"], rows, "lrcr"))


def table9(run: RunData) -> str:
    dist = run.metrics.get("min_obstacle_distance_m") or {}
    if not dist:
        return "## Table 9: minimum UAV-obstacle distance\n\nNo obstacles in this scenario."
    safe = {o.number: o.safe_distance_m for o in run.obstacles()}
    kinds = {o.number: ("moving" if o.moving else "static") for o in run.obstacles()}
    obs = sorted(dist, key=int)
    rows, best = [], (float("inf"), None, None)
    for sysid in run.sysids or sorted({int(s) for d in dist.values() for s in d}):
        row = [run.label(sysid)]
        for o in obs:
            d = dist[o].get(str(sysid))
            cell = fmt(d, 0)
            if d is not None and d < safe.get(int(o), 30.0):
                cell = f"**{cell} (< safe)**"
            if d is not None and d < best[0]:
                best = (d, sysid, o)
            lead, paper_ob, paper_d = PAPER_OBSTACLE
            if str(sysid) == lead and o == paper_ob:
                cell += f" (paper {paper_d:.0f})"
            row.append(cell)
        rows.append(row)
    heads = ["aircraft"] + [f"obstacle {o}" + (f" ({kinds[int(o)]})" if int(o) in kinds else "")
                            for o in obs]
    ours = (f"{run.label(best[1])} to obstacle {best[2]} at {fmt(best[0], 0)} m"
            if best[1] is not None else "none")
    return ("## Table 9: minimum distance to each obstacle's threat surface (m)\n\n"
            f"The paper's smallest is the Leader to obstacle 3 at {PAPER_OBSTACLE[2]:.0f} m; ours "
            f"is {ours}. Safe distance: "
            + (", ".join(f"obstacle {k} {v:g} m" for k, v in sorted(safe.items())) or "unknown")
            + ".\n\n" + md_table(heads, rows))


def safety(run: RunData) -> str:
    v = run.metrics.get("safety_violations") or []
    if not v:
        return "## Safety violations\n\nNone."
    rows = [[str(x.get("kind", "")), fmt(x.get("t_s"), 1), str(x.get("who", "")),
             fmt(x.get("distance_m"), 1)] for x in v]
    return "## Safety violations\n\n" + md_table(["kind", "t (s)", "who", "distance (m)"], rows,
                                                 "lrlr")


def failsafes(run: RunData) -> str:
    v = run.metrics.get("failsafe_events") or []
    if not v:
        text = "## Failsafe events\n\nNone."
    else:
        rows = [[run.label(x["sysid"]) if "sysid" in x else "?", fmt(x.get("t_s"), 1),
                 str(x.get("action", ""))] for x in v]
        text = "## Failsafe events\n\n" + md_table(["aircraft", "t (s)", "action"], rows, "lrl")
    return text + host_stalls(run)


def host_stalls(run: RunData) -> str:
    """Real-time runs: the host stalls each process's clock slipped over (the simulation paused
    with the host; not link losses: docs/architecture.md, "Time")."""
    hs = run.metrics.get("host_stalls")
    if not hs:
        return ""
    rows = []
    if "gcs" in hs:
        g = hs["gcs"]
        rows.append(["GCS", str(g.get("count", 0)), fmt(g.get("wall_s"), 2), "—"])
    for s, v in sorted((hs.get("vehicles") or {}).items(), key=lambda kv: int(kv[0])):
        rows.append([run.label(s), str(v.get("count", 0)), fmt(v.get("wall_s"), 2),
                     fmt(v.get("sim_s"), 2)])
    return ("\n\n### Host stalls\n\nStalls of the host that paused a process (the simulation "
            "clock slipped: the flight paused with the host; not failsafes).\n\n"
            + md_table(["process", "stalls", "wall time (s)", "simulation time slipped (s)"],
                       rows, "lrrr"))


def links(run: RunData) -> str:
    ls = run.metrics.get("links") or {}
    if not ls:
        return "## Links\n\nNo link statistics."
    rows = [[run.label(s), str(v.get("sent", "—")), str(v.get("received", "—")),
             fmt(v.get("loss_pct"), 2), fmt(v.get("rtt_ms_median"), 1)]
            for s, v in sorted(ls.items(), key=lambda kv: int(kv[0]))]
    return ("## Links (GCS side)\n\n"
            + md_table(["aircraft", "sent", "received", "loss (%)", "median RTT (ms)"], rows))


def figures_section(run: RunData, figures: list[tuple[str, Path]]) -> str:
    if not figures:
        return "## Figures\n\nNo time series (series.npz) in this run folder: no plots."
    out = ["## Figures"]
    if not any("moving obstacle" in c for c, _ in figures):
        out.append("No moving obstacle in this scenario (no Figure 9).")
    for caption, path in figures:
        out.append(f"### {caption}\n\n![{caption}]({path.name})")
    return "\n\n".join(out)
