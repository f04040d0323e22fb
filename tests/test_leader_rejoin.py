"""Re-forming after an avoidance: the leader resumes its leg from where it is once its shift is
released (gcs.leader.LeaderGuidance.rejoin; docs/avoidance.md, "Re-forming")."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gcs.avoider import AvoidanceBias
from gcs.config import load_gcs_config
from gcs.formation_turns import TurnLimits
from gcs.leader import LeaderGuidance
from gcs.state import AircraftState
from mission.scenario import Waypoint
from tools.runtime.lockstep import make_world
from tools.runtime.world import fly

LIMITS = TurnLimits(math.radians(45.0), math.radians(3.0))
V_M_S = 200.0


def _at(x_m, y_m, chi_rad=0.0):
    return AircraftState(1, 0.0, x_m, y_m, 3000.0, V_M_S * math.cos(chi_rad),
                         V_M_S * math.sin(chi_rad), 0.0, 0.0, 0.0, chi_rad, V_M_S, 0.0, chi_rad,
                         0.05, 0.0, 0.0)


def test_rejoin_starts_the_leg_where_the_aircraft_is_but_not_in_a_turn():
    lg = LeaderGuidance(load_gcs_config().leader, (Waypoint(70000.0, 0.0, 3000.0),), V_M_S)
    lg.follow_route(_at(0.0, 0.0), LIMITS)
    off = _at(10000.0, 500.0)
    before = lg.follow_route(off, LIMITS)
    assert before.reference.cross_track_m == pytest.approx(500.0)
    assert before.course_rad < -0.01  # steering back to the old line
    lg.rejoin(off)
    after = lg.follow_route(off, LIMITS)
    assert after.reference.cross_track_m == pytest.approx(0.0, abs=1e-9)
    assert after.course_rad == pytest.approx(math.atan2(-500.0, 60000.0))
    # in a planned turn the turn is flown on: rejoin does nothing
    turn = LeaderGuidance(load_gcs_config().leader, (Waypoint(20000.0, 0.0, 3000.0),
                                                   Waypoint(20000.0, 20000.0, 3000.0)), V_M_S)
    turn.follow_route(_at(0.0, 0.0), LIMITS)
    inside = _at(19900.0, 50.0)
    turn.follow_route(inside, LIMITS)
    assert turn.turning
    planned = turn.turn
    turn.rejoin(inside)
    assert turn.turn is planned and turn.turning


class ReleasedCourseBias:
    """Steers the leader ``bias_rad`` right of its route until ``release_s``, then releases
    it; says so in ``leader_lateral_m`` only if ``tells``."""

    def __init__(self, bias_rad: float, release_s: float, tells: bool):
        self.bias_rad, self.release_s, self.tells = bias_rad, release_s, tells

    def update(self, snap):
        n = len(snap.follower_ids)
        on = snap.t_s < self.release_s
        return AvoidanceBias(self.bias_rad if on else 0.0, 0.0, np.zeros(n), np.zeros(n),
                             np.zeros(n), leader_lateral_m=100.0 if on and self.tells else 0.0)


def _cross_track_after_release_m(tells: bool) -> float:
    world, _ = make_world("config/missions/quick_trio.yaml", "pid",
                          ReleasedCourseBias(0.3, 5.0, tells))
    fly(world, 5.5)
    return world.station.leader.cross_track_m


def test_the_station_resumes_the_leg_when_the_leaders_shift_is_released():
    # told that the shift is released, the leader's leg starts where it is: no cross-track
    # error to fly back; an avoider that does not tell leaves the old line
    told = _cross_track_after_release_m(True)
    untold = _cross_track_after_release_m(False)
    assert untold > 50.0
    assert abs(told) < 0.5 * untold  # what it flew since, at its old heading
