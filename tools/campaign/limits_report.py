"""The operating-limit section of `formation campaign-report`: pop-up crossing threats.

For a campaign whose crossing movers are pop-up threats (run parameter ``obstacle_detect_s``,
config/campaigns/popup_limits.yaml): each run as a point over (threat speed / formation speed,
warning), safe or not, with the analytic boundary of :mod:`tools.campaign.limits` drawn for a
path through the threat's axis; a table per cell; and every run's side of the boundary
(``inside``: every aircraft hears the threat early enough to move out), so that an unsafe run
inside it stands out.
"""

from __future__ import annotations

import math
from collections import defaultdict
from functools import lru_cache
from pathlib import Path

import numpy as np

from mission.configio import CONFIG_DIR, from_mapping
from mission.scenario import load_scenario
from tools.campaign.limits import Capability, relative_unit, run_inside, warning_needed_s
from tools.campaign.obstacle_report import is_safe
from tools.campaign.obstacles import place_obstacles
from tools.campaign.spec import PARAM_NAMES, RunParams



def is_limits_campaign(rows: list[dict]) -> bool:
    """True if the runs hold pop-up crossing threats."""
    return any(r.get("obstacle_case") == "crossing" and r.get("obstacle_detect_s") is not None
               for r in rows)


@lru_cache(maxsize=8)
def _base(name: str):
    return load_scenario(CONFIG_DIR / "missions" / f"{name}.yaml")


def run_side(row: dict) -> tuple[bool, float]:
    """(inside, slack_s) of a row (:func:`tools.campaign.limits.run_inside`)."""
    scen = place_obstacles(_base(str(row["scenario"])), _params(row))
    lead = scen.leader().initial
    return run_inside(scen, _capability(scen.route.speed_m_s, lead.h_m))


def _params(row: dict) -> RunParams:
    return from_mapping(RunParams, {k: row[k] for k in PARAM_NAMES if row.get(k) is not None},
                        f"row {row.get('key')}")


@lru_cache(maxsize=8)
def _capability(speed_m_s: float, alt_m: float) -> Capability:
    return Capability.of_formation(speed_m_s, alt_m)


def _popup_rows(rows: list[dict]) -> list[dict]:
    return [r for r in rows if r.get("obstacle_case") == "crossing"
            and r.get("obstacle_detect_s") is not None and r.get("status") == "ok"]


def _draw_of(row: dict) -> tuple:
    """What a run drew and flew, its avoidance mode aside: the pairing of two modes' runs (a
    parameter a row lacks counts at its default)."""
    p = _params(row)
    return (row.get("scenario"), *(getattr(p, k) for k in PARAM_NAMES))


def _mover(row: dict):
    """The run's pop-up mover (:class:`mission.scenario.MovingObstacle`)."""
    return place_obstacles(_base(str(row["scenario"])), _params(row)).moving_obstacles[0]


def paired_lines(rows: list[dict], other: list[dict]) -> list[str]:
    """Markdown lines comparing ``rows`` with ``other``, the same campaign flown with another
    avoidance mode (`formation campaign --apf MODE`, possibly ``--draws N``), run by run over
    the draws both flew."""
    mine = {_draw_of(r): r for r in _popup_rows(rows)}
    pairs = [(mine[k], r) for k, r in ((_draw_of(r), r) for r in _popup_rows(other)) if k in mine]
    if not pairs:
        return []
    ours, theirs = pairs[0][0].get("apf"), pairs[0][1].get("apf")
    cells: dict = defaultdict(list)
    for a, b in pairs:
        cells[(a["obstacle_speed_m_s"], a["obstacle_detect_s"])].append((a, b))
    inside = [(a, b) for a, b in pairs if run_side(a)[0]]
    lines = ["", f"### The same draws with `apf: {theirs}`", "",
             f"{len(pairs)} runs flown with both `{ours}` and `{theirs}` avoidance (the same "
             f"draws: `formation campaign --apf {theirs} --draws N`). Inside the boundary: "
             f"{len(inside)} pairs, {sum(is_safe(a) for a, _ in inside)} without violation with "
             f"`{ours}`, {sum(is_safe(b) for _, b in inside)} with `{theirs}`.", "",
             f"| threat speed (m/s) | warning (s) | pairs | without violation, {ours} | "
             f"without violation, {theirs} | only {ours} | only {theirs} |",
             "|---|---|---|---|---|---|---|"]
    for (v, t), sel in sorted(cells.items()):
        sa = [is_safe(a) for a, _ in sel]
        sb = [is_safe(b) for _, b in sel]
        lines.append(f"| {v:g} | {t:g} | {len(sel)} | {sum(sa)} | {sum(sb)} | "
                     f"{sum(x and not y for x, y in zip(sa, sb))} | "
                     f"{sum(y and not x for x, y in zip(sa, sb))} |")
    return lines + [""]


def limits_section(rows: list[dict], out_dir: Path,
                   against: list[dict] | None = None) -> list[str]:
    """Markdown lines (and ``campaign_limits.png`` in ``out_dir``) for the pop-up runs;
    ``against``: the rows of the same campaign flown in another avoidance mode
    (:func:`paired_lines`)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from tools.report.plots import save_figure

    rows = _popup_rows(rows)
    if not rows:
        return []
    base = _base(str(rows[0]["scenario"]))
    speed = base.route.speed_m_s
    cap = _capability(speed, base.leader().initial.h_m)
    movers = [_mover(r) for r in rows]
    sizes: dict = defaultdict(list)  # (emitter, radius, safe distance) -> run indices
    for i, m in enumerate(movers):
        sizes[(m.adsb_emitter, m.radius_m, m.safe_distance_m)].append(i)
    sides = [run_side(r) for r in rows]
    gen = np.random.default_rng(0)  # jitter of the points in their cell, for the eye only
    fig = Figure(figsize=(9, 8))
    ax = fig.add_subplot(1, 1, 1)
    for (inside, _), r in zip(sides, rows):
        x = r["obstacle_speed_m_s"] / speed + gen.uniform(-0.06, 0.06)
        y = r["obstacle_detect_s"] + gen.uniform(-0.6, 0.6)
        if is_safe(r):
            ax.plot(x, y, "o", ms=3, color="tab:green" if inside else "tab:olive", alpha=0.6)
        else:
            # a violation inside the boundary drawn large and on top: it is a defect
            ax.plot(x, y, "x", ms=10 if inside else 6, mew=2.5 if inside else 1.0,
                    zorder=5 if inside else 2, color="black" if inside else "tab:red")
    ks = np.linspace(0.25, 2.2, 80)
    drawn = [r["obstacle_bearing_deg"] for r in rows]  # the crossing angles the runs drew
    bearings = np.linspace(min(drawn), max(drawn), 61)
    shades = ("tab:blue", "tab:purple", "tab:cyan", "tab:gray")
    for n, (emitter, radius, safe) in enumerate(sorted(sizes, key=lambda z: z[1])):
        need = radius + safe
        at90 = [warning_needed_s(cap, *relative_unit(k, math.pi / 2), need) for k in ks]
        worst = [max(warning_needed_s(cap, *relative_unit(k, math.radians(b)), need)
                     for b in bearings) for k in ks]
        colour = shades[n % len(shades)]
        what = f", {radius:.0f} m ({emitter})" if len(sizes) > 1 else ""
        ax.plot(ks, at90, "-", color=colour, label=f"boundary at 90 deg{what}")
        ax.plot(ks, np.minimum(worst, 60.0), "--", color=colour,
                label=f"boundary at the least favourable angle{what}")
    ax.set_title(f"crossing angles drawn {min(drawn):.0f}-{max(drawn):.0f} deg", fontsize=9)
    ax.set_xlabel("threat speed / formation speed")
    ax.set_ylabel("warning: time from first heard to closest approach (s)")
    ax.set_ylim(0, max(r["obstacle_detect_s"] for r in rows) + 4)
    ax.grid(True, alpha=0.3)
    ax.plot([], [], "o", color="tab:green", label="safe, inside its boundary")
    ax.plot([], [], "o", color="tab:olive", label="safe, outside its boundary")
    ax.plot([], [], "x", color="tab:red", label="violation, outside its boundary")
    ax.plot([], [], "x", ms=10, mew=2.5, color="black",
            label="violation, inside its boundary (a defect)")
    # below the axes: inside them it would hide the runs of the longest warning
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2)
    fig.tight_layout()
    save_figure(fig, out_dir / "campaign_limits.png")
    inside = [(r, s) for r, (i, s) in zip(rows, sides) if i]
    outside = [(r, s) for r, (i, s) in zip(rows, sides) if not i]
    cells: dict = defaultdict(list)
    for r, (i, _) in zip(rows, sides):
        cells[(r["obstacle_speed_m_s"], r["obstacle_detect_s"])].append((r, i))
    needs = " / ".join(f"{radius + safe:.0f} m" for _, radius, safe in
                       sorted(sizes, key=lambda z: z[1]))
    by_size = ("; the radius by the mover's ADS-B emitter category, as the station assumes it"
               if len(sizes) > 1 else "")
    lines = ["", "## Operating limits: pop-up crossing threats", "",
             "Each run's mover is heard only `obstacle_detect_s` before it meets its follower's "
             "slot; the boundary is the warning a path through the threat's axis needs to move "
             f"{needs} (its radius and safe distance{by_size}) across the relative velocity, "
             f"after {cap.reaction_s:.2f} s of reaction (docs/avoidance.md, \"Operating "
             "limits\"). A run is inside its boundary when every aircraft is, from its own "
             "geometry.", "",
             "![limits](campaign_limits.png)", "",
             f"Inside the boundary: {len(inside)} runs, {sum(is_safe(r) for r, _ in inside)} "
             f"without violation. Outside: {len(outside)} runs, "
             f"{sum(is_safe(r) for r, _ in outside)} without violation.", "",
             "| threat speed (m/s) | warning (s) | runs | without violation | inside | "
             "violations inside |", "|---|---|---|---|---|---|"]
    for (v, t), sel in sorted(cells.items()):
        lines.append(f"| {v:g} | {t:g} | {len(sel)} | {sum(is_safe(r) for r, _ in sel)} | "
                     f"{sum(i for _, i in sel)} | {sum(i and not is_safe(r) for r, i in sel)} |")
    if len(sizes) > 1:
        lines += ["", "| emitter category | threat radius (m) | runs | without violation | "
                  "inside | violations inside |", "|---|---|---|---|---|---|"]
        for (emitter, radius, _), idx in sorted(sizes.items(), key=lambda kv: kv[0][1]):
            sel = [(rows[i], sides[i][0]) for i in idx]
            lines.append(f"| {emitter} | {radius:g} | {len(sel)} | "
                         f"{sum(is_safe(r) for r, _ in sel)} | {sum(i for _, i in sel)} | "
                         f"{sum(i and not is_safe(r) for r, i in sel)} |")
    bad = [(r, s) for r, s in inside if not is_safe(r)]
    if bad:
        lines += ["", "Violations inside the boundary:", "",
                  "| key | formation | speed (m/s) | bearing (deg) | warning (s) | slack (s) | "
                  "min obstacle distance (m) | min separation (m) |", "|---|---|---|---|---|---|---|---|"]
        for r, s in bad:
            lines.append(f"| {r.get('key')} | {r.get('formation')} | {r['obstacle_speed_m_s']:g} "
                         f"| {r['obstacle_bearing_deg']:.0f} | {r['obstacle_detect_s']:g} | "
                         f"{s:.1f} | {r.get('min_obstacle_distance_overall_m')} | "
                         f"{r.get('min_separation_overall_m')} |")
    if against:
        lines += paired_lines(rows, against)
    return lines + [""]
