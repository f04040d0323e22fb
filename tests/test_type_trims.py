"""Formations of several aircraft types: the most limited member's envelope and each
follower's trims relative to the leader's (gcs/formation_turns.py, gcs/type_trims.py)."""

from __future__ import annotations

import math

import pytest

from gcs.formation_turns import Envelope, load_envelope, load_envelope_table
from gcs.type_trims import TypeTrims
from mission.configio import ConfigError


def test_the_formation_flies_the_most_limited_members_envelope():
    f15, a4 = load_envelope(models=("f15",)), load_envelope(models=("A4",))
    both = load_envelope(models=("f15", "A4", "f15"))
    for alt in (1500.0, 3000.0, 6000.0):
        lo = max(f15.speed_range(alt)[0], a4.speed_range(alt)[0])
        hi = min(f15.speed_range(alt)[1], a4.speed_range(alt)[1])
        assert both.speed_range(alt) == pytest.approx((lo, hi))
        acc, dec = both.accelerations(alt, 200.0)
        assert acc == pytest.approx(min(f15.accelerations(alt, 200.0)[0],
                                        a4.accelerations(alt, 200.0)[0]))
        assert dec == pytest.approx(max(f15.accelerations(alt, 200.0)[1],
                                        a4.accelerations(alt, 200.0)[1]))
    one = Envelope.most_limited([load_envelope_table("f15")])
    assert one.speed_range(3000.0) == f15.speed_range(3000.0)


def test_a_follower_of_another_type_trims_by_the_difference_of_the_measured_trims():
    same = TypeTrims({1: "f15", 2: "f15"}, 1, (2,))
    assert same.factors(3000.0, 200.0) is None
    mixed = TypeTrims({1: "f15", 2: "f15", 3: "A4"}, 1, (2, 3))
    (d0, k0), (d1, k1) = mixed.factors(3000.0, 200.0)
    assert (d0, k0) == (0.0, 1.0)
    (a_f, t_f), (a_l, t_l) = (load_envelope(models=("A4",)).trims(3000.0, 200.0),
                              load_envelope(models=("f15",)).trims(3000.0, 200.0))
    assert d1 == pytest.approx(a_f - a_l) and k1 == pytest.approx(t_f / t_l)
    assert math.degrees(a_l) == pytest.approx(1.855, abs=0.01)    # the measured f15 trim
    assert mixed.factors(3000.0, 5.0) == [(0.0, 1.0), (0.0, 1.0)]  # outside the envelope


def test_a_type_without_a_measured_envelope_says_how_to_measure_it():
    with pytest.raises(ConfigError, match="formation envelope --model T38"):
        load_envelope(models=("f15", "T38"))
