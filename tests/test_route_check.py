"""A route the formation cannot fly as written is refused, with the corner, the slot and the
limit (gcs/route_check.py; docs/turns.md, "Routes"), by sim, run and mission upload."""

import math

import pytest

from gcs.config import load_gcs_config
from gcs.formation_turns import load_envelope, min_turn_radius_binding, turn_limits_basis
from gcs.leader import plan_turn, planned_turn_rate_rad_s
from gcs.route_check import corner_turns, route_problems, scenario_route_problems
from mission.formats import read_mission_file
from mission.scenario import Formation, Slot, Waypoint, load_scenario
from tools.cli import main
from tools.route_gate import refuse_mission, refuse_route

CFG = load_gcs_config()
ENV = load_envelope()
BANK = math.radians(CFG.leader.max_bank_deg)
RESERVE = CFG.leader.turn_bank_reserve
V, H = 210.0, 4500.0
WIDE = {"wide": Formation(slots={2: Slot(dx_m=-300.0, dy_m=1500.0),
                                 3: Slot(dx_m=-300.0, dy_m=-1500.0),
                                 4: Slot(dx_m=-600.0, dy_m=0.0)})}


def _s_route(gap_m: float) -> tuple[Waypoint, ...]:
    """North 30 km, right 90 degrees for ``gap_m``, left 90 degrees, north 40 km."""
    return (Waypoint(x_m=30000.0, y_m=0.0, h_m=H), Waypoint(x_m=30000.0, y_m=gap_m, h_m=H),
            Waypoint(x_m=70000.0, y_m=gap_m, h_m=H))


def _problems(route, formations=WIDE, start=(0.0, 0.0)):
    return route_problems(start, route, V, formations, CFG.formation_turns, ENV, BANK, RESERVE)


def _turns(route):
    full = (Waypoint(x_m=0.0, y_m=0.0, h_m=H),) + route
    return corner_turns(full, V, WIDE, CFG.formation_turns, ENV, BANK, RESERVE)


def test_the_binding_slot_is_the_one_whose_speed_sets_the_radius():
    # one slot far out on the right: turning right it is the inner one (too slow), turning
    # left the outer one (too fast); the smaller slot never binds
    b = min_turn_radius_binding([(0.0, 100.0), (0.0, 2000.0)], 0.7, 1.3)
    assert b.slot == 1 and b.radius_m > 2000.0
    assert (b.side, b.turn) in (("slow", 1), ("fast", -1))
    # the radius: the binding slot's speed is exactly at its bound there
    k = (b.radius_m - 2000.0) / b.radius_m if b.turn > 0 else (b.radius_m + 2000.0) / b.radius_m
    assert k == pytest.approx(0.7 if b.side == "slow" else 1.3)


def test_each_corner_turn_is_the_planned_one():
    route = _s_route(40000.0)
    (t1, t2) = _turns(route)
    basis = turn_limits_basis(CFG.formation_turns, ENV, BANK,
                              [(s.dx_m, s.dy_m) for s in WIDE["wide"].slots.values()], V, H)
    plan = plan_turn(30000.0, 0.0, 0.0, math.pi / 2, V,
                     planned_turn_rate_rad_s(V, basis.limits, RESERVE),
                     basis.limits.max_turn_accel_rad_s2)
    assert t1.index == 1 and t1.course_change_deg == pytest.approx(90.0)
    assert t2.course_change_deg == pytest.approx(-90.0)
    assert t1.lead_in_m == pytest.approx(30000.0 - plan.x_m[0])
    assert t1.lead_out_m == pytest.approx(plan.y_m[-1])
    # a turn of this size: at least its radius before and after the corner
    radius = V / planned_turn_rate_rad_s(V, basis.limits, RESERVE)
    assert t1.lead_in_m > radius and t1.lead_out_m > radius


def test_turns_that_just_meet_are_flown_and_overlapping_ones_refused():
    t1, t2 = _turns(_s_route(40000.0))
    need = t1.lead_out_m + t2.lead_in_m
    assert _problems(_s_route(need + 1.0)) == []      # no straight leg between them: flyable
    (p,) = _problems(_s_route(need - 500.0))
    assert p.index in (0, 1)
    assert "waypoint 2" in p.text and f"{(need - 500.0) / 1000:.2f} km" in p.text
    assert f"{need / 1000:.2f} km" in p.text
    # the limit and the slot that set the turn's size
    assert "sysid 2" in p.text or "sysid 3" in p.text
    assert "m/s" in p.text and "deg" in p.text


def test_a_first_turn_that_would_begin_before_the_start_is_refused():
    (t1, _t2) = _turns(_s_route(40000.0))
    (p,) = _problems(_s_route(40000.0), start=(30000.0 - t1.lead_in_m + 1000.0, 0.0))
    assert p.index == 0 and "the leg from the start to waypoint 1" in p.text


def test_a_narrower_formation_flies_what_a_wide_one_cannot():
    t1, t2 = _turns(_s_route(40000.0))
    short = _s_route(0.6 * (t1.lead_out_m + t2.lead_in_m))
    assert _problems(short)
    narrow = {"narrow": Formation(slots={2: Slot(dx_m=-100.0, dy_m=100.0)})}
    assert _problems(short, narrow) == []


def test_the_scenarios_we_ship_are_flyable():
    from mission.configio import config_path
    for path in sorted([*config_path("missions").glob("*.yaml"),
                        *config_path("training", "scenarios").glob("*.yaml")]):
        assert scenario_route_problems(load_scenario(path)) == [], path


def _short_double_turn(tmp_path):
    from mission.configio import config_path
    text = (config_path("missions") / "double_turn_wide.yaml").read_text()
    path = tmp_path / "double_turn_short.yaml"
    path.write_text(text.replace("y_m: 26100", "y_m: 18000"))
    return path


def test_sim_run_and_upload_refuse_it_and_name_the_corner(tmp_path, capsys):
    path = _short_double_turn(tmp_path)
    for argv in (["sim", str(path), "--quiet", "--out", str(tmp_path / "run")],
                 ["run", str(path), "--out", str(tmp_path / "run")],
                 ["mission", "upload", str(path), "--to", "udpout:127.0.0.1:9"]):
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert "cannot fly the route as written" in err and "waypoint 1" in err, err
        assert "sysid" in err and "--force" in err
    assert not (tmp_path / "run").exists()  # nothing flew


def test_force_flies_it_with_a_warning(tmp_path, capsys):
    path = _short_double_turn(tmp_path)
    assert refuse_route(load_scenario(path), path, True, "formation sim") is False
    assert "warning (--force)" in capsys.readouterr().err
    capsys.readouterr()


def test_the_check_reads_a_wpl_export_without_its_scenario(tmp_path, capsys):
    from mission.formats import write_mission_file
    path = _short_double_turn(tmp_path)
    (wpl, *_) = write_mission_file(read_mission_file(path), "wpl", tmp_path / "short.waypoints")
    assert main(["mission", "upload", str(wpl), "--to", "udpout:127.0.0.1:9"]) == 2
    err = capsys.readouterr().err
    assert "cannot fly the route as written" in err and "sysid" in err
