"""The one way a ground station is put together: `formation gcs` (over UDP) and the lockstep
world of `formation sim` both call :func:`build_station` with the mission they downloaded from
the leader; every collaborator is given at construction.
"""

from __future__ import annotations

from typing import Callable

from mission.items import MissionItem
from mission.scenario import Scenario

from .config import GcsConfig, load_gcs_config
from .mission_knowledge import knowledge_from_items
from .runner import GcsError
from .station import GroundStation

# callable(msg, sysid, incoming, t_s): every message the station reads or sends, with the
# simulation time (s) it was read or sent at (the tlog, the forwarder to an external GCS)
Tap = Callable[[object, int, bool, float], None]


def build_station(scenario: Scenario, controller, avoider, config: GcsConfig | None = None, *,
                  links: dict, mission: tuple[MissionItem, ...], fence: tuple[MissionItem, ...],
                  recorder=None, tap: Tap | None = None) -> GroundStation:
    """The ground station of ``scenario`` flying the ``mission`` and ``fence`` items downloaded
    from its leader over ``links`` (sysid -> :class:`gcs.link.Link`).

    ``controller``: a controller name (``pid`` | ``fc`` | ``affc``, built from
    config/controllers/) or a controller object; ``avoider``: an avoidance mode name
    (:func:`gcs.avoidance.make_avoider`) or an object with its ``update(snapshot)``;
    ``config``: the GCS configuration (default config/gcs.yaml). :class:`GcsError` when the
    mission's slots are not for the scenario's followers.
    """
    from .avoidance import make_avoider
    from .formation_turns import load_envelope
    from .controllers import make_controller

    cfg = config or load_gcs_config()
    knowledge = knowledge_from_items(mission, fence, scenario.origin, scenario.route.speed_m_s)
    n_followers = len(scenario.followers())
    if len(knowledge.followers) != n_followers:
        raise GcsError(f"the leader's mission has slots for {len(knowledge.followers)} "
                       f"followers, the scenario has {n_followers}")
    if isinstance(controller, str):
        controller = make_controller(controller, n_followers)
    models = {a.sysid: a.model for a in scenario.aircraft}
    if isinstance(avoider, str):
        avoider = make_avoider(avoider, knowledge, cfg,
                               envelope=load_envelope(models=tuple(models.values())))
    return GroundStation(cfg, scenario.origin, scenario.leader().sysid, knowledge, links,
                         controller, avoider, recorder, tap=tap, models=models)
