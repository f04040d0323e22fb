"""`formation sim`: lockstep vehicles + GCS, the real mission protocol, deterministic for a seed."""

import json

import pytest

from mission.scenario import load_scenario
from tools.cli import main
from tools.sim_cli import simulate

QUICK = "config/missions/quick_trio.yaml"


@pytest.fixture(scope="module")
def quick_runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("sim")
    a = simulate(QUICK, "affc", seed=5, out_dir=base / "a", duration_s=60.0)
    b = simulate(QUICK, "affc", seed=5, out_dir=base / "b", duration_s=60.0)
    return base, a, b


def test_same_seed_same_flight(quick_runs):
    base, a, b = quick_runs
    a, b = dict(a), dict(b)
    a.pop("wall_time_s"), b.pop("wall_time_s")
    assert a == b
    assert (base / "a" / "gcs.tlog").read_bytes() == (base / "b" / "gcs.tlog").read_bytes()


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
    # the formation change happened: every follower moved by its dy step at least 90 %
    for s in followers:
        assert m["formation_change"][s]["dy"]["rise_time_s"] is not None
    for link in m["links"].values():
        assert link["received"] > 1000 and link["loss_pct"] == 0.0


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
