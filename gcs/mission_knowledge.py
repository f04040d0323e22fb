"""What the GCS learns from the leader's mission (route, formations, schedule) and its FENCE
(static obstacles), decoded with :mod:`mission.encoding`, in the scenario's local frame."""

from __future__ import annotations

from dataclasses import dataclass

from mission.encoding import decode_mission
from mission.geodesy import GeoOrigin
from mission.items import MissionItem

from .leader import RoutePoint


@dataclass(frozen=True)
class SlotOffset:
    dx_m: float
    dy_m: float
    dh_m: float


@dataclass(frozen=True)
class StaticObstacleInfo:
    x_m: float
    y_m: float
    height_m: float
    threat_radius_m: float
    safe_distance_m: float


@dataclass(frozen=True)
class MissionKnowledge:
    route: tuple[RoutePoint, ...]
    speed_m_s: float | None  # route speed (m/s); None: the leader keeps its speed at take-over
    formations: dict[int, dict[int, SlotOffset]]  # formation id -> follower sysid -> slot
    schedule: tuple[tuple[float, int], ...]  # (t_s from mission start, formation id), sorted
    static_obstacles: tuple[StaticObstacleInfo, ...]

    @property
    def followers(self) -> tuple[int, ...]:
        ids = set()
        for slots in self.formations.values():
            ids.update(slots)
        return tuple(sorted(ids))

    def formation_at(self, t_s: float) -> int:
        current = self.schedule[0][1]
        for t, fid in self.schedule:
            if t_s >= t:
                current = fid
        return current

    def first_change_s(self) -> float | None:
        return self.schedule[1][0] if len(self.schedule) > 1 else None


def knowledge_from_items(mission: tuple[MissionItem, ...], fence: tuple[MissionItem, ...],
                         origin: GeoOrigin, default_speed_m_s: float | None = None) -> MissionKnowledge:
    d = decode_mission(mission, fence, origin)
    route = tuple(RoutePoint(w.x_m, w.y_m, w.h_m, w.acceptance_radius_m) for w in d.route)
    formations = {}
    for name, fid in d.formation_ids.items():
        f = d.formations[name]
        formations[fid] = {sysid: SlotOffset(s.dx_m, s.dy_m, s.dh_m) for sysid, s in f.slots.items()}
    initial = d.formation_ids[d.initial_formation]
    schedule = [(0.0, initial)] + [(c.t_s, d.formation_ids[c.formation]) for c in d.formation_changes]
    obstacles = tuple(StaticObstacleInfo(o.x_m, o.y_m, o.height_m, o.threat_radius_m,
                                         o.safe_distance_m) for o in d.static_obstacles)
    return MissionKnowledge(route, d.speed_m_s or default_speed_m_s, formations,
                            tuple(schedule), obstacles)
