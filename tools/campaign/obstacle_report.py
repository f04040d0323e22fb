"""The obstacle section of `formation campaign-report`: runs with obstacles on the path.

For a campaign whose runs place obstacles (:mod:`tools.campaign.obstacles`), per obstacle case
and formation: the share of runs without a safety violation, the distribution of the minimum
distance to an obstacle's threat surface and of the largest slot error (``slot_error_max_m``:
largest 3-D distance of a follower from its nominal slot after the first 30 s, avoidance
included), as tables and histograms. With ``against`` (another results folder of the same
campaign in another APF mode, ``formation campaign --apf``), both are drawn side by side on
the same draws (runs matched on their inputs).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tools.campaign.results import read_rows

CASES = ("slot_line", "gap_pair", "crossing")
MATCH_KEYS = ("formation", "obstacle_case", "seed", "obstacle_pick", "obstacle_ahead_m",
              "obstacle_offset_m", "obstacle_radius_m", "obstacle_top_m", "obstacle_gap_m",
              "obstacle_speed_m_s", "obstacle_bearing_deg", "obstacle_detect_s", "controller")


def has_obstacles(rows: list[dict]) -> bool:
    """True if any run placed obstacles."""
    return any((r.get("obstacle_case") or "none") != "none" for r in rows)


def _mode(rows: list[dict]) -> str:
    return ", ".join(sorted({str(r.get("apf")) for r in rows}))


def is_safe(r: dict) -> bool:
    """The run finished (status ok) without a safety violation."""
    return r.get("status") == "ok" and bool(r.get("safe"))


def _pct(vals, q) -> str:
    v = [x for x in vals if x is not None]
    return f"{np.percentile(v, q):.0f}" if v else "-"


def _table(rows: list[dict], by: str, keys) -> list[str]:
    lines = [f"| {by} | runs | without violation | min obstacle distance (m): min / 5 % / median "
             "| largest slot error (m): median / 95 % / max |", "|---|---|---|---|---|"]
    for k in keys:
        sel = [r for r in rows if r.get(by) == k]
        if not sel:
            continue
        d = [r.get("min_obstacle_distance_overall_m") for r in sel]
        s = [r.get("slot_error_max_overall_m") for r in sel]
        dv = [x for x in d if x is not None]
        lines.append(f"| {k} | {len(sel)} | {100.0 * sum(map(is_safe, sel)) / len(sel):.1f} % | "
                     f"{(f'{min(dv):.0f}' if dv else '-')} / {_pct(d, 5)} / {_pct(d, 50)} | "
                     f"{_pct(s, 50)} / {_pct(s, 95)} / {_pct(s, 100)} |")
    return lines


REFORM_WITHIN_S = 30.0   # the deviation table's re-form criterion (s after the last threat)


def _truth_first(r: dict, key: str):
    v = r.get(f"truth.{key}")
    return r.get(key) if v is None else v


def deviation_lines(rows: list[dict]) -> list[str]:
    """The deviation table (:mod:`gcs.deviation_metrics`): per (run, follower) the largest
    deviation beyond the required one, pooled; the share of runs with a threat re-formed within
    :data:`REFORM_WITHIN_S`; the smallest separation. Truth where the rows have it."""
    excess, required, ratio = [], [], []
    threats = reformed = 0
    for r in rows:
        pre = "truth.avoidance_deviation." if any(k.startswith("truth.avoidance_deviation.")
                                                  for k in r) else "avoidance_deviation."
        for k, v in r.items():
            if k.startswith(pre) and v is not None:
                name = k[len(pre):]
                if name.endswith(".excess_m") and not name.startswith("max_"):
                    excess.append(v)
                elif name.endswith(".required_m"):
                    required.append(v)
                elif name.endswith(".ratio") and not name.startswith("max_"):
                    ratio.append(v)
        if r.get(pre + "last_threat_t_s") is not None:
            threats += 1
            rs = r.get(pre + "reform_s")
            reformed += rs is not None and rs <= REFORM_WITHIN_S
    if not excess:
        return []
    seps = [_truth_first(r, "min_separation_overall_m") for r in rows]
    seps = [v for v in seps if v is not None]
    return ["| followers x runs | required (m): median / 95 % | largest - required (m): median "
            "/ 95 % / max | largest / required: median | runs with a threat | re-formed within "
            f"{REFORM_WITHIN_S:g} s | smallest separation (m) |", "|---|---|---|---|---|---|---|",
            f"| {len(excess)} | {_pct(required, 50)} / {_pct(required, 95)} | {_pct(excess, 50)} "
            f"/ {_pct(excess, 95)} / {_pct(excess, 100)} | "
            f"{(f'{np.median(ratio):.2f}' if ratio else '-')} | {threats} | "
            f"{(f'{100.0 * reformed / threats:.1f} %' if threats else '-')} | "
            f"{(f'{min(seps):.0f}' if seps else '-')} |"]


def _hist(ax, sets, key: str, label: str) -> None:
    vals = [[r[key] for r in rows if r.get(key) is not None] for rows, _ in sets]
    flat = [v for vs in vals for v in vs]
    if not flat:
        ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
        return
    bins = np.linspace(min(flat), max(flat), 31)
    for vs, (_, name) in zip(vals, sets):
        ax.hist(vs, bins=bins, alpha=0.55, label=f"{name} (n={len(vs)})")
    ax.set_xlabel(label)
    ax.set_ylabel("runs")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)


def obstacle_section(rows: list[dict], out_dir: Path, against: Path | None = None) -> list[str]:
    """Markdown lines (and ``campaign_obstacles.png`` in ``out_dir``) for the obstacle runs."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from tools.report.plots import save_figure

    rows = [r for r in rows if (r.get("obstacle_case") or "none") != "none"]
    sets = [(rows, _mode(rows))]
    other: list[dict] = []
    if against is not None:
        other = [r for r in read_rows(Path(against))
                 if (r.get("obstacle_case") or "none") != "none"]
        sets.append((other, _mode(other)))
    fig = Figure(figsize=(12, 3.6 * len(CASES)))
    for i, case in enumerate(CASES):
        per = [([r for r in rs if r.get("obstacle_case") == case], f"{name}") for rs, name in sets]
        _hist(fig.add_subplot(len(CASES), 2, 2 * i + 1), per, "min_obstacle_distance_overall_m",
              f"{case}: min distance to an obstacle's threat surface (m)")
        _hist(fig.add_subplot(len(CASES), 2, 2 * i + 2), per, "slot_error_max_overall_m",
              f"{case}: largest slot error of any follower (m)")
    fig.tight_layout()
    save_figure(fig, out_dir / "campaign_obstacles.png")
    lines = ["", "## Obstacles on the path", "",
             "Minimum distance to an obstacle's threat surface over every aircraft and "
             "obstacle of a run (the safe distance is 30 m); largest slot error: the largest "
             "3-D distance of any follower from its nominal slot after the first 30 s "
             "(avoidance shifts count as error).", "", "![obstacles](campaign_obstacles.png)", ""]
    for rs, name in sets:
        lines += [f"### APF {name}", ""]
        lines += _table(rs, "obstacle_case", CASES) + [""]
        lines += _table(rs, "formation", sorted({str(r.get("formation")) for r in rs})) + [""]
        dev = deviation_lines(rs)
        if dev:
            lines += ["Deviation against what the geometry required (docs/avoidance.md, "
                      "\"Deviation metrics\"):", ""] + dev + [""]
        low = [r for r in rs if (r.get("obstacle_top_m") or 0.0) < 0.0
               and r.get("obstacle_case") != "crossing"]
        if low:
            lines.append(f"Static obstacles whose top is below the formation (a vertical pass "
                         f"is possible): {len(low)} runs, {sum(map(is_safe, low))} without violation.")
            lines.append("")
        bad = [r for r in rs if not is_safe(r)]
        if bad:
            lines += ["| key | case | formation | status | min obstacle distance (m) | "
                      "min separation (m) |", "|---|---|---|---|---|---|"]
            for r in bad[:40]:
                lines.append(f"| {r.get('key')} | {r.get('obstacle_case')} | {r.get('formation')} "
                             f"| {r.get('status')} | {r.get('min_obstacle_distance_overall_m')} | "
                             f"{r.get('min_separation_overall_m')} |")
            lines.append("")
    if other:
        index = {tuple(r.get(k) for k in MATCH_KEYS): r for r in other}
        pairs = [(r, index.get(tuple(r.get(k) for k in MATCH_KEYS))) for r in rows]
        pairs = [(a, b) for a, b in pairs if b is not None]
        if pairs:
            both = sum(is_safe(a) and is_safe(b) for a, b in pairs)
            only_a = sum(is_safe(a) and not is_safe(b) for a, b in pairs)
            only_b = sum(is_safe(b) and not is_safe(a) for a, b in pairs)
            lines += [f"Paired on the same draws ({len(pairs)} runs): both without violation "
                      f"{both}, only {sets[0][1]} {only_a}, only {sets[1][1]} {only_b}.", ""]
    return lines
