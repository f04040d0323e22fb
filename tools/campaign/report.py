"""`formation campaign-report DIR`: a campaign's results as markdown tables and PNG plots.

Reads DIR/rows.jsonl (the journal, :mod:`tools.campaign.results`) and writes DIR/report.md with:
the headline table (per controller, per latency x loss: success rate and Follower 2's e_ss),
success rate against latency and loss, metric distributions per controller (box plots) and the
sensitivity to turbulence and NDI model mismatch, and for runs with obstacles on the path their
distances and slot errors (:mod:`tools.campaign.obstacle_report`). A run "succeeds" when it finished (status ok)
with no safety violation; failed / timed-out runs count as not successful and are listed.
Follower 2 is each run's measured follower (``measured_follower`` in metrics.json: the second
follower by sysid, sysid 3 in paper_wedge and quick_trio; docs/model.md, "Follower 2").
"""

from __future__ import annotations

import argparse
import math
import os
from collections import defaultdict
from pathlib import Path

import numpy as np

from mission.atomicio import write_text_atomic
from mission.cliargs import CONTROLLER_CHOICES

from tools.campaign.limits_report import is_limits_campaign, limits_section
from tools.campaign.obstacle_report import has_obstacles, obstacle_section
from tools.campaign.results import publish_rows, read_rows
from tools.runtime.outcome import measured_follower_of

BOX_METRICS = (("f2_dx_ess", "F2 dx e_ss (m)"), ("f2_dy_ess", "F2 dy e_ss (m)"),
               ("f2_dx_rise", "F2 dx rise time (s)"), ("f2_dy_rise", "F2 dy rise time (s)"),
               ("min_separation_overall_m", "min separation (m)"),
               ("min_obstacle_distance_overall_m", "min obstacle distance (m)"))
TURBULENCE = ("none", "light", "moderate", "severe")


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "campaign-report", help="markdown + PNG summary of a campaign's results folder",
        description="Write DIR/report.md and PNG plots: success rate (no safety violation) "
                    "against latency and loss, metric distributions per controller, sensitivity "
                    "to turbulence and model mismatch, from DIR/rows.jsonl.")
    p.add_argument("dir", metavar="DIR", help="campaign results folder (`formation campaign --out`)")
    p.add_argument("--against", metavar="DIR2",
                   help="another results folder of the same campaign (e.g. `formation campaign "
                        "--apf paper`): its obstacle distributions drawn beside DIR's; on a "
                        "pop-up map, its runs compared with DIR's draw by draw")
    p.add_argument("--publish", metavar="DEST",
                   help="write DIR's rows, without the columns no report reads, to "
                        "DEST/rows.jsonl and the report there (committed evidence: "
                        "docs/results/data/campaigns/); with --against, DIR2 should be "
                        "a published folder too: its path is kept in DEST/against.txt")
    p.set_defaults(func=run)
    return p


AGAINST_FILE = "against.txt"  # in a published folder: the folder its report was drawn against


def run(args) -> int:
    src = Path(args.dir)
    against = getattr(args, "against", None)
    if getattr(args, "publish", None):
        src = publish_rows(src, Path(args.publish))
        if against is not None:
            # the evidence names its comparison, relative to itself, so that the report can be
            # rendered again from the committed rows alone
            rel = os.path.relpath(Path(against).resolve(), src.resolve())
            write_text_atomic(src / AGAINST_FILE, rel + "\n")
    path = write_campaign_report(src, against)
    print(f"wrote {path}")
    return 0


def _enrich(rows: list[dict]) -> list[dict]:
    for r in rows:
        f2 = measured_follower_of(r)
        r["success"] = r.get("status") == "ok" and bool(r.get("safe"))
        r["controller_name"] = r.get("controller") or r.get("controller_flown") or "?"
        for axis in ("dx", "dy"):
            base = f"formation_change.{f2}.{axis}."
            r[f"f2_{axis}_ess"] = r.get(base + "steady_state_error_m")
            r[f"f2_{axis}_rise"] = r.get(base + "rise_time_s")
    return rows


def _fmt(v, nd=2) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return f"{v:.{nd}f}"


def _median(vals) -> float | None:
    vals = [v for v in vals if v is not None]
    return float(np.median(vals)) if vals else None


def _controllers(rows) -> list[str]:
    found = {r["controller_name"] for r in rows}
    return [c for c in CONTROLLER_CHOICES if c in found] + sorted(found - set(CONTROLLER_CHOICES))


def _headline(rows: list[dict]) -> list[str]:
    lats = sorted({r.get("latency_s") or 0.0 for r in rows})
    losses = sorted({r.get("loss_prob") or 0.0 for r in rows})
    cols = [(lat, loss) for lat in lats for loss in losses]
    head = "| controller | " + " | ".join(f"{lat * 1000:g} ms / {loss * 100:g} %"
                                          for lat, loss in cols) + " |"
    lines = [head, "|---|" + "---|" * len(cols)]
    for c in _controllers(rows):
        cells = []
        for lat, loss in cols:
            sel = [r for r in rows if r["controller_name"] == c and (r.get("latency_s") or 0.0) == lat
                   and (r.get("loss_prob") or 0.0) == loss]
            if not sel:
                cells.append("-")
                continue
            rate = 100.0 * sum(r["success"] for r in sel) / len(sel)
            ess = [_median([r["f2_dx_ess"] for r in sel]), _median([r["f2_dy_ess"] for r in sel])]
            cells.append(f"{rate:.0f} % (n={len(sel)}); e_ss {_fmt(ess[0])} / {_fmt(ess[1])} m")
        lines.append(f"| {c.upper()} | " + " | ".join(cells) + " |")
    return lines


def _rate_by(rows, key) -> dict[str, dict[float, float]]:
    out: dict[str, dict] = defaultdict(dict)
    for c in _controllers(rows):
        groups = defaultdict(list)
        for r in rows:
            if r["controller_name"] == c:
                groups[r.get(key) or 0.0].append(r["success"])
        out[c] = {k: 100.0 * sum(v) / len(v) for k, v in sorted(groups.items())}
    return out


def _plots(rows, out: Path) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from tools.report.plots import save_figure

    made = []
    ctrls = _controllers(rows)
    fig = Figure(figsize=(10, 4))
    for i, (key, label, scale) in enumerate((("latency_s", "one-way latency (ms)", 1000.0),
                                             ("loss_prob", "loss (%)", 100.0))):
        ax = fig.add_subplot(1, 2, i + 1)
        for c, rates in _rate_by(rows, key).items():
            ax.plot([k * scale for k in rates], list(rates.values()), "o-", label=c.upper())
        ax.set_xlabel(label)
        ax.set_ylabel("success rate (%)")
        ax.set_ylim(-5, 105)
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.suptitle("success (finished, no safety violation) against link quality")
    save_figure(fig, out / "campaign_success.png")
    made.append("campaign_success.png")

    fig = Figure(figsize=(12, 7))
    for i, (key, label) in enumerate(BOX_METRICS):
        ax = fig.add_subplot(2, 3, i + 1)
        data = [[r[key] for r in rows if r["controller_name"] == c and r.get(key) is not None]
                for c in ctrls]
        if any(data):
            ax.boxplot([d if d else [np.nan] for d in data], tick_labels=[c.upper() for c in ctrls])
        else:  # e.g. e_ss of runs shorter than the change time + 100 s
            ax.text(0.5, 0.5, "no data (runs too short?)", ha="center", va="center",
                    transform=ax.transAxes)
            ax.set_xticks([])
            ax.set_yticks([])
        ax.set_title(label, fontsize=9)
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    save_figure(fig, out / "campaign_boxplots.png")
    made.append("campaign_boxplots.png")

    fig = Figure(figsize=(10, 4))
    ax = fig.add_subplot(1, 2, 1)
    levels = [t for t in TURBULENCE if any((r.get("turbulence") or "none") == t for r in rows)]
    for c in ctrls:
        ys = []
        for t in levels:
            sel = [r["success"] for r in rows if r["controller_name"] == c
                   and (r.get("turbulence") or "none") == t]
            ys.append(100.0 * sum(sel) / len(sel) if sel else np.nan)
        ax.plot(levels, ys, "o-", label=c.upper())
    ax.set_ylabel("success rate (%)")
    ax.set_xlabel("turbulence")
    ax.set_ylim(-5, 105)
    ax.legend()
    ax.grid(True, alpha=0.3)
    ax = fig.add_subplot(1, 2, 2)
    for c in ctrls:
        pts = [(r.get("effectiveness_scale") or 1.0, r.get("min_separation_overall_m"))
               for r in rows if r["controller_name"] == c and r.get("status") == "ok"]
        pts = [p for p in pts if p[1] is not None]
        if pts:
            ax.scatter(*zip(*pts), s=12, label=c.upper())
    ax.set_xlabel("NDI control effectiveness scale (model / plant)")
    ax.set_ylabel("min separation (m)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    save_figure(fig, out / "campaign_sensitivity.png")
    made.append("campaign_sensitivity.png")
    return made


def _sensitivity_table(rows, key, bins) -> list[str]:
    lines = [f"| {key} | " + " | ".join(c.upper() for c in _controllers(rows)) + " |",
             "|---|" + "---|" * len(_controllers(rows))]
    for label, test in bins:
        cells = []
        for c in _controllers(rows):
            sel = [r for r in rows if r["controller_name"] == c and test(r)]
            if not sel:
                cells.append("-")
                continue
            rate = 100.0 * sum(r["success"] for r in sel) / len(sel)
            sep = _median([r.get("min_separation_overall_m") for r in sel])
            cells.append(f"{rate:.0f} % (n={len(sel)}), min sep {_fmt(sep, 0)} m")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return lines


def write_campaign_report(out_dir: Path, against: Path | None = None) -> Path:
    """Write out_dir/report.md and its PNGs; returns the markdown path. Runs with obstacles on
    the path get :func:`tools.campaign.obstacle_report.obstacle_section` (``against``: a
    second folder drawn beside)."""
    rows = _enrich(read_rows(out_dir))
    if not rows:
        raise FileNotFoundError(f"{out_dir}: no rows (rows.jsonl) to report")
    n = len(rows)
    status = defaultdict(int)
    for r in rows:
        status[r.get("status")] += 1
    names = sorted({r.get("campaign") for r in rows})
    lines = [f"# Campaign report: {', '.join(map(str, names))}", "",
             f"{n} runs: " + ", ".join(f"{v} {k}" for k, v in sorted(status.items())) +
             f"; scenario {', '.join(sorted({str(r.get('scenario')) for r in rows}))}; "
             f"sim duration {', '.join(sorted({str(r.get('duration_s')) for r in rows}))} s; "
             f"project {rows[0].get('project_version')} (config {rows[0].get('config_hash')}).",
             "", "Success = the run finished (status ok) with no safety violation "
             "(separation or obstacle). e_ss = median of Follower 2's steady-state error "
             "(dx / dy); n/a where the runs were too short to measure it.", "",
             "## Headline: success rate and F2 e_ss by latency / loss", ""]
    lines += _headline(rows)
    made = _plots(rows, out_dir)
    lines += ["", "## Success against latency and loss", "", f"![success]({made[0]})", "",
              "## Metric distributions per controller", "", f"![boxplots]({made[1]})", "",
              "| controller | runs | ok | success | median F2 dx / dy e_ss (m) | "
              "median F2 dx / dy rise (s) | median min separation (m) |",
              "|---|---|---|---|---|---|---|"]
    for c in _controllers(rows):
        sel = [r for r in rows if r["controller_name"] == c]
        lines.append(
            f"| {c.upper()} | {len(sel)} | {sum(r.get('status') == 'ok' for r in sel)} | "
            f"{100.0 * sum(r['success'] for r in sel) / len(sel):.0f} % | "
            f"{_fmt(_median([r['f2_dx_ess'] for r in sel]))} / "
            f"{_fmt(_median([r['f2_dy_ess'] for r in sel]))} | "
            f"{_fmt(_median([r['f2_dx_rise'] for r in sel]), 1)} / "
            f"{_fmt(_median([r['f2_dy_rise'] for r in sel]), 1)} | "
            f"{_fmt(_median([r.get('min_separation_overall_m') for r in sel]), 0)} |")
    lines += ["", "## Sensitivity to turbulence and model mismatch", "",
              f"![sensitivity]({made[2]})", ""]
    lines += _sensitivity_table(rows, "turbulence", [
        (t, lambda r, t=t: (r.get("turbulence") or "none") == t) for t in TURBULENCE
        if any((r.get("turbulence") or "none") == t for r in rows)])
    lines += [""]
    lines += _sensitivity_table(rows, "effectiveness_scale", [
        ("< 0.9", lambda r: (r.get("effectiveness_scale") or 1.0) < 0.9),
        ("0.9 - 1.1", lambda r: 0.9 <= (r.get("effectiveness_scale") or 1.0) <= 1.1),
        ("> 1.1", lambda r: (r.get("effectiveness_scale") or 1.0) > 1.1)])
    if has_obstacles(rows):
        lines += obstacle_section(rows, out_dir, None if against is None else Path(against))
    if is_limits_campaign(rows):
        lines += limits_section(rows, out_dir,
                                None if against is None else read_rows(Path(against)))
    bad = [r for r in rows if r.get("status") != "ok"]
    if bad:
        lines += ["", "## Runs that did not finish", "", "| key | controller | status | error |",
                  "|---|---|---|---|"]
        for r in bad[:50]:
            err = str(r.get("error", "")).replace("|", "\\|").replace("\n", " ")[:160]
            lines.append(f"| {r.get('key')} | {r['controller_name']} | {r.get('status')} | {err} |")
    return write_text_atomic(out_dir / "report.md", "\n".join(lines) + "\n")
