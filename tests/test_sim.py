"""`formation sim`: lockstep vehicles + GCS, the real mission protocol, deterministic for a seed."""

import json

import numpy as np
import pytest

from mission.scenario import load_scenario
from tools.cli import main
from tools.runtime.lockstep import simulate

QUICK = "config/missions/quick_trio.yaml"


@pytest.fixture(scope="module")
def quick_runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("sim")
    a = simulate(QUICK, "affc", seed=5, out_dir=base / "a", duration_s=60.0)
    b = simulate(QUICK, "affc", seed=5, out_dir=base / "b", duration_s=60.0)
    return base, a, b


@pytest.mark.slow  # two 60 s flights, ~10 s: in `make test`
def test_same_seed_same_flight(quick_runs):
    base, a, b = quick_runs
    a, b = dict(a), dict(b)
    a.pop("wall_time_s"), b.pop("wall_time_s")
    assert a == b
    assert (base / "a" / "gcs.tlog").read_bytes() == (base / "b" / "gcs.tlog").read_bytes()


@pytest.mark.slow  # two 60 s flights, ~10 s: in `make test`
def test_run_folder_and_metrics(quick_runs):
    base, a, _ = quick_runs
    for name in ("metrics.json", "series.npz", "gcs.tlog"):
        assert (base / "a" / name).stat().st_size > 0
    m = json.loads((base / "a" / "metrics.json").read_text())
    assert m["mode"] == "sim" and m["controller"] == "affc" and m["end_reason"] == "time_limit"
    sc = load_scenario(QUICK)
    followers = {str(f.sysid) for f in sc.followers()}
    assert set(m["formation_change"]) == followers
    assert set(m["min_separation_m"]) == {"1-2", "1-3", "2-3"}
    assert not m["safety_violations"]
    # the formation change happened: the left follower reached 90 % of its dy step (the right
    # one's new slot runs through the obstacle at x = 15 km: the avoidance moves it aside first,
    # docs/avoidance.md)
    assert m["formation_change"]["2"]["dy"]["rise_time_s"] is not None
    for link in m["links"].values():
        assert link["received"] > 1000 and link["loss_pct"] == 0.0


@pytest.mark.slow  # two 60 s flights, ~10 s: in `make test`
def test_tlog_is_readable_by_pymavlink(quick_runs):
    from pymavlink import mavutil

    base, _, _ = quick_runs
    log = mavutil.mavlink_connection(str(base / "a" / "gcs.tlog"))
    kinds = set()
    for _ in range(5000):
        m = log.recv_match()
        if m is None:
            break
        kinds.add(m.get_type())
    assert {"ATTITUDE", "GLOBAL_POSITION_INT", "HEARTBEAT", "SET_ATTITUDE_TARGET"} <= kinds


def test_sim_cli_writes_folder(tmp_path, capsys):
    assert main(["sim", QUICK, "--duration", "5", "--out", str(tmp_path / "r"), "--quiet"]) == 0
    assert "time_limit" in capsys.readouterr().out
    assert (tmp_path / "r" / "metrics.json").exists()


def test_an_impairment_that_does_nothing_flies_exactly_as_clean_links(tmp_path):
    """An impaired link delivers at the same points of the lockstep as a clean one: a profile
    with no delay and no loss (an outage after the end) gives the same flight bit for bit."""
    import numpy as np

    from tools.runtime.impairment import DirectionProfile, LinkProfile, LinkProfiles

    idle = DirectionProfile(outages_s=((1000.0, 1.0),))
    profiles = LinkProfiles(default=LinkProfile(up=idle, down=idle))
    clean = simulate("config/missions/quick_trio.yaml", "affc", seed=0, out_dir=tmp_path / "a",
                     duration_s=20.0)
    idle_run = simulate("config/missions/quick_trio.yaml", "affc", seed=0,
                        out_dir=tmp_path / "b", duration_s=20.0, link_profile=profiles)
    a, b = np.load(tmp_path / "a" / "series.npz"), np.load(tmp_path / "b" / "series.npz")
    assert all(np.array_equal(a[k], b[k], equal_nan=True) for k in a.files)
    assert clean["formation_change"] == idle_run["formation_change"]


def test_a_formation_change_marks_the_slot_channels_that_stepped():
    """The station tells the controller which followers' x / y / z set-points a formation change
    moved (quick_trio: column -> vee at 30 s), once, so their integrators wait out the approach."""
    from gcs.controllers import make_controller
    from tools.runtime.world import build_world, fly

    calls = []

    def factory(n):
        ctrl = make_controller("pid", n)
        inner = ctrl.begin_approach
        ctrl.begin_approach = lambda stepped, *rest: (calls.append(np.array(stepped)),
                                                      inner(stepped, *rest))
        return ctrl

    world = build_world(QUICK, controller=factory)
    fly(world, until_s=34.0)
    assert len(calls) == 1
    # follower 2: dx -500 -> -500, dy 0 -> -500; follower 3: dx -1000 -> -500, dy 0 -> +500
    np.testing.assert_array_equal(calls[0][:, :3], [[False, True, False], [True, True, False]])
    assert not calls[0][:, 3:].any()
