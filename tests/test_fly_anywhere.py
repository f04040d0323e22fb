"""Lockstep flights away from the paper's flight condition (docs/turns.md): a formation at
another altitude and speed, starting below its slots, flies a 60-degree turn. Checks the
figures docs/turns.md states for turns: the leader's heading overshoot and its cross-track on
the new leg, every follower's slot error through the turn, separation, and that a vertical
offset is trimmed and integrated away (the alpha trim is the aircraft's, not a constant)."""

import math

import numpy as np
import pytest
import yaml

from tools.runtime.lockstep import simulate

pytestmark = pytest.mark.slow  # flights of over ~10 s: left out by `make test-fast`

# heading 060 at 7000 m / 240 m/s; 60 degrees right onto 120 after 12 km, for 25 km
C0, C1 = math.radians(60.0), math.radians(120.0)
CORNER = (12000.0 * math.cos(C0), 12000.0 * math.sin(C0))
END = (CORNER[0] + 25000.0 * math.cos(C1), CORNER[1] + 25000.0 * math.sin(C1))


def _slot_xy(dx, dy):
    return (dx * math.cos(C0) - dy * math.sin(C0), dx * math.sin(C0) + dy * math.cos(C0))


SCENARIO = {
    "name": "turn_7000",
    "aircraft": [
        {"sysid": 1, "role": "leader", "initial": {"x_m": 0, "y_m": 0, "h_m": 7000,
                                                   "speed_m_s": 240, "heading_deg": 60}},
    ] + [
        {"sysid": s, "role": "follower",
         "initial": dict(zip(("x_m", "y_m"), _slot_xy(-300.0, dy)), h_m=6975, speed_m_s=240,
                         heading_deg=60)} for s, dy in ((2, -450.0), (3, 450.0))
    ],
    "formations": {"vee": {"slots": {2: {"dx_m": -300, "dy_m": -450},
                                     3: {"dx_m": -300, "dy_m": 450}}}},
    "initial_formation": "vee",
    "route": {"waypoints": [
        {"x_m": CORNER[0], "y_m": CORNER[1], "h_m": 7000, "acceptance_radius_m": 500},
        {"x_m": END[0], "y_m": END[1], "h_m": 7000, "acceptance_radius_m": 1000}],
        "speed_m_s": 240, "time_limit_s": 160},
    "guidance": {"controller": "affc"},
}


@pytest.fixture(scope="module")
def turn_run(tmp_path_factory):
    base = tmp_path_factory.mktemp("turn")
    path = base / "turn_7000.yaml"
    path.write_text(yaml.safe_dump(SCENARIO))
    metrics = simulate(str(path), "affc", seed=0, out_dir=base / "run")
    return metrics, dict(np.load(base / "run" / "series.npz"))


def test_leader_turns_onto_the_new_leg_without_overshoot(turn_run):
    (turn,) = turn_run[0]["turns"]
    assert turn["turn_deg"] == pytest.approx(60.0)
    assert turn["t_complete_s"] is not None
    assert turn["heading_overshoot_deg"] <= 3.0
    assert turn["cross_track_after_30s_m"] < 50.0


def test_followers_hold_their_slots_through_the_turn(turn_run):
    m = turn_run[0]
    (turn,) = m["turns"]
    assert set(turn["max_slot_error_m"]) == {"2", "3"}
    assert max(turn["max_slot_error_m"].values()) <= 50.0
    assert min(m["min_separation_m"].values()) >= 100.0
    assert not m["safety_violations"]


def test_a_vertical_offset_is_removed_at_another_flight_condition(turn_run):
    # they start 25 m below their slots at 7000 m / 240 m/s; on the new leg, 20 s after the
    # roll-out, they are on them (a constant paper trim left them ~15 m off for good)
    series = turn_run[1]
    last = series["t"] >= series["t"][-1] - 20.0
    assert np.abs(series["e_z"][last]).mean(axis=0).max() < 3.0


def test_the_shipped_seven_aircraft_echelon_turn(tmp_path):
    """config/missions/echelon_turn.yaml through its 60-degree turn and 30 s beyond (AFFC)."""
    m = simulate("config/missions/echelon_turn.yaml", "affc", seed=0, out_dir=tmp_path,
                 duration_s=185.0)
    (turn,) = m["turns"]
    assert turn["t_complete_s"] is not None and turn["t_complete_s"] + 30.0 <= 185.0
    assert turn["heading_overshoot_deg"] <= 3.0
    assert turn["cross_track_after_30s_m"] < 50.0
    assert len(turn["max_slot_error_m"]) == 6 and max(turn["max_slot_error_m"].values()) <= 50.0
    assert min(m["min_separation_m"].values()) >= 100.0 and not m["safety_violations"]
