"""Scenario <-> MAVLink mission items (docs/missions.md).

Layout of the MISSION list written by :func:`encode_scenario` (``docs/missions.md`` has the table):

==========  =====================================  ============  ===============================
seq         command                                frame         content
==========  =====================================  ============  ===============================
0           MAV_CMD_NAV_WAYPOINT (16)              GLOBAL_INT    home: the leader's start
1           MAV_CMD_DO_CHANGE_SPEED (178)          MISSION       p1 0 (airspeed), p2 route speed
                                                                 (m/s), p3 -1 (throttle unchanged)
2..         MAV_CMD_USER_1 (31010), per formation  MISSION       p1 formation id, p2 follower
            (id order) and follower (sysid order)                sysid, p3 dx, p4 dy, z dh (m)
next        MAV_CMD_USER_2 (31011)                 MISSION       p1 id of the initial formation
next pairs  MAV_CMD_CONDITION_DELAY (112)          MISSION       p1 delay (s) after the previous
            + MAV_CMD_USER_2 (31011)                             change (mission start for the
                                                                 first), then p1 formation id
rest        MAV_CMD_NAV_WAYPOINT (16)              GLOBAL_INT    route: p2 acceptance radius (m),
                                                                 x/y lat/lon degE7, z alt (m AMSL)
==========  =====================================  ============  ===============================

FENCE list: one MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION (5004) per static obstacle, frame GLOBAL_INT:
p1 threat radius (m), p2 vehicle group 0, p3 safe distance (m), x/y centre degE7, z top altitude
(m AMSL = origin altitude + obstacle height). Moving obstacles are not mission content: the
aircraft see them as ADS-B traffic.

Formation ids are 1, 2, ... in the order the scenario lists its formations
(:func:`formation_ids`). MISSION_ITEM_INT carries no names, so :func:`decode_mission` names
formation ``k`` ``"formation_k"`` unless given a ``formation_names`` mapping. The schedule is
interpreted by the GCS (not by the autopilot's sequencer): delays accumulate from mission start.
Parameters are rounded to float32 when encoding, as the wire carries them, so an encoded mission
equals what a download of it returns.
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass, field
from typing import Iterable, Mapping

from mission.geodesy import GeoOrigin
from mission.items import (CMD_FORMATION_CHANGE, CMD_FORMATION_SLOT, MISSION_TYPE_FENCE,
                           MISSION_TYPE_MISSION, MissionItem)
from mission.scenario import Formation, FormationChange, Scenario, Slot, StaticObstacle, Waypoint

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_CONDITION_DELAY = 112
MAV_CMD_DO_CHANGE_SPEED = 178
MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION = 5004

MAV_FRAME_GLOBAL = 0
MAV_FRAME_MISSION = 2
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
MAV_FRAME_GLOBAL_INT = 5
MAV_FRAME_GLOBAL_RELATIVE_ALT_INT = 6

ABSOLUTE_FRAMES = (MAV_FRAME_GLOBAL, MAV_FRAME_GLOBAL_INT)
RELATIVE_FRAMES = (MAV_FRAME_GLOBAL_RELATIVE_ALT, MAV_FRAME_GLOBAL_RELATIVE_ALT_INT)

DEFAULT_ACCEPTANCE_RADIUS_M = 500.0


class MissionDecodeError(ValueError):
    """A mission item could not be interpreted; ``seq`` and ``mission_type`` say which."""

    def __init__(self, seq: int, mission_type: int, reason: str):
        self.seq = seq
        self.mission_type = mission_type
        self.reason = reason
        kind = "fence" if mission_type == MISSION_TYPE_FENCE else "mission"
        super().__init__(f"{kind} item {seq}: {reason}")


@dataclass(frozen=True)
class MissionSet:
    """The MISSION and FENCE item lists of one plan (each numbered from seq 0)."""

    mission: tuple[MissionItem, ...] = ()
    fence: tuple[MissionItem, ...] = ()


@dataclass(frozen=True)
class RouteWaypoint(Waypoint):
    """A route :class:`~mission.scenario.Waypoint` as a vehicle flying AUTO needs it: with the
    ``seq`` of its mission item."""

    seq: int = field(kw_only=True)


@dataclass(frozen=True)
class DecodedMission:
    """What a downloaded mission + fence says, in the scenario's local frame (m, s, m/s).

    ``home_m`` is (x_m, y_m, h_m) of item 0 or None; ``speed_m_s`` the first DO_CHANGE_SPEED
    speed or None; ``formation_ids`` maps names to the ids used on the wire; ``ignored_seqs``
    lists mission items this decoder does not interpret (other commands are legal, not errors).
    """

    home_m: tuple[float, float, float] | None
    speed_m_s: float | None
    route: tuple[Waypoint, ...]
    formations: dict[str, Formation]
    formation_ids: dict[str, int]
    initial_formation: str | None
    formation_changes: tuple[FormationChange, ...]
    static_obstacles: tuple[StaticObstacle, ...]
    ignored_seqs: tuple[int, ...] = field(default=())

    def formation_by_id(self, formation_id: int) -> Formation:
        """The formation sent under ``formation_id``; KeyError if absent."""
        for name, fid in self.formation_ids.items():
            if fid == formation_id:
                return self.formations[name]
        raise KeyError(formation_id)


def f32(v: float) -> float:
    """Round to the nearest float32, as MISSION_ITEM_INT's float fields carry it."""
    return struct.unpack("<f", struct.pack("<f", float(v)))[0]


def to_deg_e7(lat_deg: float, lon_deg: float) -> tuple[int, int]:
    """Degrees -> (lat, lon) degE7 integers, longitude wrapped into [-180, 180)."""
    lon = (lon_deg + 180.0) % 360.0 - 180.0
    return int(round(lat_deg * 1e7)), int(round(lon * 1e7))


def formation_ids(scenario: Scenario) -> dict[str, int]:
    """Formation name -> wire id: 1, 2, ... in the scenario's order."""
    return {name: i + 1 for i, name in enumerate(scenario.formations)}


def _global_item(origin: GeoOrigin, x_m: float, y_m: float, h_m: float, **kw) -> MissionItem:
    lat, lon, alt = origin.to_geodetic(x_m, y_m, h_m)
    x, y = to_deg_e7(lat, lon)
    return MissionItem(seq=0, frame=MAV_FRAME_GLOBAL_INT, x=x, y=y, z=f32(alt), **kw)


def _mission_item(command: int, p1: float = 0.0, p2: float = 0.0, p3: float = 0.0,
                  p4: float = 0.0, z: float = 0.0) -> MissionItem:
    return MissionItem(seq=0, frame=MAV_FRAME_MISSION, command=command, param1=f32(p1),
                       param2=f32(p2), param3=f32(p3), param4=f32(p4), z=f32(z))


def encode_scenario(scenario: Scenario) -> MissionSet:
    """The scenario's MISSION and FENCE items (layout in the module docstring)."""
    origin = scenario.origin
    lead = scenario.leader().initial
    ids = formation_ids(scenario)
    items = [_global_item(origin, lead.x_m, lead.y_m, lead.h_m, command=MAV_CMD_NAV_WAYPOINT),
             _mission_item(MAV_CMD_DO_CHANGE_SPEED, 0.0, scenario.route.speed_m_s, -1.0)]
    for name, form in scenario.formations.items():
        for sysid in sorted(form.slots):
            s = form.slots[sysid]
            items.append(_mission_item(CMD_FORMATION_SLOT, ids[name], sysid, s.dx_m, s.dy_m, s.dh_m))
    items.append(_mission_item(CMD_FORMATION_CHANGE, ids[scenario.initial_formation]))
    last_t = 0.0
    for ch in scenario.formation_changes:
        items.append(_mission_item(MAV_CMD_CONDITION_DELAY, ch.t_s - last_t))
        items.append(_mission_item(CMD_FORMATION_CHANGE, ids[ch.formation]))
        last_t = ch.t_s
    for wp in scenario.route.waypoints:
        items.append(_global_item(origin, wp.x_m, wp.y_m, wp.h_m, command=MAV_CMD_NAV_WAYPOINT,
                                  param2=f32(wp.acceptance_radius_m)))
    mission = tuple(it.with_seq(i) for i, it in enumerate(items))
    fence = []
    for ob in scenario.static_obstacles:
        fence.append(_global_item(origin, ob.x_m, ob.y_m, ob.height_m,
                                  command=MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION,
                                  param1=f32(ob.threat_radius_m), param2=0.0,
                                  param3=f32(ob.safe_distance_m),
                                  mission_type=MISSION_TYPE_FENCE))
    return MissionSet(mission, tuple(it.with_seq(i) for i, it in enumerate(fence)))


def _finite(it: MissionItem, name: str, value: float) -> float:
    if not math.isfinite(value):
        raise MissionDecodeError(it.seq, it.mission_type, f"{name} must be finite, got {value!r}")
    return value


def _whole(it: MissionItem, name: str, value: float, lo: int, hi: int) -> int:
    _finite(it, name, value)
    if value != int(value) or not lo <= value <= hi:
        raise MissionDecodeError(it.seq, it.mission_type,
                                 f"{name} must be an integer {lo}..{hi}, got {value!r}")
    return int(value)


def _local(it: MissionItem, origin: GeoOrigin, home_alt_m: float | None) -> tuple[float, float, float]:
    """Local (x, y, h) of a global-frame item; relative frames are relative to home."""
    if not (-900_000_000 <= it.x <= 900_000_000 and -1_800_000_000 <= it.y <= 1_800_000_000):
        raise MissionDecodeError(it.seq, it.mission_type, f"lat/lon out of range ({it.x}, {it.y})")
    z = _finite(it, "z", it.z)
    if it.frame in ABSOLUTE_FRAMES:
        alt = z
    elif it.frame in RELATIVE_FRAMES:
        alt = z + (home_alt_m if home_alt_m is not None else origin.alt_m)
    else:
        raise MissionDecodeError(it.seq, it.mission_type,
                                 f"frame {it.frame} is not a global frame (0, 3, 5 or 6)")
    return origin.to_local(it.lat_deg, it.lon_deg, alt)


def _home_alt(items: list[MissionItem]) -> float | None:
    if items and items[0].seq == 0 and items[0].frame in ABSOLUTE_FRAMES:
        return items[0].z
    return None


def route_from_items(items: Iterable[MissionItem], origin: GeoOrigin,
                     default_acceptance_radius_m: float = DEFAULT_ACCEPTANCE_RADIUS_M
                     ) -> tuple[RouteWaypoint, ...]:
    """The NAV_WAYPOINT items after home (seq 0), in local metres, for a vehicle flying AUTO.

    param2 is the acceptance radius; 0 or NaN means ``default_acceptance_radius_m`` (as ArduPlane
    falls back to WP_RADIUS). Relative-altitude frames are taken relative to the home item.
    """
    items = sorted(items, key=lambda it: it.seq)
    home_alt = _home_alt(items)
    out = []
    for it in items:
        if it.seq == 0 or it.command != MAV_CMD_NAV_WAYPOINT:
            continue
        x, y, h = _local(it, origin, home_alt)
        r = it.param2
        if math.isnan(r) or r <= 0.0:
            r = default_acceptance_radius_m
        elif not math.isfinite(r):
            raise MissionDecodeError(it.seq, it.mission_type, "acceptance radius must be finite")
        out.append(RouteWaypoint(x, y, h, r, seq=it.seq))
    return tuple(out)


def decode_mission(mission_items: Iterable[MissionItem], fence_items: Iterable[MissionItem],
                   origin: GeoOrigin, formation_names: Mapping[int, str] | None = None
                   ) -> DecodedMission:
    """Interpret MISSION and FENCE items (as :func:`encode_scenario` writes them) back.

    ``formation_names`` maps wire ids to names (e.g. ``{v: k for k, v in
    formation_ids(scenario).items()}``); without it formation ``k`` is named ``"formation_k"``.
    Items of other commands are skipped and listed in ``ignored_seqs``; malformed items of
    known commands raise :class:`MissionDecodeError`.
    """
    items = sorted(mission_items, key=lambda it: it.seq)
    home_alt = _home_alt(items)
    home = None
    speed = None
    slots: dict[int, dict[int, Slot]] = {}
    initial_id = None
    changes: list[tuple[float, int, MissionItem]] = []
    t_s = 0.0
    ignored = []
    for it in items:
        cmd = it.command
        if it.seq == 0:
            if cmd == MAV_CMD_NAV_WAYPOINT:
                home = _local(it, origin, home_alt)
            else:
                ignored.append(it.seq)
        elif cmd == MAV_CMD_NAV_WAYPOINT:
            pass  # route_from_items below
        elif cmd == MAV_CMD_DO_CHANGE_SPEED:
            v = it.param2
            if speed is None and math.isfinite(v) and v > 0.0:
                speed = v
        elif cmd == CMD_FORMATION_SLOT:
            fid = _whole(it, "param1 (formation id)", it.param1, 1, 16_000_000)
            sysid = _whole(it, "param2 (follower sysid)", it.param2, 1, 255)
            form = slots.setdefault(fid, {})
            if sysid in form:
                raise MissionDecodeError(it.seq, it.mission_type,
                                         f"second slot for follower {sysid} in formation {fid}")
            form[sysid] = Slot(_finite(it, "param3 (dx)", it.param3),
                               _finite(it, "param4 (dy)", it.param4), _finite(it, "z (dh)", it.z))
        elif cmd == MAV_CMD_CONDITION_DELAY:
            delay = _finite(it, "param1 (delay)", it.param1)
            if delay < 0.0:
                raise MissionDecodeError(it.seq, it.mission_type, f"negative delay {delay!r}")
            t_s += delay
        elif cmd == CMD_FORMATION_CHANGE:
            fid = _whole(it, "param1 (formation id)", it.param1, 1, 16_000_000)
            if t_s == 0.0 and not changes:
                initial_id = fid
            else:
                changes.append((t_s, fid, it))
        else:
            ignored.append(it.seq)
    referenced = ([initial_id] if initial_id is not None else []) + [c[1] for c in changes]
    for fid, it in zip(referenced, [None] + [c[2] for c in changes]):
        if not any(slots.values()):  # a leader alone: its formations have no slots to send
            slots.setdefault(fid, {})
        elif fid not in slots:
            seq = it.seq if it is not None else 0
            raise MissionDecodeError(seq, MISSION_TYPE_MISSION, f"formation {fid} has no slots")

    def name_of(fid: int) -> str:
        if formation_names is not None and fid in formation_names:
            return formation_names[fid]
        return f"formation_{fid}"

    formations = {name_of(fid): Formation(dict(sorted(s.items())), name_of(fid))
                  for fid, s in sorted(slots.items())}
    route = tuple(Waypoint(w.x_m, w.y_m, w.h_m, w.acceptance_radius_m)
                  for w in route_from_items(items, origin))
    return DecodedMission(
        home_m=home, speed_m_s=speed, route=route, formations=formations,
        formation_ids={name_of(fid): fid for fid in sorted(slots)},
        initial_formation=name_of(initial_id) if initial_id is not None else None,
        formation_changes=tuple(FormationChange(t, name_of(fid)) for t, fid, _ in changes),
        static_obstacles=decode_fence(fence_items, origin), ignored_seqs=tuple(ignored))


def decode_fence(fence_items: Iterable[MissionItem], origin: GeoOrigin) -> tuple[StaticObstacle, ...]:
    """Static obstacles from FENCE circle exclusions; other fence items are skipped."""
    out = []
    for it in sorted(fence_items, key=lambda it: it.seq):
        if it.command != MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION:
            continue
        x, y, h = _local(it, origin, None)
        radius = _finite(it, "param1 (threat radius)", it.param1)
        if radius <= 0.0:
            raise MissionDecodeError(it.seq, it.mission_type, f"threat radius must be > 0, got {radius!r}")
        safe = it.param3 if math.isfinite(it.param3) and it.param3 >= 0.0 else 0.0
        out.append(StaticObstacle(x, y, h, radius, safe))
    return tuple(out)


def mission_content(scenario: Scenario) -> DecodedMission:
    """What ``decode_mission(encode_scenario(s), ..., formation_names=ids)`` should give (exact
    values, before degE7/float32 quantisation)."""
    lead = scenario.leader().initial
    ids = formation_ids(scenario)
    return DecodedMission(
        home_m=(lead.x_m, lead.y_m, lead.h_m), speed_m_s=scenario.route.speed_m_s,
        route=scenario.route.waypoints, formations=dict(scenario.formations), formation_ids=ids,
        initial_formation=scenario.initial_formation,
        formation_changes=scenario.formation_changes,
        static_obstacles=scenario.static_obstacles)
