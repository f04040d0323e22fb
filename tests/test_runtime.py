"""The runtime layer on objects (docs/architecture.md, "tools/ by role"): a Scenario in, an
ExitStatus out, one executor, one flattening, one measured follower."""

import dataclasses
import json

import pytest

from gcs.runfolder import METRICS_JSON, ExitStatus, read_metrics
from mission.scenario import load_scenario, measured_follower
from tools.runtime.executor import Backend, Executor
from tools.runtime.lockstep import make_world, simulate
from tools.runtime.outcome import flatten_metrics, measured_follower_of
from tools.runtime.world import fly

QUICK = "config/missions/quick_trio.yaml"


def test_exit_status_is_its_string():
    assert ExitStatus("target_reached") is ExitStatus.TARGET_REACHED
    assert ExitStatus.TIME_LIMIT == "time_limit" and str(ExitStatus.TIMEOUT) == "timeout"
    assert json.dumps({"end": ExitStatus.STOPPED}) == '{"end": "stopped"}'


def test_simulate_takes_a_scenario_object(tmp_path):
    """A scenario changed in memory flies as given: no file is written to pass it in."""
    sc = load_scenario(QUICK)
    renamed = dataclasses.replace(sc, name="quick_in_memory")
    rec = simulate(renamed, "pid", duration_s=2.0, out_dir=tmp_path)
    assert rec["scenario"] == "quick_in_memory" and rec["end_reason"] == "time_limit"
    assert read_metrics(tmp_path)["scenario"] == "quick_in_memory"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["gcs.tlog", METRICS_JSON, "series.npz"]
    assert rec["measured_follower"] == sc.measured_follower()


def test_wall_budget_ends_the_flight_as_timeout():
    """The budget is read from an injected clock, once per simulated second."""
    world, _ = make_world(QUICK, "pid")
    ticks = iter(range(1000))
    status = fly(world, 30.0, wall_budget_s=2.5, wall_clock=lambda: float(next(ticks)))
    assert status is ExitStatus.TIMEOUT
    assert 2.9 < world.t_s < 4.1  # checked at t = 1, 2, 3 s: over the budget at the third


def test_read_metrics_names_the_folder(tmp_path):
    with pytest.raises(FileNotFoundError, match=str(tmp_path)):
        read_metrics(tmp_path)


def test_measured_follower_is_the_second_by_sysid():
    assert measured_follower([5, 3, 2, 4]) == 3
    assert measured_follower([7]) == 7 and measured_follower([]) is None
    assert load_scenario("config/missions/paper_wedge.yaml").measured_follower() == 3
    row = flatten_metrics({"measured_follower": 4, "formation_change": {"2": {}, "3": {}}})
    assert measured_follower_of(row) == "4"
    assert measured_follower_of({"formation_change.2.dx.rise_time_s": 1.0,
                                 "formation_change.3.dx.rise_time_s": 2.0}) == "3"


def _square(x):
    if x == 3:
        raise ValueError("three")
    return x * x


@pytest.mark.parametrize("backend", [Backend.SERIAL, Backend.PROCESSES])
def test_executor_keeps_item_order_and_reports_errors(backend):
    seen = []
    out = Executor(backend, workers=2).map(_square, range(5), on_result=lambda k, r: seen.append(k),
                                           on_error=lambda item, exc: f"failed {item}: {exc}")
    assert out == [0, 1, 4, "failed 3: three", 16]
    assert sorted(seen) == [0, 1, 2, 3, 4]


def test_executor_without_on_error_raises():
    with pytest.raises(ValueError, match="three"):
        Executor().map(_square, [1, 3])
    with pytest.raises(ValueError, match="Client"):
        Executor(Backend.DASK)
