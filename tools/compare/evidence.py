"""The evidence of `formation compare --family`: a compact data set meant to be committed, and
the tables and figures rendered from it without flying (`formation compare --from DATA_DIR`).

A data set is one folder (``docs/results/data/<name>/`` once committed; docs/tuning.md,
"Evidence") of one of two kinds (the manifest's ``kind``): ``family``, a held-out family's runs
(and the tunings beside them, :func:`write_data_set`), or ``tuning``, tunings only, no run
(:func:`write_tuning_set`: its manifest has ``runs`` 0 and ``rows`` null, and no family file,
conditions or scenarios). A family set holds:

- ``manifest.json``: the format, the kind, the family and its file, the seeds, the conditions
  (in order, with their settings), the scenarios (in order), the controllers, the number of
  runs, the files below, and ``outputs``: the page the rendered markdown goes into (``page``,
  between the markers of ``section``) and the folder of its figures (``figures``), paths
  relative to the repository.
- ``family.yaml``: the family file as flown.
- ``rows.csv``: one row per run, sorted by condition, scenario, controller and seed: the commit
  the run was flown at, family, condition, scenario, controller, seed, sensors, the NDI mismatch
  scales, the random draws (wind, turbulence, dispersion), the status, and every metric the tables
  use, from the truth (``truth.`` columns) and the GCS estimate: per follower and axis t_r, t_s,
  overshoot and e_ss (``formation_change.<sysid>.<axis>.<metric>``), per follower the slot
  error's last-50 s mean and maximum (``slot_error.<sysid>.*``); the fuzzy activity per
  position channel (``fuzzy_activity.<x|y|z>.*``, FC and AFFC). Numbers with 6 significant
  digits; an empty cell is a null.
- ``tuning/<name>.json`` (with ``--tuning``): a tuning's record (tune.json, paths made
  relative), every evaluation (parameter, value, score, accepted, each run's score) and the best
  candidate's training runs (the in-sample figures, with their fuzzy activity); ``<name>`` is
  the controller for a search, ``score-<folder name>`` for a ``formation tune --score-only``
  folder (:func:`history_name`).
- ``stats.json``: every statistic the tables show, computed from the rows (and the tunings).

A tuning set holds ``manifest.json`` (the format, the kind, ``runs`` 0, ``rows`` null, the
controllers and training sets of its tunings, the histories, ``outputs``), ``tuning/`` and
``stats.json``.

Rendering is deterministic: the statistics come from the rows alone (seeded bootstrap), floats
are written with fixed formats and JSON with sorted keys, and the PNGs carry no software or
date metadata (the same bytes for the same rows on one installation; other matplotlib or
FreeType versions may draw other pixels, so tests/test_evidence.py compares the committed
markdown and stats.json, and only the figures' presence).
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

from mission.atomicio import write_bytes_atomic, write_text_atomic
from mission.cliargs import CONTROLLERS
from mission.configio import to_mapping

FORMAT = "formation-compare-data/1"
FAMILY_KIND, TUNING_KIND = "family", "tuning"
MANIFEST = "manifest.json"
ROWS = "rows.csv"
STATS = "stats.json"
FAMILY_COPY = "family.yaml"
TUNING = "tuning"
ROOT = Path(__file__).resolve().parents[2]
SIGNIFICANT = 6            # significant digits of every float written
RUN_COLUMNS = ("commit", "family", "condition", "scenario", "controller", "seed", "sensors",
               "effectiveness_scale", "lift_scale", "wind_north_m_s", "wind_east_m_s",
               "wind_down_m_s", "turbulence", "dispersion_pos_m", "dispersion_alt_m",
               "dispersion_speed_m_s", "dispersion_heading_deg", "apf", "duration_s", "status",
               "end_reason", "sim_time_s", "measured_follower", "n_safety_violations",
               "truth.n_safety_violations", "n_failsafe_events")
STRING_COLUMNS = frozenset({"commit", "family", "condition", "scenario", "controller", "sensors",
                            "turbulence", "apf", "status", "end_reason"})
INT_COLUMNS = frozenset({"seed", "measured_follower", "n_safety_violations",
                         "truth.n_safety_violations", "n_failsafe_events"})
METRIC_COLUMN = re.compile(
    r"(truth\.)?(?:formation_change\.(\d+)\.(dx|dy|dh)\.(rise_time_s|settling_time_s|"
    r"overshoot_pct|steady_state_error_m)|slot_error\.(\d+)\.(mean_last_50s_m|max_m))")
AXIS_ORDER = {"dx": 0, "dy": 1, "dh": 2}
FUZZY_FIELDS = ("saturated_frac", "e_saturated_frac", "ec_saturated_frac", "dkp_of_base",
                "dki_of_base", "dkd_of_base", "dkp_of_full", "dki_of_full", "dkd_of_full",
                "mean_factor")
FUZZY_CHANNELS = ("x", "y", "z")
FUZZY_COLUMN = re.compile(rf"fuzzy_activity\.({'|'.join(FUZZY_CHANNELS)})\."
                          rf"({'|'.join(FUZZY_FIELDS)})")
BEGIN = "<!-- BEGIN rendered {section} -->"
END = "<!-- END rendered {section} -->"


@dataclass(frozen=True)
class DataSet:
    """A loaded data set: its folder, manifest, per-run rows (none in a tuning set) and tuning
    histories (by name: :func:`history_name`)."""

    folder: Path
    manifest: dict
    rows: tuple[dict, ...]
    tuning: dict


# -- values -----------------------------------------------------------------------------------
def rounded(obj):
    """``obj`` with every float to SIGNIFICANT significant digits (recursively)."""
    if isinstance(obj, float):
        return float(f"{obj:.{SIGNIFICANT}g}") if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: rounded(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [rounded(v) for v in obj]
    return obj


def canonical_json(obj) -> str:
    """The one text of ``obj``: floats rounded, keys sorted, one-space indent."""
    return json.dumps(rounded(obj), indent=1, sort_keys=True, ensure_ascii=False) + "\n"


def portable(obj):
    """``obj`` with every absolute path made relative to the repository (a path outside it
    keeps its file name only): a data set names no machine path."""
    if isinstance(obj, dict):
        return {k: portable(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [portable(v) for v in obj]
    if isinstance(obj, str) and os.path.isabs(obj):
        p = Path(obj)
        try:
            return str(p.resolve().relative_to(ROOT))
        except ValueError:
            return p.name
    return obj


def data_name(folder: Path) -> str:
    """How the rendered text names a data set: its path in the repository, else its name."""
    try:
        return str(Path(folder).resolve().relative_to(ROOT))
    except ValueError:
        return Path(folder).name


# -- rows -------------------------------------------------------------------------------------
def _metric_order(column: str) -> tuple:
    m = METRIC_COLUMN.fullmatch(column)
    truth = 0 if m.group(1) else 1
    if m.group(2):
        return (truth, 0, int(m.group(2)), AXIS_ORDER[m.group(3)], m.group(4))
    return (truth, 1, int(m.group(5)), 0, m.group(6))


def _fuzzy_order(column: str) -> tuple:
    m = FUZZY_COLUMN.fullmatch(column)
    return FUZZY_CHANNELS.index(m.group(1)), FUZZY_FIELDS.index(m.group(2))


def compact_row(row: dict) -> dict:
    """The data set's columns of a campaign row (see the module doc)."""
    out = {k: row.get(k) for k in RUN_COLUMNS}
    out.update({k: v for k, v in row.items()
                if METRIC_COLUMN.fullmatch(k) or FUZZY_COLUMN.fullmatch(k)})
    return out


def _cell(v) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:.{SIGNIFICANT}g}" if math.isfinite(v) else ""
    return str(v)


def _value(column: str, text: str):
    if text == "":
        return None
    if column in STRING_COLUMNS:
        return text
    if column in INT_COLUMNS:
        return int(float(text))
    return float(text)


def _row_order(manifest: dict):
    conds = {c["name"]: i for i, c in enumerate(manifest["conditions"])}
    scens = {s: i for i, s in enumerate(manifest["scenarios"])}
    ctrls = {c: i for i, c in enumerate(manifest["controllers"])}

    def key(r):
        return (conds.get(r.get("condition"), len(conds)), scens.get(r.get("scenario"), len(scens)),
                ctrls.get(r.get("controller"), len(ctrls)), int(r.get("seed") or 0))
    return key


def rows_csv(rows: list[dict]) -> str:
    """The CSV text of compact rows (columns: RUN_COLUMNS, the metrics in order, the fuzzy
    activity in order)."""
    metrics = sorted({k for r in rows for k in r if METRIC_COLUMN.fullmatch(k)}, key=_metric_order)
    fuzzy = sorted({k for r in rows for k in r if FUZZY_COLUMN.fullmatch(k)}, key=_fuzzy_order)
    cols = list(RUN_COLUMNS) + metrics + fuzzy
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for r in rows:
        w.writerow([_cell(r.get(c)) for c in cols])
    return buf.getvalue()


def parse_rows_csv(text: str) -> list[dict]:
    """The rows of :func:`rows_csv`'s text, typed (strings, integers, floats, None)."""
    reader = csv.reader(io.StringIO(text))
    cols = next(reader)
    return [{c: _value(c, t) for c, t in zip(cols, line)} for line in reader if line]


# -- tuning histories -------------------------------------------------------------------------
def history_name(info: dict, tune_dir: Path) -> str:
    """The name of a tuning folder's history in a data set (``tuning/<name>.json``): the
    controller for a search, ``score-<folder name>`` for a score-only folder (tune.json's
    ``score_only``)."""
    if not info.get("score_only"):
        return info["controller"]
    return "score-" + re.sub(r"[^A-Za-z0-9_.-]+", "_", Path(tune_dir).resolve().name)


def tuning_history(tune_dir: Path) -> dict:
    """A tuning folder (formation tune, a search or ``--score-only``) compactly: its name,
    tune.json (paths relative), every evaluation without its runs but each run's score, the
    best candidate's runs as compact rows (metrics and fuzzy activity)."""
    from tools.tuning.tune import run_score

    d = Path(tune_dir)
    info = json.loads((d / "tune.json").read_text())
    evals, best = [], None
    for line in (d / "evaluations.jsonl").read_text().splitlines():
        if not line.strip():
            continue
        e = json.loads(line)
        runs = e.get("runs") or []
        evals.append({"n": e.get("n"), "param": e.get("param"), "value": e.get("value"),
                      "score": e.get("score"), "accepted": e.get("accepted"),
                      "run_scores": [run_score(r) for r in runs]})
        if runs and (best is None or e["score"] < best["score"]):
            best = e
    rows = [{k: v for k, v in compact_row(r).items() if v is not None}
            for r in (best or {}).get("runs", [])]
    return {"name": history_name(info, d), "controller": info["controller"],
            "tune": portable(info), "evaluations": evals,
            "best": {"n": (best or {}).get("n"), "runs": rows}}


def write_histories(folder: Path, tune_dirs, previous: dict | None) -> list[str]:
    """Write the histories of ``tune_dirs`` into ``folder/tuning/`` (any other history there
    removed) and return their paths relative to ``folder``, sorted; without ``tune_dirs`` the
    ones ``previous`` (the manifest) lists that exist. ValueError: two folders of one name (two
    searches of one controller, or two score-only folders of one folder name)."""
    folder = Path(folder)
    if not tune_dirs:
        return sorted(rel for rel in (previous or {}).get("tuning") or []
                      if (folder / rel).exists())
    histories = {}
    for d in tune_dirs:
        h = tuning_history(d)
        if h["name"] in histories:
            raise ValueError(f"{d}: a second tuning named {h['name']!r} (one search per "
                             "controller; score-only folders are named by their folder)")
        histories[h["name"]] = h
    (folder / TUNING).mkdir(parents=True, exist_ok=True)
    for old in (folder / TUNING).glob("*.json"):
        if old.stem not in histories:
            old.unlink()
    for name, h in histories.items():
        write_text_atomic(folder / TUNING / f"{name}.json", canonical_json(h))
    return sorted(f"{TUNING}/{name}.json" for name in histories)


# -- writing and loading ----------------------------------------------------------------------
def _condition_entry(name: str, cond) -> dict:
    return {"name": name, **to_mapping(cond)}


def manifest_of(family, family_path, tuning: list[str], previous: dict | None) -> dict:
    """The manifest of a data set of ``family`` (``outputs`` kept from ``previous``)."""
    from mission.scenario import load_scenario, resolve_scenario_path

    outputs = (previous or {}).get("outputs") or {
        "page": f"docs/results/{family.name}.md", "section": family.name,
        "figures": "docs/img"}
    return {"format": FORMAT, "kind": FAMILY_KIND, "family": family.name,
            "family_file": portable(str(Path(family_path).resolve())), "seeds": family.seeds,
            "conditions": [_condition_entry(n, c) for n, c in family.conditions.items()],
            "scenarios": [load_scenario(resolve_scenario_path(s)).name for s in family.scenarios],
            "controllers": list(family.controllers), "rows": ROWS, "stats": STATS,
            "family_copy": FAMILY_COPY, "tuning": tuning, "outputs": outputs}


def kind_of(manifest: dict) -> str:
    """A manifest's kind: ``family`` (the default of a manifest that names none) or ``tuning``."""
    return manifest.get("kind") or FAMILY_KIND


def _previous(folder: Path) -> dict | None:
    path = Path(folder) / MANIFEST
    return json.loads(path.read_text()) if path.exists() else None


def write_data_set(folder: Path, family, family_path, rows: list[dict], tune_dirs=()) -> Path:
    """Write the data set of ``rows`` (campaign rows tagged by
    :func:`tools.compare.family.family_rows`) and the tunings (without ``tune_dirs``: the
    histories the folder holds already); returns the folder."""
    folder = Path(folder)
    (folder / TUNING).mkdir(parents=True, exist_ok=True)
    previous = _previous(folder)
    tuning = write_histories(folder, tune_dirs, previous)
    manifest = manifest_of(family, family_path, tuning, previous)
    manifest["runs"] = len(rows)
    compact = sorted((compact_row(r) for r in rows), key=_row_order(manifest))
    write_text_atomic(folder / MANIFEST, canonical_json(manifest))
    write_text_atomic(folder / FAMILY_COPY, Path(family_path).read_text())
    write_text_atomic(folder / ROWS, rows_csv(compact))
    write_text_atomic(folder / STATS, canonical_json(data_stats(load_data_set(folder))))
    return folder


def tuning_manifest(folder: Path, tuning: list[str], previous: dict | None) -> dict:
    """The manifest of a tuning set whose histories (``tuning``, relative to ``folder``) are
    written; ``outputs`` kept from ``previous``, else the page docs/results/<folder name>.md."""
    name = Path(folder).resolve().name
    outputs = (previous or {}).get("outputs") or {
        "page": f"docs/results/{name}.md", "section": name, "figures": "docs/img"}
    hs = [json.loads((Path(folder) / rel).read_text()) for rel in tuning]
    return {"format": FORMAT, "kind": TUNING_KIND, "runs": 0, "rows": None, "stats": STATS,
            "controllers": [c for c in CONTROLLERS if any(h["controller"] == c for h in hs)],
            "training": sorted({h["tune"].get("training", {}).get("name") or "-" for h in hs}),
            "tuning": tuning, "outputs": outputs}


def write_tuning_set(folder: Path, tune_dirs=()) -> Path:
    """Write a data set of tunings only (no run flown: the in-sample record) from tuning folders
    (searches or ``--score-only``; without ``tune_dirs``: the histories the folder holds
    already); returns the folder. ValueError: the folder holds a family's runs, or no tuning."""
    folder = Path(folder)
    previous = _previous(folder)
    if previous is not None and kind_of(previous) != TUNING_KIND:
        raise ValueError(f"{folder}: a family's data set (formation compare --family writes it)")
    tuning = write_histories(folder, tune_dirs, previous)
    if not tuning:
        raise ValueError(f"{folder}: no tuning folder given and none held")
    write_text_atomic(folder / MANIFEST, canonical_json(tuning_manifest(folder, tuning, previous)))
    write_text_atomic(folder / STATS, canonical_json(data_stats(load_data_set(folder))))
    return folder


def load_data_set(folder: Path) -> DataSet:
    """Read a data set folder (ValueError if its format is not this one's)."""
    folder = Path(folder)
    manifest = json.loads((folder / MANIFEST).read_text())
    if manifest.get("format") != FORMAT:
        raise ValueError(f"{folder / MANIFEST}: format {manifest.get('format')!r}, "
                         f"expected {FORMAT!r}")
    rows = parse_rows_csv((folder / manifest["rows"]).read_text()) if manifest.get("rows") else []
    tuning = {}
    for rel in manifest.get("tuning") or []:
        h = json.loads((folder / rel).read_text())
        tuning[h.get("name") or h["controller"]] = h
    return DataSet(folder, manifest, tuple(rows), tuning)


# -- statistics and rendering -----------------------------------------------------------------
def _provenance(ds: DataSet) -> dict:
    """What the header states: the commits, the run counts, the mismatch draws per condition."""
    out = {"commits": sorted({r.get("commit") or "unknown" for r in ds.rows}),
           "runs": len(ds.rows), "conditions": {}}
    for c in ds.manifest["conditions"]:
        rows = [r for r in ds.rows if r.get("condition") == c["name"]]
        draws = {}
        for (scn, seed), r in {(r["scenario"], r["seed"]): r for r in rows}.items():
            k = f"{_cell(r.get('effectiveness_scale'))}/{_cell(r.get('lift_scale'))}"
            draws[k] = draws.get(k, 0) + 1
        out["conditions"][c["name"]] = {
            "runs": len(rows), "sensors": sorted({r.get("sensors") or "-" for r in rows}),
            "mismatch_draws": draws}
    return out


def data_stats(ds: DataSet) -> dict:
    """stats.json of a data set: every statistic of the tables, from its rows and tunings."""
    from tools.compare.analysis import family_stats, in_sample

    if kind_of(ds.manifest) == TUNING_KIND:
        return json.loads(canonical_json({"kind": TUNING_KIND, "runs": 0,
                                          "in_sample": in_sample(ds.tuning)}))
    conds = [c["name"] for c in ds.manifest["conditions"]]
    stats = family_stats(list(ds.rows), conds, list(ds.manifest["scenarios"]))
    stats.update(family=ds.manifest["family"], data=_provenance(ds))
    if ds.tuning:
        stats["in_sample"] = in_sample(ds.tuning)
    return json.loads(canonical_json(stats))


def figure_name(ds: DataSet, condition: str) -> str:
    return f"{ds.manifest['family']}_{condition}.png"


def figures(ds: DataSet) -> dict[str, bytes]:
    """File name -> PNG bytes of every condition's figure."""
    from tools.compare.report import figure_png

    out = {}
    for c in ds.manifest.get("conditions") or []:
        rows = [r for r in ds.rows if r.get("condition") == c["name"]]
        if rows:
            out[figure_name(ds, c["name"])] = figure_png(rows, ds.manifest["scenarios"],
                                                         f"condition {c['name']}")
    return out


def section_text(ds: DataSet, stats: dict, figure_dir: str = "") -> str:
    """The rendered markdown (no title), figures linked under ``figure_dir``."""
    from tools.compare.report import render_section, render_tuning_section

    if kind_of(ds.manifest) == TUNING_KIND:
        return render_tuning_section(stats, data_name(ds.folder))
    flown = {r.get("condition") for r in ds.rows}
    links = {c["name"]: f"{figure_dir}{figure_name(ds, c['name'])}"
             for c in ds.manifest["conditions"] if c["name"] in flown}
    return render_section(stats, ds.manifest, links, data_name(ds.folder))


def render_from(folder: Path, out_dir: Path) -> Path:
    """Render compare.md, stats.json and the figures of a data set into ``out_dir``, flying
    nothing; returns compare.md's path."""
    from tools.compare.report import title

    ds = load_data_set(folder)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    stats = data_stats(ds)
    write_text_atomic(out_dir / STATS, canonical_json(stats))
    for name, png in figures(ds).items():
        write_bytes_atomic(out_dir / name, png)
    return write_text_atomic(out_dir / "compare.md",
                             title(ds.manifest) + "\n\n" + section_text(ds, stats))


def page_figure_dir(manifest: dict) -> str:
    """The figures folder as a link prefix from the output page."""
    out = manifest["outputs"]
    rel = os.path.relpath(Path("/") / out["figures"], (Path("/") / out["page"]).parent)
    return "" if rel == "." else rel.replace(os.sep, "/") + "/"


def published_section(ds: DataSet, stats: dict, root: Path = ROOT) -> tuple[Path, str, str]:
    """(page under ``root``, section name, the markdown that belongs between its markers)."""
    out = ds.manifest["outputs"]
    return (Path(root) / out["page"], out["section"],
            section_text(ds, stats, page_figure_dir(ds.manifest)).strip("\n"))


def extract(page_text: str, section: str) -> str | None:
    """The text between a section's markers in a page, blank lines around it dropped (None
    if the page has no such markers)."""
    b, e = BEGIN.format(section=section), END.format(section=section)
    if b not in page_text or e not in page_text:
        return None
    return page_text.split(b, 1)[1].split(e, 1)[0].strip("\n")


def splice(page_text: str, section: str, body: str) -> str:
    """``page_text`` with the section's text replaced by ``body`` (appended, with its markers,
    where the page has none)."""
    b, e = BEGIN.format(section=section), END.format(section=section)
    body = body.strip("\n")
    block = f"{b}\n\n{body}\n\n{e}"
    if b in page_text and e in page_text:
        head, rest = page_text.split(b, 1)
        return head + block + rest.split(e, 1)[1]
    return page_text.rstrip("\n") + "\n\n" + block + "\n"


def publish(folder: Path, root: Path = ROOT) -> Path:
    """Write a data set's rendered section into its page and its figures into its figures
    folder (the manifest's ``outputs``, under ``root``: the repository), removing the figure of
    a condition it holds no run of; returns the page."""
    from tools.compare.report import page_head

    ds = load_data_set(folder)
    page, section, body = published_section(ds, data_stats(ds), root)
    fig_dir = Path(root) / ds.manifest["outputs"]["figures"]
    pngs = figures(ds)
    for name, png in pngs.items():
        fig_dir.mkdir(parents=True, exist_ok=True)
        write_bytes_atomic(fig_dir / name, png)
    for c in ds.manifest.get("conditions") or []:  # a condition with no run has no figure
        stale = fig_dir / figure_name(ds, c["name"])
        if stale.name not in pngs and stale.exists():
            stale.unlink()
    page.parent.mkdir(parents=True, exist_ok=True)
    text = page.read_text() if page.exists() else page_head(ds.manifest, data_name(ds.folder))
    return write_text_atomic(page, splice(text, section, body))
