"""`formation compare --family FILE`: PID, FC and AFFC over a held-out family, with statistics.

Every scenario of the family (:mod:`tools.tuning.protocol`) is one campaign (:mod:`tools.campaign.engine`,
Dask) of ``controller x seed`` runs, written to ``DIR/<scenario>/`` (resumable: a finished run
is not flown again). Per seed every controller meets the same random wind, turbulence and
initial dispersion, so the comparison is paired.

Per run and axis (dx, dy, dh) the value of a metric is the mean over the followers whose slot
steps on that axis (the formation's response), from the JSBSim truth; the paper scenario also
gets its measured follower, Follower 2 (sysid 3, the paper's Table 7 aircraft; docs/model.md,
"Follower 2") alone. A t_r or t_s not reached
inside the 100 s window counts as 100 s (the window: a rank test needs a value, and "not within
the window" is worse than any value inside it); how many runs that was is reported. Also the
slot error: mean over the followers of the mean 3-D slot error over the last 50 s, and the
largest over the followers of the largest slot error (docs/turns.md, "Metrics").

Per controller, scenario, axis and metric: the median, the mean with its 95 % bootstrap
interval (percentile, 2000 resamples, seeded), the GCS estimate's median beside the truth's;
per pair of controllers a two-sided Wilcoxon signed-rank test on the seeds (scipy); per
controller and scenario the success rate (the run flew and the truth shows no safety
violation). Written to ``DIR/compare.md``, ``DIR/stats.json`` and ``DIR/compare_family.png``.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import numpy as np
import yaml

from mission.atomicio import write_text_atomic
from mission.cliargs import CONTROLLERS
from mission.configio import to_mapping
from mission.scenario import load_scenario, resolve_scenario_path

from tools.runtime.outcome import measured_follower_of
from tools.tuning.protocol import Family, load_family

PAIRS = (("fc", "pid"), ("affc", "fc"), ("affc", "pid"))
STEP_METRICS = (("rise_time_s", "t_r (s)"), ("settling_time_s", "t_s (s)"),
                ("overshoot_pct", "overshoot (%)"), ("steady_state_error_m", "e_ss (m)"))
WINDOW_S = 100.0           # a t_r / t_s not reached inside the window counts as this
PAPER = "paper_wedge"
BOOT_RESAMPLES = 2000


def campaign_mapping(family: Family, scenario: str) -> dict:
    """The campaign file of one scenario of the family."""
    path = resolve_scenario_path(scenario).resolve()
    out = {"name": f"{family.name}-{load_scenario(path).name}", "scenario": str(path),
           "seeds": list(range(family.seeds)), "timeout_s": family.timeout_s,
           "description": f"held-out family {family.name}: {scenario}",
           "grid": {"controller": list(CONTROLLERS)}}
    if family.apf:
        out["apf"] = family.apf
    if family.duration_s:
        out["duration_s"] = family.duration_s
    if family.random.params:
        out["random"] = {"draws": 1, "params": {k: {a: b for a, b in to_mapping(d).items()
                                                    if b not in (None, [], ())}
                                                for k, d in family.random.params.items()}}
    return out


def fly_family(family_path, out_dir: Path, *, seeds: int | None = None, workers=None,
               scheduler=None, show_progress=True, log=print) -> dict[str, Path]:
    """Fly (or resume) every scenario's campaign; scenario name -> its folder."""
    import dataclasses

    from tools.campaign.engine import run_campaign

    family = load_family(family_path)
    if seeds:
        family = dataclasses.replace(family, seeds=seeds)
    out_dir = Path(out_dir)
    folders = {}
    for scn in family.scenarios:
        m = campaign_mapping(family, scn)
        name = load_scenario(resolve_scenario_path(scn)).name
        folder = out_dir / name
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "campaign.yaml").write_text(yaml.safe_dump(m, sort_keys=False))
        t0 = time.perf_counter()
        s = run_campaign(folder / "campaign.yaml", folder, scheduler=scheduler, workers=workers,
                         show_progress=show_progress)
        log(f"{name}: {s.planned} runs, {s.flown} flown now ({s.failed} failed, {s.timeout} "
            f"timeout) in {time.perf_counter() - t0:.0f} s")
        folders[name] = folder
    (out_dir / "family.yaml").write_text(Path(family_path).read_text())
    return folders


# -- per-run values ---------------------------------------------------------------------------
def _step_followers(row: dict, axis: str, prefix: str) -> list[str]:
    pre = f"{prefix}formation_change."
    ids = sorted({k[len(pre):].split(".")[0] for k in row if k.startswith(pre)})
    return [s for s in ids if row.get(f"{pre}{s}.{axis}.overshoot_pct") is not None]


def run_value(row: dict, axis: str, metric: str, prefix: str = "truth.",
              only: str | None = None) -> tuple[float | None, bool]:
    """(value, censored) of one run: the mean over the stepping followers (or ``only``)."""
    if row.get("status") != "ok":
        return None, False
    ids = [only] if only else _step_followers(row, axis, prefix)
    vals, censored = [], False
    for s in ids:
        v = row.get(f"{prefix}formation_change.{s}.{axis}.{metric}")
        if v is None and metric in ("rise_time_s", "settling_time_s") and \
                row.get(f"{prefix}formation_change.{s}.{axis}.overshoot_pct") is not None:
            v, censored = WINDOW_S, True
        if v is not None:
            vals.append(float(v))
    return (float(np.mean(vals)) if vals else None), censored


def slot_values(row: dict, prefix: str = "truth.") -> tuple[float | None, float | None]:
    """(mean over followers of mean_last_50s_m, max over followers of max_m)."""
    if row.get("status") != "ok":
        return None, None
    pre = f"{prefix}slot_error."
    means = [v for k, v in row.items() if k.startswith(pre) and k.endswith(".mean_last_50s_m")
             and v is not None]
    maxes = [v for k, v in row.items() if k.startswith(pre) and k.endswith(".max_m")
             and v is not None]
    return (float(np.mean(means)) if means else None), (max(maxes) if maxes else None)


def success(row: dict) -> bool:
    return row.get("status") == "ok" and not (row.get("truth.n_safety_violations") or 0)


# -- statistics -------------------------------------------------------------------------------
def summary(values: list[float], seed: int = 0) -> dict:
    """n, median, mean and the mean's 95 % percentile-bootstrap interval of ``values``."""
    from scipy.stats import bootstrap

    x = np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if x.size == 0:
        return {"n": 0, "median": None, "mean": None, "ci95": None}
    lo = hi = float(x.mean())
    if x.size > 1 and np.ptp(x) > 0:
        res = bootstrap((x,), np.mean, confidence_level=0.95, n_resamples=BOOT_RESAMPLES,
                        method="percentile", random_state=np.random.default_rng(seed))
        lo, hi = float(res.confidence_interval.low), float(res.confidence_interval.high)
    return {"n": int(x.size), "median": float(np.median(x)), "mean": float(x.mean()),
            "ci95": [lo, hi]}


def paired(a: dict[int, float | None], b: dict[int, float | None]) -> dict:
    """Wilcoxon signed-rank of a - b on the seeds both define; the median difference."""
    from scipy.stats import wilcoxon

    seeds = sorted(s for s in a if a[s] is not None and b.get(s) is not None)
    d = np.array([a[s] - b[s] for s in seeds], dtype=float)
    if d.size == 0:
        return {"n": 0, "median_diff": None, "p": None, "wins": None}
    p = 1.0
    if np.any(d != 0.0):
        p = float(wilcoxon(d, zero_method="wilcox", alternative="two-sided").pvalue)
    return {"n": int(d.size), "median_diff": float(np.median(d)), "p": p,
            "wins": int(np.sum(d < 0))}


def _by_controller(rows: list[dict]) -> dict[str, dict[int, dict]]:
    out: dict[str, dict[int, dict]] = {}
    for r in rows:
        out.setdefault(r.get("controller"), {})[int(r.get("seed", 0))] = r
    return out


def _entry(head: dict, truth: dict, estimate: dict, censored: dict) -> dict:
    """One metric's statistics: ``truth`` controller -> seed -> value, ``estimate`` controller ->
    the GCS's values, ``censored`` controller -> how many values were censored."""
    return {**head,
            "per_controller": {c: {**summary(list(v.values())), "censored": censored[c],
                                   "gcs_median": summary(estimate[c])["median"]}
                               for c, v in truth.items()},
            "pairs": {f"{a}-{b}": paired(truth[a], truth[b]) for a, b in PAIRS
                      if a in truth and b in truth}}


def scenario_stats(name: str, rows: list[dict]) -> dict:
    """Every statistic of one scenario's rows (see the module doc)."""
    by = _by_controller(rows)
    ctrls = [c for c in CONTROLLERS if c in by]
    out = {"scenario": name, "controllers": ctrls, "success": {}, "metrics": []}
    for c in ctrls:
        rs = list(by[c].values())
        out["success"][c] = {"n": len(rs), "ok": sum(success(r) for r in rs)}
    groups = [(axis, metric, label, None) for axis in ("dx", "dy", "dh")
              for metric, label in STEP_METRICS]
    if name == PAPER:  # its measured follower alone too: Table 7's aircraft
        focus = next((measured_follower_of(r) for r in rows if r.get("status") == "ok"), None)
        if focus is not None:
            groups = [(axis, metric, label, focus) for axis in ("dx", "dy")
                      for metric, label in STEP_METRICS] + groups
    for axis, metric, label, only in groups:
        per = {c: {s: run_value(r, axis, metric, only=only) for s, r in by[c].items()}
               for c in ctrls}
        if all(v[0] is None for c in ctrls for v in per[c].values()):
            continue
        out["metrics"].append(_entry(
            {"who": f"Follower 2 (sysid {only})" if only else "formation mean", "axis": axis,
             "metric": metric, "label": label},
            {c: {s: v for s, (v, _) in per[c].items()} for c in ctrls},
            {c: [run_value(r, axis, metric, "", only)[0] for r in by[c].values()] for c in ctrls},
            {c: sum(cz for _, cz in per[c].values()) for c in ctrls}))
    truth = {c: {s: slot_values(r) for s, r in by[c].items()} for c in ctrls}
    estimate = {c: [slot_values(r, "") for r in by[c].values()] for c in ctrls}
    for key, idx, label in (("slot_mean_last_50s_m", 0, "slot error, last 50 s (m)"),
                            ("slot_max_m", 1, "largest slot error (m)")):
        per = {c: {s: v[idx] for s, v in truth[c].items()} for c in ctrls}
        if all(v is None for c in ctrls for v in per[c].values()):
            continue
        out["metrics"].append(_entry(
            {"who": "formation", "axis": "3-D", "metric": key, "label": label}, per,
            {c: [v[idx] for v in estimate[c]] for c in ctrls}, {c: 0 for c in ctrls}))
    return out


# -- rendering --------------------------------------------------------------------------------
def _f(v, nd=2) -> str:
    return "-" if v is None else f"{v:.{nd}f}"


def _p(p) -> str:
    return "-" if p is None else (f"{p:.3f}" if p >= 0.001 else f"{p:.1e}")


def render(stats: list[dict], family_path, seeds: int) -> str:
    from tools.report.data import PAPER_TABLE7, md_table

    out = [f"# PID vs FC vs AFFC on the held-out family `{family_path}`",
           f"{seeds} seeds per scenario and controller; per seed the same wind, turbulence and "
           "initial dispersion for every controller. Values from the JSBSim truth (the GCS "
           "estimate's median beside). A cell reads median / mean [95 % bootstrap interval]; "
           f"t_r, t_s not reached within the window count as {WINDOW_S:.0f} s (the number of "
           "such runs in parentheses). Paired tests: two-sided Wilcoxon signed-rank on the "
           "seeds, p and the median of the differences (negative: the first is lower), and "
           "how many seeds the first is lower. Lower is better for every metric."]
    rows = []
    for st in stats:
        rows.append([st["scenario"]] + [f"{st['success'][c]['ok']}/{st['success'][c]['n']}"
                                        for c in st["controllers"]])
    out.append("## Success rate (flown, no safety violation in the truth)\n\n"
               + md_table(["scenario", *CONTROLLERS], rows, "l" + "r" * len(CONTROLLERS)))
    for st in stats:
        rows = []
        for e in st["metrics"]:
            cells = []
            for c in st["controllers"]:
                s = e["per_controller"][c]
                ci = s["ci95"]
                cz = f" ({s['censored']})" if s["censored"] else ""
                cells.append(f"{_f(s['median'])} / {_f(s['mean'])} "
                             f"[{_f(ci[0]) if ci else '-'}, {_f(ci[1]) if ci else '-'}]{cz}"
                             f" (GCS {_f(s['gcs_median'])})")
            tests = [f"{k}: p {_p(v['p'])}, {_f(v['median_diff'])}, {v['wins']}/{v['n']}"
                     for k, v in e["pairs"].items()]
            rows.append([e["who"], e["axis"], e["label"], *cells, "; ".join(tests)])
        out.append(f"## {st['scenario']}\n\n" + md_table(
            ["who", "axis", "metric", *st["controllers"], "paired tests"], rows,
            "lll" + "r" * len(st["controllers"]) + "l"))
        if st["scenario"] == PAPER:
            rows = []
            for e in st["metrics"]:
                if not e["who"].startswith("Follower 2"):
                    continue
                row = [e["axis"], e["label"]]
                for c in st["controllers"]:
                    row += [_f(e["per_controller"][c]["median"]),
                            _f(PAPER_TABLE7.get(c, {}).get(e["axis"], {}).get(e["metric"]))]
                rows.append(row)
            heads = ["axis", "metric"]
            for c in st["controllers"]:
                heads += [f"{c} median", f"{c} paper"]
            out.append("### Follower 2 beside the paper's Table 7 (one flight each in the paper)"
                       "\n\n" + md_table(heads, rows, "ll" + "r" * (len(heads) - 2)))
    return "\n\n".join(out) + "\n"


def in_sample(tune_dirs: list[Path]) -> dict:
    """Per controller, from its tuning folder: the best candidate's training runs (the
    in-sample figures), formation means over the runs, and the search's record."""
    out = {}
    for d in tune_dirs:
        d = Path(d)
        info = json.loads((d / "tune.json").read_text())
        best = None
        for line in (d / "evaluations.jsonl").read_text().splitlines():
            e = json.loads(line)
            if "runs" in e and (best is None or e["score"] < best["score"]):
                best = e
        vals = {}
        for axis in ("dx", "dy", "dh"):
            for metric, _ in STEP_METRICS:
                v = [run_value(r, axis, metric)[0] for r in best["runs"]]
                v = [x for x in v if x is not None]
                if v:
                    vals[f"{axis}.{metric}"] = float(np.mean(v))
        slot = [slot_values(r)[0] for r in best["runs"]]
        slot = [x for x in slot if x is not None]
        vals["slot_mean_last_50s_m"] = float(np.mean(slot)) if slot else None
        out[info["controller"]] = {"folder": str(d), "budget": info["budget"],
                                   "evaluations": info["evaluations"],
                                   "start_score": info["start_score"],
                                   "best_score": info["best_score"],
                                   "wall_time_s": info["wall_time_s"], "commit": info["commit"],
                                   "runs": len(best["runs"]), "values": vals}
    return out


def render_in_sample(ins: dict) -> str:
    from tools.report.data import md_table

    ctrls = [c for c in CONTROLLERS if c in ins]
    rows = [["tuning folder"] + [f"`{ins[c]['folder']}`" for c in ctrls],
            ["budget / evaluations used"] + [f"{ins[c]['budget']} / {ins[c]['evaluations']}"
                                             for c in ctrls],
            ["objective J, start -> best"] + [f"{ins[c]['start_score']:.1f} -> "
                                              f"{ins[c]['best_score']:.1f}" for c in ctrls],
            ["wall time (s)"] + [f"{ins[c]['wall_time_s']:.0f}" for c in ctrls]]
    keys = [k for k in ins[ctrls[0]]["values"]]
    for k in keys:
        label = ("slot error, last 50 s (m)" if "." not in k
                 else k.split(".")[0] + " " + dict(STEP_METRICS)[k.split(".")[1]])
        rows.append([label] + [_f(ins[c]["values"].get(k)) for c in ctrls])
    return ("## In sample: the training set, each controller's best candidate\n\nFormation "
            "means over the training runs (truth), as the tuning scored them.\n\n"
            + md_table(["", *ctrls], rows, "l" + "r" * len(ctrls)))


def figure(stats: list[dict], by_scenario_rows: dict[str, list[dict]], path: Path) -> Path:
    """Box plots per scenario: formation-mean t_s (dx, dy) and the last-50 s slot error."""
    from matplotlib.figure import Figure

    from tools.report import plots

    panels = (("dx", "settling_time_s", "t_s dx (s)"), ("dy", "settling_time_s", "t_s dy (s)"),
              (None, "slot", "slot error, last 50 s (m)"))
    fig = Figure(figsize=(14, 4.5), layout="constrained")
    axs = fig.subplots(1, len(panels))
    names = [st["scenario"] for st in stats]
    for ax, (axis, metric, title) in zip(axs, panels):
        for k, c in enumerate(CONTROLLERS):
            data, pos = [], []
            for i, n in enumerate(names):
                rows = [r for r in by_scenario_rows[n] if r.get("controller") == c]
                vals = [slot_values(r)[0] if axis is None else run_value(r, axis, metric)[0]
                        for r in rows]
                vals = [v for v in vals if v is not None]
                if vals:
                    data.append(vals)
                    pos.append(i + (k - 1) * 0.27)
            if data:
                bp = ax.boxplot(data, positions=pos, widths=0.22, patch_artist=True,
                                manage_ticks=False)
                for b in bp["boxes"]:
                    b.set_facecolor(plots.CONTROLLER_COLORS.get(c, f"C{k}"))
                ax.plot([], [], color=plots.CONTROLLER_COLORS.get(c, f"C{k}"), lw=6,
                        label=c.upper())
        ax.set_xticks(range(len(names)), names, rotation=20)
        ax.set_title(title)
        ax.grid(alpha=0.3)
    axs[0].legend()
    return plots.save_figure(fig, path)


def compare_family(family_path, out_dir, *, seeds=None, workers=None, scheduler=None,
                   show_progress=True, log=print, tune_dirs=()) -> Path:
    """Fly the family (resuming) and write compare.md, stats.json and the figure; with
    ``tune_dirs`` (tuning folders) the in-sample figures beside them."""
    from tools.campaign.results import read_rows

    folders = fly_family(family_path, out_dir, seeds=seeds, workers=workers, scheduler=scheduler,
                         show_progress=show_progress, log=log)
    n = seeds or load_family(family_path).seeds
    rows = {name: [r for r in read_rows(f) if int(r.get("seed", 0)) < n]
            for name, f in folders.items()}
    stats = [scenario_stats(name, rs) for name, rs in rows.items()]
    out_dir = Path(out_dir)
    (out_dir / "stats.json").write_text(json.dumps(stats, indent=2) + "\n")
    fig = figure(stats, rows, out_dir / "compare_family.png")
    text = render(stats, family_path, n) + f"\n![held-out family]({fig.name})\n"
    if tune_dirs:
        ins = in_sample(tune_dirs)
        (out_dir / "in_sample.json").write_text(json.dumps(ins, indent=2) + "\n")
        text += "\n" + render_in_sample(ins) + "\n"
    return write_text_atomic(out_dir / "compare.md", text)
