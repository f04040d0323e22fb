"""Pop-up threats: a mover's transponder silent before ``appears_at_s`` and heard only within its
``detect_range_m`` (vehicle_sim/adsb.py; docs/avoidance.md, "Pop-up threats")."""

from __future__ import annotations

import pytest

from mission.configio import ConfigError
from mission.geodesy import GeoOrigin
from mission.scenario import load_scenario, resolve_scenario_path
from vehicle_sim.adsb import AdsbReceiver, Traffic
from vehicle_sim.cli import spec_from_scenario

ORIGIN = GeoOrigin(31.2, 121.5, 0.0)


def _heard(traffic, t_s, xyh=(0.0, 0.0, 3000.0), range_m=20_000.0):
    return [args[0] for _cls, args in AdsbReceiver(traffic, range_m, ORIGIN).messages(t_s, xyh)]


def test_a_pop_up_mover_is_silent_before_it_appears():
    tr = Traffic(0xF00001, "OBST1", 1000.0, -3000.0, 3000.0, 0.0, 300.0, appears_at_s=5.0)
    assert _heard((tr,), 4.99) == []
    assert _heard((tr,), 5.0) == [0xF00001]


def test_its_own_detection_range_overrides_the_receivers():
    near = Traffic(0xF00001, "OBST1", 0.0, 4000.0, 3000.0, 0.0, 0.0, range_m=5000.0)
    far = Traffic(0xF00002, "OBST2", 0.0, 6000.0, 3000.0, 0.0, 0.0, range_m=5000.0)
    plain = Traffic(0xF00003, "OBST3", 0.0, 6000.0, 3000.0, 0.0, 0.0)
    assert _heard((near, far, plain), 0.0) == [0xF00001, 0xF00003]


def test_the_scenario_fields_reach_the_vehicles_traffic():
    sc = load_scenario("popup_mover")
    mover = sc.moving_obstacles[0]
    assert mover.appears_at_s == 85.0 and mover.detect_range_m is None
    tr = spec_from_scenario(sc, 1, seed=0).traffic[0]
    assert (tr.appears_at_s, tr.range_m) == (85.0, None)
    from dataclasses import replace

    from mission.framing import mavlink2
    heavy = replace(sc, moving_obstacles=(replace(mover, adsb_emitter="HEAVY"),))
    assert spec_from_scenario(sc, 1, seed=0).traffic[0].emitter_type == \
        mavlink2.ADSB_EMITTER_TYPE_POINT_OBSTACLE
    assert spec_from_scenario(heavy, 1, seed=0).traffic[0].emitter_type == \
        mavlink2.ADSB_EMITTER_TYPE_HEAVY


@pytest.mark.parametrize("key,value", [("appears_at_s", -1.0), ("detect_range_m", 0.0)])
def test_bad_pop_up_fields_are_refused_naming_the_key(tmp_path, key, value):
    text = resolve_scenario_path("popup_mover").read_text()
    text = text.replace("appears_at_s: 85.0", f"appears_at_s: 85.0, {key}: {value}"
                        if key != "appears_at_s" else f"appears_at_s: {value}")
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    with pytest.raises((ConfigError, ValueError), match=key):
        load_scenario(p)


def test_the_emitter_category_travels_to_the_station_as_its_threat_radius():
    """A mover's category (the scenario's adsb_emitter) is sent in ADSB_VEHICLE's emitter_type;
    the station gives the target the radius config/gcs.yaml assumes for that category."""
    from gcs.config import load_gcs_config
    from mission.adsb_emitter import emitter_type
    from mission.framing import mavlink2
    from tests.test_nav_health import Fleet

    cfg = load_gcs_config()
    fleet = Fleet()
    fleet.fly_to(1.0)
    for icao, name in ((0xF00001, "HEAVY"), (0xF00002, "LIGHT"), (0xF00003, "POINT_OBSTACLE")):
        tr = Traffic(icao, "OBST", 0.0, 6000.0, 3000.0, 0.0, 0.0, emitter_type=emitter_type(name))
        (cls, args), = AdsbReceiver((tr,), 20_000.0, ORIGIN).messages(1.0, (0.0, 0.0, 3000.0))
        msg = cls(*args)
        assert msg.emitter_type == getattr(mavlink2, f"ADSB_EMITTER_TYPE_{name}")
        fleet._send(1, msg)
    fleet.fly_to(1.2)
    radius = {icao: t.radius_m for icao, t in fleet.st.traffic.items()}
    assert radius == {0xF00001: cfg.traffic_radius_m("HEAVY"), 0xF00002: cfg.traffic_radius_m("LIGHT"),
                      0xF00003: cfg.adsb_obstacle_radius_m}
    assert cfg.traffic_radius_m("HEAVY") > cfg.adsb_obstacle_radius_m > cfg.traffic_radius_m("LIGHT")


def test_an_unknown_emitter_category_is_refused_naming_the_key(tmp_path):
    from gcs.config import load_gcs_config
    text = resolve_scenario_path("popup_mover").read_text()
    p = tmp_path / "bad.yaml"
    p.write_text(text.replace("appears_at_s: 85.0", "appears_at_s: 85.0, adsb_emitter: BLIMP"))
    with pytest.raises((ConfigError, ValueError), match="adsb_emitter"):
        load_scenario(p)
    g = tmp_path / "gcs.yaml"
    g.write_text(open("config/gcs.yaml").read().replace("  HEAVY: 300.0", "  JUMBO: 300.0"))
    with pytest.raises((ConfigError, ValueError), match="JUMBO"):
        load_gcs_config(g)
