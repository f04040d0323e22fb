"""`formation`: the one command-line entry point; each subcommand lives in its own module.

A subcommand module exposes ``add_parser(subparsers) -> argparse.ArgumentParser`` and sets
``func`` (a callable taking the parsed namespace and returning an exit code) as a default.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys

from mission.configio import ConfigError

# Subcommands that fly nothing: they start without loading the numeric kernels.
NO_FLIGHT = frozenset({"mission", "linkem", "report", "campaign-report"})

# Subcommand modules, in the order `formation --help` lists them.
SUBCOMMAND_MODULES = (
    "vehicle_sim.cli",
    "tools.fleet_cli",
    "tools.mission_cli",
    "gcs.cli",
    "tools.sim_cli",
    "tools.run",
    "tools.bench.suite",
    "tools.dev.envelope",
    "tools.links.linktest",
    "tools.links.linkem",
    "tools.report.run_report",
    "tools.compare.scenario",
    "tools.campaign.engine",
    "tools.campaign.report",
    "tools.dev.apf_compare",
    "tools.tuning.tune",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="formation",
        description="MAVLink SITL for fixed-wing formation flight: JSBSim F-15 vehicles with "
                    "onboard NDI, a formation ground station, mission and link tools.")
    parser.add_argument("-v", "--verbose", action="count", default=0,
                        help="more log output (-vv for debug)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name == name:  # a subcommand not built yet
                continue
            raise
        module.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.WARNING - 10 * min(args.verbose, 2) if args.verbose else logging.INFO,
        format="%(asctime)s %(name)s %(levelname)s: %(message)s", datefmt="%H:%M:%S")
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    if args.command not in NO_FLIGHT:
        from mission.jit import warm_up

        warm_up()  # a fresh clone's first run compiles them here, with a progress line
    try:
        return int(args.func(args) or 0)
    except ConfigError as exc:
        print(f"formation {args.command}: config error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
