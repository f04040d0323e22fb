"""The evidence of `formation compare --family`: the data set, and the tables rendered from it
without flying (`formation compare --from`), byte for byte (docs/tuning.md, "Evidence").

Every data set committed under docs/results/data/*/ must render its page's section and its
stats.json exactly; with none committed the same check runs on a synthetic data set. These
check the mechanism, never which controller wins.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from tools.compare import evidence as EV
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


def _tune_dir(tmp_path: Path, controller: str) -> Path:
    """A tuning folder as `formation tune` writes it: tune.json and evaluations.jsonl."""
    d = tmp_path / f"{controller}-run"
    d.mkdir()
    run = _row("clean", "quick_trio", controller, 0)
    (d / "tune.json").write_text(json.dumps({
        "controller": controller, "budget": 2, "evaluations": 2, "start_score": 9.0,
        "best_score": 8.0, "wall_time_s": 3.0, "commit": COMMIT,
        "training": {"source": str(ROOT / "config" / "training" / "training.yaml"),
                     "runs": [{"path": str(tmp_path / "x.yaml")}]}}))
    evals = [{"n": 1, "param": None, "value": None, "score": 9.0, "accepted": True,
              "params": {"k": 1.0}, "runs": [run]},
             {"n": 2, "param": "k", "value": 1.5, "score": 8.0, "accepted": True,
              "params": {"k": 1.5}, "runs": [run]}]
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


@pytest.mark.parametrize("data", DATA_SETS or [None],
                         ids=[p.name for p in DATA_SETS] or ["synthetic"])
def test_committed_pages_are_rendered_from_the_committed_data(data, tmp_path):
    if data is None:               # nothing committed yet: the same check on a synthetic set
        data = synthetic(tmp_path)
        EV.publish(data, root=tmp_path)
        _check_published(data, tmp_path)
        page = tmp_path / "docs" / "results" / "synth.md"
        page.write_text(page.read_text().replace("42.00", "42.01"))
        with pytest.raises(AssertionError, match="differs"):
            _check_published(data, tmp_path)
        return
    _check_published(data, ROOT)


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
