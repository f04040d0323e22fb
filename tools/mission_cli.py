"""`formation mission`: upload, download, clear, show and export missions.

Files: scenario ``.yaml`` (encoded as docs/missions.md says), QGC WPL 110 ``.waypoints``/``.txt``
(what MAVProxy's ``wp save``/``wp load`` use; a fence rides in ``NAME.fence.waypoints``) and
QGroundControl ``.plan``. Vehicles: any pymavlink connection string (``udpout:``, ``udpin:``,
``tcp:``, serial...), MAVLink 2, as system 255 / component 190 (a GCS, like MAVProxy).

Exit codes: 0 done, 1 the vehicle did not answer or refused (message on stderr), 2 bad usage
or a bad file.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from mission.endpoints import vehicle_target
from mission.items import MISSION_TYPE_FENCE, MISSION_TYPE_MISSION, MissionItem

DEFAULT_CONN = vehicle_target(1)
GCS_SYSID = 255
GCS_COMPID = 190  # MAV_COMP_ID_MISSIONPLANNER
HEARTBEAT_PERIOD_S = 1.0
LONG_TRANSFER_ITEMS = 20  # show a progress bar from this many items up


class VehicleNotFound(RuntimeError):
    """No heartbeat from the vehicle within the wait."""


# --- parser -------------------------------------------------------------------------------------

def add_parser(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "mission", help="upload, download, clear, show or export missions",
        description="Missions over MAVLink (the mission protocol, MISSION and FENCE lists) and "
                    "mission files: scenario .yaml, QGC WPL 110 .waypoints (MAVProxy wp "
                    "save/load) and QGroundControl .plan.",
        epilog="examples:\n"
               "  formation mission upload config/missions/quick_trio.yaml\n"
               "  formation mission download --to udpout:127.0.0.1:14562 -o f1.waypoints\n"
               "  formation mission export config/missions/paper_wedge.yaml --format plan "
               "-o wedge.plan",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.set_defaults(func=lambda args: _usage(parser))
    sub = parser.add_subparsers(dest="mission_command", metavar="ACTION")

    p = sub.add_parser(
        "upload", help="send a mission file to a vehicle",
        description="Upload FILE's mission list to the vehicle and, if the file has one, its "
                    "fence list. The vehicle keeps its old list unless the whole new one is "
                    "accepted.")
    p.add_argument("file", metavar="FILE", type=Path,
                   help="scenario .yaml, .waypoints/.txt (QGC WPL 110) or .plan")
    _add_link_args(p)
    p.add_argument("--force", action="store_true",
                   help="upload a route this formation cannot fly as written (the turns of two "
                        "corners overlap; docs/turns.md, \"Routes\") instead of refusing it")
    p.set_defaults(func=cmd_upload)

    p = sub.add_parser(
        "download", help="read the mission (and fence) from a vehicle",
        description="Download the vehicle's mission and fence lists; print them as a table, "
                    "or save them with -o.")
    _add_link_args(p)
    p.add_argument("-o", "--output", metavar="FILE", type=Path,
                   help="save to FILE: .waypoints/.txt (QGC WPL 110; a fence goes to "
                        "NAME.fence.waypoints) or .plan")
    p.set_defaults(func=cmd_download)

    p = sub.add_parser("clear", help="clear a vehicle's mission (or fence)",
                       description="Clear the vehicle's mission list (MISSION_CLEAR_ALL).")
    _add_link_args(p)
    which = p.add_mutually_exclusive_group()
    which.add_argument("--fence", action="store_true", help="clear the fence list instead")
    which.add_argument("--all", action="store_true", help="clear the mission and the fence")
    p.set_defaults(func=cmd_clear)

    p = sub.add_parser("show", help="print a mission file as a table",
                       description="Print the mission and fence lists FILE encodes.")
    p.add_argument("file", metavar="FILE", type=Path,
                   help="scenario .yaml, .waypoints/.txt or .plan")
    p.set_defaults(func=cmd_show)

    p = sub.add_parser(
        "export", help="write a scenario's mission as WPL or .plan",
        description="Encode SCENARIO's route, formation commands and obstacles as mission "
                    "items and write them as QGC WPL 110 (for MAVProxy 'wp load'; the fence "
                    "goes to NAME.fence.waypoints, for 'fence load') or QGroundControl .plan.")
    p.add_argument("scenario", metavar="SCENARIO", type=Path, help="scenario .yaml")
    p.add_argument("--format", required=True, choices=("wpl", "plan"), help="output format")
    p.add_argument("-o", "--output", metavar="FILE", type=Path,
                   help="output file (default: print the mission to stdout)")
    p.set_defaults(func=cmd_export)
    return parser


def _add_link_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--to", metavar="CONN", default=DEFAULT_CONN,
                   help=f"vehicle connection, pymavlink syntax (default {DEFAULT_CONN}, "
                        "vehicle sysid 1)")
    p.add_argument("--target-system", type=int, metavar="SYSID",
                   help="vehicle system id (default: the first vehicle heartbeat's)")
    p.add_argument("--target-component", type=int, default=1, metavar="COMPID",
                   help="vehicle component id (default 1, the autopilot)")
    p.add_argument("--timeout", type=float, default=10.0, metavar="S",
                   help="how long to wait for the vehicle's heartbeat, seconds (default 10)")
    from mission.signing import add_signing_args

    add_signing_args(p, "this tool")


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help(sys.stderr)
    return 2


# --- commands -----------------------------------------------------------------------------------

def cmd_upload(args) -> int:
    mission_set = _read(args.file)
    if mission_set is None:
        return 2
    from tools.route_gate import refuse_mission

    if refuse_mission(mission_set, args.file, args.force, "formation mission upload"):
        return 2

    def work(client) -> str:
        _transfer(client.upload, mission_set.mission, MISSION_TYPE_MISSION, "mission")
        text = f"{len(mission_set.mission)} mission items"
        if mission_set.fence:
            _transfer(client.upload, mission_set.fence, MISSION_TYPE_FENCE, "fence")
            text += f" and {len(mission_set.fence)} fence items"
        return f"uploaded {text} to system {client.target_system}"

    return _with_vehicle(args, work)


def cmd_download(args) -> int:
    from mission.encoding import MissionSet
    from mission.protocol import MissionProtocolError
    from pymavlink.dialects.v20 import ardupilotmega as mavlink2

    suffix = args.output.suffix.lower() if args.output else None
    if suffix not in (None, ".waypoints", ".txt", ".plan"):
        print(f"formation mission download: cannot write {args.output}: use .waypoints, .txt "
              "or .plan", file=sys.stderr)
        return 2
    result: dict = {}

    def work(client) -> str:
        result["mission"] = _transfer(client.download, None, MISSION_TYPE_MISSION, "mission")
        try:
            result["fence"] = _transfer(client.download, None, MISSION_TYPE_FENCE, "fence")
        except MissionProtocolError as exc:
            if exc.result != mavlink2.MAV_MISSION_UNSUPPORTED:
                raise
            result["fence"] = ()  # a vehicle without fence support
        return (f"downloaded {len(result['mission'])} mission items and "
                f"{len(result['fence'])} fence items from system {client.target_system}")

    code = _with_vehicle(args, work, quiet=args.output is None)
    if code != 0:
        return code
    mission_set = MissionSet(result["mission"], result["fence"])
    if args.output is None:
        _print_tables(mission_set, "vehicle")
        return 0
    from mission.formats import write_mission_file
    try:
        written = write_mission_file(mission_set, "plan" if suffix == ".plan" else "wpl",
                                     args.output)
    except OSError as exc:
        print(f"formation mission download: cannot write {args.output}: {exc}", file=sys.stderr)
        return 1
    print("wrote " + ", ".join(str(p) for p in written))
    return 0


def cmd_clear(args) -> int:
    if args.all:
        types = (MISSION_TYPE_MISSION, MISSION_TYPE_FENCE)
    else:
        types = (MISSION_TYPE_FENCE,) if args.fence else (MISSION_TYPE_MISSION,)

    def work(client) -> str:
        for mission_type in types:
            client.clear(mission_type)
        names = " and ".join("fence" if t == MISSION_TYPE_FENCE else "mission" for t in types)
        return f"cleared the {names} on system {client.target_system}"

    return _with_vehicle(args, work)


def cmd_show(args) -> int:
    mission_set = _read(args.file)
    if mission_set is None:
        return 2
    _print_tables(mission_set, str(args.file))
    return 0


def cmd_export(args) -> int:
    from mission.formats import export_scenario, plan_json, wpl_text

    if args.output is not None:
        try:
            written = export_scenario(args.scenario, args.format, args.output)
        except OSError as exc:
            print(f"formation mission export: {exc}", file=sys.stderr)
            return 1
        print("wrote " + ", ".join(str(p) for p in written))
        return 0
    mission_set = _read(args.scenario)
    if mission_set is None:
        return 2
    if args.format == "plan":
        import json
        sys.stdout.write(json.dumps(plan_json(mission_set), indent=2) + "\n")
    else:
        sys.stdout.write(wpl_text(mission_set.mission))
        if mission_set.fence:
            print(f"formation mission export: the fence ({len(mission_set.fence)} items) is a "
                  "separate WPL file: use -o to write it too", file=sys.stderr)
    return 0


# --- helpers ------------------------------------------------------------------------------------

def _read(path: Path):
    """read_mission_file, or None after printing why (missing file)."""
    from mission.formats import read_mission_file

    try:
        return read_mission_file(path)
    except FileNotFoundError as exc:
        print(f"formation mission: no such file: {exc.filename or path}", file=sys.stderr)
        return None


def _transfer(fn, items, mission_type: int, label: str):
    """Run client.upload/download with a progress bar on stderr for long transfers."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    console = Console(stderr=True)
    total = len(items) if items is not None else None
    if not console.is_terminal or (total is not None and total < LONG_TRANSFER_ITEMS):
        return fn(items, mission_type) if items is not None else fn(mission_type)
    verb = "upload" if items is not None else "download"
    with Progress(TextColumn(f"{verb} {label}"), BarColumn(), MofNCompleteColumn(),
                  console=console, transient=True) as bar:
        task = bar.add_task(label, total=total)

        def progress(done: int, n: int) -> None:
            bar.update(task, completed=done, total=n)

        if items is not None:
            return fn(items, mission_type, progress)
        return fn(mission_type, progress)


def _with_vehicle(args, work, quiet: bool = False) -> int:
    """Connect, find the vehicle, run ``work(client) -> summary``; map failures to exit 1."""
    from mission.protocol import MissionProtocolError

    os.environ["MAVLINK20"] = "1"  # before mavutil picks its dialect module
    from pymavlink import mavutil

    from gcs.link import LINK_ID_MISSION_CLI
    from mission.signing import (GCS_UNSIGNED_OK, SigningKeyError, SigningPolicy, attach_signing,
                                 key_from_args)

    try:
        key = key_from_args(getattr(args, "signing_key", None),
                            getattr(args, "signing_passphrase", None))
    except SigningKeyError as exc:
        print(f"formation mission: {exc}", file=sys.stderr)
        return 2
    try:
        conn = mavutil.mavlink_connection(args.to, source_system=GCS_SYSID,
                                          source_component=GCS_COMPID, dialect="ardupilotmega")
    except (OSError, ValueError) as exc:
        print(f"formation mission: cannot open {args.to}: {exc}", file=sys.stderr)
        return 1
    if key is not None:
        attach_signing(conn, SigningPolicy(key, GCS_UNSIGNED_OK, LINK_ID_MISSION_CLI))
    try:
        sysid, compid = wait_vehicle(conn, args.target_system, args.timeout)
        client = _client(conn, args.target_system or sysid, args.target_component)
        summary = work(client)
    except VehicleNotFound as exc:
        print(f"formation mission: {exc}", file=sys.stderr)
        return 1
    except MissionProtocolError as exc:
        print(f"formation mission: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:
        print(f"formation mission: link {args.to}: {exc}", file=sys.stderr)
        return 1
    finally:
        conn.close()
    print(summary, file=sys.stderr if quiet else sys.stdout)
    return 0


def wait_vehicle(conn, target_system: int | None, timeout_s: float) -> tuple[int, int]:
    """Heartbeat the vehicle until it heartbeats back; its (sysid, compid).

    Raises :class:`VehicleNotFound` after ``timeout_s`` seconds (wall clock: this is the CLI).
    """
    from pymavlink.dialects.v20 import ardupilotmega as mavlink2

    deadline = time.monotonic() + timeout_s
    next_beat = 0.0
    while True:
        now = time.monotonic()
        if now >= deadline:
            who = f"system {target_system}" if target_system else "a vehicle"
            raise VehicleNotFound(f"no heartbeat from {who} on {conn.address} within "
                                  f"{timeout_s:g} s (is it running? is --to right?)")
        if now >= next_beat:
            conn.mav.heartbeat_send(mavlink2.MAV_TYPE_GCS, mavlink2.MAV_AUTOPILOT_INVALID, 0, 0,
                                    mavlink2.MAV_STATE_ACTIVE)
            next_beat = now + HEARTBEAT_PERIOD_S
        msg = conn.recv_match(type="HEARTBEAT", blocking=True,
                              timeout=max(0.01, min(next_beat, deadline) - now))
        if msg is None or msg.type == mavlink2.MAV_TYPE_GCS:
            continue
        sysid = msg.get_srcSystem()
        if sysid == GCS_SYSID or (target_system and sysid != target_system):
            continue
        return sysid, msg.get_srcComponent()


def _client(conn, target_system: int, target_component: int):
    from mission.protocol import MissionClient

    def recv(timeout_s: float):
        return conn.recv_match(blocking=True, timeout=max(timeout_s, 0.001))

    return MissionClient(conn.mav.send, recv, time.monotonic, target_system=target_system,
                         target_component=target_component, own_sysid=GCS_SYSID)


def _print_tables(mission_set, source: str) -> None:
    from rich.console import Console

    console = Console(width=None if sys.stdout.isatty() else 200)
    for label, items in (("mission", mission_set.mission), ("fence", mission_set.fence)):
        if label == "fence" and not items:
            continue
        console.print(_table(f"{source}: {label} ({len(items)} items)", items))


def _table(title: str, items: tuple[MissionItem, ...]):
    from pymavlink.dialects.v20 import ardupilotmega as mavlink2
    from rich.table import Table

    from mission.protocol import GLOBAL_FRAMES

    cmd_names = mavlink2.enums["MAV_CMD"]
    frame_names = mavlink2.enums["MAV_FRAME"]
    names = {31010: "FORMATION_SLOT (USER_1)", 31011: "FORMATION_CHANGE (USER_2)"}
    table = Table(title=title, title_justify="left")
    for col in ("seq", "command", "frame", "p1", "p2", "p3", "p4", "x / lat", "y / lon",
                "z", "auto"):
        table.add_column(col, justify="left" if col in ("command", "frame") else "right")
    for it in items:
        cmd = names.get(it.command) or (cmd_names[it.command].name.removeprefix("MAV_CMD_")
                                        if it.command in cmd_names else str(it.command))
        frame = (frame_names[it.frame].name.removeprefix("MAV_FRAME_")
                 if it.frame in frame_names else str(it.frame))
        if it.frame in GLOBAL_FRAMES:
            x, y = f"{it.lat_deg:.7f}", f"{it.lon_deg:.7f}"
        else:
            x, y = str(it.x), str(it.y)
        table.add_row(str(it.seq), cmd, frame, *(f"{v:g}" for v in (it.param1, it.param2,
                                                                     it.param3, it.param4)),
                      x, y, f"{it.z:g}", str(it.autocontinue))
    return table
