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


@pytest.mark.parametrize("key,value", [("appears_at_s", -1.0), ("detect_range_m", 0.0)])
def test_bad_pop_up_fields_are_refused_naming_the_key(tmp_path, key, value):
    text = resolve_scenario_path("popup_mover").read_text()
    text = text.replace("appears_at_s: 85.0", f"appears_at_s: 85.0, {key}: {value}"
                        if key != "appears_at_s" else f"appears_at_s: {value}")
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    with pytest.raises((ConfigError, ValueError), match=key):
        load_scenario(p)
