"""What the GCS learns from the leader's mission (route, formations, schedule) and its FENCE
(static obstacles), decoded with :mod:`mission.encoding`, in the scenario's local frame."""

from __future__ import annotations

from dataclasses import dataclass

from mission.encoding import decode_mission
from mission.geodesy import GeoOrigin
from mission.items import MissionItem
from mission.scenario import Slot, StaticObstacle, Waypoint, in_force


@dataclass(frozen=True)
class MissionKnowledge:
    """The mission as the GCS flies it, in the types of :mod:`mission.scenario`."""

    route: tuple[Waypoint, ...]
    speed_m_s: float | None  # route speed (m/s); None: the leader keeps its speed at take-over
    formations: dict[int, dict[int, Slot]]  # formation id -> follower sysid -> slot
    schedule: tuple[tuple[float, int], ...]  # (t_s from mission start, formation id), sorted
    static_obstacles: tuple[StaticObstacle, ...]

    @property
    def followers(self) -> tuple[int, ...]:
        ids = set()
        for slots in self.formations.values():
            ids.update(slots)
        return tuple(sorted(ids))

    def formation_at(self, t_s: float) -> int:
        """The id of the formation in force at ``t_s`` (s)."""
        return in_force(self.schedule[0][1], self.schedule, t_s)

    def first_change_s(self) -> float | None:
        return self.schedule[1][0] if len(self.schedule) > 1 else None


def knowledge_from_items(mission: tuple[MissionItem, ...], fence: tuple[MissionItem, ...],
                         origin: GeoOrigin, default_speed_m_s: float | None = None) -> MissionKnowledge:
    d = decode_mission(mission, fence, origin)
    formations = {fid: dict(d.formations[name].slots) for name, fid in d.formation_ids.items()}
    initial = d.formation_ids[d.initial_formation]
    schedule = [(0.0, initial)] + [(c.t_s, d.formation_ids[c.formation]) for c in d.formation_changes]
    return MissionKnowledge(d.route, d.speed_m_s or default_speed_m_s, formations,
                            tuple(schedule), d.static_obstacles)
