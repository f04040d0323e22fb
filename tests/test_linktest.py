"""The link test matrix (docs/linktest.md), in `formation sim` (lockstep, seeded): a subset of the
matrix through `formation linktest`'s own code, and the 30 s cut of every link."""

import itertools
import math

import pytest
import yaml

from gcs.controllers import make_controller
from tools.runtime.impairment import DirectionProfile, LinkProfile, LinkProfiles
from tools.links.linktest import Combined, Matrix, run_matrix
from tools.runtime.world import build_world
from mission.modes import Mode
from vehicle_sim.config import load_settings

pytestmark = pytest.mark.slow  # flights of over ~10 s: left out by `make test-fast`

PAPER = "config/missions/paper_wedge.yaml"


@pytest.fixture(scope="module")
def subset(tmp_path_factory):
    out = tmp_path_factory.mktemp("linktest")
    # the look-ahead avoidance: the predictive field starts avoiding obstacles 1 and 2 inside
    # the e_ss window these bounds are about (docs/linktest.md, "What the tests check")
    data = yaml.safe_load(open(PAPER))
    data["guidance"]["apf_mode"] = "lookahead"
    paper = out / "paper_wedge.yaml"
    paper.write_text(yaml.safe_dump(data))
    matrix = Matrix(latency_s=(0.0,), combined=(Combined(latency_s=0.1, loss=0.05),
                                                 Combined(latency_s=0.5, loss=0.2)))
    rows = run_matrix(str(paper), matrix, out, "affc", seed=0, show_progress=False, jobs=2)
    return out, {r["case"]: r for r in rows}


def test_subset_writes_table_and_plots(subset):
    out, rows = subset
    assert set(rows) == {"latency 0 ms", "100 ms + 5 % loss", "500 ms + 20 % loss"}
    table = (out / "linktest.md").read_text()
    assert all(name in table for name in rows)
    assert (out / "linktest_error.png").stat().st_size > 10_000
    assert (out / "case02" / "link_profile.yaml").exists()


def test_100ms_and_5pct_loss_keeps_f2_within_its_bounds(subset):
    _, rows = subset
    clean, bad = rows["latency 0 ms"], rows["100 ms + 5 % loss"]
    for axis in ("dx", "dy"):
        assert bad[f"f2_{axis}_ess_m"] <= 1.0
        assert abs(bad[f"f2_{axis}_settling_s"] - clean[f"f2_{axis}_settling_s"]) \
            <= 0.2 * clean[f"f2_{axis}_settling_s"]


def test_500ms_and_20pct_loss_has_no_safety_violation(subset):
    _, rows = subset
    assert rows["500 ms + 20 % loss"]["end_reason"] == "target_reached"
    assert rows["500 ms + 20 % loss"]["safety_violations"] == 0
    assert rows["500 ms + 20 % loss"]["failsafe_events"] == 0


def test_all_links_cut_30s_in_the_wedge_hold_separate_and_rejoin():
    cut_s, dur_s = 90.0, 30.0  # the wedge formed at t = 50 s and has settled
    cut = LinkProfile(up=DirectionProfile(outages_s=((cut_s, dur_s),)),
                      down=DirectionProfile(outages_s=((cut_s, dur_s),)))
    w = build_world(PAPER, 0, lambda n: make_controller("affc", n),
                    link_profiles=LinkProfiles(default=cut))
    short_s = load_settings().failsafe.short_timeout_s
    held_at: dict[int, float] = {}
    min_sep = math.inf
    rejoined_s = None
    while w.t_s < cut_s + dur_s + 70.0:
        w.step()
        if w.steps % 12:
            continue  # 10 Hz checks
        pos = {s: v.xyh() for s, v in w.vehicles.items()}
        for a, b in itertools.combinations(pos, 2):
            min_sep = min(min_sep, math.dist(pos[a], pos[b]))
        for s, v in w.vehicles.items():
            if v.mode == Mode.CRUISE and s not in held_at and w.t_s >= cut_s:
                held_at[s] = w.t_s
        if rejoined_s is None and w.t_s > cut_s + dur_s + 1.0:
            e = w.station.last_errors[:, :3]
            if (abs(e) < 10.0).all():
                rejoined_s = w.t_s - (cut_s + dur_s)
    assert set(held_at) == set(w.vehicles)  # every aircraft held course on its own
    assert max(held_at.values()) - cut_s <= short_s + 0.2
    assert min_sep >= 100.0
    assert rejoined_s is not None and rejoined_s <= 60.0
    assert all(v.mode == Mode.GUIDED for v in w.vehicles.values())


def test_a_case_that_cannot_be_flown_is_a_row(tmp_path, monkeypatch):
    import tools.links.linktest as lt

    def boom(*a, **k):
        raise RuntimeError("mission never got through")

    monkeypatch.setattr(lt, "fly_case_sim", boom)
    rows = run_matrix("config/missions/quick_trio.yaml", Matrix(latency_s=(0.0,)), tmp_path,
                      show_progress=False)
    assert rows[0]["error"] == "RuntimeError: mission never got through"
    assert rows[0]["safety_violations"] is None
    assert "mission never got through" in (tmp_path / "linktest.md").read_text()
