"""The flight flags the commands share, declared once.

A command calls ``add_flight_args(parser, "controller", "apf", ...)`` with the flags it offers;
each flag has one name, one type, one set of choices and one help text for every command
(``formation run``, ``sim``, ``gcs``, ``vehicle``, ``fleet``, ``compare``, ``linktest``,
``campaign``, ``tune``). What a command does beyond that (a campaign's paired ``--apf``
comparison, ``run``'s link proxies) its own description says. ``tests/test_cliargs.py`` builds
every command's parser and checks that each of these flags came from here.

The mode names live here because :mod:`mission` is the package both the GCS and the vehicle may
import: ``gcs/apf.py``'s ``ApfConfig.mode`` and the scenario's ``apf_mode`` name the same
:data:`APF_MODES` (checked by the same test, not by an import).
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass, field

from mission.configio import positive_seconds
from mission.sensorsel import sensors_choice

# The follower controllers (config/controllers/<name>.yaml; docs/model.md).
CONTROLLERS = ("pid", "fc", "affc")
# Named variants of a controller: another file of its kind under config/controllers/, flown by
# name where a controller is chosen (docs/tuning.md, "AFFC"): the AFFC of Table 2 as written
# (f = f_table) over the installed FC. `formation tune` tunes kinds only.
CONTROLLER_VARIANTS = {"affc_t2": ("affc", "affc_table2.yaml")}
CONTROLLER_CHOICES = CONTROLLERS + tuple(CONTROLLER_VARIANTS)
# The APF modes of config/apf.yaml `mode` and a scenario's `apf_mode` (docs/avoidance.md) ...
APF_MODES = ("predictive", "lookahead", "paper")
# ... and what --apf (or a campaign's `apf`) takes: one of them, or no avoidance at all.
APF_CHOICES = APF_MODES + ("off",)

def _sensors_arg(value: str) -> str:
    """``--sensors``: a preset or a sensors file that exists (mission.sensorsel)."""
    try:
        sensors_choice(value)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return value


# The argument group the shared flags stand in (``--help`` lists them under it).
GROUP_TITLE = "flight"


@dataclass(frozen=True)
class FlightFlag:
    option: str
    help: str              # what the flag is, true for every command that offers it
    default_text: str      # the "(default: ...)" clause when the default is None
    kwargs: dict = field(default_factory=dict)


FLIGHT_FLAGS: dict[str, FlightFlag] = {
    "controller": FlightFlag(
        "--controller", "follower controller", "the scenario's",
        dict(choices=CONTROLLER_CHOICES)),
    "apf": FlightFlag(
        "--apf", "obstacle avoidance mode, or off for none",
        "the scenario's, or the campaign file's `apf`",
        dict(choices=APF_CHOICES)),
    "seed": FlightFlag(
        "--seed", "base seed of the flight's random draws: turbulence (an aircraft's seed is "
                  "this + its sysid) and impaired links; recorded in metrics.json", "",
        dict(type=int, default=0)),
    "speedup": FlightFlag(
        "--speedup", "simulation time per wall time of the vehicles' clocks, 1 being real time "
                     "(the GCS estimates simulation time by it)", "",
        dict(type=float, default=1.0)),
    "duration": FlightFlag(
        "--duration", "stop a flight after S seconds of simulation time",
        "the scenario's end condition or time limit; a lone vehicle runs until stopped",
        dict(type=positive_seconds, metavar="S")),
    "link_profile": FlightFlag(
        "--link-profile", "link impairment profile: config/links/*.yaml or a bare name such "
                          "as latency_100ms_loss_5; its delays and outages are in simulation "
                          "time", "the scenario's, else clean links",
        dict(metavar="FILE")),
    "sensors": FlightFlag(
        "--sensors", "every aircraft's sensor models: ideal (the plant's truth), default "
                     "(config/sensors.yaml: a u-blox M8-class GNSS at 5 Hz, MEMS IMU, baro, "
                     "pitot; docs/vehicle.md) or a sensors YAML file of SIM_* parameters",
        "the scenario's `sensors`, else default",
        dict(metavar="ideal|default|FILE", type=_sensors_arg)),
    "forward": FlightFlag(
        "--forward", "mirror all traffic to a GCS such as QGroundControl or MAVProxy, e.g. "
                     "udpout:127.0.0.1:14550; its commands are routed to the vehicles", "none",
        dict(metavar="CONN")),
}


def add_flight_args(parser: argparse.ArgumentParser, *names: str, defaults: dict | None = None,
                    required: tuple[str, ...] = ()) -> argparse._ArgumentGroup:
    """Add the shared flags ``names`` (keys of :data:`FLIGHT_FLAGS`) to ``parser``, in one
    argument group. ``defaults`` overrides a flag's default for this command (``formation
    linktest`` flies affc unless told); a flag in ``required`` has no default."""
    defaults = defaults or {}
    unknown = set(names) - set(FLIGHT_FLAGS) | set(defaults) - set(names) | set(required) - set(names)
    if unknown:
        raise ValueError(f"add_flight_args: unknown or unrequested flags {sorted(unknown)}")
    group = parser.add_argument_group(GROUP_TITLE)
    for name in names:
        flag = FLIGHT_FLAGS[name]
        kwargs = dict(flag.kwargs)
        if name in defaults:
            kwargs["default"] = defaults[name]
        if name in required:
            kwargs.pop("default", None)
            group.add_argument(flag.option, required=True, help=flag.help, **kwargs)
            continue
        default = kwargs.get("default")
        clause = flag.default_text if default is None else f"{default:g}" if isinstance(
            default, float) else str(default)
        group.add_argument(flag.option, help=f"{flag.help} (default: {clause})", **kwargs)
    return group
