"""The evidence of `formation compare --family`: the data set, and the tables rendered from it
without flying (`formation compare --from`), byte for byte (docs/tuning.md, "Evidence").

Every data set committed under docs/results/data/*/ (a family's or tunings only) must render
its page's section and its stats.json exactly; the same check runs on a synthetic family set
and a synthetic tuning set. These check the mechanism, never which controller wins.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from tools.compare import evidence as EV
from tools.runtime.outcome import flatten_metrics
from tools.tuning.protocol import load_family

ROOT = Path(__file__).resolve().parents[1]
DATA_SETS = sorted(p.parent for p in (ROOT / "docs" / "results" / "data").glob("*/manifest.json"))
COMMIT = "93ae42f" + "0" * 33
FAMILY = """\
name: synth
seeds: 5
scenarios: [paper_wedge, quick_trio]
conditions:
  clean: {sensors: ideal}
  robust: {sensors: default, effectiveness_scale: [0.9, 1.1], lift_scale: [0.9, 1.1]}
"""
STEP = {"pid": 40.0, "fc": 35.0, "affc": 30.0}


def _row(cond: str, scenario: str, controller: str, seed: int) -> dict:
    """A run with known values: t_s dy = STEP[controller] + seed on both followers."""
    ts = STEP[controller] + seed
    r = {"commit": COMMIT, "family": "synth", "condition": cond, "scenario": scenario,
         "controller": controller, "seed": seed,
         "sensors": "ideal" if cond == "clean" else "default",
         "effectiveness_scale": 1.0 if cond == "clean" else (0.9, 1.1)[seed % 2],
         "lift_scale": 1.0 if cond == "clean" else (0.9, 1.1)[(seed // 2) % 2],
         "wind_east_m_s": 0.5 * seed, "turbulence": "light", "status": "ok",
         "measured_follower": 3, "truth.n_safety_violations": 0, "worker": "w1",
         "links.2.loss_pct": 0.0}
    for sysid in ("2", "3"):
        for pre, off in (("truth.", 0.0), ("", 0.25)):
            r[f"{pre}formation_change.{sysid}.dy.overshoot_pct"] = 1.0
            r[f"{pre}formation_change.{sysid}.dy.settling_time_s"] = ts + off
            r[f"{pre}formation_change.{sysid}.dy.rise_time_s"] = None     # censored: 100 s
            r[f"{pre}slot_error.{sysid}.mean_last_50s_m"] = 1.0 + 0.1 * seed + off
            r[f"{pre}slot_error.{sysid}.max_m"] = 10.0 + seed
    return r


def synthetic(tmp_path: Path, tune_dirs=()) -> Path:
    """A data set of 2 conditions x 2 scenarios x 3 controllers x 5 seeds, written by the
    same function as `formation compare --family`; returns its folder."""
    fam = tmp_path / "synth.yaml"
    fam.write_text(FAMILY)
    rows = [_row(c, s, k, seed) for c in ("clean", "robust") for s in ("quick_trio", "paper_wedge")
            for k in ("affc", "pid", "fc") for seed in range(5)]
    return EV.write_data_set(tmp_path / "data", load_family(fam), fam, rows, tune_dirs)


def test_rows_keep_the_data_set_columns_and_round_trip_through_the_csv(tmp_path):
    ds = EV.load_data_set(synthetic(tmp_path))
    assert len(ds.rows) == 60
    first = ds.rows[0]
    assert (first["condition"], first["scenario"], first["controller"], first["seed"]) == \
        ("clean", "paper_wedge", "pid", 0)                 # sorted by the manifest's order
    assert "worker" not in first and "links.2.loss_pct" not in first
    assert first["truth.formation_change.3.dy.settling_time_s"] == 40.0
    assert first["formation_change.3.dy.settling_time_s"] == 40.25          # the estimate
    assert first["truth.formation_change.3.dy.rise_time_s"] is None
    assert first["commit"] == COMMIT and first["measured_follower"] == 3
    assert EV.parse_rows_csv(EV.rows_csv(list(ds.rows))) == list(ds.rows)
    robust = [r for r in ds.rows if r["condition"] == "robust"]
    assert {r["effectiveness_scale"] for r in robust} == {0.9, 1.1}
    assert {r["sensors"] for r in robust} == {"default"}


def test_a_data_set_renders_the_same_bytes_every_time(tmp_path):
    """Markdown, stats.json and (on one installation) the PNGs: identical renders."""
    data = synthetic(tmp_path)
    a = EV.render_from(data, tmp_path / "a").parent
    b = EV.render_from(data, tmp_path / "b").parent
    names = sorted(p.name for p in a.iterdir())
    assert names == ["compare.md", "stats.json", "synth_clean.png", "synth_robust.png"]
    for n in names:
        assert (a / n).read_bytes() == (b / n).read_bytes(), n
    assert (a / "stats.json").read_bytes() == (data / "stats.json").read_bytes()
    png = (a / "synth_clean.png").read_bytes()
    assert b"Software" not in png and b"Creation" not in png


def test_rows_give_the_expected_tables(tmp_path):
    data = synthetic(tmp_path)
    md = EV.render_from(data, tmp_path / "out").read_text()
    stats = json.loads((data / "stats.json").read_text())
    clean = stats["conditions"][0]
    assert [s["scenario"] for s in clean["scenarios"]] == ["paper_wedge", "quick_trio"]
    trio = clean["scenarios"][1]
    e = next(m for m in trio["metrics"] if m["metric"] == "settling_time_s" and m["axis"] == "dy")
    assert e["per_controller"]["pid"]["median"] == 42.0                 # 40 + seeds 0..4
    assert e["per_controller"]["pid"]["median_ci95"][0] >= 40.0
    pr = e["pairs"]["affc-fc"]
    assert pr["diffs"] == [[s, -5.0] for s in range(5)] and pr["median_diff_ci95"] == [-5.0, -5.0]
    assert pr["p"] == pytest.approx(0.0625)                # exact signed-rank, n = 5, all < 0
    m = clean["tests"]["m"]
    assert pr["p_holm"] == pytest.approx(min(1.0, m * 0.0625))
    rise = next(x for x in trio["metrics"] if x["metric"] == "rise_time_s")
    assert rise["per_controller"]["fc"]["censored"] == 5 and rise["pairs"]["fc-pid"]["p"] == 1.0
    # the markdown
    assert "| formation mean | dy | t_s (s) | 42.00 [40.00, 44.00] | 37.00 [35.00, 39.00] | " \
           "32.00 [30.00, 34.00] | -5.00 [-5.00, -5.00]; p 0.062, Holm 1.000; 5/5 |" in md
    assert f"Paired tests: m = {m} " in md and "Holm-Bonferroni" in md
    assert "| dy t_s (s) | lower in 0 of 2; higher in 0 |" in md
    assert "| quick_trio | 5/5 | 5/5 | 5/5 |" in md
    assert "| formation mean | dy t_s (s) | 42.00 [" in md                  # pooled table
    assert md.count("## Condition `") == 2 and "![condition robust" in md
    assert md.splitlines()[2].startswith("Flown at 93ae42f.")


def test_splice_replaces_only_its_section():
    page = "# P\n\nintro\n\n" + EV.BEGIN.format(section="s") + "\n\nold\n\n" + \
        EV.END.format(section="s") + "\n\nafter\n"
    new = EV.splice(page, "s", "new table\n")
    assert EV.extract(new, "s") == "new table" and new.endswith("\n\nafter\n")
    assert new.startswith("# P\n\nintro\n\n") and EV.splice(new, "s", "new table") == new
    assert EV.extract(EV.splice("# Q\n", "t", "x"), "t") == "x"
    assert EV.extract("# Q\n", "t") is None


def _tune_dir(tmp_path: Path, controller: str, *, folder: str | None = None,
              scores=(9.0, 8.0), runs=None, **extra) -> Path:
    """A tuning folder as `formation tune` writes it: tune.json (``extra`` added) and
    evaluations.jsonl, a start and one better candidate flying ``runs`` (default one run)."""
    d = tmp_path / (folder or f"{controller}-run")
    d.mkdir()
    runs = runs or [_row("clean", "quick_trio", controller, 0)]
    (d / "tune.json").write_text(json.dumps({
        "controller": controller, "budget": 2, "evaluations": 2, "start_score": scores[0],
        "best_score": scores[1], "wall_time_s": 3.0, "commit": COMMIT, "start_from": "neutral",
        "training": {"name": "default",
                     "source": str(ROOT / "config" / "training" / "training.yaml"),
                     "runs": [{"path": str(tmp_path / "x.yaml"), "sensors": "ideal"}]},
        **extra}))
    evals = [{"n": 1, "param": None, "value": None, "score": scores[0], "accepted": True,
              "params": {"k": 1.0}, "runs": runs},
             {"n": 2, "param": "k", "value": 1.5, "score": scores[1], "accepted": True,
              "params": {"k": 1.5}, "runs": runs}][:1 if extra.get("score_only") else 2]
    (d / "evaluations.jsonl").write_text("".join(json.dumps(e) + "\n" for e in evals))
    return d


def test_tuning_history_is_compact_and_names_no_machine_path(tmp_path):
    h = EV.tuning_history(_tune_dir(tmp_path, "pid"))
    text = json.dumps(h)
    assert str(tmp_path) not in text and str(ROOT) not in text
    assert h["tune"]["training"]["source"] == "config/training/training.yaml"
    assert h["best"]["n"] == 2 and len(h["best"]["runs"]) == 1
    assert [len(e["run_scores"]) for e in h["evaluations"]] == [1, 1]
    assert "worker" not in h["best"]["runs"][0]


def test_tuning_histories_render_the_in_sample_table(tmp_path):
    data = synthetic(tmp_path, tune_dirs=[_tune_dir(tmp_path, c) for c in ("fc", "pid")])
    assert EV.load_data_set(data).manifest["tuning"] == ["tuning/fc.json", "tuning/pid.json"]
    md = EV.render_from(data, tmp_path / "out").read_text()
    assert "## In sample" in md and "| objective J, start -> best | 9.0 -> 8.0 | 9.0 -> 8.0 |" in md
    assert "| dy t_s (s) | 40.00 | 35.00 |" in md and "tuned at 93ae42f (pid), 93ae42f (fc)." in md


def _check_published(data: Path, root: Path) -> None:
    """The page's section and stats.json are what the data set renders (figures: present)."""
    ds = EV.load_data_set(data)
    stats = EV.data_stats(ds)
    assert EV.canonical_json(stats) == (data / ds.manifest["stats"]).read_text(), \
        f"{data}: stats.json is not what its rows render (formation compare --from)"
    page, section, body = EV.published_section(ds, stats, root)
    found = EV.extract(page.read_text(), section)
    assert found is not None, f"{page}: no section {section!r}"
    assert found == body, (f"{page}: section {section!r} differs from what {data} renders; "
                           f"formation compare --from {data.name} --publish")
    fig_dir = root / ds.manifest["outputs"]["figures"]
    for name in EV.figures(ds):
        assert (fig_dir / name).exists(), f"{fig_dir / name}: missing"


@pytest.mark.parametrize("data", DATA_SETS, ids=[p.name for p in DATA_SETS])
def test_committed_pages_are_rendered_from_the_committed_data(data):
    _check_published(data, ROOT)


def test_a_synthetic_family_set_publishes_and_its_check_catches_an_edit(tmp_path):
    data = synthetic(tmp_path)
    EV.publish(data, root=tmp_path)
    _check_published(data, tmp_path)
    page = tmp_path / "docs" / "results" / "synth.md"
    page.write_text(page.read_text().replace("42.00", "42.01"))
    with pytest.raises(AssertionError, match="differs"):
        _check_published(data, tmp_path)


def test_a_condition_not_flown_yet_has_no_figure_and_its_old_one_goes(tmp_path):
    """A family flown in parts: a condition without runs links no figure, and publishing
    removes the figure an earlier data set left for it."""
    fam = tmp_path / "synth.yaml"
    fam.write_text(FAMILY)
    rows = [_row("clean", s, k, seed) for s in ("quick_trio", "paper_wedge")
            for k in ("affc", "pid", "fc") for seed in range(5)]
    data = EV.write_data_set(tmp_path / "data", load_family(fam), fam, rows)
    old = tmp_path / "docs" / "img" / "synth_robust.png"
    old.parent.mkdir(parents=True)
    old.write_bytes(b"an earlier flight")
    page = EV.publish(data, root=tmp_path)
    assert not old.exists() and (old.parent / "synth_clean.png").exists()
    text = page.read_text()
    assert "synth_clean.png" in text and "synth_robust.png" not in text
    _check_published(data, tmp_path)


# -- a data set of tunings only ---------------------------------------------------------------
FC_POINT = {"params": {"affc:factor_center": 1.0, "affc:factor_spread": 0.0}, "score": 9.0,
            "admissible": True, "why_not": None}
AFFC_BLOCK = {
    "fc_point": FC_POINT,
    "table2_as_written": {"params": {"affc:factor_center": 1.0, "affc:factor_spread": 1.0},
                          "score": 12.5, "admissible": False, "why_not": "largest factor 2.4"},
    "others": {"table2_half_anchored": {
        "params": {"affc:factor_center": 0.9, "affc:factor_spread": 0.5}, "score": None,
        "admissible": False, "why_not": "lowest output -0.1 <= 0"}},
    "best": {"params": {"affc:factor_center": 1.05, "affc:factor_spread": 0.25}, "score": 7.0},
    "searches": [], "f_max": 1.8}


def _fuzzy_run(controller: str, seed: int, sat: float, dki: float | None) -> dict:
    """A training run whose metrics.json has fuzzy activity on x and y (z never flown),
    flattened into its row as the campaign worker does."""
    ch = {"ticks": 100, "saturated_frac": sat, "e_saturated_frac": sat, "ec_saturated_frac": 0.0,
          "dkp_of_base": 2 * sat, "dki_of_base": dki, "dkd_of_base": 0.0, "dkp_of_full": 0.5,
          "dki_of_full": 0.5, "dkd_of_full": 0.0}
    if controller == "affc":
        ch["mean_factor"] = 1.0 + sat
    activity = flatten_metrics({"fuzzy_activity": {"x": ch, "y": dict(ch, saturated_frac=1.0),
                                                   "z": None}})
    return {**_row("clean", "quick_trio", controller, seed), **activity}


def _tuning_folders(tmp_path: Path) -> list[Path]:
    """pid, fc and affc searches, and a score-only AFFC folder of Table 2 as written."""
    runs = {c: [_fuzzy_run(c, 0, 0.25, None), _fuzzy_run(c, 1, 0.75, 0.5)] for c in ("fc", "affc")}
    return [_tune_dir(tmp_path, "pid", scores=(20.0, 15.0)),
            _tune_dir(tmp_path, "fc", scores=(12.0, 9.0), runs=runs["fc"]),
            _tune_dir(tmp_path, "affc", scores=(9.0, 7.0), runs=runs["affc"], affc=AFFC_BLOCK),
            _tune_dir(tmp_path, "affc", folder="affc-table2", scores=(10.0, 10.0),
                      runs=runs["affc"][:1], score_only=True, score=10.0, budget=1,
                      evaluations=1, start_from="installed",
                      controllers=str(ROOT / "config" / "controllers"),
                      start={"affc:factor_center": 1.0, "affc:factor_spread": 1.0})]


def test_campaign_rows_carry_the_fuzzy_activity_and_the_data_set_keeps_it():
    row = _fuzzy_run("affc", 0, 0.25, None)
    assert row["fuzzy_activity.x.saturated_frac"] == 0.25
    assert row["fuzzy_activity.x.mean_factor"] == 1.25 and row["fuzzy_activity.x.ticks"] == 100
    assert not any(k.startswith("fuzzy_activity.z.") for k in row)
    assert "fuzzy_activity.x.ticks" not in EV.compact_row(row)
    compact = EV.compact_row(row)
    assert EV.parse_rows_csv(EV.rows_csv([compact]))[0]["fuzzy_activity.y.saturated_frac"] == 1.0
    assert not any(k.startswith("fuzzy_activity.")                    # PID: null
                   for k in flatten_metrics({"fuzzy_activity": None}))


def test_a_tuning_set_holds_no_run_and_renders_the_same_bytes_twice(tmp_path):
    data = EV.write_tuning_set(tmp_path / "tuning", _tuning_folders(tmp_path))
    ds = EV.load_data_set(data)
    assert ds.manifest["kind"] == "tuning" and ds.manifest["runs"] == 0
    assert ds.manifest["rows"] is None and ds.rows == ()
    assert ds.manifest["tuning"] == ["tuning/affc.json", "tuning/fc.json", "tuning/pid.json",
                                     "tuning/score-affc-table2.json"]
    assert ds.manifest["controllers"] == ["pid", "fc", "affc"]
    assert ds.manifest["outputs"] == {"page": "docs/results/tuning.md", "section": "tuning",
                                      "figures": "docs/img"}
    assert sorted(p.name for p in data.iterdir()) == ["manifest.json", "stats.json", "tuning"]
    a = EV.render_from(data, tmp_path / "a").parent
    b = EV.render_from(data, tmp_path / "b").parent
    assert sorted(p.name for p in a.iterdir()) == ["compare.md", "stats.json"]
    for n in ("compare.md", "stats.json"):
        assert (a / n).read_bytes() == (b / n).read_bytes(), n
    assert (a / "stats.json").read_bytes() == (data / "stats.json").read_bytes()
    assert str(tmp_path) not in (data / "tuning" / "score-affc-table2.json").read_text()


def test_a_tuning_set_gives_the_expected_in_sample_tables(tmp_path):
    data = EV.write_tuning_set(tmp_path / "tuning", _tuning_folders(tmp_path))
    md = EV.render_from(data, tmp_path / "out").read_text()
    lines = md.splitlines()
    assert lines[0] == "# In sample: the tunings on the training set"
    assert lines[2] == ("Tuned at 93ae42f (pid), 93ae42f (fc), 93ae42f (affc); scored at 93ae42f "
                        "(score-affc-table2). Data set `tuning` (tunings only, no held-out run: 4 "
                        "tuning histories), rendered by `formation compare --from`.")
    score = "AFFC (`score-affc-table2`)"
    assert f"|  | PID | FC | AFFC | {score} |" in md
    assert "| objective J, start -> best | 20.0 -> 15.0 | 12.0 -> 9.0 | 9.0 -> 7.0 | 10.0 |" in md
    assert "| budget / evaluations used | 2 / 2 | 2 / 2 | 2 / 2 | 1 / 1 |" in md
    assert ("| start | neutral | neutral | neutral | Table 2 as written (factor_center 1, "
            "factor_spread 1) over the FC of the files of `config/controllers` |") in md
    assert "| commit |" not in md and "Tuned at 93ae42f" in md
    assert "| training set |" + " default: 1 run, sensors ideal |" * 4 in md
    assert "| dy t_s (s) | 40.00 | 35.50 | 30.50 | 30.00 |" in md      # seeds 0, 1: + 0.5
    # AFFC's points side by side
    assert "| FC point (f = 1) | 1.000 | 0.000 | 9.00 |" in md
    assert ("| Table 2 as written | 1.000 | 1.000 | 12.50 (a reference, not a candidate: "
            "largest factor 2.4) |") in md
    assert ("| Table 2 at half its range, f(0, 0) = 1 | 0.900 | 0.500 | not flown (lowest "
            "output -0.1 <= 0) |") in md
    assert "| best | 1.050 | 0.250 | 7.00 |" in md
    # the fuzzy activity: the mean over the best candidate's runs (a null skipped)
    assert "| FC | x | 2 | 0.500 | 1.000 | 0.500 | 0.000 | - |" in md
    assert "| FC | y | 2 | 1.000 | 1.000 | 0.500 | 0.000 | - |" in md
    assert "| FC | z | 0 | - | - | - | - | - |" in md
    assert "| AFFC | x | 2 | 0.500 | 1.000 | 0.500 | 0.000 | 1.500 |" in md
    assert f"| {score} | x | 1 | 0.250 | 0.500 | - | 0.000 | 1.250 |" in md
    assert "| PID | x |" not in md and "No fuzzy activity" not in md
    stats = json.loads((data / "stats.json").read_text())
    assert stats["in_sample"]["fc"]["fuzzy"]["x"]["saturated_frac"] == 0.5


def test_a_tuning_set_is_rewritten_refuses_a_family_and_a_second_search(tmp_path):
    folders = _tuning_folders(tmp_path)
    data = EV.write_tuning_set(tmp_path / "tuning", folders)
    stats = (data / "stats.json").read_bytes()
    EV.write_tuning_set(data)                                   # from the histories it holds
    assert (data / "stats.json").read_bytes() == stats
    EV.write_tuning_set(data, folders[:2])
    assert sorted(p.name for p in (data / "tuning").iterdir()) == ["fc.json", "pid.json"]
    with pytest.raises(ValueError, match="a second tuning named 'pid'"):
        EV.write_tuning_set(data, [folders[0], _tune_dir(tmp_path, "pid", folder="pid-again")])
    with pytest.raises(ValueError, match="family"):
        EV.write_tuning_set(synthetic(tmp_path))
    with pytest.raises(ValueError, match="no tuning"):
        EV.write_tuning_set(tmp_path / "empty")


def test_formation_compare_writes_a_tuning_set_from_the_command_line(tmp_path, capsys):
    from tools.cli import build_parser

    folders = [str(d) for d in _tuning_folders(tmp_path)]
    args = build_parser().parse_args(["compare", "--tuning", *folders,
                                      "--data", str(tmp_path / "tuning"),
                                      "--out", str(tmp_path / "out")])
    assert args.func(args) == 0
    assert (tmp_path / "out" / "compare.md").read_text().startswith("# In sample")
    args = build_parser().parse_args(["compare", "--tuning", *folders])
    assert args.func(args) == 2 and "--data DATA_DIR" in capsys.readouterr().out


def test_a_synthetic_tuning_set_publishes_into_a_new_page(tmp_path):
    data = EV.write_tuning_set(tmp_path / "tuning", _tuning_folders(tmp_path))
    page = EV.publish(data, root=tmp_path)
    assert page == tmp_path / "docs" / "results" / "tuning.md"
    text = page.read_text()
    assert text.startswith("# In sample: the tunings on the training set\n\nEvery number below "
                           "the marker is in sample")
    assert "formation compare --from tuning --publish" in text
    _check_published(data, tmp_path)
    assert not (tmp_path / "docs" / "img").exists()            # a tuning set has no figure
    page.write_text(text.replace("| 12.0 -> 9.0 |", "| 12.0 -> 9.1 |"))
    with pytest.raises(AssertionError, match="differs"):
        _check_published(data, tmp_path)


MACHINE_PATH = re.compile(r"(?<![\w.])(/(home|work|tmp|root|Users|mnt|var)/|runs/(?!s\b))")


def test_results_pages_name_no_machine_path_or_run_folder():
    bad = [f"{p.name}:{n}: {line.strip()[:80]}"
           for p in sorted((ROOT / "docs" / "results").rglob("*.md"))
           for n, line in enumerate(p.read_text().splitlines(), 1) if MACHINE_PATH.search(line)]
    assert not bad, "\n".join(bad)


def test_the_shipped_family_writes_its_manifest_targets(tmp_path):
    fam = load_family()
    m = EV.manifest_of(fam, ROOT / "config" / "evaluation" / "heldout.yaml", [], None)
    assert m["family_file"] == "config/evaluation/heldout.yaml"
    assert m["outputs"] == {"page": "docs/results/heldout.md", "section": "heldout",
                            "figures": "docs/img"}
    assert [c["name"] for c in m["conditions"]] == ["clean", "robust"]
    assert np.all([isinstance(s, str) for s in m["scenarios"]])
