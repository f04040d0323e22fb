"""The statistics of `formation compare --family`, from its per-run rows (campaign rows or a
data set's, :mod:`tools.compare.evidence`): no flight, no file.

Per run and axis (dx, dy, dh) the value of a metric is the mean over the followers whose slot
steps on that axis (the formation's response), from the JSBSim truth (``truth.`` columns; the
GCS estimate's from the others); the paper scenario also gets its measured follower, Follower 2
(sysid 3, the paper's Table 7 aircraft; docs/model.md, "Follower 2") alone. A t_r or t_s not
reached inside the 100 s window counts as 100 s (the window: a rank test needs a value, and "not
within the window" is worse than any value inside it); how many runs that was is reported. Also
the slot error: mean over the followers of the mean 3-D slot error over the last 50 s, and the
largest over the followers of the largest slot error (docs/turns.md, "Metrics").

Per condition (:mod:`tools.compare.stats` for the methods): per scenario, metric and controller
the median with its bootstrap interval (and the GCS estimate's beside the truth's); per pair of
controllers the per-seed differences, their median with its bootstrap interval, the Wilcoxon
signed-rank p and the Holm-adjusted p over every paired test of the condition's per-scenario
tables; the same medians pooled over the scenarios (descriptive, no test); the verdict counted
over scenarios; per controller and scenario the success rate (the run flew and the truth shows
no safety violation).
"""

from __future__ import annotations

import numpy as np

from mission.cliargs import CONTROLLER_CHOICES

from tools.compare.stats import (ALPHA, BOOT_RESAMPLES, BOOT_SEED, CONFIDENCE, difference_summary,
                                 differences, holm, paired, summary)
from tools.runtime.outcome import measured_follower_of

# (a, b): a - b; those whose two controllers a data set holds are tested
PAIRS = (("fc", "pid"), ("affc", "fc"), ("affc", "pid"), ("affc_t2", "fc"), ("affc", "affc_t2"))
STEP_METRICS = (("rise_time_s", "t_r (s)"), ("settling_time_s", "t_s (s)"),
                ("overshoot_pct", "overshoot (%)"), ("steady_state_error_m", "e_ss (m)"))
SLOT_METRICS = (("slot_mean_last_50s_m", 0, "slot error, last 50 s (m)"),
                ("slot_max_m", 1, "largest slot error (m)"))
SLOT_INDEX = {key: i for key, i, _ in SLOT_METRICS}
LABELS = {**dict(STEP_METRICS), **{key: label for key, _, label in SLOT_METRICS}}
AXES = ("dx", "dy", "dh")
WINDOW_S = 100.0           # a t_r / t_s not reached inside the window counts as this
PAPER = "paper_wedge"
FORMATION_MEAN = "formation mean"
FORMATION = "formation"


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
    """(mean over followers of mean_last_50s_m, max over followers of max_m), m."""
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


def metric_value(row: dict, group: tuple, prefix: str = "truth.") -> tuple[float | None, bool]:
    """(value, censored) of one run for one metric ``group`` (see :func:`metric_groups`)."""
    who, axis, metric, only = group
    if who == FORMATION:
        return slot_values(row, prefix)[SLOT_INDEX[metric]], False
    return run_value(row, axis, metric, prefix, only)


def metric_groups(name: str, rows: list[dict]) -> list[tuple]:
    """(who, axis, metric, only) of every metric a scenario's table has: the paper scenario's
    measured follower alone first, then the formation means, then the slot errors."""
    groups = [(FORMATION_MEAN, axis, metric, None) for axis in AXES for metric, _ in STEP_METRICS]
    if name == PAPER:  # its measured follower alone too: Table 7's aircraft
        focus = next((measured_follower_of(r) for r in rows if r.get("status") == "ok"), None)
        if focus is not None:
            groups = [(f"Follower 2 (sysid {focus})", axis, metric, focus) for axis in ("dx", "dy")
                      for metric, _ in STEP_METRICS] + groups
    return groups + [(FORMATION, "3-D", key, None) for key, _, _ in SLOT_METRICS]


# -- statistics -------------------------------------------------------------------------------
def _by_controller(rows: list[dict]) -> dict[str, dict[int, dict]]:
    out: dict[str, dict[int, dict]] = {}
    for r in rows:
        out.setdefault(r.get("controller"), {})[int(r.get("seed", 0))] = r
    return out


def _entry(group: tuple, by: dict[str, dict[int, dict]], ctrls: list[str]) -> dict | None:
    """One metric's statistics over one scenario's runs (None: no run defines it)."""
    who, axis, metric, _ = group
    truth = {c: {s: metric_value(r, group) for s, r in by[c].items()} for c in ctrls}
    if all(v[0] is None for c in ctrls for v in truth[c].values()):
        return None
    values = {c: {s: v for s, (v, _) in truth[c].items()} for c in ctrls}
    per = {}
    for c in ctrls:
        estimate = [metric_value(r, group, "")[0] for r in by[c].values()]
        per[c] = {**summary(list(values[c].values())),
                  "censored": sum(cz for _, cz in truth[c].values()),
                  "estimate": summary(estimate, with_mean=False)}
    return {"who": who, "axis": axis, "metric": metric, "label": LABELS[metric],
            "per_controller": per,
            "pairs": {f"{a}-{b}": paired(values[a], values[b]) for a, b in PAIRS
                      if a in values and b in values}}


def scenario_stats(name: str, rows: list[dict]) -> dict:
    """Every statistic of one scenario's rows in one condition (see the module doc)."""
    by = _by_controller(rows)
    ctrls = [c for c in CONTROLLER_CHOICES if c in by]
    out = {"scenario": name, "controllers": ctrls, "success": {}, "metrics": []}
    for c in ctrls:
        rs = list(by[c].values())
        out["success"][c] = {"n": len(rs), "ok": sum(success(r) for r in rs)}
    for group in metric_groups(name, rows):
        e = _entry(group, by, ctrls)
        if e is not None:
            out["metrics"].append(e)
    return out


def pooled_stats(by_scenario: dict[str, list[dict]]) -> list[dict]:
    """The formation metrics pooled over the scenarios: per controller the median of every
    (scenario, seed) value, per pair the median difference over (scenario, seed); no test (the
    scenarios' runs are not exchangeable: the verdict is counted over scenarios)."""
    groups = [g for g in metric_groups("", []) if g[0] in (FORMATION_MEAN, FORMATION)]
    out = []
    for group in groups:
        values: dict[str, dict[tuple, float | None]] = {}
        for name, rows in by_scenario.items():
            for r in rows:
                values.setdefault(r.get("controller"), {})[(name, int(r.get("seed", 0)))] = \
                    metric_value(r, group)[0]
        ctrls = [c for c in CONTROLLER_CHOICES if c in values]
        if all(v is None for c in ctrls for v in values[c].values()):
            continue
        out.append({"who": group[0], "axis": group[1], "metric": group[2],
                    "label": LABELS[group[2]],
                    "per_controller": {c: summary(list(values[c].values())) for c in ctrls},
                    "pairs": {f"{a}-{b}": difference_summary(differences(values[a], values[b])[1])
                              for a, b in PAIRS if a in values and b in values}})
    return out


def adjust(scenarios: list[dict]) -> dict:
    """Set every paired test's ``p_holm`` (Holm over all the tests of these scenario tables);
    returns the family's description (method, m, alpha)."""
    tests = [pr for st in scenarios for e in st["metrics"] for pr in e["pairs"].values()
             if pr["p"] is not None]
    for pr, q in zip(tests, holm([pr["p"] for pr in tests])):
        pr["p_holm"] = q
    # what the seeds allow: an exact two-sided signed-rank test of n non-zero differences
    # cannot give p below 2^(1 - n), nor Holm over m tests below m times that
    n_max = max((sum(d != 0.0 for _, d in pr["diffs"]) for pr in tests), default=0)
    floor = 2.0 ** (1 - n_max) if n_max else None
    return {"method": "Holm-Bonferroni", "m": len(tests), "alpha": ALPHA,
            "over": "every paired test of the condition's per-scenario tables",
            "n_max": n_max, "min_p": floor,
            "min_p_holm": None if floor is None else min(1.0, len(tests) * floor)}


def verdict(scenarios: list[dict]) -> list[dict]:
    """Per formation metric and pair: the scenarios where the first is lower (higher) than the
    second at Holm-adjusted p < ALPHA (the sign of the median difference), of those tested."""
    out = {}
    for st in scenarios:
        for e in st["metrics"]:
            if e["who"] not in (FORMATION_MEAN, FORMATION):
                continue
            for pair, pr in e["pairs"].items():
                v = out.setdefault((e["who"], e["axis"], e["metric"], pair), {
                    "who": e["who"], "axis": e["axis"], "metric": e["metric"],
                    "label": e["label"], "pair": pair, "tested": [], "lower": [], "higher": []})
                if pr["p_holm"] is None:
                    continue
                v["tested"].append(st["scenario"])
                if pr["p_holm"] < ALPHA and pr["median_diff"] < 0:
                    v["lower"].append(st["scenario"])
                elif pr["p_holm"] < ALPHA and pr["median_diff"] > 0:
                    v["higher"].append(st["scenario"])
    return list(out.values())


def condition_stats(name: str, rows: list[dict], scenarios: list[str]) -> dict:
    """Every statistic of one condition: per scenario, pooled, Holm and the verdict."""
    by_scenario = {s: [r for r in rows if r.get("scenario") == s] for s in scenarios}
    by_scenario = {s: rs for s, rs in by_scenario.items() if rs}
    per = [scenario_stats(s, rs) for s, rs in by_scenario.items()]
    tests = adjust(per)
    return {"condition": name, "scenarios": per, "pooled": pooled_stats(by_scenario),
            "tests": tests, "verdict": verdict(per)}


def family_stats(rows: list[dict], conditions: list[str], scenarios: list[str]) -> dict:
    """The statistics of a family's rows (condition by condition, scenarios in this order)."""
    flown = {r.get("controller") for r in rows}
    return {"method": {"interval": f"percentile bootstrap, {BOOT_RESAMPLES} resamples, "
                                   f"generator seed {BOOT_SEED}, {CONFIDENCE:.0%}",
                       "test": "two-sided Wilcoxon signed-rank on the per-seed differences "
                               "a - b (zero differences dropped)",
                       "adjustment": "Holm-Bonferroni per condition", "alpha": ALPHA,
                       "censoring": f"t_r, t_s not reached count as {WINDOW_S:g} s"},
            "pairs": [f"{a}-{b}" for a, b in PAIRS if {a, b} <= flown],
            "conditions": [condition_stats(c, [r for r in rows if r.get("condition") == c],
                                           scenarios) for c in conditions]}


FUZZY_CHANNELS = ("x", "y", "z")
FUZZY_MEANS = ("saturated_frac", "dkp_of_base", "dki_of_base", "dkd_of_base", "mean_factor")


def formation_means(runs: list[dict]) -> dict:
    """Per axis and step metric, and the last-50 s slot error: the mean over ``runs`` of the
    formation means (truth; s, %, m), as the tuning scored them."""
    vals = {}
    for axis in AXES:
        for metric, _ in STEP_METRICS:
            v = [x for x in (run_value(r, axis, metric)[0] for r in runs) if x is not None]
            if v:
                vals[f"{axis}.{metric}"] = float(np.mean(v))
    slot = [x for x in (slot_values(r)[0] for r in runs) if x is not None]
    vals["slot_mean_last_50s_m"] = float(np.mean(slot)) if slot else None
    return vals


def fuzzy_means(runs: list[dict]) -> dict | None:
    """Per channel x, y, z: the mean over the runs that carry it of each of FUZZY_MEANS (the
    saturated fraction, the mean |dk*| as fractions of the base gain, AFFC's mean factor;
    dimensionless) and how many runs carry that channel; None if no run carries any."""
    out = {}
    for ch in FUZZY_CHANNELS:
        cols = {name: f"fuzzy_activity.{ch}.{name}" for name in FUZZY_MEANS}
        entry = {}
        for name, col in cols.items():
            v = [r[col] for r in runs if r.get(col) is not None]
            entry[name] = float(np.mean(v)) if v else None
        entry["runs"] = sum(any(r.get(c) is not None for c in cols.values()) for r in runs)
        out[ch] = entry
    return out if any(e["runs"] for e in out.values()) else None


def affc_points(info: dict) -> list[dict] | None:
    """An AFFC search's points side by side from its tune.json (``affc``): the FC point,
    Table 2 as written, the other starts (by name), the best; each with its Table 2 range
    (factor_center, factor_spread), J, and whether it was a candidate. None: no such block."""
    a = info.get("affc")
    if not a:
        return None
    named = [("fc_point", a["fc_point"]), ("table2_as_written", a["table2_as_written"])]
    named += sorted((a.get("others") or {}).items())
    named.append(("best", {**a["best"], "admissible": True}))
    return [{"point": n, "factor_center": p["params"].get("affc:factor_center"),
             "factor_spread": p["params"].get("affc:factor_spread"), "score": p.get("score"),
             "admissible": p.get("admissible", True), "why_not": p.get("why_not")}
            for n, p in named]


def training_of(info: dict) -> dict:
    """The training set a tuning flew: its name, how many runs, their sensors."""
    t = info.get("training") or {}
    runs = t.get("runs") or []
    return {"name": t.get("name"), "runs": len(runs),
            "sensors": sorted({r.get("sensors") or "scenario's own" for r in runs})}


def in_sample(histories: dict[str, dict]) -> dict:
    """Per tuning history (by name, :func:`tools.compare.evidence.tuning_history`): the search's
    record (budget, evaluations used, J of the start and of the best, start, commit, training
    set, for AFFC its points side by side; a score-only folder's J as both) and its best
    candidate's training runs (formation means and fuzzy activity: the in-sample figures)."""
    out = {}
    for name, h in histories.items():
        info, runs = h["tune"], h["best"]["runs"]
        only = bool(info.get("score_only"))
        start = info.get("start") or {}
        out[name] = {
            "controller": h["controller"], "score_only": only, "budget": info.get("budget"),
            "evaluations": info.get("evaluations"),
            "start_score": info.get("score") if only else info.get("start_score"),
            "best_score": info.get("score") if only else info.get("best_score"),
            "wall_time_s": info.get("wall_time_s"), "commit": info.get("commit"),
            "start_from": info.get("start_from"), "files": info.get("controllers"),
            "factor": ([start.get("affc:factor_center"), start.get("affc:factor_spread")]
                       if h["controller"] == "affc" else None),
            "failed": info.get("failed"), "training": training_of(info), "runs": len(runs),
            "values": formation_means(runs), "fuzzy": fuzzy_means(runs),
            "affc": affc_points(info)}
    return out
