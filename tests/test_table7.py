"""Table 7's flight on the paper scenario (lockstep, seed 0, `formation compare --duration 155`)
for PID, FC and AFFC: every Follower 2 (sysid 3) response metric is measured and the formation
stays safe. Which controller wins is a finding reported with its figures (docs/tuning.md,
README), not something a test asserts. Flown with the look-ahead avoidance: the predictive
field starts avoiding obstacles 1 and 2 inside the paper's e_ss window (docs/turns.md,
"Results"), which would measure the avoidance, not the formation change."""

import pytest

from tools.runtime.lockstep import simulate

pytestmark = pytest.mark.slow  # flights of over ~10 s: left out by `make test-fast`

PAPER = "config/missions/paper_wedge.yaml"
METRICS = ("rise_time_s", "settling_time_s", "overshoot_pct", "steady_state_error_m")


@pytest.fixture(scope="module")
def table7():
    return {kind: simulate(PAPER, kind, apf="lookahead", seed=0, duration_s=155.0)
            for kind in ("pid", "fc", "affc")}


@pytest.mark.parametrize("kind", ["pid", "fc", "affc"])
@pytest.mark.parametrize("axis", ["dx", "dy"])
def test_follower2_response_is_measured(table7, kind, axis):
    got = table7[kind]["formation_change"]["3"][axis]
    print(f"\n{kind} {axis}: " + ", ".join(f"{m} {got[m]}" for m in METRICS))
    for metric in METRICS:
        assert got[metric] is not None and got[metric] >= 0.0, (metric, got[metric])


@pytest.mark.parametrize("kind", ["pid", "fc", "affc"])
def test_no_safety_violation(table7, kind):
    assert not table7[kind]["safety_violations"]
