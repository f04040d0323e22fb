"""The avoidance interface: make_avoider by mode name, the three modes as Avoiders on one
snapshot, and the kernel the modes share (gcs/apf_kernel.py)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from gcs.apf import load_apf_config
from gcs.apf_kernel import AvoidanceCommand, eq23, not_self, time_weight, worst_per_aircraft
from gcs.apf_lookahead import LookaheadAvoider
from gcs.apf_paper import PaperAvoider
from gcs.apf_predictive import PredictiveAvoider
from gcs.avoidance import make_avoider
from gcs.avoider import AvoidanceBias, Avoider
from gcs.obstacles import KIND_AIRCRAFT, KIND_STATIC
from gcs.snapshot import FormationSnapshot, LeaderReference, SlotArrays
from mission.cliargs import APF_CHOICES
from mission.scenario import StaticObstacle

ALT_M = 3000.0
V_M_S = 200.0
KNOWLEDGE = SimpleNamespace(
    static_obstacles=[StaticObstacle(x_m=5000.0, y_m=-450.0, height_m=ALT_M + 1000.0,
                                     threat_radius_m=200.0)],
    route=[SimpleNamespace(x_m=70000.0, y_m=0.0, h_m=ALT_M, acceptance_radius_m=1000.0)])


def _state(sysid, x, y):
    return SimpleNamespace(sysid=sysid, x_m=x, y_m=y, h_m=ALT_M, vn_m_s=V_M_S, ve_m_s=0.0,
                           vd_m_s=0.0, mu_rad=0.0, yaw_rate_rad_s=0.0, speed_m_s=V_M_S,
                           chi_rad=0.0, age_s=0.0)


def _snap():
    """A leader and two followers in a vee heading north, follower 3 without a state yet,
    follower 2's slot line 50 m beside the obstacle's surface."""
    leader, f2 = _state(1, 0.0, 0.0), _state(2, -500.0, -500.0)
    ids = (2, 3)
    slots = SlotArrays(np.array([-500.0, -500.0]), np.array([-500.0, 500.0]), np.zeros(2))
    return FormationSnapshot(0.0, leader, {1: leader, 2: f2, 3: None}, ids, (f2, None),
                             (True, False), 1, slots, LeaderReference(0.0, 0.0, ALT_M), ())


def test_make_avoider_names_each_mode_once():
    kinds = {"predictive": PredictiveAvoider, "lookahead": LookaheadAvoider,
             "paper": PaperAvoider}
    for mode, cls in kinds.items():
        av = make_avoider(mode, KNOWLEDGE)
        assert type(av) is cls and isinstance(av, Avoider)
    assert make_avoider("off", KNOWLEDGE) is None
    # no mode: config/apf.yaml's
    assert type(make_avoider(None, KNOWLEDGE)) is kinds[load_apf_config().mode]


def test_an_unknown_mode_names_the_choices():
    with pytest.raises(ValueError) as exc:
        make_avoider("potential", KNOWLEDGE)
    text = str(exc.value)
    assert "'potential'" in text and all(c in text for c in APF_CHOICES)


@pytest.mark.parametrize("mode", ["predictive", "lookahead", "paper"])
def test_each_mode_gives_one_bias_per_follower(mode):
    snap = _snap()
    b = make_avoider(mode, KNOWLEDGE).update(snap)
    assert isinstance(b, AvoidanceBias)
    for a in (b.ddx_m, b.ddy_m, b.ddh_m):
        assert a.shape == (len(snap.follower_ids),) and np.all(np.isfinite(a))
    assert b.ddx_m[1] == b.ddy_m[1] == b.ddh_m[1] == 0.0  # no state: left alone
    assert np.isfinite(b.leader_course_rad) and np.isfinite(b.leader_h_m)
    assert np.isfinite(b.leader_speed_m_s)
    if mode == "paper":
        assert b.leader_speed_m_s == 0.0  # Eq. 23 has no along-track term


def test_the_field_pushes_the_follower_off_the_obstacle():
    """Predictive and look-ahead: follower 2's slot moves left, away from the obstacle."""
    for mode in ("predictive", "lookahead"):
        assert make_avoider(mode, KNOWLEDGE).update(_snap()).ddy_m[0] < -10.0, mode


def test_eq23_in_metres_and_in_units_of_d0():
    """The paper form (metres, L = d0) and the field's (rho / d0, d0 = 1, L = 1) are the same
    potential up to d0^2 (u = 1/rho - 1/d0 becomes d0 u); the derivative is exact."""
    rho = np.array([20.0, 80.0, 150.0])
    d0 = np.full(3, 200.0)
    e_m, de_m, per_g = eq23(rho, d0, 1.2, 0.4, d0)
    e_q, _, _ = eq23(rho / d0, 1.0, 1.2, 0.4, 1.0)
    np.testing.assert_allclose(e_q, e_m * d0 ** 2, rtol=1e-12)
    np.testing.assert_array_equal(per_g, e_m)  # goal factor 1
    h = 1e-4
    fd = (eq23(rho + h, d0, 1.2, 0.4, d0)[0] - eq23(rho - h, d0, 1.2, 0.4, d0)[0]) / (2 * h)
    np.testing.assert_allclose(de_m, fd, rtol=1e-6)
    e_g, _, _ = eq23(rho, d0, 1.2, 0.4, d0, goal_factor=0.5, with_grad=False)
    np.testing.assert_allclose(e_g, 0.5 * e_m, rtol=1e-15)


def test_time_weight_ramps():
    w = time_weight(np.array([40.0, 30.0, 25.0, 20.0, 0.0, -5.0, -10.0, -20.0]), 30.0, 20.0, 10.0)
    np.testing.assert_allclose(w, [0.0, 0.0, 0.5, 1.0, 1.0, 0.5, 0.0, 0.0])


def test_self_exclusion_and_the_worst_threat():
    kind = np.array([KIND_AIRCRAFT, KIND_AIRCRAFT, KIND_STATIC])
    ident = np.array([0, 1, 0])
    assert not_self(kind, ident, np.array([0, 0, 0])).tolist() == [False, True, True]
    i = np.array([0, 1, 0, 1, 0])
    score = np.array([1.0, 5.0, 3.0, 2.0, 0.5])
    assert worst_per_aircraft(i, score).tolist() == [2, 1]


def test_with_first_row_builds_a_new_command():
    def cmd(v, n):
        a = np.full(n, v)
        return AvoidanceCommand(a.copy(), a.copy(), a.copy(), np.full(n, int(v), np.int8),
                                np.full(n, int(v)), a.copy(), a.copy(), up_m=a.copy())
    many, one = cmd(1.0, 3), cmd(7.0, 1)
    out = many.with_first_row(one)
    assert out.lateral_m.tolist() == [7.0, 1.0, 1.0] and out.up_m.tolist() == [7.0, 1.0, 1.0]
    assert out.threat_kind.dtype == np.int8 and out.threat_kind.tolist() == [7, 1, 1]
    assert many.lateral_m.tolist() == [1.0, 1.0, 1.0]  # the inputs are left as they were
