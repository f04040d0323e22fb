"""`formation apf-compare RUN_DIR...`: runs of one scenario in different APF modes, side by side.

For each run folder (``formation sim SCENARIO --apf MODE --out DIR``): the safety verdict, the
minimum inter-aircraft separation per pair (Table 8) and the minimum distance of every aircraft
to every obstacle's threat surface (Table 9), next to the paper's Tables 8 and 9 when the
scenario is ``paper_wedge``, plus the largest slot error per follower (``slot_error``). Columns
are named by the run folders (name them by mode). Writes markdown to stdout or ``--out``
(docs/avoidance.md has the commands and the results).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from gcs.runfolder import read_metrics

# The paper's Table 8 (inter-UAV minimum separations, m) by sysid pair and Table 9 (minimum
# UAV-obstacle distances, m) by obstacle number then sysid (Leader 1 = sysid 1, Follower k =
# sysid k + 1).
PAPER_TABLE8 = {"1-2": 500, "1-3": 635, "1-4": 1336, "1-5": 1339, "2-3": 469, "2-4": 225,
                "2-5": 1500, "3-4": 456, "3-5": 165, "4-5": 499}
PAPER_TABLE9 = {"1": {"1": 88, "2": 253, "3": 644, "4": 415, "5": 1295},
                "2": {"1": 208, "2": 1869, "3": 274, "4": 1852, "5": 451},
                "3": {"1": 71, "2": 489, "3": 195, "4": 996, "5": 639}}


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "apf-compare", help="runs of one scenario in different APF modes, side by side",
        description="Markdown tables of runs (one per APF mode): safety, Table 8 (minimum "
                    "separations), Table 9 (minimum obstacle distances) beside the paper's for "
                    "paper_wedge, and the largest slot errors.")
    p.add_argument("runs", nargs="+", metavar="RUN_DIR", help="run folders (with metrics.json)")
    p.add_argument("--out", metavar="FILE", help="write the markdown here instead of stdout")
    p.set_defaults(func=run)
    return p


def _cell(v, nd: int = 0) -> str:
    return "-" if v is None else f"{v:.{nd}f}"


def _who(sysid: str) -> str:
    return "Leader" if sysid == "1" else f"F{int(sysid) - 1}"


def compare(run_dirs: list[Path]) -> str:
    """The markdown comparison of ``run_dirs`` (module doc)."""
    runs = [read_metrics(Path(d)) for d in run_dirs]
    names = [Path(d).name for d in run_dirs]  # metrics.json does not name the APF mode
    paper = all(m.get("scenario") == "paper_wedge" for m in runs)
    heads = names + (["paper's"] if paper else [])
    out = [f"# APF modes compared: {', '.join(sorted({str(m.get('scenario')) for m in runs}))}",
           "", "| | " + " | ".join(heads) + " |", "|---|" + "---|" * len(heads)]
    out.append("| safety violations | " + " | ".join(
        str(len(m.get("safety_violations") or [])) for m in runs) + (" | 0 |" if paper else " |"))
    out.append("| end | " + " | ".join(f"{m.get('end_reason')} at {_cell(m.get('sim_time_s'))} s"
                                       for m in runs) + (" | |" if paper else " |"))
    out += ["", "## Table 8: minimum separation per pair (m)", "",
            "| pair | " + " | ".join(heads) + " |", "|---|" + "---|" * len(heads)]
    pairs = sorted({p for m in runs for p in (m.get("min_separation_m") or {})},
                   key=lambda p: tuple(int(x) for x in p.split("-")))
    for p in pairs:
        a, b = p.split("-")
        cells = [_cell((m.get("min_separation_m") or {}).get(p)) for m in runs]
        if paper:
            cells.append(_cell(PAPER_TABLE8.get(p)))
        out.append(f"| {_who(a)}-{_who(b)} | " + " | ".join(cells) + " |")
    out += ["", "## Table 9: minimum distance to the obstacle's threat surface (m)", "",
            "| obstacle | aircraft | " + " | ".join(heads) + " |",
            "|---|---|" + "---|" * len(heads)]
    obstacles = sorted({o for m in runs for o in (m.get("min_obstacle_distance_m") or {})},
                       key=int)
    for o in obstacles:
        ids = sorted({s for m in runs for s in (m.get("min_obstacle_distance_m") or {}).get(o, {})},
                     key=int)
        for s in ids:
            cells = [_cell((m.get("min_obstacle_distance_m") or {}).get(o, {}).get(s), 1)
                     for m in runs]
            if paper:
                cells.append(_cell(PAPER_TABLE9.get(o, {}).get(s)))
            out.append(f"| {o} | {_who(s)} | " + " | ".join(cells) + " |")
    out += ["", "## Largest slot error after settling (m; avoidance shifts count)", "",
            "| follower | " + " | ".join(heads[:len(runs)]) + " |", "|---|" + "---|" * len(runs)]
    ids = sorted({s for m in runs for s in (m.get("slot_error") or {})}, key=int)
    for s in ids:
        out.append(f"| {_who(s)} | " + " | ".join(
            _cell((m.get("slot_error") or {}).get(s, {}).get("max_m")) for m in runs) + " |")
    return "\n".join(out) + "\n"


def run(args) -> int:
    try:
        text = compare([Path(d) for d in args.runs])
    except (FileNotFoundError, json.JSONDecodeError) as exc:
        print(f"apf-compare: {exc}", file=sys.stderr)
        return 2
    if args.out:
        Path(args.out).write_text(text)
        print(f"wrote {args.out}")
    else:
        print(text, end="")
    return 0
