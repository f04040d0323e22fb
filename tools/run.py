"""`formation run SCENARIO`: the paper's experiment flown by real processes over real UDP
(:mod:`tools.runtime.launcher`), then its report.

1. `formation fleet`-style: one `formation vehicle` process per aircraft (logs in the run
   folder), each with its simulation clock held at 0 (``--hold-clock``: the aircraft frozen at
   its initial state); the vehicles also broadcast the scenario's moving obstacles as ADS-B
   traffic;
2. the scenario's mission and fence are uploaded to the leader over MAVLink (mission protocol);
3. `formation gcs` is started as its own process on the same links and downloads the mission;
   once it says it is ready (:data:`gcs.cli.READY_PREFIX`), every vehicle's clock is started at
   one wall instant, so the flight starts as `formation sim`'s does: all clocks at t = 0
   together, the GCS guiding from the first samples (docs/architecture.md, "Time"). With a
   link profile the clocks are started together before the upload instead (the proxies need
   the epoch of simulation time when they start), so the mission transfer and the GCS's start
   are flown, as the mission transfer through impaired links is in `formation sim`. The GCS
   then flies the scenario (its progress lines are shown here);
4. when the GCS ends (target reached / time limit) every process is stopped; on Ctrl-C, or
   when the GCS dies, too. A vehicle that dies is reported and the run goes on without it (the
   GCS treats its link as lost);
5. the run folder holds metrics.json, series.npz, gcs.tlog, vehicle<N>.log, each vehicle's
   stats file vehicle<N>_stats.json and the report; metrics.json's ``host_stalls`` gets the
   vehicles' clock slips beside the GCS's, and the last lines say how many failsafes and how
   many host stalls the run had (docs/architecture.md, "Time").
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from gcs.runfolder import METRICS_JSON
from mission.cliargs import add_flight_args
from mission.endpoints import BASE_PORT
from mission.scenario import load_scenario
from mission.signing import SigningKeyError, add_signing_args, key_from_args

from tools.report.run_report import write_report
from tools.route_gate import refuse_route
from tools.runtime.launcher import LaunchOptions, launch


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "run", help="fly a scenario with real vehicle processes, the GCS and real UDP links",
        description="Start one vehicle process per aircraft, upload the scenario's mission over "
                    "MAVLink, start the GCS process, fly until the scenario's end condition, stop "
                    "every process and write the run folder (metrics.json, series.npz, gcs.tlog, "
                    "vehicle logs, report). With --link-profile, one `formation linkem` proxy "
                    "stands between each impaired aircraft and the GCS.")
    p.add_argument("scenario", help="scenario YAML (e.g. config/missions/paper_wedge.yaml)")
    add_flight_args(p, "controller", "apf", "speedup", "seed", "duration", "sensors", "forward",
                    "link_profile")
    p.add_argument("--out", metavar="DIR", help="run folder (default runs/<scenario>-<controller>-<time>)")
    p.add_argument("--base-port", type=int, default=BASE_PORT, metavar="PORT",
                   help=f"vehicle N listens on udpin:127.0.0.1:PORT+N (default {BASE_PORT}); "
                        "another base lets two runs share a machine, as SITL's --instance does")
    add_signing_args(p, "every vehicle and the GCS")
    p.add_argument("--force", action="store_true",
                   help="fly a route this formation cannot fly as written (the turns of two "
                        "corners overlap; docs/turns.md, \"Routes\") instead of refusing it")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    if not 1024 <= args.base_port <= 65535 - 250:
        print(f"formation run: --base-port {args.base_port}: expected 1024..{65535 - 250}",
              file=sys.stderr)
        return 2
    try:
        key = key_from_args(args.signing_key, args.signing_passphrase)
    except SigningKeyError as exc:
        print(f"formation run: {exc}", file=sys.stderr)
        return 2
    scenario = load_scenario(args.scenario)
    if refuse_route(scenario, args.scenario, args.force, "formation run"):
        return 2
    kind = args.controller or scenario.guidance.controller
    out = Path(args.out or f"runs/{scenario.name}-{kind}-{time.strftime('%Y%m%d-%H%M%S')}")
    opts = LaunchOptions(args.scenario, kind, args.apf, args.speedup, args.seed, args.duration,
                         args.forward, args.link_profile, args.base_port, key, args.sensors)
    code = launch(opts, scenario, out)
    if (out / METRICS_JSON).exists():
        report = write_report(out, scenario)
        print(f"run: run folder {out}; report {report}", flush=True)
    return code
