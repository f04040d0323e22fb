"""A third-party avoider: a class written here, not in gcs/, that the lockstep sim (the path of
``formation sim``) flies through the same protocol as the APF modes (gcs.avoider.Avoider)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gcs.avoider import AvoidanceBias, Avoider
from gcs.snapshot import FormationSnapshot
from tools.runtime.lockstep import make_world, simulate
from tools.runtime.world import fly

SCENARIO = "config/missions/quick_trio.yaml"
BIAS_RAD = 0.3
FLIGHT_S = 8.0


class ConstantCourseBias:
    """Steers the leader a constant angle right of its route (and, given ``speed_m_s``, that
    much faster than the formation's speed); leaves the slots alone. Keeps the snapshots it
    was given."""

    def __init__(self, bias_rad: float, speed_m_s: float = 0.0):
        self.bias_rad, self.speed_m_s = bias_rad, speed_m_s
        self.seen: list[FormationSnapshot] = []

    def update(self, snap: FormationSnapshot) -> AvoidanceBias:
        self.seen.append(snap)
        n = len(snap.follower_ids)
        return AvoidanceBias(self.bias_rad, 0.0, np.zeros(n), np.zeros(n), np.zeros(n),
                             leader_speed_m_s=self.speed_m_s)


def _flown(apf):
    world, _ = make_world(SCENARIO, "pid", apf)
    fly(world, FLIGHT_S)
    return world


def test_the_test_class_is_an_avoider():
    assert isinstance(ConstantCourseBias(0.0), Avoider)


def test_the_lockstep_sim_flies_a_third_party_avoider():
    av = ConstantCourseBias(BIAS_RAD)
    world = _flown(av)
    assert world.station.avoidance is av
    # evaluated at the station's avoidance rate on every tick's snapshot
    rate_hz = world.station.cfg.avoidance_rate_hz
    assert len(av.seen) >= int(FLIGHT_S * rate_hz) - 1
    assert all(s.follower_ids == world.station.follower_ids for s in av.seen)
    assert [s.t_s for s in av.seen] == sorted(s.t_s for s in av.seen)
    # the bias reached the leader's commands: it flies off its route line to the right, where
    # the cross-track law balances the bias; without avoidance it stays on the line
    lead = world.station.leader
    off = _flown("off").station.leader
    assert abs(off.cross_track_m) < 5.0
    assert lead.cross_track_m > 50.0
    assert math.isclose(world.station._bias.leader_course_rad, BIAS_RAD)


def test_the_leader_flies_the_avoiders_speed_bias():
    # an along-track shift of the leader reaches it as a speed bias (the predictive field's
    # leader_speed_m_s); the followers keep station on the leader, so only its speed is checked
    bias_m_s = 10.0
    def leader_tas_m_s(world):
        return world.vehicles[world.scenario.leader().sysid].plant.state.tas_m_s

    gained_m_s = (leader_tas_m_s(_flown(ConstantCourseBias(0.0, bias_m_s)))
                  - leader_tas_m_s(_flown("off")))
    assert 0.3 * bias_m_s < gained_m_s < 1.5 * bias_m_s


def test_simulate_takes_an_avoider_object():
    av = ConstantCourseBias(BIAS_RAD)
    record = simulate(SCENARIO, "pid", av, duration_s=3.0)
    assert record["sim_time_s"] == pytest.approx(3.0, abs=0.1) and av.seen
