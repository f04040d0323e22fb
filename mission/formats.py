"""Mission files: QGC WPL 110 text (MAVProxy ``wp``/``fence`` save/load) and QGroundControl ``.plan``.

QGC WPL 110: header line ``QGC WPL 110``, then one tab-separated line per item
``seq current frame command p1 p2 p3 p4 x y z autocontinue``; ``#`` lines are comments. As in
MAVProxy (pymavlink ``mavwp``), x/y are float degrees for commands that carry a location
(``has_location`` in pymavlink's MAV_CMD table) and plain numbers otherwise, seq 0 is home, and
items are renumbered in file order. A WPL file holds one list: a file of fence commands only
(5000-5004) is a FENCE list; the fence that goes with mission ``name.waypoints`` is written to
``name.fence.waypoints`` (load it in MAVProxy with ``fence load``).

Lat/lon are written with enough digits that both MAVProxy's ``int(x * 1e7)`` and our
``round(x * 1e7)`` give back the same degE7 integer; params and z are written as the shortest
text of their float32 value (what the wire carries), so write -> read is lossless.

``.plan``: QGroundControl's JSON plan: mission items as ``SimpleItem`` (our formation commands
too, with their 7 params), home as ``plannedHomePosition`` (not an item), circle exclusions as
``geoFence.circles``; their safe distance, vehicle group and top altitude, which QGC has no field
for, ride in an extra ``formation_sitl`` object inside each circle (QGC ignores it; a circle
without it reads as safe distance 0 and top altitude :data:`PLAN_DEFAULT_TOP_ALT_M`). Global
frames are written as QGC writes them (0 absolute, 3 relative) and read back as the MISSION_ITEM_INT
frames 5 and 6.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Iterable, Literal

import numpy as np
from pymavlink.dialects.v20 import ardupilotmega as mavlink2

from mission.configio import ConfigError
from mission.atomicio import write_text_atomic
from mission.encoding import (MAV_CMD_DO_CHANGE_SPEED, MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, MAV_FRAME_GLOBAL_INT,
                              MAV_FRAME_GLOBAL_RELATIVE_ALT, MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                              MissionSet, f32, encode_scenario)
from mission.items import MISSION_TYPE_FENCE, MISSION_TYPE_MISSION, MissionItem
from mission.scenario import load_scenario

WPL_HEADER = "QGC WPL 110"
FENCE_COMMANDS = frozenset(range(5000, 5005))  # return point, polygon vertices, circles
CMD_FENCE_POLYGON_INCLUSION = 5001
CMD_FENCE_POLYGON_EXCLUSION = 5002
CMD_FENCE_CIRCLE_INCLUSION = 5003
CMD_FENCE_CIRCLE_EXCLUSION = 5004
PLAN_DEFAULT_TOP_ALT_M = 30_000.0
_PLAN_FRAME_OUT = {MAV_FRAME_GLOBAL_INT: MAV_FRAME_GLOBAL,
                   MAV_FRAME_GLOBAL_RELATIVE_ALT_INT: MAV_FRAME_GLOBAL_RELATIVE_ALT}
_PLAN_FRAME_IN = {v: k for k, v in _PLAN_FRAME_OUT.items()}


def has_location(command: int) -> bool:
    """Whether x/y of ``command`` are lat/lon (MAVProxy's rule, from pymavlink's MAV_CMD table)."""
    entry = mavlink2.enums["MAV_CMD"].get(command)
    return bool(getattr(entry, "has_location", True)) if entry is not None else False


def _atomic_write(path: str | Path, text: str) -> Path:
    return write_text_atomic(path, text, newline="\n")


# ----------------------------------------------------------------------------- WPL
def _fmt_f32(v: float) -> str:
    if math.isnan(v):
        return "nan"
    return np.format_float_positional(np.float32(v), unique=True, trim="0")


def _fmt_deg_e7(d: int) -> str:
    """Degrees text for degE7 ``d`` that MAVProxy (truncating) and we (rounding) read back as d."""
    for nudge, digits in ((0.0, 7), (0.25, 9), (0.4, 10)):
        text = f"{(d + math.copysign(nudge, d)) / 1e7:.{digits}f}"
        if int(float(text) * 1e7) == d and round(float(text) * 1e7) == d:
            return text
    raise ValueError(f"cannot write degE7 value {d} as WPL degrees")


def wpl_text(items: Iterable[MissionItem]) -> str:
    """QGC WPL 110 text of ``items`` (in seq order)."""
    lines = [WPL_HEADER]
    for it in sorted(items, key=lambda i: i.seq):
        if has_location(it.command):
            x, y = _fmt_deg_e7(it.x), _fmt_deg_e7(it.y)
        else:
            x, y = str(it.x), str(it.y)
        fields = [str(it.seq), str(it.current), str(it.frame), str(it.command),
                  *(_fmt_f32(v) for v in (it.param1, it.param2, it.param3, it.param4)),
                  x, y, _fmt_f32(it.z), str(it.autocontinue)]
        lines.append("\t".join(fields))
    return "\n".join(lines) + "\n"


def write_wpl(items: Iterable[MissionItem], path: str | Path) -> Path:
    """Write ``items`` as a QGC WPL 110 file (atomically); returns the path."""
    return _atomic_write(path, wpl_text(items))


def parse_wpl(text: str, source: str = "<wpl>") -> tuple[MissionItem, ...]:
    """Parse QGC WPL 110 text; the list is FENCE if every command is a fence command."""
    lines = text.splitlines()
    if not lines or lines[0].strip() != WPL_HEADER:
        raise ConfigError(source, "line 1", f"the header {WPL_HEADER!r}",
                          lines[0].strip() if lines else "an empty file")
    rows = []
    for n, raw in enumerate(lines[1:], start=2):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        a = line.split()
        if len(a) != 12:
            raise ConfigError(source, f"line {n}", "12 tab-separated fields "
                              "(seq current frame command p1 p2 p3 p4 x y z autocontinue)",
                              f"{len(a)} fields")
        try:
            ints = [int(a[i]) for i in (0, 1, 2, 3, 11)]
        except ValueError:
            raise ConfigError(source, f"line {n}", "integers in seq, current, frame, command and "
                              "autocontinue", line) from None
        try:
            floats = [float(a[i]) for i in range(4, 11)]
        except ValueError:
            raise ConfigError(source, f"line {n}", "numbers in p1..p4, x, y, z", line) from None
        rows.append((n, ints, floats))
    fence = bool(rows) and all(r[1][3] in FENCE_COMMANDS for r in rows)
    items = []
    for n, (_seq_in_file, current, frame, command, autocontinue), fl in rows:
        seq = len(items)
        if command == 0 and seq == 0:
            command = MAV_CMD_NAV_WAYPOINT  # Mission Planner's home line, as MAVProxy reads it
        x_f, y_f = fl[4], fl[5]
        if not (math.isfinite(x_f) and math.isfinite(y_f)):
            raise ConfigError(source, f"line {n}", "finite x and y", f"{a[8]} {a[9]}")
        if has_location(command):
            if not (-90.0 <= x_f <= 90.0 and -180.0 <= y_f <= 180.0):
                raise ConfigError(source, f"line {n}", "latitude -90..90 and longitude -180..180",
                                  (x_f, y_f))
            x, y = int(round(x_f * 1e7)), int(round(y_f * 1e7))
        else:
            x, y = int(x_f), int(y_f)
        items.append(MissionItem(
            seq=seq, frame=frame, command=command, current=current, autocontinue=autocontinue,
            param1=f32(fl[0]), param2=f32(fl[1]), param3=f32(fl[2]), param4=f32(fl[3]),
            x=x, y=y, z=f32(fl[6]),
            mission_type=MISSION_TYPE_FENCE if fence else MISSION_TYPE_MISSION))
    return tuple(items)


def read_wpl(path: str | Path) -> tuple[MissionItem, ...]:
    """Read a QGC WPL 110 file (see :func:`parse_wpl`)."""
    return parse_wpl(_read_text(path), str(path))


def fence_wpl_path(mission_path: str | Path) -> Path:
    """Where the fence of WPL mission ``name.waypoints`` lives: ``name.fence.waypoints``."""
    p = Path(mission_path)
    return p.with_name(f"{p.stem}.fence{p.suffix or '.waypoints'}")


def _read_text(path: str | Path) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(str(path), "", "a readable text file",
                          getattr(exc, "strerror", None) or str(exc)) from None


# ----------------------------------------------------------------------------- .plan
def _json_num(v: float) -> float | None:
    return None if math.isnan(v) else float(v)


def _plan_item(it: MissionItem, jump_id: int) -> dict[str, Any]:
    if has_location(it.command):
        x, y = it.x * 1e-7, it.y * 1e-7
    else:
        x, y = it.x, it.y
    return {"autoContinue": bool(it.autocontinue), "command": it.command, "doJumpId": jump_id,
            "frame": _PLAN_FRAME_OUT.get(it.frame, it.frame),
            "params": [_json_num(v) for v in (it.param1, it.param2, it.param3, it.param4)]
            + [x, y, _json_num(it.z)],
            "type": "SimpleItem"}


def plan_json(mission_set: MissionSet) -> dict[str, Any]:
    """The QGroundControl plan (as a JSON-able dict) of ``mission_set``."""
    mission = sorted(mission_set.mission, key=lambda i: i.seq)
    home = [0.0, 0.0, 0.0]
    if mission and mission[0].seq == 0 and has_location(mission[0].command):
        home = [mission[0].lat_deg, mission[0].lon_deg, float(mission[0].z)]
        mission = mission[1:]
    speed = next((it.param2 for it in mission if it.command == MAV_CMD_DO_CHANGE_SPEED and it.param2 > 0), 200.0)
    circles, polygons, pending = [], [], []
    for it in sorted(mission_set.fence, key=lambda i: i.seq):
        if it.command in (CMD_FENCE_CIRCLE_EXCLUSION, CMD_FENCE_CIRCLE_INCLUSION):
            circles.append({"circle": {"center": [it.lat_deg, it.lon_deg], "radius": float(it.param1)},
                            "inclusion": it.command == CMD_FENCE_CIRCLE_INCLUSION, "version": 1,
                            "formation_sitl": {"group": float(it.param2),
                                               "safe_distance_m": float(it.param3),
                                               "top_alt_m": float(it.z)}})
        elif it.command in (CMD_FENCE_POLYGON_INCLUSION, CMD_FENCE_POLYGON_EXCLUSION):
            pending.append(it)
            if len(pending) >= max(int(pending[0].param1), 1):
                polygons.append({"inclusion": pending[0].command == CMD_FENCE_POLYGON_INCLUSION,
                                 "polygon": [[p.lat_deg, p.lon_deg] for p in pending], "version": 1})
                pending = []
    return {
        "fileType": "Plan", "groundStation": "formation-sitl", "version": 1,
        "mission": {"cruiseSpeed": float(speed), "firmwareType": mavlink2.MAV_AUTOPILOT_ARDUPILOTMEGA,
                    "vehicleType": mavlink2.MAV_TYPE_FIXED_WING, "hoverSpeed": 5,
                    "items": [_plan_item(it, i + 1) for i, it in enumerate(mission)],
                    "plannedHomePosition": home, "version": 2},
        "geoFence": {"circles": circles, "polygons": polygons, "version": 2},
        "rallyPoints": {"points": [], "version": 2},
    }


def write_plan(mission_set: MissionSet, path: str | Path) -> Path:
    """Write ``mission_set`` as a QGroundControl ``.plan`` file (atomically); returns the path."""
    return _atomic_write(path, json.dumps(plan_json(mission_set), indent=4, allow_nan=False) + "\n")


class _PlanReader:
    def __init__(self, source: str):
        self.source = source

    def get(self, obj: Any, key: str, path: str, kind: type | tuple, required: bool = True,
            default: Any = None) -> Any:
        if not isinstance(obj, dict):
            raise ConfigError(self.source, path, "an object", obj)
        sub = f"{path}.{key}" if path else key
        if key not in obj:
            if required:
                raise ConfigError(self.source, sub, f"a value ({_kind_name(kind)})", "missing key")
            return default
        v = obj[key]
        kinds = kind if isinstance(kind, tuple) else (kind,)
        if (isinstance(v, bool) and bool not in kinds) or not isinstance(v, kinds):
            raise ConfigError(self.source, sub, _kind_name(kind), v)
        return v

    def num(self, v: Any, path: str, allow_null: bool) -> float:
        if v is None and allow_null:
            return math.nan
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ConfigError(self.source, path, "a finite number" + (" or null" if allow_null else ""), v)
        return float(v)

    def latlon(self, v: Any, path: str) -> tuple[int, int]:
        if not isinstance(v, list) or len(v) < 2:
            raise ConfigError(self.source, path, "[latitude, longitude]", v)
        lat, lon = self.num(v[0], f"{path}[0]", False), self.num(v[1], f"{path}[1]", False)
        if not (-90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0):
            raise ConfigError(self.source, path, "latitude -90..90 and longitude -180..180", v)
        return int(round(lat * 1e7)), int(round(lon * 1e7))


def _kind_name(kind) -> str:
    names = {dict: "an object", list: "a list", str: "a string", int: "an integer",
             bool: "true or false", float: "a number"}
    kinds = kind if isinstance(kind, tuple) else (kind,)
    return " or ".join(names.get(k, k.__name__) for k in kinds)


def parse_plan(text: str, source: str = "<plan>") -> MissionSet:
    """Parse QGroundControl plan JSON into a :class:`MissionSet` (home becomes item 0)."""
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ConfigError(source, f"line {exc.lineno}", "valid JSON", exc.msg) from None
    r = _PlanReader(source)
    if r.get(doc, "fileType", "", str) != "Plan":
        raise ConfigError(source, "fileType", "'Plan'", doc.get("fileType"))
    mission_obj = r.get(doc, "mission", "", dict)
    home = r.get(mission_obj, "plannedHomePosition", "mission", list)
    hx, hy = r.latlon(home, "mission.plannedHomePosition")
    hz = r.num(home[2], "mission.plannedHomePosition[2]", False) if len(home) > 2 else 0.0
    items = [MissionItem(seq=0, frame=MAV_FRAME_GLOBAL_INT, command=MAV_CMD_NAV_WAYPOINT,
                         x=hx, y=hy, z=f32(hz))]
    for i, obj in enumerate(r.get(mission_obj, "items", "mission", list)):
        path = f"mission.items[{i}]"
        kind = r.get(obj, "type", path, str)
        if kind != "SimpleItem":
            raise ConfigError(source, f"{path}.type", "'SimpleItem' (complex items such as surveys "
                              "are not supported)", kind)
        command = r.get(obj, "command", path, int)
        frame = r.get(obj, "frame", path, int)
        params = r.get(obj, "params", path, list)
        if len(params) != 7:
            raise ConfigError(source, f"{path}.params", "7 numbers (p1..p4, x, y, z)", params)
        p = [r.num(v, f"{path}.params[{k}]", k not in (4, 5)) for k, v in enumerate(params)]
        if has_location(command):
            x, y = r.latlon(params[4:6], f"{path}.params")
            frame = _PLAN_FRAME_IN.get(frame, frame)
        else:
            x, y = int(p[4]), int(p[5])
        auto = r.get(obj, "autoContinue", path, bool, required=False, default=True)
        items.append(MissionItem(seq=len(items), frame=frame, command=command,
                                 autocontinue=int(auto), param1=f32(p[0]), param2=f32(p[1]),
                                 param3=f32(p[2]), param4=f32(p[3]), x=x, y=y, z=f32(p[6])))
    fence: list[MissionItem] = []
    geo = r.get(doc, "geoFence", "", dict, required=False, default={})
    for i, c in enumerate(r.get(geo, "circles", "geoFence", list, required=False, default=[])):
        path = f"geoFence.circles[{i}]"
        circle = r.get(c, "circle", path, dict)
        cx, cy = r.latlon(r.get(circle, "center", f"{path}.circle", list), f"{path}.circle.center")
        radius = r.num(r.get(circle, "radius", f"{path}.circle", (int, float)), f"{path}.circle.radius", False)
        if radius <= 0:
            raise ConfigError(source, f"{path}.circle.radius", "a radius > 0", radius)
        incl = r.get(c, "inclusion", path, bool, required=False, default=True)
        extra = r.get(c, "formation_sitl", path, dict, required=False, default={})
        ex = {k: r.num(r.get(extra, k, f"{path}.formation_sitl", (int, float), required=False,
                             default=d), f"{path}.formation_sitl.{k}", False)
              for k, d in (("group", 0.0), ("safe_distance_m", 0.0), ("top_alt_m", PLAN_DEFAULT_TOP_ALT_M))}
        fence.append(MissionItem(
            seq=len(fence), frame=MAV_FRAME_GLOBAL_INT,
            command=CMD_FENCE_CIRCLE_INCLUSION if incl else CMD_FENCE_CIRCLE_EXCLUSION,
            param1=f32(radius), param2=f32(ex["group"]), param3=f32(ex["safe_distance_m"]),
            x=cx, y=cy, z=f32(ex["top_alt_m"]), mission_type=MISSION_TYPE_FENCE))
    for i, poly in enumerate(r.get(geo, "polygons", "geoFence", list, required=False, default=[])):
        path = f"geoFence.polygons[{i}]"
        vertices = r.get(poly, "polygon", path, list)
        if len(vertices) < 3:
            raise ConfigError(source, f"{path}.polygon", "at least 3 vertices", len(vertices))
        incl = r.get(poly, "inclusion", path, bool, required=False, default=True)
        for k, v in enumerate(vertices):
            vx, vy = r.latlon(v, f"{path}.polygon[{k}]")
            fence.append(MissionItem(
                seq=len(fence), frame=MAV_FRAME_GLOBAL_INT,
                command=CMD_FENCE_POLYGON_INCLUSION if incl else CMD_FENCE_POLYGON_EXCLUSION,
                param1=float(len(vertices)), x=vx, y=vy, mission_type=MISSION_TYPE_FENCE))
    return MissionSet(tuple(items), tuple(fence))


def read_plan(path: str | Path) -> MissionSet:
    """Read a QGroundControl ``.plan`` file (see :func:`parse_plan`)."""
    return parse_plan(_read_text(path), str(path))


# ----------------------------------------------------------------------------- any file
def read_mission_file(path: str | Path, fence_path: str | Path | None = None) -> MissionSet:
    """A :class:`MissionSet` from a scenario ``.yaml``, a QGC WPL file or a ``.plan``.

    WPL: a fence-only file is returned as the fence; a mission file's fence is read from
    ``fence_path`` or, when that is None, from :func:`fence_wpl_path` if that file exists.
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix in (".yaml", ".yml"):
        return encode_scenario(load_scenario(p))
    if suffix == ".plan":
        return read_plan(p)
    items = read_wpl(p)
    if items and items[0].mission_type == MISSION_TYPE_FENCE:
        return MissionSet((), items)
    fp = Path(fence_path) if fence_path is not None else fence_wpl_path(p)
    fence: tuple[MissionItem, ...] = ()
    if fence_path is not None or fp.exists():
        fence = read_wpl(fp)
        if any(it.mission_type != MISSION_TYPE_FENCE for it in fence):
            raise ConfigError(str(fp), "", "fence commands only (5000-5004)")
    return MissionSet(items, fence)


def write_mission_file(mission_set: MissionSet, fmt: Literal["wpl", "plan"],
                       out_path: str | Path) -> tuple[Path, ...]:
    """Write ``mission_set`` as WPL (mission + sibling fence file if any) or ``.plan``."""
    if fmt == "plan":
        return (write_plan(mission_set, out_path),)
    if fmt == "wpl":
        written = [write_wpl(mission_set.mission, out_path)]
        if mission_set.fence:
            written.append(write_wpl(mission_set.fence, fence_wpl_path(out_path)))
        return tuple(written)
    raise ValueError(f"unknown mission file format {fmt!r} (expected 'wpl' or 'plan')")


def export_scenario(scenario_path: str | Path, fmt: Literal["wpl", "plan"],
                    out_path: str | Path) -> tuple[Path, ...]:
    """Encode a scenario and write it as WPL or ``.plan``; returns the files written."""
    return write_mission_file(encode_scenario(load_scenario(scenario_path)), fmt, out_path)
