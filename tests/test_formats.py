"""Mission files: QGC WPL 110 (MAVProxy) and QGroundControl .plan round trips and errors."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pymavlink import mavwp

from mission.configio import ConfigError, config_path
from mission.encoding import MAV_CMD_NAV_WAYPOINT, MissionSet, decode_mission, encode_scenario
from mission.formats import (PLAN_DEFAULT_TOP_ALT_M, _fmt_deg_e7, export_scenario, fence_wpl_path,
                             has_location, parse_plan, parse_wpl, plan_json, read_mission_file,
                             read_plan, read_wpl, write_plan, write_wpl, wpl_text)
from mission.items import MISSION_TYPE_FENCE, MISSION_TYPE_MISSION, MissionItem
from mission.scenario import load_scenario

PAPER = config_path("missions", "paper_wedge.yaml")
QUICK = config_path("missions", "quick_trio.yaml")


def _same(a, b) -> bool:
    return len(a) == len(b) and all(x.same_content(y) and x.current == y.current for x, y in zip(a, b))


@pytest.mark.parametrize("scenario", [PAPER, QUICK])
def test_wpl_round_trip(tmp_path, scenario):
    ms = encode_scenario(load_scenario(scenario))
    written = export_scenario(scenario, "wpl", tmp_path / "m.waypoints")
    assert written == (tmp_path / "m.waypoints", tmp_path / "m.fence.waypoints")
    assert written[0].read_text().startswith("QGC WPL 110\n0\t0\t5\t16\t")
    back = read_mission_file(written[0])
    assert back == ms
    assert read_mission_file(written[1]) == MissionSet((), ms.fence)
    assert read_mission_file(scenario) == ms


@pytest.mark.parametrize("scenario", [PAPER, QUICK])
def test_plan_round_trip(tmp_path, scenario):
    ms = encode_scenario(load_scenario(scenario))
    (path,) = export_scenario(scenario, "plan", tmp_path / "m.plan")
    doc = json.loads(path.read_text())
    assert doc["fileType"] == "Plan" and doc["mission"]["version"] == 2
    assert doc["mission"]["plannedHomePosition"] == [31.2, 121.5, 3000.0]
    assert len(doc["mission"]["items"]) == len(ms.mission) - 1  # home is not an item
    assert all(i["type"] == "SimpleItem" for i in doc["mission"]["items"])
    assert doc["mission"]["items"][-1]["frame"] == 0  # written as QGC writes an absolute waypoint
    circles = doc["geoFence"]["circles"]
    assert len(circles) == len(ms.fence) and circles[0]["inclusion"] is False
    assert circles[0]["circle"]["radius"] == 200.0
    assert read_plan(path) == ms
    assert read_mission_file(path) == ms


def test_our_wpl_reads_identically_in_mavproxy(tmp_path):
    """pymavlink's mavwp loader (what MAVProxy `wp load` uses) + MAVProxy's MISSION_ITEM -> _INT rule."""
    ms = encode_scenario(load_scenario(PAPER))
    for items, name in ((ms.mission, "m.waypoints"), (ms.fence, "f.waypoints")):
        write_wpl(items, tmp_path / name)
        loader = mavwp.MAVWPLoader()
        assert loader.load(str(tmp_path / name)) == len(items)
        for k, it in enumerate(items):
            w = loader.wp(k)
            if has_location(w.command):
                x, y = int(w.x * 1.0e7), int(w.y * 1.0e7)  # MAVProxy truncates
            else:
                x, y = int(w.x), int(w.y)
            assert (w.seq, w.frame, w.command, w.current, w.autocontinue) == (
                it.seq, it.frame, it.command, it.current, it.autocontinue)
            assert (x, y) == (it.x, it.y)
            assert (w.param1, w.param2, w.param3, w.param4, w.z) == (
                it.param1, it.param2, it.param3, it.param4, it.z)


@settings(max_examples=50, deadline=None, derandomize=True)
@given(st.integers(-900_000_000, 900_000_000), st.integers(-1_800_000_000, 1_799_999_999))
def test_deg_e7_text_survives_truncation_and_rounding(lat, lon):
    for d in (lat, lon):
        text = _fmt_deg_e7(d)
        assert int(float(text) * 1e7) == d and round(float(text) * 1e7) == d


MAVPROXY_SAVED = """QGC WPL 110
0\t1\t0\t16\t0.000000\t0.000000\t0.000000\t0.000000\t-35.363262\t149.165237\t584.090000\t1
# a comment line
1\t0\t3\t22\t15.000000\t0.000000\t0.000000\t0.000000\t-35.361354\t149.163651\t40.000000\t1
2\t0\t3\t16\t0.000000\t0.000000\t0.000000\t0.000000\t-35.357330\t149.164307\t100.000000\t1

3\t0\t0\t178\t0.000000\t25.000000\t-1.000000\tnan\t0.000000\t0.000000\t0.000000\t1
4\t0\t3\t16\t0.000000\t0.000000\t0.000000\t0.000000\t-35.359467\t149.161697\t100.000000\t1
"""


def test_reads_mavproxy_saved_wpl():
    items = parse_wpl(MAVPROXY_SAVED, "saved.txt")
    assert [it.seq for it in items] == [0, 1, 2, 3, 4]
    assert all(it.mission_type == MISSION_TYPE_MISSION for it in items)
    home, takeoff, wp = items[0], items[1], items[2]
    assert (home.current, home.frame, home.x, home.y) == (1, 0, -353632620, 1491652370)
    assert abs(home.z - 584.09) < 1e-4
    assert (takeoff.command, takeoff.param1, takeoff.z) == (22, 15.0, 40.0)
    assert (wp.frame, wp.x, wp.y) == (3, -353573300, 1491643070)
    assert items[3].command == 178 and math.isnan(items[3].param4) and items[3].param2 == 25.0
    # relative-altitude waypoints decode relative to home
    from mission.geodesy import GeoOrigin
    d = decode_mission(items, [], GeoOrigin(-35.363262, 149.165237, 584.09))
    assert [round(w.h_m, 2) for w in d.route] == [100.0, 100.0] and d.speed_m_s == 25.0
    assert d.ignored_seqs == (1,)  # the takeoff


def test_wpl_renumbers_and_maps_mission_planner_home():
    text = "QGC WPL 110\n5\t0\t0\t0\t0\t0\t0\t0\t10.0\t20.0\t0\t1\n9\t0\t3\t16\t0\t0\t0\t0\t10.1\t20.0\t50\t1\n"
    items = parse_wpl(text)
    assert [(it.seq, it.command) for it in items] == [(0, MAV_CMD_NAV_WAYPOINT), (1, 16)]


def test_wpl_nan_and_negative_coordinates_round_trip(tmp_path):
    items = (MissionItem(seq=0, frame=5, command=16, x=-123456789, y=-1799999999, z=12.5),
             MissionItem(seq=1, frame=2, command=178, param1=1.0, param2=0.1, param3=-1.0,
                         param4=float("nan")),
             MissionItem(seq=2, frame=6, command=16, current=1, autocontinue=0, x=1, y=-1, z=-3.25))
    back = read_wpl(write_wpl(items, tmp_path / "x.txt"))
    assert back[1].param2 == pytest.approx(0.1, rel=1e-7)
    items = tuple(replace(it, param2=back[k].param2) if k == 1 else it for k, it in enumerate(items))
    assert _same(back, items)


def test_fence_only_wpl_and_explicit_fence_path(tmp_path):
    ms = encode_scenario(load_scenario(PAPER))
    write_wpl(ms.mission, tmp_path / "a.txt")
    write_wpl(ms.fence, tmp_path / "obstacles.txt")
    assert read_mission_file(tmp_path / "a.txt") == MissionSet(ms.mission, ())
    assert read_mission_file(tmp_path / "a.txt", tmp_path / "obstacles.txt") == ms
    assert all(it.mission_type == MISSION_TYPE_FENCE for it in read_wpl(tmp_path / "obstacles.txt"))
    assert fence_wpl_path(tmp_path / "a.txt") == tmp_path / "a.fence.txt"
    with pytest.raises(ConfigError, match="fence commands only"):
        read_mission_file(tmp_path / "a.txt", tmp_path / "a.txt")


def test_writes_are_atomic_and_replace(tmp_path):
    target = tmp_path / "m.plan"
    target.write_text("old")
    ms = encode_scenario(load_scenario(QUICK))
    write_plan(ms, target)
    assert read_plan(target) == ms
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.plan"]  # no temp file left


def test_plan_from_qgroundcontrol(tmp_path):
    """A QGC-made plan: frame 3 waypoints, null params, a polygon and a circle without our extras."""
    doc = {"fileType": "Plan", "groundStation": "QGroundControl", "version": 1,
           "geoFence": {"version": 2,
                        "circles": [{"circle": {"center": [31.3, 121.5], "radius": 250},
                                     "inclusion": False, "version": 1}],
                        "polygons": [{"inclusion": True, "version": 1,
                                      "polygon": [[31.0, 121.0], [31.0, 122.0], [32.0, 122.0]]}]},
           "mission": {"version": 2, "firmwareType": 3, "vehicleType": 1, "cruiseSpeed": 15,
                       "hoverSpeed": 5, "plannedHomePosition": [31.2, 121.5, 10],
                       "items": [{"AMSLAltAboveTerrain": None, "Altitude": 500, "AltitudeMode": 1,
                                  "autoContinue": True, "command": 16, "doJumpId": 1, "frame": 3,
                                  "params": [0, 0, 0, None, 31.25, 121.5, 500], "type": "SimpleItem"}]},
           "rallyPoints": {"points": [], "version": 2}}
    ms = parse_plan(json.dumps(doc), "qgc.plan")
    home, wp = ms.mission
    assert (home.seq, home.frame, home.x, home.z) == (0, 5, 312_000_000, 10.0)
    assert (wp.seq, wp.frame, wp.x, wp.z) == (1, 6, 312_500_000, 500.0) and math.isnan(wp.param4)
    circle, *poly = ms.fence
    assert (circle.command, circle.param1, circle.param3, circle.z) == (5004, 250.0, 0.0, PLAN_DEFAULT_TOP_ALT_M)
    assert [p.command for p in poly] == [5001] * 3 and all(p.param1 == 3 for p in poly)
    again = parse_plan(json.dumps(plan_json(ms)))
    assert _same(again.mission, ms.mission) and again.fence == ms.fence  # NaN and polygons survive


PLAN_OK = plan_json(encode_scenario(load_scenario(QUICK)))


def _plan_with(mutate):
    doc = json.loads(json.dumps(PLAN_OK))
    mutate(doc)
    return json.dumps(doc)


@pytest.mark.parametrize("text, where", [
    ("{not json", "line 1"),
    (_plan_with(lambda d: d.update(fileType="Mission")), "fileType"),
    (_plan_with(lambda d: d.pop("mission")), "mission"),
    (_plan_with(lambda d: d["mission"].pop("plannedHomePosition")), "mission.plannedHomePosition"),
    (_plan_with(lambda d: d["mission"].update(plannedHomePosition=[95, 0, 0])), "mission.plannedHomePosition"),
    (_plan_with(lambda d: d["mission"]["items"][0].update(type="ComplexItem")), "mission.items[0].type"),
    (_plan_with(lambda d: d["mission"]["items"][1].pop("command")), "mission.items[1].command"),
    (_plan_with(lambda d: d["mission"]["items"][1].update(command="16")), "mission.items[1].command"),
    (_plan_with(lambda d: d["mission"]["items"][2].update(params=[1, 2])), "mission.items[2].params"),
    (_plan_with(lambda d: d["mission"]["items"][2]["params"].__setitem__(2, "x")), "mission.items[2].params[2]"),
    (_plan_with(lambda d: d["mission"]["items"][-1]["params"].__setitem__(4, None)), "mission.items[8].params[4]"),
    (_plan_with(lambda d: d["mission"]["items"][0].update(autoContinue=1)), "mission.items[0].autoContinue"),
    (_plan_with(lambda d: d["geoFence"]["circles"][0]["circle"].update(radius=0)), "geoFence.circles[0].circle.radius"),
    (_plan_with(lambda d: d["geoFence"]["circles"][0].pop("circle")), "geoFence.circles[0].circle"),
    (_plan_with(lambda d: d["geoFence"]["circles"][0]["formation_sitl"].update(top_alt_m="x")),
     "geoFence.circles[0].formation_sitl.top_alt_m"),
    (_plan_with(lambda d: d["geoFence"].update(polygons=[{"polygon": [[1, 2]]}])), "geoFence.polygons[0].polygon"),
])
def test_malformed_plan_names_file_and_key(tmp_path, text, where):
    path = tmp_path / "bad.plan"
    path.write_text(text)
    with pytest.raises(ConfigError) as err:
        read_mission_file(path)
    assert err.value.key_path == where, str(err.value)
    assert str(err.value).startswith(f"{path}: {where}: expected ")


GOOD_LINE = "0\t0\t5\t16\t0\t0\t0\t0\t31.2\t121.5\t3000\t1"


@pytest.mark.parametrize("text, where, expected", [
    ("", "line 1", "header"),
    ("QGC WPL 100\n" + GOOD_LINE + "\n", "line 1", "header"),
    ("QGC WPL 110\n" + GOOD_LINE + "\n1\t0\t5\t16\t0\t0\t0\t31.2\t121.5\t3000\t1\n", "line 3", "12 tab-separated"),
    ("QGC WPL 110\n# c\n\n0\t0\t5\tsixteen\t0\t0\t0\t0\t31.2\t121.5\t3000\t1\n", "line 4", "integers"),
    ("QGC WPL 110\n0\t0\t5\t16\t0\t0\tzero\t0\t31.2\t121.5\t3000\t1\n", "line 2", "numbers"),
    ("QGC WPL 110\n0\t0\t5\t16\t0\t0\t0\t0\t95.0\t121.5\t3000\t1\n", "line 2", "latitude"),
    ("QGC WPL 110\n0\t0\t5\t16\t0\t0\t0\t0\tnan\t121.5\t3000\t1\n", "line 2", "finite x and y"),
])
def test_malformed_wpl_names_file_and_line(tmp_path, text, where, expected):
    path = tmp_path / "bad.waypoints"
    path.write_text(text)
    with pytest.raises(ConfigError, match=expected) as err:
        read_mission_file(path)
    assert err.value.key_path == where
    assert str(err.value).startswith(f"{path}: {where}: expected ")


def test_missing_and_unknown_files(tmp_path):
    with pytest.raises(ConfigError, match="readable"):
        read_mission_file(tmp_path / "nope.waypoints")
    with pytest.raises(ValueError, match="unknown mission file format"):
        export_scenario(QUICK, "kml", tmp_path / "x.kml")


def test_wpl_text_is_tab_separated_twelve_columns():
    text = wpl_text(encode_scenario(load_scenario(QUICK)).mission)
    lines = text.splitlines()
    assert lines[0] == "QGC WPL 110"
    assert all(len(line.split("\t")) == 12 for line in lines[1:])
