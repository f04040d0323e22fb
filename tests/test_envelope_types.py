"""`formation envelope --model M` for every type the shipped scenarios fly: the committed
tables (config/aircraft/<M>_envelope.yaml) are what JSBSim trims and flies
(tools/dev/envelope.py; docs/turns.md, "Envelope")."""

from __future__ import annotations

import math

import pytest

from gcs.formation_turns import load_envelope_table
from tools.dev.envelope import DRAG_RISE_AT_N, _accel, _drag_rise, _trimmed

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


@pytest.mark.parametrize("model", TYPES)
def test_the_committed_drag_rise_is_jsbsims_drag_at_the_higher_lift(model):
    """The drag's rise with load factor is JSBSim's drag re-evaluated at the alpha that lifts
    1.2 times the trim's lift: what the table holds, and the drag it predicts at that lift."""
    _table, p = _point(model, 3000.0, 200.0)
    plant = _trimmed(3000.0, 200.0, model)
    assert p.drag_rise is not None and 0.0 < p.drag_rise < 1.0
    assert _drag_rise(plant) == pytest.approx(p.drag_rise, abs=6e-5)
    plant = _trimmed(3000.0, 200.0, model)
    lift_1, drag_1 = plant.lift_drag_at_alpha(plant.trim.alpha_rad)
    lift_2, _ = plant.lift_drag_at_alpha(plant.trim.alpha_rad + math.radians(1.0))
    alpha_n = plant.trim.alpha_rad + (DRAG_RISE_AT_N - 1.0) * lift_1 * math.radians(1.0) / (
        lift_2 - lift_1)
    lift_n, drag_n = plant.lift_drag_at_alpha(alpha_n)
    n = lift_n / lift_1
    assert n == pytest.approx(DRAG_RISE_AT_N, abs=0.02)
    assert drag_n == pytest.approx(drag_1 * (1.0 + p.drag_rise * (n * n - 1.0)), rel=1e-3)
