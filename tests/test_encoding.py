"""Scenario <-> MISSION/FENCE items: exact layout for paper_wedge, hypothesis round trip."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pymavlink.dialects.v20 import ardupilotmega as mavlink2

from mission.configio import config_path
from mission.encoding import (MAV_CMD_CONDITION_DELAY, MAV_CMD_DO_CHANGE_SPEED,
                              MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION, MAV_CMD_NAV_WAYPOINT,
                              MAV_FRAME_GLOBAL_INT, MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                              MAV_FRAME_MISSION, MissionDecodeError, decode_mission,
                              encode_scenario, formation_ids, mission_content, route_from_items,
                              to_deg_e7)
from mission.items import (CMD_FORMATION_CHANGE, CMD_FORMATION_SLOT, MISSION_TYPE_FENCE,
                           MISSION_TYPE_MISSION, MissionItem)
from mission.scenario import (AircraftSpec, Formation, FormationChange, InitialState, Origin, Route,
                              Scenario, Slot, StaticObstacle, Waypoint, load_scenario)

POS_TOL_M = 0.02  # degE7 is ~1.1 cm
HYP = settings(max_examples=50, deadline=None, derandomize=True)


def test_paper_wedge_item_layout():
    s = load_scenario(config_path("missions", "paper_wedge.yaml"))
    ms = encode_scenario(s)
    m = ms.mission
    assert [it.seq for it in m] == list(range(14))
    assert all(it.mission_type == MISSION_TYPE_MISSION for it in m)
    home = m[0]
    assert (home.command, home.frame, home.x, home.y, home.z) == (
        MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL_INT, 312_000_000, 1_215_000_000, 3000.0)
    assert (m[1].command, m[1].frame, m[1].param1, m[1].param2, m[1].param3) == (
        MAV_CMD_DO_CHANGE_SPEED, MAV_FRAME_MISSION, 0.0, 200.0, -1.0)
    slots = [(it.param1, it.param2, it.param3, it.param4, it.z) for it in m[2:10]]
    assert all(it.command == CMD_FORMATION_SLOT and it.frame == MAV_FRAME_MISSION for it in m[2:10])
    assert slots == [(1, 2, -500, 0, 0), (1, 3, -1000, 0, 0), (1, 4, -1500, 0, 0), (1, 5, -2000, 0, 0),
                     (2, 2, -500, 500, 0), (2, 3, -500, -500, 0), (2, 4, -1000, 1000, 0),
                     (2, 5, -1000, -1000, 0)]
    assert (m[10].command, m[10].param1) == (CMD_FORMATION_CHANGE, 1)  # initial: column
    assert (m[11].command, m[11].frame, m[11].param1) == (MAV_CMD_CONDITION_DELAY, MAV_FRAME_MISSION, 50.0)
    assert (m[12].command, m[12].param1) == (CMD_FORMATION_CHANGE, 2)  # wedge
    wp = m[13]
    assert (wp.command, wp.frame, wp.param2, wp.z) == (MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL_INT, 1000.0, 3000.0)
    lat, lon, _ = s.origin.to_geodetic(70000.0, 0.0, 3000.0)
    assert (wp.x, wp.y) == to_deg_e7(lat, lon) and wp.y == 1_215_000_000
    f = ms.fence
    assert [it.seq for it in f] == [0, 1]
    for it, (x, y, top) in zip(f, [(35000, 250, 4000), (38000, -1000, 4500)]):
        assert (it.command, it.frame, it.mission_type) == (
            MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION, MAV_FRAME_GLOBAL_INT, MISSION_TYPE_FENCE)
        assert (it.param1, it.param2, it.param3, it.z) == (200.0, 0.0, 30.0, top)
        lx, ly, _ = s.origin.to_local(it.lat_deg, it.lon_deg, 0.0)
        assert abs(lx - x) < POS_TOL_M and abs(ly - y) < POS_TOL_M
    assert formation_ids(s) == {"column": 1, "wedge": 2}


def test_items_survive_the_wire_unchanged():
    """Params are float32 already, so pack -> parse -> MissionItem is identity."""
    s = load_scenario(config_path("missions", "quick_trio.yaml"))
    mav = mavlink2.MAVLink(None, srcSystem=255, srcComponent=190)
    for it in encode_scenario(s).mission + encode_scenario(s).fence:
        buf = it.to_msg(1, 1).pack(mav)
        back = MissionItem.from_msg(mav.parse_char(buf))
        assert back == it


# ----------------------------------------------------------------------------- round trip
@st.composite
def scenarios(draw):
    fin = dict(allow_nan=False, allow_infinity=False)
    origin = Origin(draw(st.floats(-70.0, 70.0, **fin)), draw(st.floats(-180.0, 180.0, **fin)),
                    draw(st.floats(-100.0, 3000.0, **fin)))
    n_followers = draw(st.integers(1, 5))
    sysids = draw(st.lists(st.integers(1, 250), min_size=n_followers + 1,
                           max_size=n_followers + 1, unique=True))
    x0 = draw(st.floats(-1e5, 1e5, **fin))
    y0 = draw(st.floats(-1e5, 1e5, **fin))
    h0 = draw(st.floats(500.0, 15000.0, **fin))
    aircraft = [AircraftSpec(sysids[0], "leader", InitialState(x0, y0, h0))]
    aircraft += [AircraftSpec(sid, "follower", InitialState(x0 - 600.0 * (k + 1), y0, h0))
                 for k, sid in enumerate(sysids[1:])]
    names = draw(st.lists(st.text("abcdefgh_-", min_size=1, max_size=8), min_size=1, max_size=3,
                          unique=True))
    off = st.floats(-20000.0, 20000.0, **fin)
    formations = {n: Formation({sid: Slot(draw(off), draw(off), draw(st.floats(-3000.0, 3000.0, **fin)))
                                for sid in sysids[1:]}) for n in names}
    gaps = draw(st.lists(st.floats(0.01, 300.0, **fin), max_size=4))
    t, changes = 0.0, []
    for g in gaps:
        t += g
        changes.append(FormationChange(t, draw(st.sampled_from(names))))
    pos = st.floats(-2e5, 2e5, **fin)
    waypoints = tuple(Waypoint(draw(pos), draw(pos), draw(st.floats(100.0, 20000.0, **fin)),
                               draw(st.floats(1.0, 5000.0, **fin)))
                      for _ in range(draw(st.integers(1, 5))))
    obstacles = tuple(StaticObstacle(draw(pos), draw(pos), draw(st.floats(1.0, 20000.0, **fin)),
                                     draw(st.floats(1.0, 5000.0, **fin)),
                                     draw(st.floats(0.0, 500.0, **fin)))
                      for _ in range(draw(st.integers(0, 4))))
    return Scenario(name="gen", aircraft=tuple(aircraft), formations=formations,
                    initial_formation=draw(st.sampled_from(names)),
                    formation_changes=tuple(changes),
                    route=Route(waypoints, speed_m_s=draw(st.floats(50.0, 600.0, **fin))),
                    static_obstacles=obstacles, origin=origin)


def _close(a: float, b: float, abs_tol: float = 1e-3) -> bool:
    return math.isclose(a, b, rel_tol=1e-6, abs_tol=abs_tol)


def assert_same_content(got, want):
    assert got.home_m is not None
    assert all(_close(a, b, POS_TOL_M) for a, b in zip(got.home_m, want.home_m)), (got.home_m, want.home_m)
    assert _close(got.speed_m_s, want.speed_m_s)
    assert len(got.route) == len(want.route)
    for g, w in zip(got.route, want.route):
        assert _close(g.x_m, w.x_m, POS_TOL_M) and _close(g.y_m, w.y_m, POS_TOL_M), (g, w)
        assert _close(g.h_m, w.h_m, POS_TOL_M) and _close(g.acceptance_radius_m, w.acceptance_radius_m)
    assert list(got.formations) == list(want.formations)
    for name, form in want.formations.items():
        g = got.formations[name]
        assert g.name == name and list(g.slots) == sorted(form.slots)
        for sid, slot in form.slots.items():
            gs = g.slots[sid]
            assert _close(gs.dx_m, slot.dx_m) and _close(gs.dy_m, slot.dy_m) and _close(gs.dh_m, slot.dh_m)
    assert got.formation_ids == want.formation_ids
    assert got.initial_formation == want.initial_formation
    assert [c.formation for c in got.formation_changes] == [c.formation for c in want.formation_changes]
    assert all(_close(g.t_s, w.t_s) for g, w in zip(got.formation_changes, want.formation_changes))
    assert len(got.static_obstacles) == len(want.static_obstacles)
    for g, w in zip(got.static_obstacles, want.static_obstacles):
        assert _close(g.x_m, w.x_m, POS_TOL_M) and _close(g.y_m, w.y_m, POS_TOL_M), (g, w)
        assert _close(g.height_m, w.height_m, POS_TOL_M)
        assert _close(g.threat_radius_m, w.threat_radius_m) and _close(g.safe_distance_m, w.safe_distance_m)
    assert got.ignored_seqs == ()


@HYP
@given(scenarios())
def test_round_trip_with_names(s):
    ms = encode_scenario(s)
    names = {fid: name for name, fid in formation_ids(s).items()}
    got = decode_mission(ms.mission, ms.fence, s.origin, formation_names=names)
    assert_same_content(got, mission_content(s))


@HYP
@given(scenarios())
def test_round_trip_canonical_names(s):
    """Without the name map, formation k decodes as 'formation_k' (ids in scenario order)."""
    ms = encode_scenario(s)
    got = decode_mission(reversed(ms.mission), ms.fence, s.origin)  # order of arrival is irrelevant
    canon = {name: f"formation_{fid}" for name, fid in formation_ids(s).items()}
    want = mission_content(s)
    want = replace(
        want, formations={canon[n]: replace(f, name=canon[n]) for n, f in want.formations.items()},
        formation_ids={canon[n]: i for n, i in want.formation_ids.items()},
        initial_formation=canon[want.initial_formation],
        formation_changes=tuple(FormationChange(c.t_s, canon[c.formation]) for c in want.formation_changes))
    assert_same_content(got, want)


def test_formation_by_id_and_route_for_auto():
    s = load_scenario(config_path("missions", "paper_wedge.yaml"))
    ms = encode_scenario(s)
    d = decode_mission(ms.mission, ms.fence, s.origin)
    assert d.formation_by_id(2).slots[3] == Slot(-500.0, -500.0, 0.0)
    with pytest.raises(KeyError):
        d.formation_by_id(3)
    (wp,) = route_from_items(ms.mission, s.origin)
    assert wp.seq == 13 and abs(wp.x_m - 70000) < POS_TOL_M and wp.acceptance_radius_m == 1000.0


def test_route_relative_frame_and_default_radius():
    o = Origin(31.2, 121.5, 100.0)
    home = MissionItem(seq=0, frame=MAV_FRAME_GLOBAL_INT, command=MAV_CMD_NAV_WAYPOINT,
                       x=312_000_000, y=1_215_000_000, z=150.0)
    wp = MissionItem(seq=1, frame=MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, command=MAV_CMD_NAV_WAYPOINT,
                     x=312_100_000, y=1_215_000_000, z=2000.0, param2=float("nan"))
    (r,) = route_from_items([home, wp], o, default_acceptance_radius_m=321.0)
    assert abs(r.h_m - 2050.0) < 1e-3 and r.acceptance_radius_m == 321.0
    assert 1100 < r.x_m < 1120 and abs(r.y_m) < POS_TOL_M


def _paper_items():
    s = load_scenario(config_path("missions", "paper_wedge.yaml"))
    return s, list(encode_scenario(s).mission), list(encode_scenario(s).fence)


@pytest.mark.parametrize("seq, change, reason", [
    (13, dict(z=float("nan")), "z must be finite"),
    (13, dict(frame=MAV_FRAME_MISSION), "frame 2"),
    (13, dict(x=950_000_000), "lat/lon out of range"),
    (6, dict(param1=1.5), "formation id"),
    (6, dict(param2=0.0), "follower sysid"),
    (6, dict(param3=float("inf")), "dx"),
    (7, dict(param2=2.0), "second slot"),
    (11, dict(param1=-1.0), "negative delay"),
    (12, dict(param1=9.0), "formation 9 has no slots"),
])
def test_decode_rejects_malformed_items(seq, change, reason):
    s, mission, fence = _paper_items()
    mission[seq] = replace(mission[seq], **change)
    with pytest.raises(MissionDecodeError, match=reason) as err:
        decode_mission(mission, fence, s.origin)
    assert err.value.seq == seq


def test_leader_alone_decodes_its_empty_formation():
    lead = AircraftSpec(7, "leader", InitialState(0.0, 0.0, 3000.0))
    s = Scenario(name="solo", aircraft=(lead,), formations={"none": Formation({})},
                 initial_formation="none", route=Route((Waypoint(1e4, 0.0, 3000.0),)))
    ms = encode_scenario(s)
    d = decode_mission(ms.mission, ms.fence, s.origin, {1: "none"})
    assert d.formations == {"none": Formation({}, "none")} and d.initial_formation == "none"


def test_decode_fence_errors_and_unknown_items_are_skipped():
    s, mission, fence = _paper_items()
    fence[1] = replace(fence[1], param1=0.0)
    with pytest.raises(MissionDecodeError, match="fence item 1: threat radius"):
        decode_mission(mission, fence, s.origin)
    extra = MissionItem(seq=14, frame=MAV_FRAME_MISSION, command=mavlink2.MAV_CMD_DO_JUMP, param1=1)
    d = decode_mission(mission + [extra], [], s.origin)
    assert d.ignored_seqs == (14,) and d.static_obstacles == ()
