"""GCS behaviour when links go down and come back (docs/architecture.md, "Links and their impairment"), in lockstep."""

import numpy as np

from gcs.controllers import make_controller
from tools.runtime.world import build_world
from mission.modes import Mode

QUICK = "config/missions/quick_trio.yaml"


class Cut:
    """Both directions of one in-memory link, switchable."""

    def __init__(self, world, sysid):
        self.up = world.links[sysid].framing.mav.file  # GCS -> vehicle
        self.down = world.vehicles[sysid].framing.mav.file  # vehicle -> GCS
        self._up, self._down = self.up.write, self.down.write

    def set(self, cut: bool):
        self.up.write = (lambda frame: None) if cut else self._up
        self.down.write = (lambda frame: None) if cut else self._down


def _world():
    return build_world(QUICK, 0, lambda n: make_controller("affc", n))


def _fly_to(world, t_s, each=None):
    while world.t_s < t_s:
        world.step()
        if each is not None:
            each(world)


def _slot_error_m(world, sysid):
    st = world.station
    i = st.follower_ids.index(sysid)
    return float(np.linalg.norm(st.last_errors[i, :3]))


def test_follower_link_lost_and_back():
    w = _world()
    cut = Cut(w, 3)
    _fly_to(w, 60.0)  # after the formation change (30 s) has settled a while
    cut.set(True)
    _fly_to(w, 75.0)
    st = w.station
    assert st.status[3].lost and not st.status[2].lost
    assert w.vehicles[3].mode == Mode.CRUISE  # its own failsafe: hold course
    assert _slot_error_m(w, 2) < 30.0  # the others fly on
    assert np.isnan(st.last_errors[st.follower_ids.index(3)]).all()
    cut.set(False)
    _fly_to(w, 80.0)
    assert w.vehicles[3].mode == Mode.GUIDED  # re-taken by the GCS
    _fly_to(w, 115.0)
    assert _slot_error_m(w, 3) < 50.0  # rejoined
    texts = [t for _, t in st.events]
    assert "link to 3 lost" in texts and "link to 3 back" in texts


def test_leader_lost_followers_dead_reckon_then_hold_then_rejoin():
    w = _world()
    cut = Cut(w, 1)
    _fly_to(w, 40.0)
    cut.set(True)
    _fly_to(w, 48.0)  # within the dead-reckoning time: followers still guided
    assert w.station.status[1].lost and not w.station.holding
    assert w.vehicles[2].mode == Mode.GUIDED
    _fly_to(w, 60.0)  # past leader_dead_reckon_s (10 s) after the loss was detected
    assert w.station.holding
    assert w.vehicles[2].mode == Mode.CRUISE and w.vehicles[3].mode == Mode.CRUISE
    cut.set(False)
    _fly_to(w, 66.0)
    assert not w.station.holding
    assert all(w.vehicles[s].mode == Mode.GUIDED for s in (1, 2, 3))
    texts = [t for _, t in w.station.events]
    assert any("safe hold" in t for t in texts) and any("rejoin" in t for t in texts)
