"""The markdown tables and the figures of `formation compare --family` / `--from`, from
stats.json's statistics and a data set's rows (:mod:`tools.compare.evidence`).

Fixed formats throughout (two decimals; p with three decimals, or two significant digits in
exponent form below 0.001), so the same statistics give the same text.
"""

from __future__ import annotations

import io

from mission.cliargs import CONTROLLERS

from tools.report.data import CONTROLLER_NAMES, PAPER_TABLE7, md_table

ND = 2                     # decimals of every value in the tables


def _f(v, nd: int = ND) -> str:
    return "-" if v is None else f"{v:.{nd}f}"


def _p(p) -> str:
    return "-" if p is None else (f"{p:.3f}" if p >= 0.001 else f"{p:.1e}")


def _ci(ci) -> str:
    return "[-, -]" if not ci else f"[{_f(ci[0])}, {_f(ci[1])}]"


def _name(c: str) -> str:
    return CONTROLLER_NAMES.get(c, c)


def _pair_name(pair: str) -> str:
    a, b = pair.split("-")
    return f"{_name(a)} - {_name(b)}"


def _metric_name(e: dict) -> str:
    return e["label"] if e["axis"] == "3-D" else f"{e['axis']} {e['label']}"


def _short(commit: str) -> str:
    return commit if commit == "unknown" else commit[:7] + ("+dirty" if "+dirty" in commit else "")


def title(manifest: dict) -> str:
    return f"# PID vs FC vs AFFC on the family `{manifest['family']}`"


# -- header -----------------------------------------------------------------------------------
def _scales(v) -> str:
    vals = v if isinstance(v, list) else [v]
    return _f(vals[0], 1) if len(vals) == 1 else "{" + ", ".join(_f(x, 1) for x in vals) + "}"


def condition_text(c: dict, prov: dict) -> str:
    """One condition's settings and, where drawn, how often each mismatch pair was flown."""
    sensors = c.get("sensors") or "each scenario's own"
    eff, lift = c.get("effectiveness_scale", 1.0), c.get("lift_scale", 1.0)
    drawn = isinstance(eff, list) or isinstance(lift, list)
    text = (f"sensors {sensors} (flown: {', '.join(prov.get('sensors', []))}); NDI model "
            f"effectiveness x {_scales(eff)}, lift x {_scales(lift)}")
    if drawn:
        draws = ", ".join(f"{k}: {n}" for k, n in sorted(prov.get("mismatch_draws", {}).items()))
        text += (" (drawn per scenario and seed, the same for every controller; "
                 f"effectiveness/lift flown: {draws})")
    return text


def _seeds(n: int) -> str:
    return "seed 0" if n == 1 else f"seeds 0-{n - 1}"


def header(stats: dict, manifest: dict, data: str) -> str:
    prov = stats["data"]
    commits = [_short(c) for c in prov["commits"]]
    line = f"Flown at {', '.join(commits[:4])}" + (f" and {len(commits) - 4} more"
                                                  if len(commits) > 4 else "")
    ins = stats.get("in_sample") or {}
    if ins:
        line += "; tuned at " + ", ".join(f"{_short(ins[c].get('commit') or 'unknown')} ({c})"
                                         for c in CONTROLLERS if c in ins)
    conds = "; ".join(f"`{c['name']}`: {condition_text(c, prov['conditions'].get(c['name'], {}))}"
                      for c in manifest["conditions"])
    return (f"{line}. Data set `{data}` ({prov['runs']} runs; family file "
            f"`{manifest['family_file']}`), rendered by `formation compare --from`.\n\n"
            f"Scenarios: {', '.join(manifest['scenarios'])}; {_seeds(manifest['seeds'])}, per "
            "seed the same wind, turbulence and initial dispersion for every controller and "
            f"every condition. Conditions: {conds}.")


def method_text(stats: dict) -> str:
    m = stats["method"]
    return (f"Values from the JSBSim truth; lower is better for every metric; {m['censoring']} "
            "(the number of such runs in parentheses). A controller's cell: the median over the "
            f"seeds [its {m['interval']} interval]. A pair's cell (a - b): the median of the "
            "per-seed differences [its bootstrap interval]; p of the "
            f"{m['test']}; Holm: that p adjusted by {m['adjustment']} (m stated per "
            "condition); and on how many seeds a is lower. The verdict counts scenarios, never "
            "pooled seeds; the pooled table is descriptive (docs/tuning.md, \"Statistics\").")


# -- tables -----------------------------------------------------------------------------------
def verdict_table(cs: dict) -> str:
    pairs = list(dict.fromkeys(v["pair"] for v in cs["verdict"]))
    rows = {}
    for v in cs["verdict"]:
        n = len(v["tested"])
        cell = "-"
        if n:
            low = f" ({', '.join(v['lower'])})" if v["lower"] else ""
            high = f" ({', '.join(v['higher'])})" if v["higher"] else ""
            cell = f"lower in {len(v['lower'])} of {n}{low}; higher in {len(v['higher'])}{high}"
        rows.setdefault((v["who"], v["axis"], v["metric"]), [_metric_name(v)]).append(cell)
    body = [r for r in rows.values() if any(c != "-" for c in r[1:])]
    return md_table(["metric", *(_pair_name(p) for p in pairs)], body, "l" * (len(pairs) + 1))


def success_table(cs: dict) -> str:
    rows = [[st["scenario"]] + [f"{st['success'][c]['ok']}/{st['success'][c]['n']}"
                                if c in st["success"] else "-" for c in CONTROLLERS]
            for st in cs["scenarios"]]
    return md_table(["scenario", *map(_name, CONTROLLERS)], rows, "l" + "r" * len(CONTROLLERS))


def _value_cell(s: dict) -> str:
    if not s or not s.get("n"):
        return "-"
    cens = f" ({s['censored']})" if s.get("censored") else ""
    return f"{_f(s['median'])} {_ci(s['median_ci95'])}{cens}"


def _pair_cell(pr: dict) -> str:
    if not pr or not pr.get("n"):
        return "-"
    return (f"{_f(pr['median_diff'])} {_ci(pr['median_diff_ci95'])}; p {_p(pr['p'])}, "
            f"Holm {_p(pr['p_holm'])}; {pr['wins']}/{pr['n']}")


def scenario_table(st: dict, pairs: list[str]) -> str:
    rows = [[e["who"], e["axis"], e["label"],
             *(_value_cell(e["per_controller"].get(c)) for c in CONTROLLERS),
             *(_pair_cell(e["pairs"].get(p)) for p in pairs)] for e in st["metrics"]]
    return md_table(["who", "axis", "metric", *map(_name, CONTROLLERS),
                     *map(_pair_name, pairs)], rows, "lll" + "r" * (len(CONTROLLERS) + len(pairs)))


def pooled_table(cs: dict, pairs: list[str]) -> str:
    rows = []
    for e in cs["pooled"]:
        cells = [f"{_value_cell(e['per_controller'].get(c))} ({e['per_controller'][c]['n']})"
                 if c in e["per_controller"] else "-" for c in CONTROLLERS]
        diffs = [f"{_f(pr['median_diff'])} {_ci(pr['median_diff_ci95'])} ({pr['n']})"
                 if (pr := e["pairs"].get(p)) and pr["n"] else "-" for p in pairs]
        rows.append([e["who"], _metric_name(e), *cells, *diffs])
    return md_table(["who", "metric", *map(_name, CONTROLLERS), *map(_pair_name, pairs)], rows,
                    "ll" + "r" * (len(CONTROLLERS) + len(pairs)))


def estimate_table(cs: dict) -> str:
    rows = []
    for st in cs["scenarios"]:
        e = next((e for e in st["metrics"] if e["metric"] == "slot_mean_last_50s_m"), None)
        if e is None:
            continue
        per = e["per_controller"]
        rows.append([st["scenario"]] + [
            f"{_value_cell(per[c])} / {_value_cell(per[c]['estimate'])}" if c in per else "-"
            for c in CONTROLLERS])
    return md_table(["scenario", *map(_name, CONTROLLERS)], rows, "l" + "r" * len(CONTROLLERS))


def table7(st: dict) -> str | None:
    rows = []
    for e in st["metrics"]:
        if not e["who"].startswith("Follower 2"):
            continue
        row = [e["axis"], e["label"]]
        for c in CONTROLLERS:
            row += [_value_cell(e["per_controller"].get(c)),
                    _f(PAPER_TABLE7.get(c, {}).get(e["axis"], {}).get(e["metric"]))]
        rows.append(row)
    if not rows:
        return None
    heads = ["axis", "metric"]
    for c in CONTROLLERS:
        heads += [f"{_name(c)} ours", f"{_name(c)} paper"]
    return md_table(heads, rows, "ll" + "r" * (len(heads) - 2))


def condition_section(cs: dict, pairs: list[str], figure: str | None) -> str:
    t = cs["tests"]
    out = [f"## Condition `{cs['condition']}`",
           f"Paired tests: m = {t['m']} ({t['over']}), adjusted by {t['method']}; significant: "
           f"Holm-adjusted p < {t['alpha']:g}.",
           "### Verdict over scenarios\n\nA cell: in how many of the scenarios where the "
           "metric was tested the first controller is lower (higher) than the second at "
           f"Holm-adjusted p < {t['alpha']:g}, by the sign of the median paired difference.\n\n"
           + verdict_table(cs),
           "### Success rate (flown, no safety violation in the truth)\n\n" + success_table(cs),
           "### Pooled over the scenarios (descriptive)\n\nEvery (scenario, seed) run pooled: "
           "a controller's median [bootstrap interval] (runs); a pair's median difference over "
           "the (scenario, seed) pairs [interval] (pairs). No test: runs of different scenarios "
           "are not exchangeable.\n\n" + pooled_table(cs, pairs),
           "### Per scenario"]
    for st in cs["scenarios"]:
        out.append(f"#### {st['scenario']}\n\n" + scenario_table(st, pairs))
        t7 = table7(st)
        if t7:
            out.append("Follower 2 beside the paper's Table 7 (one flight each in the paper):"
                       "\n\n" + t7)
    out.append("### Truth and estimate\n\nSlot error over the last 50 s (m), the truth's median "
               "[interval] / the GCS estimate's median [interval].\n\n" + estimate_table(cs))
    if figure:
        out.append(f"![condition {cs['condition']}: t_s dx, t_s dy and the slot error per "
                   f"scenario]({figure})")
    return "\n\n".join(out)


def in_sample_section(ins: dict) -> str:
    from tools.compare.analysis import STEP_METRICS

    ctrls = [c for c in CONTROLLERS if c in ins]
    rows = [["history"] + [f"`tuning/{c}.json`" for c in ctrls],
            ["budget / evaluations used"] + [f"{ins[c]['budget']} / {ins[c]['evaluations']}"
                                             for c in ctrls],
            ["objective J, start -> best"] + [f"{_f(ins[c]['start_score'], 1)} -> "
                                              f"{_f(ins[c]['best_score'], 1)}" for c in ctrls],
            ["wall time (s)"] + [_f(ins[c]["wall_time_s"], 0) for c in ctrls]]
    for k in ins[ctrls[0]]["values"]:
        label = ("slot error, last 50 s (m)" if "." not in k
                 else k.split(".")[0] + " " + dict(STEP_METRICS)[k.split(".")[1]])
        rows.append([label] + [_f(ins[c]["values"].get(k)) for c in ctrls])
    return ("## In sample: the training set, each controller's best candidate\n\nFormation "
            "means over the training runs (truth), as the tuning scored them.\n\n"
            + md_table(["", *map(_name, ctrls)], rows, "l" + "r" * len(ctrls)))


def render_section(stats: dict, manifest: dict, figures: dict[str, str], data: str) -> str:
    """The whole rendered markdown but the title: header, method, every condition, in sample."""
    pairs = stats["pairs"]
    parts = [header(stats, manifest, data), method_text(stats)]
    parts += [condition_section(cs, pairs, figures.get(cs["condition"]))
              for cs in stats["conditions"]]
    if stats.get("in_sample"):
        parts.append(in_sample_section(stats["in_sample"]))
    return "\n\n".join(parts) + "\n"


# -- figure -----------------------------------------------------------------------------------
def figure_png(rows: list[dict], scenarios: list[str], title_text: str) -> bytes:
    """Box plots per scenario of the formation-mean t_s (dx, dy) and the last-50 s slot error,
    as PNG bytes with no software or date metadata."""
    from matplotlib.figure import Figure

    from tools.compare.analysis import run_value, slot_values
    from tools.report import plots

    panels = (("dx", "settling_time_s", "t_s dx (s)"), ("dy", "settling_time_s", "t_s dy (s)"),
              (None, "slot", "slot error, last 50 s (m)"))
    fig = Figure(figsize=(14, 4.5), layout="constrained")
    axs = fig.subplots(1, len(panels))
    names = [s for s in scenarios if any(r.get("scenario") == s for r in rows)]
    for ax, (axis, metric, name) in zip(axs, panels):
        for k, c in enumerate(CONTROLLERS):
            data, pos = [], []
            for i, n in enumerate(names):
                vals = [slot_values(r)[0] if axis is None else run_value(r, axis, metric)[0]
                        for r in rows if r.get("scenario") == n and r.get("controller") == c]
                vals = [v for v in vals if v is not None]
                if vals:
                    data.append(vals)
                    pos.append(i + (k - 1) * 0.27)
            color = plots.CONTROLLER_COLORS.get(c, f"C{k}")
            if data:
                bp = ax.boxplot(data, positions=pos, widths=0.22, patch_artist=True,
                                manage_ticks=False)
                for b in bp["boxes"]:
                    b.set_facecolor(color)
            ax.plot([], [], color=color, lw=6, label=_name(c))
        ax.set_xticks(range(len(names)), names, rotation=20)
        ax.set_title(name)
        ax.grid(alpha=0.3)
    axs[0].legend()
    fig.suptitle(title_text)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=plots.DPI, metadata={"Software": None})
    return buf.getvalue()
