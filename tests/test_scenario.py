"""Scenario model: the shipped files load, paper_wedge is docs/model.md's, every bad field is named."""

from __future__ import annotations

import copy

import pytest
import yaml

from mission.configio import ConfigError, config_path
from mission.geodesy import GeoOrigin
from mission.scenario import (AircraftSpec, Formation, FormationChange, InitialState, Origin, Route,
                              Scenario, Slot, Waypoint, load_scenario)

PAPER = config_path("missions", "paper_wedge.yaml")
QUICK = config_path("missions", "quick_trio.yaml")


def test_both_files_load_by_path_and_by_name():
    for path in (PAPER, QUICK):
        s = load_scenario(path)
        assert load_scenario(path.stem) == s
        assert s.name == path.stem


def test_paper_wedge_is_spec_section_2():
    s = load_scenario(PAPER)
    assert (s.origin.lat_deg, s.origin.lon_deg, s.origin.alt_m) == (31.2, 121.5, 0.0)
    assert isinstance(s.origin, GeoOrigin)
    assert s.origin.geo() == GeoOrigin(31.2, 121.5, 0.0)
    # Table 3
    table3 = {1: (0, 0, 3000), 2: (-500, 0, 2950), 3: (-1000, 0, 2960), 4: (-1500, 0, 2970),
              5: (-2000, 0, 2950)}
    assert [a.sysid for a in s.aircraft] == [1, 2, 3, 4, 5]
    for sysid, xyh in table3.items():
        ini = s.aircraft_by_sysid(sysid).initial
        assert (ini.x_m, ini.y_m, ini.h_m) == xyh
        assert (ini.speed_m_s, ini.heading_deg, ini.mode) == (200.0, 0.0, "GUIDED")
    assert s.leader().sysid == 1 and s.leader().role == "leader"
    assert [f.sysid for f in s.followers()] == [2, 3, 4, 5]
    with pytest.raises(KeyError):
        s.aircraft_by_sysid(6)
    # column, then Table 4's wedge at t = 50 s
    assert s.initial_formation == "column"
    column = {k: (v.dx_m, v.dy_m, v.dh_m) for k, v in s.formations["column"].slots.items()}
    assert column == {2: (-500, 0, 0), 3: (-1000, 0, 0), 4: (-1500, 0, 0), 5: (-2000, 0, 0)}
    wedge = {k: (v.dx_m, v.dy_m, v.dh_m) for k, v in s.formations["wedge"].slots.items()}
    assert wedge == {2: (-500, 500, 0), 3: (-500, -500, 0), 4: (-1000, 1000, 0), 5: (-1000, -1000, 0)}
    assert s.formations["wedge"].name == "wedge"
    assert s.formation_changes == (FormationChange(50.0, "wedge"),)
    assert s.formation_at(49.9).name == "column" and s.formation_at(50.0).name == "wedge"
    # Table 5
    statics = [(o.x_m, o.y_m, o.height_m, o.threat_radius_m, o.safe_distance_m) for o in s.static_obstacles]
    assert statics == [(35000, 250, 4000, 200, 30), (38000, -1000, 4500, 200, 30)]
    (mov,) = s.moving_obstacles
    assert (mov.x_m, mov.y_m, mov.height_m, mov.radius_m, mov.safe_distance_m) == (60000, -15400, 5000, 150, 30)
    assert (mov.vx_m_s, mov.vy_m_s) == (0.0, 50.0)
    assert mov.position_at(308.0) == (60000.0, 0.0)  # reaches y = 0 at t = 308 s
    # route and end condition
    assert [(w.x_m, w.y_m, w.h_m) for w in s.route.waypoints] == [(70000, 0, 3000)]
    assert s.route.target_radius_m == 1000 and s.route.time_limit_s == 420
    assert s.route.speed_m_s == 200
    assert s.min_separation_m == 100
    assert s.world.adsb_range_m == 20000 and s.world.turbulence == "none"
    assert (s.guidance.controller, s.guidance.apf_mode) == ("affc", "predictive")
    assert s.links is None


def test_quick_trio_is_small_and_short():
    s = load_scenario(QUICK)
    assert len(s.aircraft) == 3 and len(s.followers()) == 2
    assert len(s.static_obstacles) == 1 and not s.moving_obstacles
    flight_s = s.route.target.x_m / s.route.speed_m_s
    assert 100 <= flight_s <= 140
    assert 20 <= s.formation_changes[0].t_s <= 40


def test_to_mapping_round_trips_through_the_loader():
    from mission.configio import to_mapping
    from mission.scenario import scenario_from_mapping
    for path in (PAPER, QUICK):
        s = load_scenario(path)
        assert scenario_from_mapping(yaml.safe_load(yaml.safe_dump(to_mapping(s)))) == s


def test_origin_transforms_work_on_the_scenario():
    s = load_scenario(QUICK)
    lat, lon, alt = s.origin.to_geodetic(1000.0, 500.0, 3000.0)
    x, y, h = s.origin.to_local(lat, lon, alt)
    assert abs(x - 1000.0) < 1e-3 and abs(y - 500.0) < 1e-3 and abs(h - 3000.0) < 1e-6


def test_direct_construction_checks_and_fills_names():
    lead = AircraftSpec(1, "leader", InitialState(0.0, 0.0, 3000.0))
    f = AircraftSpec(2, "follower", InitialState(-500.0, 0.0, 3000.0), name="wing")
    s = Scenario(name="x", aircraft=(lead, f), formations={"a": Formation({2: Slot(-500.0, 0.0)})},
                 initial_formation="a", route=Route((Waypoint(1e4, 0.0, 3000.0),)),
                 origin=GeoOrigin(10.0, 20.0, 0.0))
    assert isinstance(s.origin, Origin) and s.formations["a"].name == "a"
    assert lead.name == "uav1" and f.name == "wing"
    with pytest.raises(ValueError, match="slots.2"):
        Scenario(name="x", aircraft=(lead, f), formations={"a": Formation({})},
                 initial_formation="a", route=Route((Waypoint(1e4, 0.0, 3000.0),)))


# ----------------------------------------------------------------------------- invalid fields
DEL = object()


def _set(data, path, value):
    node = data
    for key in path[:-1]:
        node = node[key]
    if value is DEL:
        del node[path[-1]]
    elif isinstance(node, list) and path[-1] == len(node):
        node.append(value)
    else:
        node[path[-1]] = value


def _slot(dx=-3000.0, dy=0.0):
    return {"dx_m": dx, "dy_m": dy, "dh_m": 0.0}


# (mutation path, value, expected key path). Base: paper_wedge.yaml (has every section).
MUTATIONS = [
    (("bogus",), 1, "bogus"),
    (("name",), 5, "name"),
    (("name",), "  ", "name"),
    (("name",), DEL, "name"),
    (("origin", "lat_deg"), 95.0, "origin.lat_deg"),
    (("origin", "lon_deg"), 200.0, "origin.lon_deg"),
    (("origin", "alt_m"), "high", "origin.alt_m"),
    (("origin", "datum"), "wgs84", "origin.datum"),
    (("origin",), [31.2, 121.5], "origin"),
    (("aircraft",), {"leader": 1}, "aircraft"),
    (("aircraft",), [], "aircraft"),
    (("aircraft", 0, "sysid"), 0, "aircraft[0].sysid"),
    (("aircraft", 0, "sysid"), 251, "aircraft[0].sysid"),
    (("aircraft", 0, "sysid"), 1.5, "aircraft[0].sysid"),
    (("aircraft", 0, "sysid"), "1", "aircraft[0].sysid"),
    (("aircraft", 0, "sysid"), DEL, "aircraft[0].sysid"),
    (("aircraft", 2, "sysid"), 2, "aircraft[2].sysid"),
    (("aircraft", 0, "role"), "wingman", "aircraft[0].role"),
    (("aircraft", 1, "role"), "leader", "aircraft[1].role"),
    (("aircraft", 0, "role"), "follower", "aircraft"),
    (("aircraft", 0, "name"), 3, "aircraft[0].name"),
    (("aircraft", 0, "name"), " ", "aircraft[0].name"),
    (("aircraft", 0, "callsign"), "x", "aircraft[0].callsign"),
    (("aircraft", 0, "initial"), DEL, "aircraft[0].initial"),
    (("aircraft", 0, "initial", "x_m"), "north", "aircraft[0].initial.x_m"),
    (("aircraft", 0, "initial", "x_m"), 3e6, "aircraft[0].initial.x_m"),
    (("aircraft", 0, "initial", "y_m"), -3e6, "aircraft[0].initial.y_m"),
    (("aircraft", 0, "initial", "y_m"), DEL, "aircraft[0].initial.y_m"),
    (("aircraft", 0, "initial", "h_m"), 50.0, "aircraft[0].initial.h_m"),
    (("aircraft", 0, "initial", "h_m"), float("nan"), "aircraft[0].initial.h_m"),
    (("aircraft", 0, "initial", "speed_m_s"), 40.0, "aircraft[0].initial.speed_m_s"),
    (("aircraft", 0, "initial", "speed_m_s"), 700.0, "aircraft[0].initial.speed_m_s"),
    (("aircraft", 0, "initial", "heading_deg"), 400.0, "aircraft[0].initial.heading_deg"),
    (("aircraft", 0, "initial", "heading_deg"), True, "aircraft[0].initial.heading_deg"),
    (("aircraft", 0, "initial", "mode"), "RTL", "aircraft[0].initial.mode"),
    (("aircraft", 0, "initial", "alt_m"), 3000, "aircraft[0].initial.alt_m"),
    (("aircraft", 1, "initial", "x_m"), -50.0, "aircraft[1].initial"),
    (("formations",), [], "formations"),
    (("formations",), {}, "formations"),
    (("formations", "wedge", "slots", 2, "dx_m"), "ahead", "formations.wedge.slots.2.dx_m"),
    (("formations", "wedge", "slots", 2, "dx_m"), 6e4, "formations.wedge.slots.2.dx_m"),
    (("formations", "wedge", "slots", 2, "dy_m"), -6e4, "formations.wedge.slots.2.dy_m"),
    (("formations", "wedge", "slots", 2, "dh_m"), 6000.0, "formations.wedge.slots.2.dh_m"),
    (("formations", "wedge", "slots", 2, "dz_m"), 0.0, "formations.wedge.slots.2.dz_m"),
    (("formations", "wedge", "slots", 2), [-500, 500], "formations.wedge.slots.2"),
    (("formations", "wedge", "slots", "two"), _slot(), "formations.wedge.slots.two"),
    (("formations", "wedge", "slots", 5), DEL, "formations.wedge.slots.5"),
    (("formations", "wedge", "slots", 1), _slot(), "formations.wedge.slots.1"),
    (("formations", "wedge", "slots", 9), _slot(), "formations.wedge.slots.9"),
    (("formations", "wedge", "slots"), DEL, "formations.wedge.slots"),
    (("formations", "wedge", "name"), "vee", "formations.wedge.name"),
    (("formations", "wedge", "colour"), "red", "formations.wedge.colour"),
    (("initial_formation",), "diamond", "initial_formation"),
    (("initial_formation",), DEL, "initial_formation"),
    (("formation_changes",), {"t_s": 50}, "formation_changes"),
    (("formation_changes", 0, "t_s"), 0.0, "formation_changes[0].t_s"),
    (("formation_changes", 0, "t_s"), -5.0, "formation_changes[0].t_s"),
    (("formation_changes", 0, "t_s"), "soon", "formation_changes[0].t_s"),
    (("formation_changes", 0, "formation"), "diamond", "formation_changes[0].formation"),
    (("formation_changes", 0, "formation"), DEL, "formation_changes[0].formation"),
    (("formation_changes", 1), {"t_s": 40.0, "formation": "column"}, "formation_changes[1].t_s"),
    (("formation_changes", 0, "at"), 3, "formation_changes[0].at"),
    (("route",), DEL, "route"),
    (("route", "waypoints"), [], "route.waypoints"),
    (("route", "waypoints"), DEL, "route.waypoints"),
    (("route", "waypoints", 0, "x_m"), "far", "route.waypoints[0].x_m"),
    (("route", "waypoints", 0, "y_m"), 3e6, "route.waypoints[0].y_m"),
    (("route", "waypoints", 0, "h_m"), 50.0, "route.waypoints[0].h_m"),
    (("route", "waypoints", 0, "acceptance_radius_m"), 0.0, "route.waypoints[0].acceptance_radius_m"),
    (("route", "waypoints", 0, "lat"), 1.0, "route.waypoints[0].lat"),
    (("route", "speed_m_s"), 700.0, "route.speed_m_s"),
    (("route", "target_radius_m"), -1.0, "route.target_radius_m"),
    (("route", "time_limit_s"), 0.0, "route.time_limit_s"),
    (("route", "time_limit"), 420, "route.time_limit"),
    (("static_obstacles", 0, "x_m"), "x", "static_obstacles[0].x_m"),
    (("static_obstacles", 0, "y_m"), DEL, "static_obstacles[0].y_m"),
    (("static_obstacles", 1, "height_m"), 0.0, "static_obstacles[1].height_m"),
    (("static_obstacles", 0, "threat_radius_m"), 0.0, "static_obstacles[0].threat_radius_m"),
    (("static_obstacles", 0, "safe_distance_m"), -1.0, "static_obstacles[0].safe_distance_m"),
    (("static_obstacles", 0, "radius_m"), 200, "static_obstacles[0].radius_m"),
    (("moving_obstacles", 0, "x_m"), None, "moving_obstacles[0].x_m"),
    (("moving_obstacles", 0, "y_m"), 3e6, "moving_obstacles[0].y_m"),
    (("moving_obstacles", 0, "vx_m_s"), 2000.0, "moving_obstacles[0].vx_m_s"),
    (("moving_obstacles", 0, "vy_m_s"), "fast", "moving_obstacles[0].vy_m_s"),
    (("moving_obstacles", 0, "radius_m"), 0.0, "moving_obstacles[0].radius_m"),
    (("moving_obstacles", 0, "height_m"), -10.0, "moving_obstacles[0].height_m"),
    (("moving_obstacles", 0, "safe_distance_m"), -1.0, "moving_obstacles[0].safe_distance_m"),
    (("moving_obstacles", 0, "h_m"), "top", "moving_obstacles[0].h_m"),
    (("moving_obstacles", 0, "vz_m_s"), 1.0, "moving_obstacles[0].vz_m_s"),
    (("world", "wind_north_m_s"), 100.0, "world.wind_north_m_s"),
    (("world", "wind_east_m_s"), "gusty", "world.wind_east_m_s"),
    (("world", "wind_down_m_s"), 30.0, "world.wind_down_m_s"),
    (("world", "turbulence"), "extreme", "world.turbulence"),
    (("world", "adsb_range_m"), 0.0, "world.adsb_range_m"),
    (("world", "gravity"), 9.8, "world.gravity"),
    (("guidance", "controller"), "lqr", "guidance.controller"),
    (("guidance", "apf_mode"), "exact", "guidance.apf_mode"),
    (("guidance", "gain"), 1.0, "guidance.gain"),
    (("links",), 5, "links"),
    (("min_separation_m",), 0.0, "min_separation_m"),
    (("min_separation_m",), "far", "min_separation_m"),
]


@pytest.mark.parametrize("path, value, key_path", MUTATIONS,
                         ids=[f"{'.'.join(map(str, m[0]))}={m[1]!r}"[:60] for m in MUTATIONS])
def test_every_invalid_field_is_named(tmp_path, path, value, key_path):
    data = copy.deepcopy(yaml.safe_load(PAPER.read_text()))
    _set(data, path, value)
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data, sort_keys=False))
    with pytest.raises(ConfigError) as err:
        load_scenario(bad)
    assert err.value.key_path == key_path, str(err.value)
    msg = str(err.value)
    assert msg.startswith(f"{bad}: {key_path}: expected "), msg


def test_yaml_syntax_error_names_file_and_line(tmp_path):
    bad = tmp_path / "broken.yaml"
    bad.write_text("name: x\naircraft: [\n")
    with pytest.raises(ConfigError, match=r"broken\.yaml: line \d+: expected valid YAML"):
        load_scenario(bad)


def test_root_must_be_a_mapping(tmp_path):
    bad = tmp_path / "list.yaml"
    bad.write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match=r"list\.yaml: <root>: expected a mapping"):
        load_scenario(bad)


def test_missing_file_is_a_config_error(tmp_path):
    with pytest.raises(ConfigError, match="readable file"):
        load_scenario(tmp_path / "absent.yaml")
