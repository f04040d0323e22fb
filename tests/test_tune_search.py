"""The AFFC search as FC's nested model, the factor bound and score-only (tools/tuning/tune.py).

A fake objective stands in for the flights: J is a known function of (factor_center,
factor_spread), so the tests check the search's mechanics, never a flight outcome.
"""

from __future__ import annotations

import json
import math

import pytest

from tools.tuning import affc as A
from tools.tuning import neutral as N
from tools.tuning import search as S
from tools.tuning import tune as T
from tools.tuning.protocol import load_training_set


def _factor(c):
    return T.get_param(c, "affc:factor_center"), T.get_param(c, "affc:factor_spread")


class Fake:
    """Counts evaluations and keeps every candidate flown."""

    def __init__(self, j):
        self.j, self.flown = j, []

    def __call__(self, cands):
        out = []
        for c in cands:
            self.flown.append(_factor(c))
            out.append((float(self.j(*_factor(c))), [{"status": "ok"}]))
        return out


def _neutral_affc():
    cfgs = T.load_configs()
    for p, v in N.AFFC_NEUTRAL.items():
        T.set_param(cfgs, p, v)
    return cfgs


def _bowl(center, spread):
    return 10.0 + math.log(center / 1.2) ** 2 + (spread - 0.3) ** 2


def test_affc_search_starts_from_the_fc_point_and_table2_and_keeps_the_best():
    fake, records = Fake(_bowl), []
    res = A.affc_search(_neutral_affc(), fake, budget=30, f_max=50.0, log=lambda s: None,
                        record=records.append)
    third = pytest.approx((1 - 0.5 * 0.5333, 0.5), abs=1e-3)      # f(0, 0) = 1.533
    assert fake.flown[:3] == [(1.0, 0.0), (1.0, 1.0), third]
    assert res["evaluations"] == len(fake.flown) <= 30
    assert [r["n"] for r in records] == list(range(1, len(records) + 1))
    assert {r["start"] for r in records} == set(res["points"])
    assert [s["start"] for s in res["searches"]] == list(res["points"])     # one search each
    j_fc = res["points"]["fc_point"]["score"]
    assert j_fc == pytest.approx(_bowl(1.0, 0.0))
    assert res["points"]["table2_as_written"]["score"] == pytest.approx(_bowl(1.0, 1.0))
    assert res["score"] <= j_fc and res["score"] == min(_bowl(*f) for f in fake.flown)
    assert res["score"] == pytest.approx(_bowl(*_factor(res["cfgs"])))
    fc_search = next(s for s in res["searches"] if s["start"] == "fc_point")
    assert fc_search["best"]["affc:factor_spread"] > 0.0      # additive steps leave spread 0


def test_affc_at_its_optimum_on_the_fc_point_returns_the_fc_point():
    res = A.affc_search(_neutral_affc(), Fake(lambda c, s: 5.0 + (c - 1) ** 2 + s), budget=20,
                        f_max=50.0, log=lambda s: None)
    assert _factor(res["cfgs"]) == (1.0, 0.0)
    assert res["score"] == res["points"]["fc_point"]["score"] == 5.0


def test_spread_moves_additively_and_never_below_zero():
    c = _neutral_affc()
    assert S.moves(c, "affc:factor_spread", 1.5) == [0.5]
    T.set_param(c, "affc:factor_spread", 0.3)
    assert S.moves(c, "affc:factor_spread", 1.5) == pytest.approx([0.8, 0.0])
    assert S.moves(c, "affc:factor_center", 1.5) == pytest.approx([1.5, 1 / 1.5])
    assert S.searchable(_neutral_affc(), "affc:factor_spread")


def test_factor_bound_keeps_the_search_where_table1_grades_the_settling_band():
    steps = N.TypicalSteps(200.0, 300.0, 50.0)
    fc = {"channels": {"x": {"e_max": 200.0}, "y": {"e_max": 600.0}, "z": {"e_max": 25.0}}}
    assert A.factor_bound(fc, steps) == pytest.approx(25.0 / (0.02 * 50.0))       # z binds
    table = A._factor_table()
    f_max = 4.0
    fake = Fake(lambda c, s: -(c + s))                       # wants ever larger factors
    res = A.affc_search(_neutral_affc(), fake, budget=40, f_max=f_max, log=lambda s: None,
                        extra_starts={"installed": (49.5, 78.2)}, table=table)
    for center, spread in fake.flown[2:]:                    # all but the two reference points
        lo, hi = A.factor_range(center, spread, table)
        assert lo > 0.0 and hi <= f_max + 1e-9
    assert (49.5, 78.2) not in fake.flown
    inst = res["points"]["installed"]
    assert inst["admissible"] is False and "bound" in inst["why_not"] and inst["score"] is None
    assert A.factor_range(*_factor(res["cfgs"]), table)[1] <= f_max + 1e-9
    check = A.affc_admissible(table, f_max)
    assert check(_neutral_affc()) is None
    c = _neutral_affc()
    T.set_param(c, "affc:factor_center", 0.5)
    T.set_param(c, "affc:factor_spread", 1.0)
    assert "lowest" in check(c)


def test_affc_needs_budget_for_its_start_points():
    with pytest.raises(ValueError, match="at least 3"):
        A.affc_search(_neutral_affc(), Fake(_bowl), budget=2, f_max=50.0, log=lambda s: None)


def test_an_affc_worse_than_its_fc_point_fails_loudly(monkeypatch):
    """A search that ends worse than the FC point (here a broken one) fails the tuning."""
    def broken(kind, cfgs, evaluate, budget, *a, start=None, **kw):
        return {"cfgs": cfgs, "score": start[0] + 1.0, "evaluations": 0, "start_score": start[0]}

    monkeypatch.setattr(A, "coordinate_search", broken)
    with pytest.raises(A.TuningError, match="worse than the FC point") as exc:
        A.affc_search(_neutral_affc(), Fake(_bowl), budget=10, f_max=50.0, log=lambda s: None)
    assert exc.value.result["points"]["fc_point"]["score"] == pytest.approx(_bowl(1.0, 0.0))


def test_the_cli_fails_with_a_nonzero_exit_when_the_tuning_fails(monkeypatch, capsys, tmp_path):
    def failing(*a, **kw):
        raise A.TuningError("affc: the best J 2 is worse than the FC point's 1")

    monkeypatch.setattr(T, "tune", failing)
    import argparse
    ap = argparse.ArgumentParser()
    T.add_parser(ap.add_subparsers())
    args = ap.parse_args(["tune", "--controller", "affc", "--out", str(tmp_path)])
    assert T.run(args) == 3
    assert "FAILED" in capsys.readouterr().out


def test_score_only_flies_the_files_once_and_records_j(tmp_path):
    fake = Fake(_bowl)
    info = T.score_only("affc", tmp_path / "s", evaluate=fake)
    assert len(fake.flown) == 1 and fake.flown[0] == _factor(T.load_configs())
    saved = json.loads((tmp_path / "s" / "tune.json").read_text())
    assert saved["score_only"] is True and saved["start_from"] == "installed"
    assert saved["score"] == pytest.approx(info["score"]) == pytest.approx(_bowl(*fake.flown[0]))
    assert len((tmp_path / "s" / "evaluations.jsonl").read_text().splitlines()) == 1
    fake = Fake(_bowl)
    T.score_only("affc", tmp_path / "n", evaluate=fake, start="neutral")     # the FC point
    assert fake.flown == [(1.0, 0.0)]


def test_coordinate_search_skips_inadmissible_candidates_at_no_cost():
    calls = []

    def evaluate(cands):
        calls.extend(cands)
        return [(float(T.get_param(c, "affc:factor_center")), []) for c in cands]

    res = T.coordinate_search("affc", _neutral_affc(), evaluate, budget=10, log=lambda s: None,
                              admissible=lambda c: "no" if T.get_param(c, "affc:factor_center")
                              < 0.9 else None, start=(1.0, []))
    assert all(T.get_param(c, "affc:factor_center") >= 0.9 for c in calls)
    assert res["evaluations"] == len(calls) and res["start_score"] == 1.0


def test_training_steps_feed_the_factor_bound_of_the_installed_fc():
    bound = A.factor_bound(T.load_configs()["fc"], N.typical_steps(load_training_set()))
    assert bound > 1.0
