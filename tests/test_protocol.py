"""The tuning and evaluation protocol: disjoint sets, one objective, equal budgets, statistics.

These check the protocol's mechanics (docs/tuning.md, "Protocol"), never which controller wins.
"""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest
import yaml
from scipy.stats import wilcoxon

from gcs import controllers as C
from gcs.recorder import truth_series
from mission.configio import ConfigError
from mission.scenario import resolve_scenario_path
from tools.compare import analysis as CA
from tools.compare import family as CF
from tools.compare import stats as S
from tools.tuning import tune as T
from tools.tuning.protocol import (Condition, ProtocolError, check_disjoint, load_family,
                                   load_training_set)


def test_shipped_training_set_and_family_are_disjoint():
    training, family = load_training_set(), load_family()
    check_disjoint(training, family)
    assert len(family.scenarios) >= 5 and "paper_wedge" in family.scenarios
    assert len(training.runs) >= 4


def _family(tmp_path, extra: str):
    f = tmp_path / "family.yaml"
    f.write_text("name: f\nseeds: 3\nscenarios: [quick_trio]\n" + extra)
    return f


def test_family_conditions_default_to_one_clean_and_are_validated(tmp_path):
    assert load_family(_family(tmp_path, "")).conditions == {"clean": Condition()}
    shipped = load_family()
    assert list(shipped.conditions) == ["clean", "robust"]
    robust = shipped.conditions["robust"]
    assert robust.sensors == "default"
    assert robust.campaign_params()[1] == {
        "effectiveness_scale": {"dist": "choice", "values": [0.9, 1.1]},
        "lift_scale": {"dist": "choice", "values": [0.9, 1.1]}}
    for bad, match in (("conditions: {x: {bogus: 1}}", "bogus"),
                       ("conditions: {x: {sensors: no_such_sensors}}", "no_such_sensors"),
                       ("conditions: {x: {lift_scale: [0.9, 3.0]}}", "lift_scale"),
                       ("conditions: {Bad-Name: {}}", "Bad-Name"),
                       ("conditions: {}", "at least one"),
                       ("random: {params: {lift_scale: {dist: choice, values: [1.0]}}}\n"
                        "conditions: {x: {lift_scale: 0.9}}", "lift_scale")):
        with pytest.raises(ConfigError, match=match):
            load_family(_family(tmp_path, bad))


def test_conditions_share_the_seeds_draws_and_draw_the_mismatch_per_seed(tmp_path):
    """Every condition of a scenario draws the same wind per seed; the robust condition's
    scales are one of {0.9, 1.1} per seed, the same for every controller; its sensors reach
    the run's scenario."""
    from tools.campaign.spec import expand, load_campaign
    from tools.campaign.worker import per_run_scenario

    fam = load_family(_family(tmp_path, (
        "random: {params: {wind_east_m_s: {dist: normal, mean: 0.0, std: 4.0}}}\n"
        "conditions:\n  clean: {sensors: ideal}\n"
        "  robust: {sensors: default, effectiveness_scale: [0.9, 1.1], lift_scale: [0.9, 1.1]}\n")))
    runs = {}
    for cond in fam.conditions:
        f = tmp_path / f"{cond}.yaml"
        mapping = CF.campaign_mapping(fam, "quick_trio", cond)
        f.write_text(yaml.safe_dump(mapping, sort_keys=False))     # the order of the draws
        runs[cond] = expand(load_campaign(f), f)
    wind = {c: {(s.params.controller, s.params.seed): s.params.wind_east_m_s for s in r}
            for c, r in runs.items()}
    assert wind["clean"] == wind["robust"] and len(set(wind["clean"].values())) == 3
    for s in runs["clean"]:
        assert (s.params.sensors, s.params.effectiveness_scale, s.params.lift_scale) == \
            ("ideal", 1.0, 1.0)
    per_seed = {}
    for s in runs["robust"]:
        pair = (s.params.effectiveness_scale, s.params.lift_scale)
        assert set(pair) <= {0.9, 1.1} and s.params.sensors == "default"
        assert per_seed.setdefault(s.params.seed, pair) == pair       # every controller alike
    scen = per_run_scenario(runs["robust"][0])
    assert scen["sensors"] == "default" and all(a["sensors"] is None for a in scen["aircraft"])


def _training_file(tmp_path, scenario_path, extra=""):
    f = tmp_path / "training.yaml"
    f.write_text(f"name: t\nruns:\n  - {{scenario: {scenario_path}, seed: 1{extra}}}\n")
    return f


def test_refuses_an_evaluation_scenario_by_name(tmp_path):
    f = _training_file(tmp_path, resolve_scenario_path("high_diamond"))
    with pytest.raises(ProtocolError, match="high_diamond"):
        check_disjoint(load_training_set(f), load_family())


def test_refuses_the_paper_scenario_under_another_name(tmp_path):
    data = yaml.safe_load(resolve_scenario_path("paper_wedge").read_text())
    data["name"] = "my_wedge"
    data["world"] = {"turbulence": "light"}          # another sky is still the same flight
    scen = tmp_path / "my_wedge.yaml"
    scen.write_text(yaml.safe_dump(data))
    with pytest.raises(ProtocolError, match="same flight"):
        check_disjoint(load_training_set(_training_file(tmp_path, scen)), None)


# -- near-copies (tools/tuning/nearcopy.py) ------------------------------------------------------
def _paper():
    return yaml.safe_load(resolve_scenario_path("paper_wedge").read_text())


def _rotate_ne(n, e, deg):
    """(north, east) rotated clockwise by ``deg`` (a heading change of ``deg``)."""
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return n * c - e * s, n * s + e * c


def _moved(data, deg, shift_n, shift_e, name="moved"):
    """The scenario ``data`` rotated by ``deg`` about the origin and shifted, as a whole."""
    d = copy.deepcopy(data)
    d["name"] = name

    def place(obj, xk="x_m", yk="y_m"):
        obj[xk], obj[yk] = (v + s for v, s in zip(_rotate_ne(obj[xk], obj[yk], deg),
                                                  (shift_n, shift_e)))
    for a in d["aircraft"]:
        place(a["initial"])
        a["initial"]["heading_deg"] = (a["initial"].get("heading_deg", 0.0) + deg) % 360.0
    for w in d["route"]["waypoints"]:
        place(w)
    for o in d.get("static_obstacles", []):
        place(o)
    for o in d.get("moving_obstacles", []):
        place(o)
        o["vx_m_s"], o["vy_m_s"] = _rotate_ne(o["vx_m_s"], o["vy_m_s"], deg)
    return d


def _refusal(tmp_path, data):
    scen = tmp_path / f"{data['name']}.yaml"
    scen.write_text(yaml.safe_dump(data))
    try:
        check_disjoint(load_training_set(_training_file(tmp_path, scen)), load_family())
    except ProtocolError as exc:
        return str(exc)
    return None


def test_refuses_a_shifted_and_rotated_copy_of_the_paper_scenario(tmp_path):
    why = _refusal(tmp_path, _moved(_paper(), 137.0, 40_000.0, -25_000.0))
    assert why and "near-copy of the evaluation scenario 'paper_wedge'" in why
    assert "formation step" in why and "3 of the 3 obstacles" in why


def test_refuses_an_obstacle_stripped_copy_with_fewer_followers(tmp_path):
    """The paper's formations without its obstacles (all followers, or Follower 2 alone) at its
    condition, rotated: still the step the evaluation measures."""
    d = _moved(_paper(), 250.0, 1000.0, 2000.0, "stripped")
    d.pop("static_obstacles")
    d.pop("moving_obstacles")
    d["formation_changes"] = [{"t_s": 25.0, "formation": "wedge"}]       # another time
    d["route"]["time_limit_s"] = 130.0
    why = _refusal(tmp_path, d)
    assert why and "'paper_wedge'" in why and "0 of the 3 obstacles" in why
    alone = copy.deepcopy(d)
    alone["name"] = "alone"
    alone["aircraft"] = [a for a in d["aircraft"] if a["sysid"] in (1, 3)]
    for f in alone["formations"].values():
        f["slots"] = {3: f["slots"][3]}
    why = _refusal(tmp_path, alone)
    assert why and "follower 3's slots" in why and "'paper_wedge'" in why


def test_refuses_a_mirrored_copy_and_an_obstacle_course_copy(tmp_path):
    d = _moved(_paper(), 30.0, 0.0, 0.0, "mirror")
    for f in d["formations"].values():                   # the wedge flown left for right
        for slot in f["slots"].values():
            slot["dy_m"] = -slot["dy_m"] + 20.0
    why = _refusal(tmp_path, d)
    assert why and "formation step" in why and "mirrored" in why
    course = _moved(_paper(), 90.0, 0.0, 0.0, "course")
    for f in course["formations"].values():              # other formations, the same obstacles
        for slot in f["slots"].values():
            slot["dx_m"] *= 1.5
    why = _refusal(tmp_path, course)
    assert why and "obstacle course" in why


def test_accepts_another_flight_condition_with_other_formations(tmp_path):
    d = _moved(_paper(), 60.0, 0.0, 0.0, "higher")
    for a in d["aircraft"]:
        a["initial"]["h_m"] += 500.0                     # 3500 m: 17 % above the paper's
    d["route"]["waypoints"][0]["h_m"] += 500.0
    for f in d["formations"].values():
        for slot in f["slots"].values():
            slot["dx_m"] *= 0.7
    assert _refusal(tmp_path, d) is None
    d["formations"] = _paper()["formations"]             # the same formations: 17 % is not 10 %
    assert _refusal(tmp_path, d) is None
    for a in d["aircraft"]:
        a["initial"]["h_m"] -= 250.0                     # 3250 m: 8 %, a near-copy again
    assert "formation step" in _refusal(tmp_path, d)


def test_training_set_rejects_a_controller_and_unknown_keys(tmp_path):
    scen = load_training_set().runs[0].path
    with pytest.raises(ConfigError, match="controller"):
        load_training_set(_training_file(tmp_path, scen, ", controller: pid"))
    with pytest.raises(ConfigError, match="bogus"):
        load_training_set(_training_file(tmp_path, scen, ", bogus: 1"))


def test_pid_layer_includes_derivative_gains_and_zero_kd_is_searchable():
    cfgs = T.load_configs()
    for ch in ("x", "y", "z"):
        assert f"pid:{ch}.kd" in T.PARAMS["pid"]
    c = copy.deepcopy(cfgs)
    T.set_param(c, "pid:x.kd", 0.0)
    kp, ki = T.get_param(c, "pid:x.kp"), T.get_param(c, "pid:x.ki")
    assert T.start_value(c, "pid:x.kd") == pytest.approx(kp ** 2 / (4 * ki))


def test_affc_layer_is_only_the_adaptive_factor():
    assert all(p.startswith("affc:factor_") for p in T.PARAMS["affc"])
    assert not set(T.PARAMS["affc"]) & set(T.PARAMS["fc"])


def test_objective_refers_to_no_other_controller():
    """The score of a row is a function of that row alone: the same row scores the same
    whichever controller flew it, and whatever other rows exist."""
    row = {"status": "ok", "truth.n_safety_violations": 0,
           "truth.formation_change.3.dx.rise_time_s": 10.0,
           "truth.formation_change.3.dx.settling_time_s": 20.0,
           "truth.formation_change.3.dx.overshoot_pct": 1.5,
           "truth.formation_change.3.dx.steady_state_error_m": 0.25,
           "truth.formation_change.3.dy.overshoot_pct": None,
           "truth.formation_change.3.dy.steady_state_error_m": 0.5}
    expect = 10 + 20 + T.W_OS * 1.5 + T.W_ESS * 0.25 + T.W_ESS * 0.5
    for c in ("pid", "fc", "affc"):
        assert T.run_score(dict(row, controller=c)) == pytest.approx(expect)
    assert T.score([row, row]) == pytest.approx(expect)
    unsafe = dict(row, **{"truth.n_safety_violations": 2})
    assert T.run_score(unsafe) == pytest.approx(expect + 2 * T.W_UNSAFE)
    assert T.run_score({"status": "failed"}) == T.J_FAILED


@pytest.mark.parametrize("kind", T.KINDS)
def test_every_kind_gets_the_same_search_and_budget(kind):
    """A fake evaluator (a smooth bowl in log-parameters) counts the evaluations."""
    calls = []
    start = T.load_configs()
    target = {p: 1.7 * (T.start_value(start, p) or 1.0) for p in T.PARAMS[kind]}

    def evaluate(cands):
        out = []
        for c in cands:
            calls.append(1)
            j = sum(np.log(max(T.get_param(c, p), 1e-12) / target[p]) ** 2 for p in target)
            out.append((float(j), [{"status": "ok"}]))
        return out

    res = T.coordinate_search(kind, copy.deepcopy(start), evaluate, budget=17)
    assert res["evaluations"] == len(calls) <= 17
    assert res["score"] <= res["start_score"]
    if kind != "affc":                 # enough parameters to spend the whole budget
        assert len(calls) == 17


def test_candidate_files_build_every_controller(tmp_path):
    cfgs = T.load_configs()
    T.set_param(cfgs, "affc:factor_spread", 0.8)
    for name, text in T.controller_files(cfgs):
        (tmp_path / name).write_text(text)
    for kind in T.KINDS:
        ctrl = C.make_controller(kind, 2, tmp_path / f"{kind}.yaml")
        assert ctrl.kind == kind
    affc = C.make_controller("affc", 1, tmp_path / "affc.yaml")
    assert affc.affc_config.factor_spread == 0.8 and affc.fc_config.error_sign == "signed"


def test_candidate_files_in_memory_are_the_files_on_disk(tmp_path):
    """A candidate's files held in memory (how campaign workers fly them) build the controller
    its files written to a folder build; a file it lacks is a ConfigError naming it."""
    cfgs = T.load_configs()
    T.set_param(cfgs, "fc:x.dkp_max", 0.7)
    files = dict(T.controller_files(cfgs))
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    for kind in T.KINDS:
        mem = C.make_controller(kind, 2, files=files)
        disk = C.make_controller(kind, 2, tmp_path / f"{kind}.yaml")
        assert mem.config == disk.config
        assert getattr(mem, "fc_config", None) == getattr(disk, "fc_config", None)
    with pytest.raises(ConfigError, match="pid.yaml"):
        C.make_controller("fc", 2, files={"fc.yaml": files["fc.yaml"]})


def test_affc_factor_range_is_an_affine_map_of_table2():
    shipped = C.make_controller("affc", 3)
    base = C.AFFCController(3, shipped.config, shipped.fc_config, shipped.gain_table,
                            C.AFFCConfig(), shipped.factor_table)      # Table 2 as written
    e = np.array([[0.0] * 7, [50.0, 200, 5, 3, 0.02, 0.1, 0.1], [500.0, -400, -50, 20, 0.1, 0.4, 0.5]])
    ec = np.array([[0.0] * 7, [10.0, -20, 1, 1, 0.01, 0.05, 0.1], [-80.0, 60, 10, 4, 0.05, 0.1, 0.5]])
    f = base.factor(e, ec)
    cfg = C.AFFCConfig(factor_center=1.1, factor_spread=0.5)
    moved = C.AFFCController(3, base.config, base.fc_config, base.gain_table, cfg,
                             base.factor_table)
    np.testing.assert_allclose(moved.factor(e, ec), 1.1 + 0.5 * (f - 1.0), atol=1e-12)
    with pytest.raises(ValueError, match="must stay > 0"):
        C.AFFCController(1, base.config, base.fc_config, base.gain_table,
                         C.AFFCConfig(factor_center=0.5, factor_spread=1.0), base.factor_table)


def test_install_writes_only_the_tuned_kind(tmp_path):
    dest = tmp_path / "controllers"
    dest.mkdir()
    for name in ("pid.yaml", "fc.yaml", "affc.yaml"):
        (dest / name).write_text((C.CONTROLLER_DIR / name).read_text())
    before = {n: (dest / n).read_text() for n in ("pid.yaml", "fc.yaml", "affc.yaml")}
    folder = tmp_path / "tune"
    folder.mkdir()
    info = {"best": {"pid:x.kp": 0.0123, "pid:x.kd": 0.004}, "training": {"name": "t"},
            "budget": 3, "evaluations": 3, "start_score": 2.0, "best_score": 1.0,
            "commit": "abc"}
    (folder / "tune.json").write_text(json.dumps(info))
    (folder / "best").mkdir()
    (folder / "best" / "pid.yaml").write_text(before["pid.yaml"])
    T.install("pid", folder, dest)
    assert (dest / "fc.yaml").read_text() == before["fc.yaml"]
    assert (dest / "affc.yaml").read_text() == before["affc.yaml"]
    pid = C.load_pid_config(dest / "pid.yaml")
    assert pid.channels.x.kp == 0.0123 and pid.channels.x.kd == 0.004


def test_install_takes_the_whole_layer_as_flown(tmp_path):
    """A key the search did not move (set by the neutral start) is installed as flown; the
    installed file's references to the other files stay."""
    dest = tmp_path / "controllers"
    dest.mkdir()
    for name in ("pid.yaml", "fc.yaml", "affc.yaml"):
        (dest / name).write_text((C.CONTROLLER_DIR / name).read_text())
    folder = tmp_path / "tune"
    (folder / "best").mkdir(parents=True)
    flown = T.load_configs(dest)["fc"]
    flown["gain_table"] = "/elsewhere/table1.yaml"
    flown["channels"]["v"]["e_max"] = 12.5
    (folder / "best" / "fc.yaml").write_text(T.dump(flown))
    info = {"best": {"fc:x.e_max": 111.0}, "training": {"name": "t"}, "budget": 3,
            "evaluations": 3, "start_score": 2.0, "best_score": 1.0, "commit": "abc"}
    (folder / "tune.json").write_text(json.dumps(info))
    T.install("fc", folder, dest)
    fc = T.load_configs(dest)["fc"]
    assert fc["channels"]["v"]["e_max"] == 12.5 and fc["channels"]["x"]["e_max"] == 111.0
    assert fc["gain_table"] == "../fuzzy/table1_pid_gains.yaml"


# -- statistics ---------------------------------------------------------------------------------
def test_summary_intervals_are_seeded_percentile_bootstraps():
    from scipy.stats import bootstrap

    x = list(np.random.default_rng(3).normal(10.0, 2.0, 20))
    s = CA.summary(x)
    assert s["n"] == 20 and s["median"] == pytest.approx(float(np.median(x)))
    assert s["median_ci95"][0] < s["median"] < s["median_ci95"][1]
    assert s["mean_ci95"][0] < s["mean"] < s["mean_ci95"][1]
    ref = bootstrap((np.array(x),), np.median, confidence_level=0.95, n_resamples=S.BOOT_RESAMPLES,
                    method="percentile", rng=np.random.default_rng(S.BOOT_SEED))
    assert s["median_ci95"] == pytest.approx([ref.confidence_interval.low,
                                              ref.confidence_interval.high])
    assert CA.summary(x) == s
    assert CA.summary([1.0, 1.0])["median_ci95"] == [1.0, 1.0]
    assert CA.summary([None])["n"] == 0 and CA.summary([None])["median_ci95"] is None


def test_paired_test_is_scipys_wilcoxon_on_common_seeds():
    gen = np.random.default_rng(4)
    a = {s: float(v) for s, v in enumerate(gen.normal(0, 1, 20))}
    b = {s: float(v) + 0.3 for s, v in enumerate(gen.normal(0, 1, 20))}
    b[7] = None
    r = CA.paired(a, b)
    seeds = [s for s in a if b[s] is not None]
    d = np.array([a[s] - b[s] for s in seeds])
    assert r["n"] == 19 and r["p"] == pytest.approx(wilcoxon(d).pvalue)
    assert r["wins"] == int((d < 0).sum())
    assert [k for k, _ in r["diffs"]] == seeds
    assert [v for _, v in r["diffs"]] == pytest.approx(list(d))
    assert r["median_diff"] == pytest.approx(float(np.median(d)))
    assert r["median_diff_ci95"][0] <= r["median_diff"] <= r["median_diff_ci95"][1]
    assert CA.paired({0: 1.0}, {0: 1.0})["p"] == 1.0
    assert CA.paired({0: 1.0}, {0: None})["p"] is None


def test_holm_matches_a_hand_example():
    # sorted: 0.005 x4 = 0.02, 0.01 x3 = 0.03, 0.03 x2 = 0.06, 0.04 x1 = 0.04 -> 0.06 (monotone)
    assert S.holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert S.holm([0.5, 0.6]) == pytest.approx([1.0, 1.0])           # capped at 1
    assert S.holm([0.02]) == pytest.approx([0.02]) and S.holm([]) == []


def _rows(scenario, effect, seeds=20, condition="clean"):
    """Rows of one scenario: affc's dy t_s ``effect`` s off fc's on every seed."""
    gen = np.random.default_rng(len(scenario))
    out = []
    for seed in range(seeds):
        base = 40.0 + float(gen.normal(0, 3))
        for c, ts in (("pid", base + float(gen.normal(0, 1))), ("fc", base),
                      ("affc", base + effect)):
            out.append({"status": "ok", "controller": c, "seed": seed, "scenario": scenario,
                        "condition": condition, "truth.n_safety_violations": 0,
                        "truth.formation_change.2.dy.overshoot_pct": 1.0,
                        "truth.formation_change.2.dy.settling_time_s": ts})
    return out


def test_verdict_counts_scenarios_at_holm_adjusted_p():
    rows = _rows("a", -5.0) + _rows("b", -5.0) + _rows("c", 0.0)
    st = CA.family_stats(rows, ["clean"], ["a", "b", "c"])
    cs = st["conditions"][0]
    tests = [pr for s in cs["scenarios"] for e in s["metrics"] for pr in e["pairs"].values()]
    assert cs["tests"]["m"] == len([t for t in tests if t["p"] is not None]) > 3
    assert cs["tests"]["method"] == "Holm-Bonferroni"
    ps = [t["p"] for t in tests if t["p"] is not None]
    assert [t["p_holm"] for t in tests if t["p"] is not None] == pytest.approx(S.holm(ps))
    v = next(v for v in cs["verdict"] if v["metric"] == "settling_time_s" and v["axis"] == "dy"
             and v["pair"] == "affc-fc")
    assert v["tested"] == ["a", "b", "c"] and v["lower"] == ["a", "b"] and v["higher"] == []
    pooled = next(e for e in cs["pooled"] if e["metric"] == "settling_time_s")
    assert pooled["per_controller"]["fc"]["n"] == 60 and pooled["pairs"]["affc-fc"]["n"] == 60
    assert "p" not in pooled["pairs"]["affc-fc"]               # descriptive: no pooled test


def test_run_value_means_the_stepping_followers_and_counts_censoring():
    row = {"status": "ok",
           "truth.formation_change.2.dx.overshoot_pct": 1.0,
           "truth.formation_change.2.dx.settling_time_s": 30.0,
           "truth.formation_change.3.dx.overshoot_pct": 2.0,
           "truth.formation_change.3.dx.settling_time_s": None,
           "truth.formation_change.4.dx.overshoot_pct": None,       # no step on dx
           "truth.formation_change.4.dx.settling_time_s": None}
    v, censored = CA.run_value(row, "dx", "settling_time_s")
    assert v == pytest.approx((30.0 + CA.WINDOW_S) / 2) and censored
    assert CA.run_value(row, "dx", "settling_time_s", only="2") == (30.0, False)
    assert CA.run_value({"status": "failed"}, "dx", "settling_time_s") == (None, False)


def test_scenario_stats_pairs_by_seed_and_counts_success():
    rows = []
    for seed in range(6):
        for c, ts in (("pid", 40.0), ("fc", 35.0), ("affc", 30.0)):
            rows.append({"status": "ok", "controller": c, "seed": seed,
                         "truth.n_safety_violations": 1 if (c == "fc" and seed == 0) else 0,
                         "truth.formation_change.2.dy.overshoot_pct": 1.0,
                         "truth.formation_change.2.dy.settling_time_s": ts + seed,
                         "formation_change.2.dy.overshoot_pct": 1.0,
                         "formation_change.2.dy.settling_time_s": ts + seed + 0.5})
    st = CA.scenario_stats("x", rows)
    assert st["success"]["fc"] == {"n": 6, "ok": 5} and st["success"]["pid"]["ok"] == 6
    e = next(m for m in st["metrics"] if m["metric"] == "settling_time_s" and m["axis"] == "dy")
    assert e["per_controller"]["pid"]["median"] == pytest.approx(42.5)
    assert e["per_controller"]["pid"]["estimate"]["median"] == pytest.approx(43.0)
    assert e["pairs"]["affc-fc"]["median_diff"] == pytest.approx(-5.0)
    assert e["pairs"]["affc-fc"]["wins"] == 6


def test_truth_series_measures_errors_from_the_true_positions():
    series = {"t": np.array([0.0, 1.0]), "x": np.zeros((2, 2)), "y": np.zeros((2, 2)),
              "h": np.zeros((2, 2)),
              "e_x": np.array([[5.0], [1.0]]), "e_y": np.array([[0.0], [2.0]]),
              "e_z": np.array([[0.0], [0.0]]),
              "r_x": np.array([[-505.0], [-501.0]]), "r_y": np.array([[0.0], [-2.0]]),
              "r_z": np.array([[0.0], [0.0]]),
              "truth_x": np.ones((2, 2)), "truth_y": np.ones((2, 2)), "truth_h": np.ones((2, 2)),
              "truth_r_x": np.array([[-503.0], [-500.0]]), "truth_r_y": np.array([[1.0], [0.0]]),
              "truth_r_z": np.array([[0.5], [0.0]])}
    t = truth_series(series)
    np.testing.assert_allclose(t["e_x"], [[3.0], [0.0]])      # slot -500: desired - true
    np.testing.assert_allclose(t["e_y"], [[-1.0], [0.0]])
    np.testing.assert_allclose(t["e_z"], [[-0.5], [0.0]])
    assert (t["x"] == 1.0).all() and truth_series({"t": np.zeros(2)}) is None


def test_lockstep_metrics_hold_the_truth_beside_the_estimate():
    from tools.runtime.lockstep import simulate

    m = simulate(str(resolve_scenario_path("quick_trio")), duration_s=6.0)
    assert set(m["truth"]) >= {"formation_change", "slot_error", "min_separation_m",
                               "safety_violations"}
    for pair, d in m["min_separation_m"].items():        # the estimate follows the truth
        assert abs(m["truth"]["min_separation_m"][pair] - d) < 25.0


def test_a_candidate_flies_from_memory():
    """A training run's spec carries its candidate's files; the worker flies them with no file
    written (tools/campaign/worker.py)."""
    import dataclasses

    from tools.campaign.worker import execute_run

    cfgs = T.load_configs()
    T.set_param(cfgs, "pid:x.kp", 1.1 * T.get_param(cfgs, "pid:x.kp"))
    spec = T.training_specs(load_training_set(T.DEFAULT_TRAINING), "pid", cfgs)[0]
    assert dict(spec.controller_files)["pid.yaml"]
    row = execute_run(dataclasses.replace(spec, duration_s=2.0))
    assert row["status"] == "ok", row["error"]
    assert row["controller_flown"] == "pid" and row["sim_time_s"] >= 2.0
