"""`formation gcs`: the formation ground station over real MAVLink links."""

from __future__ import annotations

import argparse
import logging
import sys
import time
from pathlib import Path

import numpy as np

from mission.configio import ConfigError, positive_seconds
from mission.endpoints import BASE_PORT, EndpointError, UdpEndpoint, vehicle_target
from mission.framing import Framing
from mission.protocol import MissionProtocolError
from mission.scenario import load_scenario
from mission.signing import SigningKeyError, add_signing_args, key_from_args
from mission.stopsignal import StopSignal

from .config import load_gcs_config
from .link import Link, UdpSocket
from .recorder import Recorder
from .runfolder import TLOG, ExitStatus, metrics_record, save_run
from .runner import (GcsError, SimClock, download_mission, fly_realtime,
                     upload_scenario, wait_for_heartbeats)
from .tlog import TlogWriter

log = logging.getLogger("gcs")
# the line the GCS prints once it has the mission and is about to guide: `formation run` starts
# the vehicles' held clocks on it, so the flight starts where `formation sim`'s does
# (docs/architecture.md, "Time")
READY_PREFIX = "gcs: flying "


def parse_vehicle_args(items: list[str]) -> dict[int, str]:
    out = {}
    for item in items or []:
        sysid, sep, conn = item.partition("=")
        if not sep or not sysid.isdigit() or not conn:
            raise ConfigError("--vehicle", item, "SYSID=CONNECTION, e.g. 2=udpout:127.0.0.1:14562")
        out[int(sysid)] = conn
    return out


def add_parser(sub) -> argparse.ArgumentParser:
    from mission.cliargs import add_flight_args  # here: this hunk stays inside add_parser

    p = sub.add_parser(
        "gcs", help="run the formation ground station (leader-follower guidance + APF)",
        description="Connect to every aircraft of the scenario, download the formation mission and "
                    "fence from the leader, and fly the formation by SET_ATTITUDE_TARGET at 50 Hz "
                    "of simulation time, until the leader reaches the target or the time limit. "
                    "Writes gcs.tlog, series.npz and metrics.json to --log.")
    p.add_argument("--scenario", required=True, help="scenario YAML (roles, origin, obstacles)")
    p.add_argument("--vehicle", action="append", metavar="SYSID=CONN",
                   help=f"link of one vehicle (default udpout:127.0.0.1:{BASE_PORT}+SYSID); repeatable")
    add_flight_args(p, "controller", "apf", "forward", "speedup", "seed", "duration")
    p.add_argument("--log", metavar="DIR", help="run folder (default runs/<scenario>-gcs-<time>)")
    p.add_argument("--upload", action="store_true",
                   help="upload the scenario's mission and fence to the leader first")
    p.add_argument("--timeout", type=float, default=20.0,
                   help="seconds to wait for every vehicle's heartbeat (default 20)")
    add_signing_args(p, "the GCS")
    p.set_defaults(func=run)
    return p


class Forwarder:
    """Mirror vehicle traffic to an external GCS (QGroundControl, MAVProxy) and route its
    messages to the vehicles they are addressed to, frames unchanged."""

    def __init__(self, conn: str, links: dict[int, Link]):
        self.links = links
        self.socket = UdpSocket(conn)
        self.framing = Framing(255, 191, self.socket.write)  # parses only: nothing of ours
        self.socket.start()

    def outgoing(self, msg) -> None:
        self.socket.write(bytes(msg.get_msgbuf()))

    def pump(self) -> None:
        for data in self.socket.receive(200):
            for m in self.framing.parse(data, "forward"):
                target = getattr(m, "target_system", 0)
                for sysid, link in self.links.items():
                    if target in (0, sysid):
                        link.send_frame(bytes(m.get_msgbuf()))

    def close(self) -> None:
        self.socket.close()


def run(args) -> int:
    from .build import build_station
    from .controllers import make_controller

    try:
        key = key_from_args(args.signing_key, args.signing_passphrase)
    except SigningKeyError as exc:
        print(f"formation gcs: {exc}", file=sys.stderr)
        return 2
    scenario = load_scenario(args.scenario)
    cfg = load_gcs_config()
    controller_kind = args.controller or scenario.guidance.controller
    apf_mode = args.apf or scenario.guidance.apf_mode
    conns = {ac.sysid: vehicle_target(ac.sysid) for ac in scenario.aircraft}
    conns.update(parse_vehicle_args(args.vehicle))
    try:
        links = {sysid: Link.udp(sysid, conn, signing_key=key) for sysid, conn in conns.items()}
        if args.forward:
            UdpEndpoint.parse(args.forward)
    except EndpointError as exc:
        print(f"formation gcs: --vehicle/--forward: {exc}", file=sys.stderr)
        return 2
    out_dir = Path(args.log or f"runs/{scenario.name}-gcs-{time.strftime('%Y%m%d-%H%M%S')}")
    out_dir.mkdir(parents=True, exist_ok=True)
    stop = StopSignal.install()
    tlog = TlogWriter(out_dir / TLOG)
    forwarder = None
    # built before the vehicles are waited for: it compiles the fuzzy tables
    controller = make_controller(controller_kind, len(scenario.followers()))
    try:
        for link in links.values():
            link.start()
        wait_for_heartbeats(links, args.timeout)
        leader = scenario.leader().sysid
        if args.upload:
            upload_scenario(links[leader], scenario)
            print(f"gcs: uploaded {scenario.name} to sysid {leader}", flush=True)
        mission, fence = download_mission(links[leader])
        if args.forward:
            forwarder = Forwarder(args.forward, links)

        def tap(msg, sysid, incoming, t_s):
            tlog.write(msg, time.time())
            if forwarder is not None and incoming:
                forwarder.outgoing(msg)

        recorder = Recorder(tuple(sorted(links)), leader)
        station = build_station(scenario, controller, apf_mode, cfg, links=links,
                                mission=mission, fence=fence, recorder=recorder, tap=tap)
        tlog.start()
        station.request_streams(0.0)
        print(f"{READY_PREFIX}{scenario.name} with {controller_kind}, apf {apf_mode}, "
              f"{len(station.follower_ids)} followers, signing {'on' if key else 'off'}",
              flush=True)
        clock = SimClock(args.speedup)

        def end_condition():
            st = station.trackers[leader].state
            if st is not None and scenario.route.reached(st.x_m, st.y_m):
                return ExitStatus.TARGET_REACHED
            return None

        shown = {"wall": 0.0}

        def progress(now_s):
            if forwarder is not None:
                forwarder.pump()
            if time.monotonic() - shown["wall"] < 5.0:
                return
            shown["wall"] = time.monotonic()
            err = station.last_errors[:, :3]
            worst = float(np.nanmax(np.abs(err))) if np.isfinite(err).any() else 0.0
            health = " ".join(
                f"{s}:{'LOST' if station.status[s].lost else f'{link.health.loss_pct:.0f}%'}"
                for s, link in sorted(links.items()))
            print(f"gcs: t={now_s:7.1f} s  max offset error {worst:7.1f} m  links {health}",
                  flush=True)

        limit_s = scenario.route.time_limit_s
        if args.duration is not None:
            limit_s = min(limit_s, args.duration)
        result = fly_realtime(station, links, clock, leader, end_condition, limit_s,
                              stop, progress)
        record = metrics_record(scenario, controller_kind, "run", args.seed, result,
                                recorder.arrays(), station)
        save_run(out_dir, record, recorder)
        stalls = result.extra["host_stalls"]
        print(f"gcs: {result.end_reason} at t={result.sim_time_s:.1f} s; "
              f"{len(station.failsafes)} vehicle failsafes seen; {stalls['count']} host stalls "
              f"slipped over ({stalls['wall_s']:.1f} s); run folder {out_dir}", flush=True)
        return 0
    except (GcsError, MissionProtocolError) as exc:
        print(f"formation gcs: {exc}", file=sys.stderr)
        return 1
    finally:
        tlog.close()
        if forwarder is not None:
            forwarder.close()
        for link in links.values():
            link.close()
