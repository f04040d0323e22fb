"""`formation envelope --model M` for every type the shipped scenarios fly: the committed
tables (config/aircraft/<M>_envelope.yaml) are what JSBSim trims and flies
(tools/dev/envelope.py; docs/turns.md, "Envelope")."""

from __future__ import annotations

import math

import pytest

from gcs.formation_turns import load_envelope_table
from tools.dev.envelope import _accel, _trimmed

TYPES = ("f15", "A4", "F4N")


def _point(model: str, alt_m: float, speed_m_s: float):
    table = load_envelope_table(model)
    (row,) = [a for a in table.altitudes if a.alt_m == alt_m]
    (p,) = [p for p in row.points if p.speed_m_s == speed_m_s]
    return table, p


@pytest.mark.parametrize("model", TYPES)
@pytest.mark.parametrize("alt_m,speed_m_s", [(3000.0, 200.0), (1500.0, 160.0)])
def test_the_committed_trim_is_jsbsims(model, alt_m, speed_m_s):
    _table, p = _point(model, alt_m, speed_m_s)
    plant = _trimmed(alt_m, speed_m_s, model)
    assert plant is not None and p.trim_throttle is not None
    assert plant.trim.thrust == pytest.approx(p.trim_throttle, abs=6e-5)
    assert math.degrees(plant.trim.alpha_rad) == pytest.approx(p.trim_alpha_deg, abs=6e-4)


@pytest.mark.parametrize("model", TYPES)
def test_the_committed_accelerations_are_what_the_plant_flies(model):
    table, p = _point(model, 3000.0, 200.0)
    hold_s, window_s = 8.0, 3.0  # the tool's defaults, which wrote the tables
    assert _accel(3000.0, 200.0, 1.0, hold_s, window_s, model) == pytest.approx(
        p.accel_max_m_s2, abs=6e-4)
    assert _accel(3000.0, 200.0, 0.0, hold_s, window_s, model) == pytest.approx(
        p.accel_min_m_s2, abs=6e-4)


def test_a_speed_the_type_cannot_trim_is_outside_its_table():
    # the A4 and F4N top out near 320 m/s at 3000 m; the f15 trims to the grid's end
    for model, inside in (("f15", True), ("A4", False), ("F4N", False)):
        _t, p = _point(model, 3000.0, 400.0)
        assert (p.trim_throttle is not None) is inside, model
