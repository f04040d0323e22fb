"""`formation vehicle`: one JSBSim F-15 with onboard NDI as a MAVLink system over UDP."""

from __future__ import annotations

import argparse
import dataclasses
import logging
import math
import sys
import time

from mission.adsb_emitter import emitter_type
from mission.cliargs import add_flight_args
from mission.configio import ConfigError
from mission.atomicio import write_json_atomic
from mission.endpoints import BASE_PORT, EndpointError, UdpEndpoint, vehicle_listen
from mission.modes import Mode
from mission.sensorsel import DEFAULT_SENSORS
from mission.signing import SigningKeyError, add_signing_args, key_from_args
from mission.stopsignal import StopSignal

from .config import load_settings
from .plant import Atmosphere
from .faults import fault_window
from .sensors import load_sensors
from .udp import StartLine, UdpTransport, hold_clock, run_realtime
from .adsb import Traffic
from .aircraft_types import aircraft_type
from .vehicle import Vehicle, VehicleSpec

log = logging.getLogger("vehicle")
def spec_from_scenario(scenario, sysid: int, seed: int, sensors: str | None = None
                       ) -> VehicleSpec:
    """The VehicleSpec of aircraft ``sysid`` in ``scenario`` (a
    :class:`~mission.scenario.Scenario`, or a scenario file)."""
    from mission.scenario import Scenario, as_scenario, sensors_of

    sc = as_scenario(scenario)
    try:
        ac = sc.aircraft_by_sysid(sysid)
    except KeyError:
        ids = ", ".join(str(a.sysid) for a in sc.aircraft)
        raise ConfigError(str(scenario) if not isinstance(scenario, Scenario) else sc.name,
                          "aircraft", f"an aircraft with sysid {sysid} (have {ids})") from None
    i = ac.initial
    w = sc.world
    traffic = tuple(
        Traffic(icao=0xF00000 + k, callsign=f"OBST{k + 1 + len(sc.static_obstacles)}",
                x_m=o.x_m, y_m=o.y_m, h_m=o.report_h_m, vx_m_s=o.vx_m_s, vy_m_s=o.vy_m_s,
                appears_at_s=o.appears_at_s, range_m=o.detect_range_m,
                emitter_type=emitter_type(o.adsb_emitter))
        for k, o in enumerate(sc.moving_obstacles))
    origin = sc.origin.geo() if hasattr(sc.origin, "geo") else sc.origin
    lat0, _, alt0 = origin.to_geodetic(i.x_m, i.y_m, i.h_m)
    faults = tuple(fault_window(f, lat0, alt0) for f in sc.faults if f.sysid == sysid)
    try:
        aircraft_type(ac.model)
    except ConfigError as exc:
        where = str(scenario) if not isinstance(scenario, Scenario) else sc.name
        k = next(n for n, a in enumerate(sc.aircraft) if a.sysid == sysid)
        raise ConfigError(where, f"aircraft[{k}].model", exc.expected) from None
    return VehicleSpec(
        sysid=sysid, x_m=i.x_m, y_m=i.y_m, h_m=i.h_m, speed_m_s=i.speed_m_s,
        heading_rad=math.radians(i.heading_deg), mode=Mode[i.mode], origin=origin,
        atmosphere=Atmosphere(w.wind_north_m_s, w.wind_east_m_s, w.wind_down_m_s, w.turbulence),
        traffic=traffic, seed=seed + sysid, flight_seed=seed, faults=faults,
        sensors=load_sensors(sensors or sensors_of(sc, sysid)), model=ac.model)


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "vehicle", help="run one simulated jet (JSBSim + onboard NDI; the F-15 by default) as a "
                        "MAVLink vehicle",
        description="Start one JSBSim aircraft (the F-15, or --model) flown by the onboard NDI "
                    "autopilot, speaking MAVLink 2 "
                    "over UDP like an ArduPlane SITL instance (ArduPlane mode numbers, parameters, "
                    "missions, GUIDED attitude setpoints, GCS failsafe). It starts airborne, trimmed "
                    "and armed, in GUIDED holding course unless the scenario says otherwise.",
        epilog="Example: formation vehicle --sysid 1 &  mavproxy.py --master udpout:127.0.0.1:14561")
    p.add_argument("--sysid", type=int, required=True, help="MAVLink system id (1..250)")
    p.add_argument("--link", help=f"connection string (default udpin:127.0.0.1:{BASE_PORT}+SYSID)")
    p.add_argument("--scenario", help="scenario YAML: initial state, origin, wind, traffic")
    p.add_argument("--model", help="the JSBSim aircraft, a key of config/aircraft/types.yaml "
                                   "(f15, A4, F4N; default the scenario's, else f15)")
    add_flight_args(p, "speedup", "seed", "duration", "sensors")
    p.add_argument("--config-dir", help="directory with vehicle.yaml, ndi.yaml, failsafe.yaml "
                                        "(default: the project's config/)")
    p.add_argument("--stats-file", metavar="FILE",
                   help="write the receive counters (dropped / rejected input by reason) and "
                        "the host stalls the clock slipped over to FILE as JSON every second and "
                        "at exit (used by tools/dev/fuzz.py and `formation run`)")
    p.add_argument("--hold-clock", action="store_true",
                   help="hold the simulation clock at 0 (the aircraft frozen at its initial state) "
                        "until a line 'start [MONOTONIC_S]' on standard input: the clock starts at "
                        "that time.monotonic() instant (default: on reading it; end of input: at "
                        "once). Meanwhile MAVLink is answered (missions, parameters, commands, "
                        "TIMESYNC at t=0) and a HEARTBEAT is sent every second, no other "
                        "telemetry. For launchers that start several vehicles' clocks together "
                        "once their GCS is ready (`formation run`); without it the clock runs from "
                        "the start")
    add_signing_args(p, "the vehicle")
    p.add_argument("--allow-setup-signing", action="store_true",
                   help="with signing off, accept an unsigned SETUP_SIGNING (e.g. MAVProxy's "
                        "`signing setup`) to install a key; with a key, SETUP_SIGNING is accepted "
                        "only when signed with that key")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    if not 1 <= args.sysid <= 250:
        print(f"formation vehicle: --sysid {args.sysid}: expected 1..250", file=sys.stderr)
        return 2
    if not (math.isfinite(args.speedup) and 0.01 <= args.speedup <= 1000):
        print(f"formation vehicle: --speedup {args.speedup}: expected 0.01..1000", file=sys.stderr)
        return 2
    try:
        key = key_from_args(args.signing_key, args.signing_passphrase)
    except SigningKeyError as exc:
        print(f"formation vehicle: {exc}", file=sys.stderr)
        return 2
    settings = load_settings(args.config_dir)
    try:
        if args.scenario:
            spec = spec_from_scenario(args.scenario, args.sysid, args.seed, args.sensors)
        else:
            v = settings.vehicle
            spec = VehicleSpec(sysid=args.sysid, h_m=v.initial_alt_m,
                               speed_m_s=v.initial_speed_m_s,
                               heading_rad=math.radians(v.initial_heading_deg), seed=args.seed,
                               sensors=load_sensors(args.sensors or DEFAULT_SENSORS))
        if args.model:
            aircraft_type(args.model)
            spec = dataclasses.replace(spec, model=args.model)
    except ConfigError as exc:  # an aircraft type it cannot fly
        print(f"formation vehicle: {'--model: ' if args.model else ''}{exc}", file=sys.stderr)
        return 2
    except ValueError as exc:  # a --sensors that names no preset and no file
        print(f"formation vehicle: --sensors: {exc}", file=sys.stderr)
        return 2
    conn = args.link or vehicle_listen(args.sysid)
    try:
        link = UdpEndpoint.parse(conn)
    except EndpointError as exc:
        print(f"formation vehicle: --link: {exc}", file=sys.stderr)
        return 2
    transport = UdpTransport(link, settings.vehicle.max_peers, settings.vehicle.peer_timeout_s)
    vehicle = Vehicle(spec, settings, lambda frame: transport.send(frame), signing_key=key,
                      allow_setup_signing=args.allow_setup_signing)
    try:
        transport.start()
    except OSError as exc:
        print(f"formation vehicle: cannot open {conn}: {exc.strerror}", file=sys.stderr)
        return 1
    stop = StopSignal.install()
    try:
        vehicle.start()
        log.info("sysid %d on %s, speedup %g, trim thrust %.3f, signing %s", spec.sysid, conn,
                 args.speedup, vehicle.trim.thrust, "required" if key else "off")
        print(f"vehicle sysid={spec.sysid} link={conn}", flush=True)
        on_tick = None
        if args.stats_file:
            def on_tick(stats):
                write_stats(args.stats_file, vehicle, stats)
        start_s = None
        if args.hold_clock:
            log.info("simulation clock held at t=%.1f s until a start line on stdin", vehicle.t_s)
            start_s = hold_clock(vehicle, transport, StartLine(sys.stdin.fileno()),
                                 stop)
            if start_s is None:
                return 0
            log.info("simulation clock starts %.3f s from now", start_s - time.monotonic())
        stats = run_realtime(vehicle, transport, args.speedup, stop,
                             args.duration, on_tick, start_wall_s=start_s)
        if args.stats_file:
            write_stats(args.stats_file, vehicle, stats)
    finally:
        transport.close()
    log.info("stopped at t=%.1f s sim (%.1f s wall, max lag %.3f s, %d host stalls slipped over: "
             "%.2f s wall; %d stalls of this process alone caught up: %.2f s wall)", stats.sim_s,
             stats.wall_s, stats.max_lag_s, stats.slips, stats.slipped_wall_s, stats.lone_stalls,
             stats.lone_stalled_wall_s)
    return 0


def write_stats(path: str, vehicle: Vehicle, stats) -> None:
    """Receive counters as JSON, replaced atomically (readers never see half a file)."""
    data = {"t_s": vehicle.t_s, "mode": vehicle.mode.name, "datagrams_in": stats.datagrams_in,
            "wall_s": stats.wall_s, "sim_s": stats.sim_s, "max_lag_s": stats.max_lag_s,
            "slips": stats.slips, "slipped_wall_s": stats.slipped_wall_s,
            "slipped_sim_s": stats.slipped_sim_s, "lone_stalls": stats.lone_stalls,
            "lone_stalled_wall_s": stats.lone_stalled_wall_s,
            "failsafe_events": [{"t_s": e.t_s, "state": e.state.value, "action": e.action,
                                 "silent_s": e.silent_s} for e in vehicle.failsafe.history],
            "signing": vehicle.framing.signing_required, **vehicle.rx_counters()}
    write_json_atomic(path, data, indent=None)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m vehicle_sim")
    add_parser(parser.add_subparsers(dest="command"))
    logging.basicConfig(level=logging.INFO,
                        format="%(asctime)s %(name)s %(levelname)s: %(message)s")
    args = parser.parse_args(["vehicle", *(argv if argv is not None else sys.argv[1:])])
    from mission.jit import warm_up

    warm_up()  # the kernels compiled or loaded before the plant starts
    try:
        return args.func(args)
    except ConfigError as exc:
        print(f"formation vehicle: config error: {exc}", file=sys.stderr)
        return 2
