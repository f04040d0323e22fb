"""The commands' refusal of a route the formation cannot fly as written (gcs/route_check.py;
docs/turns.md, "Routes"): sim, run and mission upload check before anything flies or is sent."""

from __future__ import annotations

import sys

from gcs.route_check import mission_route_problems, refusal_text, scenario_route_problems


def refuse_route(scenario, path, force: bool, command: str) -> bool:
    """True (after printing why on stderr) when ``scenario``'s route cannot be flown as written
    and ``force`` is not set; with ``force`` the problems are printed as a warning."""
    return _gate(scenario_route_problems(scenario), path, force, command, "flies")


def refuse_mission(mission_set, path, force: bool, command: str) -> bool:
    """:func:`refuse_route` for a mission list (a scenario's encoding, a WPL or .plan file)."""
    return _gate(mission_route_problems(mission_set), path, force, command, "uploads")


def _gate(problems, path, force: bool, command: str, verb: str) -> bool:
    if not problems:
        return False
    text = refusal_text(path, problems)
    if force:
        print(f"{command}: warning (--force): {text}", file=sys.stderr)
        return False
    print(f"{command}: {text}\n(--force {verb} it anyway)", file=sys.stderr)
    return True
