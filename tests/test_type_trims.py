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


def test_control_authority_reads_the_trims_as_the_analytic_laws_say():
    """b_x = |a_idle| / T_trim; b_z = g V^2 / k for trims alpha = alpha_0 + k / V^2 (an
    envelope written with exactly that law gives back b_z)."""
    import numpy as np

    from gcs.formation_turns import EnvelopePoint, EnvelopeAltitude, EnvelopeTable
    from gcs.type_trims import control_authority
    g, k, alpha0 = 9.80665, 1500.0, -0.01
    speeds = (150.0, 170.0, 190.0, 210.0, 230.0)
    pts = tuple(EnvelopePoint(speed_m_s=v, trim_alpha_deg=math.degrees(alpha0 + k / v**2),
                              trim_throttle=0.3, accel_max_m_s2=10.0, accel_min_m_s2=-2.4)
                for v in speeds)
    table = EnvelopeTable(aircraft="test", alpha_max_deg=20.0,
                          altitudes=(EnvelopeAltitude(alt_m=3000.0, points=pts),))
    b_x, b_z = control_authority(Envelope.most_limited([table]), 3000.0, 190.0)
    assert b_x == pytest.approx(2.4 / 0.3)
    assert b_z == pytest.approx(g * 190.0**2 / k, rel=1e-6)
    assert np.isfinite(b_z)


def test_a_follower_of_another_type_flies_the_tuned_gains_scaled_by_its_authority():
    from gcs.type_trims import control_authority
    t = TypeTrims({1: "f15", 2: "A4", 3: "f15"}, 1, (2, 3))
    s = t.gain_scales(3000.0, 200.0)
    f15, a4 = (control_authority(load_envelope(models=(m,)), 3000.0, 200.0)
               for m in ("f15", "A4"))
    assert s[0, 0] == pytest.approx(f15[0] / a4[0]) and s[0, 3] == s[0, 0]   # x, v
    assert s[0, 2] == pytest.approx(f15[1] / a4[1]) and s[0, 4] == s[0, 2]   # z, gamma
    assert s[0, [1, 5, 6]].tolist() == [1.0, 1.0, 1.0]                      # y, chi, mu
    assert s[1].tolist() == [1.0] * 7                                      # the tuned type
    assert TypeTrims({1: "A4", 2: "f15"}, 1, (2,)).gain_scales(3000.0, 200.0) is None


def test_the_controller_multiplies_each_rows_gains_by_its_scales():
    import numpy as np

    from gcs.controllers import make_controller
    a, b = make_controller("pid", 2), make_controller("pid", 2)
    e = np.tile([[20.0, -10.0, 5.0, 1.0, 0.01, 0.02, 0.0]], (2, 1))
    scales = np.ones((2, 7))
    scales[1, 0] = 2.0
    a.update(e, 0.02, gain_scales=scales)
    b.update(e, 0.02)
    kp_a, kp_b = a.last_gains[0], b.last_gains[0]
    assert np.allclose(kp_a[1, 0], 2.0 * kp_b[0, 0]) and np.allclose(kp_a[0], kp_b[0])
