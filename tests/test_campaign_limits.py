"""The operating-limit map: pop-up crossing movers and the analytic boundary
(tools/campaign/limits.py, tools/campaign/limits_report.py; docs/avoidance.md, "Operating
limits")."""

import math

import pytest

from mission.configio import CONFIG_DIR
from mission.scenario import load_scenario
from tools.campaign.limits import Capability, relative_unit, run_inside, warning_needed_s
from tools.campaign.limits_report import is_limits_campaign, limits_section
from tools.campaign.obstacles import place_obstacles
from tools.campaign.spec import RunParams

CAP = Capability(200.0, 4079.0, 2.4, 2.35)


@pytest.fixture(scope="module")
def base():
    return load_scenario(CONFIG_DIR / "missions" / "obstacle_field.yaml")


def _crossing(detect_s, speed=300.0, bearing=90.0, offset=0.0):
    return RunParams(formation="column", obstacle_case="crossing", obstacle_pick=0.0,
                     obstacle_ahead_m=8000.0, obstacle_offset_m=offset, obstacle_top_m=1500.0,
                     obstacle_speed_m_s=speed, obstacle_bearing_deg=bearing,
                     obstacle_detect_s=detect_s)


def test_a_popup_mover_is_silent_until_its_warning(base):
    (mv,) = place_obstacles(base, _crossing(12.0)).moving_obstacles
    assert mv.appears_at_s == pytest.approx(8000.0 / 200.0 - 12.0)
    (heard,) = place_obstacles(base, _crossing(None)).moving_obstacles
    assert heard.appears_at_s == 0.0


def test_the_warning_needed_grows_with_the_miss_to_make_and_is_nil_for_none():
    u = relative_unit(1.5, math.pi / 2)
    t = [warning_needed_s(CAP, *u, need) for need in (0.0, 50.0, 180.0, 400.0)]
    assert t[0] == 0.0 and t[1] < t[2] < t[3]
    assert CAP.miss_gain_m(t[2], *u) == pytest.approx(180.0, abs=0.5)
    # a threat flying along with the aircraft at its own along-track speed leaves only the
    # along-track escape: the least effective direction
    along_only = relative_unit(2.0, math.acos(0.5))
    assert abs(along_only[0]) < 1e-9
    assert warning_needed_s(CAP, *along_only, 180.0) > t[2]


def test_a_run_is_inside_its_boundary_only_with_warning_enough_for_every_aircraft(base):
    long_ok, slack = run_inside(place_obstacles(base, _crossing(40.0)), CAP)
    short, slack_short = run_inside(place_obstacles(base, _crossing(3.0)), CAP)
    assert long_ok and slack > 0.0 and not short and slack_short < 0.0
    # a head-on mover on a line 5 km to the side misses every path: nothing is needed
    wide = run_inside(place_obstacles(base, _crossing(1.0, bearing=180.0, offset=5000.0)), CAP)
    assert wide == (True, math.inf)


def test_the_report_section_draws_every_run_and_names_a_violation_inside(tmp_path):
    rows = []
    for k, (detect, safe) in enumerate(((40.0, True), (40.0, False), (3.0, False))):
        rows.append({"key": f"r{k}", "status": "ok", "safe": safe, "scenario": "obstacle_field",
                     "formation": "column", "obstacle_case": "crossing", "obstacle_pick": 0.0,
                     "obstacle_ahead_m": 8000.0, "obstacle_offset_m": 0.0,
                     "obstacle_top_m": 1500.0, "obstacle_speed_m_s": 300.0,
                     "obstacle_bearing_deg": 90.0, "obstacle_detect_s": detect,
                     "min_obstacle_distance_overall_m": 10.0, "min_separation_overall_m": 400.0})
    assert is_limits_campaign(rows)
    text = "\n".join(limits_section(rows, tmp_path))
    assert (tmp_path / "campaign_limits.png").exists()
    assert "Inside the boundary: 2 runs, 1 without violation. Outside: 1 runs, 0" in text
    assert "| r1 | column | 300 | 90 | 40 |" in text


def test_another_mode_is_compared_draw_by_draw_over_the_draws_both_flew(tmp_path):
    def row(key, apf, detect, safe):
        return {"key": key, "apf": apf, "status": "ok", "safe": safe,
                "scenario": "obstacle_field", "formation": "column", "obstacle_case": "crossing",
                "obstacle_pick": 0.0, "obstacle_ahead_m": 8000.0, "obstacle_offset_m": 0.0,
                "obstacle_top_m": 1500.0, "obstacle_speed_m_s": 300.0,
                "obstacle_bearing_deg": 90.0, "obstacle_detect_s": detect}
    ours = [row("a1", "predictive", 40.0, True), row("a2", "predictive", 30.0, True),
            row("a3", "predictive", 3.0, False)]
    # the paper's field flew two of the three draws (--draws), unsafe in one of them
    theirs = [row("b1", "paper", 40.0, False), row("b3", "paper", 3.0, False)]
    text = "\n".join(limits_section(ours, tmp_path, theirs))
    assert "2 runs flown with both `predictive` and `paper`" in text
    assert "Inside the boundary: 1 pairs, 1 without violation with `predictive`, 0 with " \
           "`paper`" in text
    assert "| 300 | 40 | 1 | 1 | 0 | 1 | 0 |" in text
    assert "| 300 | 3 | 1 | 0 | 0 | 0 | 0 |" in text
