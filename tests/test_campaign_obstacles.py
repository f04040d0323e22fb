"""Obstacles on a campaign run's path (tools/campaign/obstacles.py) and the obstacles campaign
file: placement geometry, formation start, validation, expansion, report section."""

from __future__ import annotations

import dataclasses
import json
import math

import pytest

from gcs.config import load_gcs_config
from mission.configio import ConfigError, from_mapping
from mission.scenario import load_scenario, scenario_from_mapping
from tools.campaign.obstacle_report import obstacle_section
from tools.campaign.obstacles import place_obstacles
from tools.campaign.spec import RunParams, expand, load_campaign
from tools.campaign.worker import per_run_scenario

BASE = "config/missions/obstacle_field.yaml"


@pytest.fixture(scope="module")
def base():
    return load_scenario(BASE)


def _params(**kw) -> RunParams:
    return from_mapping(RunParams, kw, "test")


def test_formation_start_puts_followers_in_their_slots(base):
    s = place_obstacles(base, _params(formation="wedge"))
    assert s.initial_formation == "wedge" and s.formation_changes == ()
    lead = s.leader().initial
    for ac in s.followers():
        sl = s.formations["wedge"].slots[ac.sysid]
        assert (ac.initial.x_m, ac.initial.y_m, ac.initial.h_m) == pytest.approx(
            (lead.x_m + sl.dx_m, lead.y_m + sl.dy_m, lead.h_m + sl.dh_m))


def test_slot_line_cylinder_is_on_the_picked_followers_line(base):
    p = _params(formation="wedge", obstacle_case="slot_line", obstacle_pick=0.99,
                obstacle_ahead_m=9000.0, obstacle_offset_m=20.0, obstacle_radius_m=180.0,
                obstacle_top_m=-100.0)
    s = place_obstacles(base, p)
    (ob,) = s.static_obstacles
    sl = s.formations["wedge"].slots[5]  # pick 0.99 of 4 followers: the last sysid
    assert (ob.x_m, ob.y_m) == pytest.approx((sl.dx_m + 9000.0, sl.dy_m + 20.0))
    assert ob.height_m == pytest.approx(s.leader().initial.h_m - 100.0)
    assert ob.threat_radius_m == 180.0


def test_gap_pair_leaves_the_drawn_gap(base):
    p = _params(formation="abreast", obstacle_case="gap_pair", obstacle_pick=0.0,
                obstacle_gap_m=250.0, obstacle_radius_m=150.0)
    a, b = place_obstacles(base, p).static_obstacles
    assert math.hypot(a.x_m - b.x_m, a.y_m - b.y_m) - 2 * 150.0 == pytest.approx(250.0)


def test_crossing_mover_meets_the_follower(base):
    p = _params(formation="column", obstacle_case="crossing", obstacle_pick=0.3,
                obstacle_ahead_m=10000.0, obstacle_speed_m_s=70.0, obstacle_bearing_deg=120.0)
    s = place_obstacles(base, p)
    (mv,) = s.moving_obstacles
    sl = s.formations["column"].slots[3]
    t_meet = 10000.0 / s.route.speed_m_s
    assert mv.position_at(t_meet) == pytest.approx((sl.dx_m + 10000.0, sl.dy_m))
    assert math.hypot(mv.vx_m_s, mv.vy_m_s) == pytest.approx(70.0)
    assert math.degrees(math.atan2(mv.vy_m_s, mv.vx_m_s)) == pytest.approx(120.0)
    assert mv.radius_m == load_gcs_config().adsb_obstacle_radius_m
    assert mv.adsb_emitter == "POINT_OBSTACLE"
    heavy = place_obstacles(base, dataclasses.replace(p, obstacle_emitter="HEAVY"))
    (mv,) = heavy.moving_obstacles
    assert (mv.adsb_emitter, mv.radius_m) == ("HEAVY", load_gcs_config().traffic_radius_m("HEAVY"))


def test_bad_inputs_are_rejected(base):
    with pytest.raises(ValueError, match="formation"):
        place_obstacles(base, _params(formation="nope"))
    with pytest.raises(ValueError, match="ground"):
        place_obstacles(base, _params(obstacle_case="slot_line", obstacle_top_m=-5000.0))
    with pytest.raises(ConfigError):
        _params(obstacle_case="tornado")
    with pytest.raises((ConfigError, ValueError), match="emitter"):
        _params(obstacle_emitter="BLIMP")
    with pytest.raises(ConfigError):
        _params(obstacle_pick=1.5)


def test_obstacles_campaign_expands_to_valid_runs():
    camp = load_campaign("config/campaigns/obstacles.yaml")
    runs = expand(camp, fingerprint={"project_version": "test", "config_hash": "x"})
    assert len(runs) >= 200
    assert {r.params.obstacle_case for r in runs} == {"slot_line", "gap_pair", "crossing"}
    assert len({r.params.formation for r in runs}) >= 4
    for spec in runs[::7]:
        data = per_run_scenario(spec)
        s = scenario_from_mapping(data, "run")
        assert s.static_obstacles or s.moving_obstacles
    # every draw of a crossing moves at 30-100 m/s
    speeds = [r.params.obstacle_speed_m_s for r in runs if r.params.obstacle_case == "crossing"]
    assert 30.0 <= min(speeds) and max(speeds) <= 100.0


def test_obstacle_report_section(tmp_path):
    rows = []
    for k, case in enumerate(("slot_line", "gap_pair", "crossing") * 3):
        rows.append({"key": f"k{k}", "obstacle_case": case, "formation": "wedge", "seed": 0,
                     "apf": "predictive", "status": "ok", "safe": k != 4,
                     "min_obstacle_distance_overall_m": 20.0 + 10 * k,
                     "slot_error_max_overall_m": 100.0 + k, "obstacle_top_m": -50.0 + 20 * k})
    other = tmp_path / "other"
    other.mkdir()
    (other / "rows.jsonl").write_text("".join(
        json.dumps({**r, "apf": "paper", "safe": False}) + "\n" for r in rows))
    lines = obstacle_section(rows, tmp_path, other)
    text = "\n".join(lines)
    assert (tmp_path / "campaign_obstacles.png").stat().st_size > 0
    assert "### APF predictive" in text and "### APF paper" in text
    assert "| slot_line | 3 | 100.0 % |" in text and "| gap_pair | 3 | 66.7 % |" in text
    assert "only predictive 8, only paper 0" in text
