"""`formation fleet SCENARIO`: one `formation vehicle` process per aircraft of a scenario.

Prints each vehicle's sysid and link, then waits; Ctrl-C or SIGTERM stops them all (SIGTERM,
then SIGKILL after a grace period), so no process is left behind. If a vehicle dies on its own,
the fleet says so and stops the rest (:class:`tools.runtime.fleet.Fleet`).
"""

from __future__ import annotations

import argparse
import sys
import time

from mission.endpoints import BASE_PORT
from mission.cliargs import add_flight_args
from mission.signing import SigningKeyError, add_signing_args, key_from_args
from mission.stopsignal import StopSignal

from tools.runtime.fleet import Fleet


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "fleet", help="start one vehicle process per aircraft of a scenario",
        description="Start `formation vehicle` for every aircraft in SCENARIO (each on its "
                    f"default link udpin:127.0.0.1:{BASE_PORT}+SYSID), print their sysids and links, and "
                    "keep them running until Ctrl-C or SIGTERM, which stops them all.")
    p.add_argument("scenario", help="scenario YAML (e.g. config/missions/paper_wedge.yaml)")
    add_flight_args(p, "speedup", "seed", "sensors")
    add_signing_args(p, "every vehicle")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    try:
        key = key_from_args(args.signing_key, args.signing_passphrase)
    except SigningKeyError as exc:
        print(f"formation fleet: {exc}", file=sys.stderr)
        return 2
    fleet = Fleet(args.scenario, args.speedup, args.seed, signing_key=key, sensors=args.sensors)
    stop = StopSignal.install()
    try:
        fleet.start()
    except RuntimeError as exc:
        print(f"formation fleet: {exc}", file=sys.stderr)
        return 1
    for m in fleet.members:
        print(f"sysid {m.sysid}: {m.link} (pid {m.proc.pid})", flush=True)
    code = 0
    try:
        while not stop():
            dead = fleet.dead()
            if dead:
                for m in dead:
                    print(f"formation fleet: vehicle {m.sysid} exited with code {m.proc.returncode}",
                          file=sys.stderr)
                code = 1
                break
            time.sleep(0.2)
    finally:
        fleet.stop()
    print("fleet stopped", flush=True)
    return code
