"""Issue 4's ordering on the paper scenario (lockstep, seed 0, `formation compare --duration 155`):
for Follower 2 (sysid 3), AFFC beats FC and FC beats PID on rise time, settling time and
steady-state error in dx and dy, and AFFC reaches the paper's AFFC row (SPEC Table 7)."""

import pytest

from tools.sim_cli import simulate

PAPER = "config/missions/paper_wedge.yaml"
METRICS = ("rise_time_s", "settling_time_s", "steady_state_error_m")
PAPER_AFFC = {"dx": {"rise_time_s": 20.4, "settling_time_s": 23.8, "overshoot_pct": 1.0,
                     "steady_state_error_m": 0.1},
              "dy": {"rise_time_s": 13.3, "settling_time_s": 16.8, "overshoot_pct": 1.0,
                     "steady_state_error_m": 0.1}}


@pytest.fixture(scope="module")
def table7():
    return {kind: simulate(PAPER, kind, seed=0, duration_s=155.0)["formation_change"]["3"]
            for kind in ("pid", "fc", "affc")}


@pytest.mark.parametrize("axis", ["dx", "dy"])
@pytest.mark.parametrize("metric", METRICS)
def test_affc_beats_fc_beats_pid(table7, axis, metric):
    pid, fc, affc = (table7[k][axis][metric] for k in ("pid", "fc", "affc"))
    print(f"\n{axis} {metric}: PID {pid:.4f}  FC {fc:.4f}  AFFC {affc:.4f}")
    assert affc < fc < pid


@pytest.mark.parametrize("axis", ["dx", "dy"])
def test_affc_reaches_the_paper_row(table7, axis):
    got = table7["affc"][axis]
    for metric, bound in PAPER_AFFC[axis].items():
        assert got[metric] is not None and got[metric] <= bound, (metric, got[metric], bound)
