"""Aircraft types (vehicle_sim/aircraft_types.py, config/aircraft/types.yaml): the plant flies
the type a scenario names, and a type it cannot fly is refused naming the key."""

from __future__ import annotations

import pytest

from mission.configio import ConfigError
from mission.scenario import load_scenario, resolve_scenario_path
from vehicle_sim.aircraft_types import aircraft_type, known_models
from vehicle_sim.cli import spec_from_scenario
from vehicle_sim.plant import Plant, PlantInit


def test_each_listed_type_trims_and_reports_its_surfaces_normalised():
    assert set(known_models()) >= {"f15", "A4", "F4N"}
    for model in known_models():
        ac = aircraft_type(model)
        plant = Plant(PlantInit(31.2, 121.5, 3000.0, 200.0), aircraft=ac)
        trim = plant.start()
        assert 0.0 < trim.thrust < 1.0 and trim.throttle_norm == pytest.approx(
            trim.thrust * ac.full_throttle_norm)
        s = plant.state
        assert -1.0 <= s.elevator_norm <= 1.0 and s.fuel_kg > 0.0
        plant.set_controls(0.0, trim.elevator_norm, 0.0, 5.0)      # clipped to full throttle
        plant.step()
        assert plant.state.throttle_norm == pytest.approx(ac.full_throttle_norm)


def test_thrust_maps_linearly_onto_the_types_throttle():
    f15, a4 = aircraft_type("f15"), aircraft_type("A4")
    assert f15.thrust_to_throttle(0.5) == 1.0 and f15.thrust_to_throttle(2.0) == 2.0
    assert a4.thrust_to_throttle(1.0) == 1.0 and a4.throttle_to_thrust(0.5) == 0.5


@pytest.mark.parametrize("model,what", [("no_such_jet", "one of the aircraft types f15"),
                                        ("f16", "types f15.*f16: no CLalpha")])
def test_a_type_the_vehicle_cannot_fly_is_refused_naming_the_aircraft(tmp_path, model, what):
    text = resolve_scenario_path("quick_trio").read_text().replace(
        "{sysid: 3, role: follower, name: right,", f"{{sysid: 3, role: follower, name: right, "
        f"model: {model},")
    p = tmp_path / "typed.yaml"
    p.write_text(text)
    sc = load_scenario(p)
    assert sc.aircraft[2].model == model
    spec_from_scenario(sc, 2, seed=0)                               # the others are fine
    with pytest.raises(ConfigError, match=what) as err:
        spec_from_scenario(sc, 3, seed=0)
    assert err.value.key_path == "aircraft[2].model"
