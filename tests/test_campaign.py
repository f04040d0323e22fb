"""`formation campaign` on a LocalCluster: rows, failures as rows, resume; campaign files."""

import json
from pathlib import Path

import pytest

from mission.configio import ConfigError
from tools.campaign.engine import run_campaign
from tools.campaign.report import write_campaign_report
from tools.campaign.results import read_rows
from tools.campaign.spec import expand, load_campaign
from tools.campaign.worker import execute_run, per_run_scenario

ROOT = Path(__file__).resolve().parent.parent

TINY = """\
name: tiny
scenario: quick_trio
duration_s: 20
timeout_s: 120
seeds: [0, 1]
fixed: {controller: pid}
grid:
  link_profile: [clean, latency_100ms_loss_5, no_such_profile]
"""


def _write(tmp_path: Path, text: str, name: str = "c.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_tiny_campaign_rows_failures_and_resume(tmp_path):
    camp = _write(tmp_path, TINY)
    out = tmp_path / "out"
    s = run_campaign(camp, out, workers=2)
    assert (s.planned, s.flown, s.ok, s.failed) == (6, 6, 4, 2)
    rows = read_rows(out)
    assert len(rows) == 6
    assert {r["key"] for r in rows} == {spec.key for spec in expand(load_campaign(camp), camp)}
    bad = [r for r in rows if r["status"] != "ok"]
    assert {r["link_profile"] for r in bad} == {"no_such_profile"}
    assert all("no_such_profile" in r["error"] for r in bad)
    good = [r for r in rows if r["status"] == "ok"]
    assert all(r["sim_time_s"] == pytest.approx(20.0, abs=0.1) for r in good)
    assert all(r["min_separation_overall_m"] > 100 and r["safe"] for r in good)
    assert len({r["worker"] for r in rows}) >= 1 and all(r["worker"] != "" for r in rows)
    lossy = [r for r in good if r["link_profile"] == "latency_100ms_loss_5"]
    assert all(r["links.2.loss_pct"] > 0 for r in lossy)
    # columnar file + CSV, one row per run
    import pyarrow.parquet as pq

    table = pq.read_table(out / "results.parquet")
    assert table.num_rows == 6 and "formation_change.3.dx.rise_time_s" in table.column_names
    assert len((out / "results.csv").read_text().strip().splitlines()) == 7
    # resume: nothing new
    again = run_campaign(camp, out, workers=2)
    assert (again.skipped, again.flown) == (6, 0)
    assert len((out / "rows.jsonl").read_text().splitlines()) == 6
    md = write_campaign_report(out).read_text()
    assert "Headline" in md and "no_such_profile" in md
    assert (out / "campaign_boxplots.png").stat().st_size > 1000


def test_timeout_is_a_row(tmp_path):
    camp = _write(tmp_path, TINY.replace("timeout_s: 120", "timeout_s: 0.5")
                  .replace("duration_s: 20", "duration_s: 30"))
    spec = expand(load_campaign(camp), camp)[0]
    row = execute_run(spec)
    assert row["status"] == "timeout" and "wall time" in row["error"]


def test_campaign_file_validation(tmp_path):
    with pytest.raises(ConfigError, match="bogus"):
        load_campaign(_write(tmp_path, TINY + "bogus: 1\n"))
    with pytest.raises(ConfigError, match=r"grid.loss_prob\[1\]"):
        load_campaign(_write(tmp_path, TINY.replace("link_profile: [clean, latency_100ms_loss_5, "
                                                    "no_such_profile]", "loss_prob: [0.1, 1.5]")))
    with pytest.raises(ConfigError, match="run parameters"):
        load_campaign(_write(tmp_path, TINY.replace("link_profile:", "not_a_param:")))
    for name in ("small", "robustness"):
        c = load_campaign(ROOT / "config" / "campaigns" / f"{name}.yaml")
        assert len(expand(c, ROOT / "config" / "campaigns" / f"{name}.yaml")) > 0


def test_expansion_is_stable_and_keyed_on_inputs(tmp_path):
    text = TINY.replace("grid:\n  link_profile: [clean, latency_100ms_loss_5, no_such_profile]",
                        "grid:\n  latency_s: [0.0, 0.2]\nrandom:\n  draws: 3\n  params:\n"
                        "    wind_east_m_s: {dist: normal, mean: 0, std: 5}\n"
                        "    turbulence: {dist: choice, values: [none, light]}\n"
                        "    dispersion_pos_m: {dist: uniform, low: 10, high: 50}\n")
    camp = _write(tmp_path, text)
    a = expand(load_campaign(camp), camp)
    b = expand(load_campaign(camp), camp)
    assert len(a) == 2 * 2 * 3
    assert [s.key for s in a] == [s.key for s in b]
    assert len({s.key for s in a}) == len(a)
    # common random numbers: both latencies see the same draws for a (seed, draw)
    assert a[0].params.wind_east_m_s == a[6].params.wind_east_m_s
    other = expand(load_campaign(camp), camp, fingerprint={"project_version": "9",
                                                           "config_hash": "x"})
    assert not {s.key for s in a} & {s.key for s in other}
    # the per-run scenario carries the world and the dispersed initial states
    data = per_run_scenario(a[0])
    assert data["world"]["turbulence"] == a[0].params.turbulence
    assert data["aircraft"][0]["initial"]["x_m"] != 0.0
    json.dumps(data)


TINY_FAMILY = """\
name: tinyfam
seeds: 1
duration_s: 35
timeout_s: 300
scenarios: [quick_trio]
random:
  params:
    wind_east_m_s: {dist: normal, mean: 0.0, std: 3.0}
conditions:
  clean: {sensors: ideal}
  robust: {sensors: default, effectiveness_scale: [0.9, 1.1], lift_scale: [0.9, 1.1]}
"""


def test_compare_family_flies_its_conditions_and_renders_from_its_data_set(tmp_path, monkeypatch):
    """compare --family: DIR/<condition>/<scenario>/ run folders, a data set whose rows record
    their condition, sensors and mismatch, and tables that --from renders again unchanged."""
    from tools.compare.evidence import load_data_set, render_from
    from tools.compare.family import compare_family

    fam = _write(tmp_path, TINY_FAMILY, "tinyfam.yaml")
    out = tmp_path / "out"
    md = compare_family(fam, out, workers=1, show_progress=False, log=lambda *_: None)
    for cond in ("clean", "robust"):
        assert len(read_rows(out / cond / "quick_trio")) == 3
    ds = load_data_set(out / "data")
    rows = {(r["condition"], r["controller"]): r for r in ds.rows}
    assert len(ds.rows) == 6 and all(r["status"] == "ok" for r in ds.rows)
    assert all(r["commit"] and r["family"] == "tinyfam" for r in ds.rows)
    for c in ("pid", "fc", "affc"):
        clean, robust = rows[("clean", c)], rows[("robust", c)]
        assert (clean["sensors"], clean["effectiveness_scale"], clean["lift_scale"]) == \
            ("ideal", 1.0, 1.0)
        assert robust["sensors"] == "default"
        assert (robust["effectiveness_scale"], robust["lift_scale"]) == \
            (rows[("robust", "pid")]["effectiveness_scale"], rows[("robust", "pid")]["lift_scale"])
        assert {robust["effectiveness_scale"], robust["lift_scale"]} <= {0.9, 1.1}
        assert clean["wind_east_m_s"] == robust["wind_east_m_s"]
        assert clean["truth.slot_error.2.mean_last_50s_m"] is not None
        assert clean["slot_error.2.mean_last_50s_m"] is not None            # the estimate
    text = md.read_text()
    assert "## Condition `clean`" in text and "## Condition `robust`" in text and "m = " in text
    again = render_from(out / "data", tmp_path / "again")
    assert again.read_text() == text
    assert (tmp_path / "again" / "stats.json").read_bytes() == (out / "stats.json").read_bytes()
    # another sitting, its run folders gone: the data set's runs are kept, none flown again
    import tools.compare.reuse as reuse
    from tools.campaign.results import read_rows as rows_in

    before = (out / "data" / "rows.csv").read_text()
    monkeypatch.setattr(reuse, "same_flight_code", lambda commit, root=None: True)
    compare_family(fam, tmp_path / "later", workers=1, show_progress=False,
                   log=lambda *_: None, data_dir=out / "data", limit=2)
    assert not any(rows_in(tmp_path / "later" / c / "quick_trio") for c in ("clean", "robust"))
    assert (out / "data" / "rows.csv").read_text() == before
    # other flight code: nothing kept, and --limit flies only that many
    monkeypatch.setattr(reuse, "same_flight_code", lambda commit, root=None: False)
    compare_family(fam, tmp_path / "other", workers=1, show_progress=False,
                   log=lambda *_: None, data_dir=tmp_path / "other_data", limit=1)
    assert len(load_data_set(tmp_path / "other_data").rows) == 1


def test_draws_keeps_the_first_draws_of_every_grid_point():
    """--draws N: the runs of the first N draws, keyed as in the whole campaign (a paired
    subset); fewer than one draw is refused."""
    from tools.campaign.engine import _overridden

    path = Path("config/campaigns/popup_limits.yaml")
    camp = load_campaign(path)
    whole = {s.key: s for s in expand(camp, path)}
    part = expand(_overridden(camp, "paper", 2), path)
    assert len(part) == len(whole) * 2 // camp.random.draws
    paired = expand(_overridden(camp, None, 2), path)
    assert {s.key for s in paired} <= set(whole)
    assert all(s.params == whole[s.key].params for s in paired)
    with pytest.raises(ValueError, match="--draws"):
        _overridden(camp, None, 0)
