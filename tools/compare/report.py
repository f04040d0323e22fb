"""The markdown tables and the figures of `formation compare --family` / `--from`, from
stats.json's statistics and a data set's rows (:mod:`tools.compare.evidence`): a family's
section (its conditions, and the tunings' in-sample figures beside them) or a tuning set's
(the in-sample figures alone).

Fixed formats throughout (two decimals; p with three decimals, or two significant digits in
exponent form below 0.001), so the same statistics give the same text.
"""

from __future__ import annotations

import io

from mission.cliargs import CONTROLLER_CHOICES

from tools.report.data import CONTROLLER_NAMES, PAPER_TABLE7, md_table

ND = 2                     # decimals of every value in the tables
ND_FRACTION = 3            # decimals of the fuzzy activity's fractions and the AFFC factors
TUNING_TITLE = "# In sample: the tunings on the training set"
AFFC_POINTS = {(1.0, 0.0): "the FC point", (1.0, 1.0): "Table 2 as written"}
POINT_NAMES = {"fc_point": "FC point (f = 1)", "table2_as_written": "Table 2 as written",
               "table2_half_anchored": "Table 2 at half its range, f(0, 0) = 1",
               "installed": "the installed point", "best": "best"}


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


def _controllers(cs: dict) -> list[str]:
    """The controllers a condition's scenario tables hold, in the order of the choices."""
    held = {c for st in cs["scenarios"] for c in st["controllers"]}
    return [c for c in CONTROLLER_CHOICES if c in held]


def _metric_name(e: dict) -> str:
    return e["label"] if e["axis"] == "3-D" else f"{e['axis']} {e['label']}"


def _short(commit: str) -> str:
    return commit if commit == "unknown" else commit[:7] + ("+dirty" if "+dirty" in commit else "")


def title(manifest: dict) -> str:
    """The title of a data set's compare.md (and of a page made for it)."""
    if manifest.get("kind") == "tuning":
        return TUNING_TITLE
    return f"# PID vs FC vs AFFC on the family `{manifest['family']}`"


def page_head(manifest: dict, data: str) -> str:
    """The text a new page for a data set starts with: its title, and for a tuning set what the
    numbers are (in sample), from which data set and by which command."""
    if manifest.get("kind") != "tuning":
        return title(manifest) + "\n"
    return (f"{TUNING_TITLE}\n\nEvery number below the marker is in sample: the objective J and "
            "the figures of the training set (`config/training/`) the parameters were chosen "
            "on, as each tuning scored them; not evidence of how the controllers do on the "
            "held-out family (docs/results/heldout.md). Method: docs/tuning.md (\"Protocol\", "
            "\"AFFC\", \"Fuzzy activity\", \"Evidence\").\n\n"
            f"Rendered from the committed data set `{data}` (tunings only, no held-out run) by"
            f"\n\n    formation compare --from {data} --publish\n\nwhich flies nothing; "
            "`tests/test_evidence.py` fails when this page's section differs from what the data "
            "set renders. The data set is written from the tuning folders by\n\n"
            f"    formation compare --tuning PID_DIR FC_DIR AFFC_DIR [SCORE_DIR ...] --data "
            f"{data}\n")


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
    tuned = tuned_text(stats.get("in_sample") or {})
    if tuned:
        line += "; " + tuned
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
    ctrls = _controllers(cs)
    rows = [[st["scenario"]] + [f"{st['success'][c]['ok']}/{st['success'][c]['n']}"
                                if c in st["success"] else "-" for c in ctrls]
            for st in cs["scenarios"]]
    return md_table(["scenario", *map(_name, ctrls)], rows, "l" + "r" * len(ctrls))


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
    ctrls = st["controllers"]
    rows = [[e["who"], e["axis"], e["label"],
             *(_value_cell(e["per_controller"].get(c)) for c in ctrls),
             *(_pair_cell(e["pairs"].get(p)) for p in pairs)] for e in st["metrics"]]
    return md_table(["who", "axis", "metric", *map(_name, ctrls),
                     *map(_pair_name, pairs)], rows, "lll" + "r" * (len(ctrls) + len(pairs)))


def pooled_table(cs: dict, pairs: list[str]) -> str:
    ctrls = _controllers(cs)
    rows = []
    for e in cs["pooled"]:
        cells = [f"{_value_cell(e['per_controller'].get(c))} ({e['per_controller'][c]['n']})"
                 if c in e["per_controller"] else "-" for c in ctrls]
        diffs = [f"{_f(pr['median_diff'])} {_ci(pr['median_diff_ci95'])} ({pr['n']})"
                 if (pr := e["pairs"].get(p)) and pr["n"] else "-" for p in pairs]
        rows.append([e["who"], _metric_name(e), *cells, *diffs])
    return md_table(["who", "metric", *map(_name, ctrls), *map(_pair_name, pairs)], rows,
                    "ll" + "r" * (len(ctrls) + len(pairs)))


def estimate_table(cs: dict) -> str:
    ctrls = _controllers(cs)
    rows = []
    for st in cs["scenarios"]:
        e = next((e for e in st["metrics"] if e["metric"] == "slot_mean_last_50s_m"), None)
        if e is None:
            continue
        per = e["per_controller"]
        rows.append([st["scenario"]] + [
            f"{_value_cell(per[c])} / {_value_cell(per[c]['estimate'])}" if c in per else "-"
            for c in ctrls])
    return md_table(["scenario", *map(_name, ctrls)], rows, "l" + "r" * len(ctrls))


def table7(st: dict) -> str | None:
    rows = []
    for e in st["metrics"]:
        if not e["who"].startswith("Follower 2"):
            continue
        row = [e["axis"], e["label"]]
        for c in st["controllers"]:
            row += [_value_cell(e["per_controller"].get(c)),
                    _f(PAPER_TABLE7.get(c, {}).get(e["axis"], {}).get(e["metric"]))]
        rows.append(row)
    if not rows:
        return None
    heads = ["axis", "metric"]
    for c in st["controllers"]:
        heads += [f"{_name(c)} ours", f"{_name(c)} paper"]
    return md_table(heads, rows, "ll" + "r" * (len(heads) - 2))


def condition_section(cs: dict, pairs: list[str], figure: str | None) -> str:
    t = cs["tests"]
    power = ""
    if t.get("min_p_holm") is not None:
        power = (f" With at most {t['n_max']} non-zero per-seed differences a test's smallest "
                 f"attainable p is 2^(1 - {t['n_max']}) = {_p(t['min_p'])}, and after Holm over "
                 f"m = {t['m']} tests {_p(t['min_p_holm'])}"
                 + (": at this number of seeds no difference can be significant, whatever the "
                    "data; read the intervals." if t["min_p_holm"] >= t["alpha"] else "."))
    flown = ", ".join(f"{st['scenario']} ({max(v['n'] for v in st['success'].values())} seeds)"
                      for st in cs["scenarios"]) or "no run yet"
    out = [f"## Condition `{cs['condition']}`",
           f"Flown: {flown}. Paired tests: m = {t['m']} ({t['over']}), adjusted by "
           f"{t['method']}; significant: Holm-adjusted p < {t['alpha']:g}.{power}",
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


# -- in sample ----------------------------------------------------------------------------------
def in_sample_order(ins: dict) -> list[str]:
    """The tunings' names in table order: the searches by controller, then the score-only
    folders by name."""
    searches = [c for c in CONTROLLER_CHOICES if c in ins and not ins[c].get("score_only")]
    return searches + sorted(n for n in ins if n not in searches)


def tuned_text(ins: dict) -> str:
    """"tuned at <commit> (<controller>), ...; scored at <commit> (<name>), ..." ("" if none)."""
    names = in_sample_order(ins)
    parts = []
    for verb, only in (("tuned at", False), ("scored at", True)):
        done = [f"{_short(ins[n].get('commit') or 'unknown')} ({n})" for n in names
                if bool(ins[n].get("score_only")) == only]
        if done:
            parts.append(f"{verb} {', '.join(done)}")
    return "; ".join(parts)


def _column(name: str, e: dict) -> str:
    return _name(e["controller"]) + (f" (`{name}`)" if e.get("score_only") else "")


def files_label(e: dict) -> str:
    """What a tuning started from (a score-only folder: what it flew), from its record: the
    files of its controllers folder, or the neutral start over them; for AFFC the Table 2 point
    (factor_center, factor_spread) over the FC of those files."""
    src = f"`{e['files']}`" if e.get("files") else "the installed folder"
    factor = e.get("factor") or [None, None]
    if e["controller"] == "affc" and None not in factor:
        c, s = (float(v) for v in factor)
        point = AFFC_POINTS.get((c, s), "Table 2")
        return (f"{point} (factor_center {c:g}, factor_spread {s:g}) over the FC of the files "
                f"of {src}")
    if e.get("start_from") == "installed":
        return f"the files of {src}"
    start = e.get("start_from") or "-"
    return f"the {start} {_name(e['controller'])} layer over the files of {src}"


def _training(t: dict) -> str:
    n = t["runs"]
    return (f"{t.get('name') or '-'}: {n} run{'' if n == 1 else 's'}, sensors "
            f"{', '.join(t['sensors']) or '-'}")


def _objective(e: dict) -> str:
    if e.get("score_only"):
        return _f(e["best_score"], 1)
    return f"{_f(e['start_score'], 1)} -> {_f(e['best_score'], 1)}"


def _value_keys(ins: dict) -> list[str]:
    from tools.compare.analysis import AXES, STEP_METRICS

    keys = [f"{a}.{m}" for a in AXES for m, _ in STEP_METRICS] + ["slot_mean_last_50s_m"]
    return [k for k in keys if any(k in e["values"] for e in ins.values())]


def _value_label(key: str) -> str:
    from tools.compare.analysis import STEP_METRICS

    if "." not in key:
        return "slot error, last 50 s (m)"
    axis, metric = key.split(".")
    return f"{axis} {dict(STEP_METRICS)[metric]}"


def in_sample_table(ins: dict, names: list[str]) -> str:
    """One column per tuning: its record, then the formation means of its best candidate."""
    es = [ins[n] for n in names]
    rows = [["history"] + [f"`tuning/{n}.json`" for n in names],
            ["start"] + [files_label(e) if e.get("score_only") else (e.get("start_from") or "-")
                         for e in es],
            ["training set"] + [_training(e["training"]) if e.get("training") else "-"
                                for e in es],
            ["budget / evaluations used"] + [f"{e['budget']} / {e['evaluations']}" for e in es],
            ["objective J, start -> best"] + [_objective(e) for e in es],
            ["wall time (s)"] + [_f(e["wall_time_s"], 0) for e in es]]
    if any(e.get("failed") for e in es):
        rows.append(["failed"] + [e.get("failed") or "-" for e in es])
    rows += [[_value_label(k)] + [_f(e["values"].get(k)) for e in es] for k in _value_keys(ins)]
    return md_table(["", *(_column(n, ins[n]) for n in names)], rows, "l" + "r" * len(names))


def _point_j(p: dict) -> str:
    if p["score"] is None:
        return f"not flown ({p.get('why_not') or '-'})"
    if not p.get("admissible", True):
        return f"{_f(p['score'])} (a reference, not a candidate: {p.get('why_not') or '-'})"
    return _f(p["score"])


def affc_table(points: list[dict]) -> str:
    """The AFFC search's points side by side: Table 2's range and J."""
    rows = [[POINT_NAMES.get(p["point"], p["point"]), _f(p["factor_center"], ND_FRACTION),
             _f(p["factor_spread"], ND_FRACTION), _point_j(p)] for p in points]
    return md_table(["point", "factor_center", "factor_spread", "objective J"], rows, "lrrr")


def fuzzy_table(ins: dict, names: list[str]) -> str | None:
    """Per FC / AFFC tuning and channel x, y, z: the best candidate's fuzzy activity, mean over
    its training runs (None: no tuning carries any)."""
    rows = []
    for n in names:
        fz = ins[n].get("fuzzy")
        for ch, v in sorted((fz or {}).items(), key=lambda kv: "xyz".index(kv[0])):
            rows.append([_column(n, ins[n]), ch, str(v["runs"]),
                         *(_f(v.get(k), ND_FRACTION) for k in (
                             "saturated_frac", "dkp_of_base", "dki_of_base", "dkd_of_base",
                             "mean_factor"))])
    if not rows:
        return None
    return md_table(["tuning", "channel", "runs", "saturated", "dkp / kp0", "dki / ki0",
                     "dkd / kd0", "mean f"], rows, "llrrrrrr")


def fuzzy_section(ins: dict, names: list[str]) -> str | None:
    """The fuzzy-activity table of the FC and AFFC tunings, and which carry none (None: no FC
    or AFFC tuning)."""
    fuzzy = [n for n in names if ins[n]["controller"] in ("fc", "affc")]
    if not fuzzy:
        return None
    out = ["### Fuzzy activity of the best candidate\n\nPer position channel, the mean over the "
           "training runs (how many carry it: runs) of the fraction of ticks with Table 1's input "
           "saturated and of the mean |correction| Table 1 adds to kp, ki and kd as a fraction "
           "of the base gain; for AFFC the mean Table 2 factor f (docs/tuning.md, \"Fuzzy "
           "activity\")."]
    table = fuzzy_table(ins, fuzzy)
    if table:
        out.append(table)
    missing = [_column(n, ins[n]) for n in fuzzy if not ins[n].get("fuzzy")]
    if missing:
        out.append(f"No fuzzy activity in the training runs' rows of: {', '.join(missing)}.")
    return "\n\n".join(out)


def in_sample_section(ins: dict) -> str:
    """The in-sample section: every tuning's record and best candidate, AFFC's points side by
    side, the fuzzy activity."""
    names = in_sample_order(ins)
    parts = ["## In sample: the training set, each tuning's best candidate\n\nFormation means "
             "over the training runs (truth) of each search's best candidate and of the files "
             "each score-only folder flew, as the tuning scored them.\n\n"
             + in_sample_table(ins, names)]
    for n in names:
        if ins[n].get("affc"):
            parts.append(f"### AFFC: the FC point, Table 2 as written and the best "
                         f"(`tuning/{n}.json`)\n\nWith factor_center 1 and factor_spread 0 the "
                         "AFFC is the FC: the best of the search is at most the FC point's J.\n\n"
                         + affc_table(ins[n]["affc"]))
    fuzzy = fuzzy_section(ins, names)
    if fuzzy:
        parts.append(fuzzy)
    return "\n\n".join(parts)


def render_tuning_section(stats: dict, data: str) -> str:
    """A tuning set's rendered markdown but the title: where from, then the in-sample section."""
    ins = stats["in_sample"]
    tuned = tuned_text(ins)
    return (f"{tuned[:1].upper() + tuned[1:]}. Data set `{data}` (tunings only, no held-out run: "
            f"{len(ins)} tuning histories), rendered by `formation compare --from`.\n\n"
            + in_sample_section(ins) + "\n")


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
    ctrls = [c for c in CONTROLLER_CHOICES if any(r.get("controller") == c for r in rows)]
    step = 0.81 / max(len(ctrls), 1)   # box spacing within a scenario (0.27 for three)
    for ax, (axis, metric, name) in zip(axs, panels):
        for k, c in enumerate(ctrls):
            data, pos = [], []
            for i, n in enumerate(names):
                vals = [slot_values(r)[0] if axis is None else run_value(r, axis, metric)[0]
                        for r in rows if r.get("scenario") == n and r.get("controller") == c]
                vals = [v for v in vals if v is not None]
                if vals:
                    data.append(vals)
                    pos.append(i + (k - (len(ctrls) - 1) / 2) * step)
            color = plots.CONTROLLER_COLORS.get(c, f"C{k}")
            if data:
                bp = ax.boxplot(data, positions=pos, widths=0.8 * step, patch_artist=True,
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
