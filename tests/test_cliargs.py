"""The shared flight flags (mission/cliargs.py): every command's parser takes them from
add_flight_args, with one type, one set of choices and one help text, and the mode names agree
with the config loaders' Literal types."""

import argparse
import typing

import pytest

from mission.cliargs import (APF_CHOICES, APF_MODES, CONTROLLER_CHOICES, CONTROLLER_VARIANTS,
                            CONTROLLERS, FLIGHT_FLAGS, GROUP_TITLE)
from mission.configio import CONFIG_DIR
from tools.cli import build_parser

OPTIONS = {flag.option: name for name, flag in FLIGHT_FLAGS.items()}
# What each command offers: a command that drops or gains one of these flags says so here.
EXPECTED = {
    "vehicle": {"speedup", "seed", "duration", "sensors"},
    "fleet": {"speedup", "seed", "sensors"},
    "gcs": {"controller", "apf", "forward", "speedup", "seed", "duration"},
    "sim": {"controller", "apf", "seed", "link_profile", "duration", "sensors"},
    "run": {"controller", "apf", "speedup", "seed", "duration", "sensors", "forward",
            "link_profile"},
    "linktest": {"controller", "seed", "duration", "speedup"},
    "compare": {"seed", "duration", "apf"},
    "campaign": {"apf"},
    "tune": {"controller"},
    "linkem": {"seed", "speedup"},
}


def commands() -> dict[str, argparse.ArgumentParser]:
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


def flight_actions(parser: argparse.ArgumentParser) -> dict[str, argparse.Action]:
    """The parser's actions whose option is a shared flight flag, by flag name."""
    return {OPTIONS[o]: a for a in parser._actions for o in a.option_strings if o in OPTIONS}


def test_every_command_takes_the_shared_flags_from_add_flight_args():
    parsers = commands()
    for command, parser in parsers.items():
        actions = flight_actions(parser)
        assert set(actions) == EXPECTED.get(command, set()), command
        group = next((g for g in parser._action_groups if g.title == GROUP_TITLE), None)
        for name, action in actions.items():
            flag = FLIGHT_FLAGS[name]
            assert group is not None and action in group._group_actions, (command, name)
            assert action.help.startswith(flag.help), (command, name)
            assert action.choices == flag.kwargs.get("choices"), (command, name)
            assert action.type == flag.kwargs.get("type"), (command, name)
            assert action.metavar == flag.kwargs.get("metavar"), (command, name)
    assert set(EXPECTED) <= set(parsers)


def test_the_defaults_each_command_keeps():
    parsers = commands()
    defaults = {name: flight_actions(parsers[c])[name].default
                for c in EXPECTED for name in EXPECTED[c]}
    assert defaults["seed"] == 0 and defaults["speedup"] == 1.0
    assert flight_actions(parsers["linktest"])["controller"].default == "affc"
    assert flight_actions(parsers["sim"])["controller"].default is None
    assert flight_actions(parsers["tune"])["controller"].required
    for command in ("run", "sim", "gcs", "campaign", "compare"):
        assert flight_actions(parsers[command])["apf"].choices == APF_CHOICES


@pytest.mark.parametrize("argv", [["sim", "x.yaml", "--duration", "0"],
                                  ["vehicle", "--sysid", "1", "--duration", "-1"],
                                  ["run", "x.yaml", "--apf", "predictiv"]])
def test_a_bad_value_is_refused_by_every_command(argv, capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args(argv)


def literal(cls, field_name):
    hints = typing.get_type_hints(cls)
    tp = hints[field_name]
    args = typing.get_args(tp)
    if typing.get_origin(tp) is typing.Union:  # `Literal[...] | None`
        args = next(typing.get_args(a) for a in args if typing.get_origin(a) is typing.Literal)
    return args


def test_the_mode_and_controller_names_agree_with_the_loaders():
    from gcs.apf import ApfConfig
    from mission.scenario import GuidanceSelection
    from tools.campaign.spec import Campaign, RunParams
    from tools.tuning.protocol import Family, TrainingSet

    assert literal(ApfConfig, "mode") == APF_MODES
    assert literal(GuidanceSelection, "apf_mode") == APF_MODES
    assert APF_CHOICES == APF_MODES + ("off",)
    for cls in (Campaign, TrainingSet, Family):
        assert literal(cls, "apf") == APF_CHOICES, cls
    assert literal(GuidanceSelection, "controller") == CONTROLLER_CHOICES
    assert literal(RunParams, "controller") == CONTROLLER_CHOICES
    assert CONTROLLER_CHOICES == CONTROLLERS + tuple(CONTROLLER_VARIANTS)
    for kind, name in CONTROLLER_VARIANTS.values():
        assert kind in CONTROLLERS and (CONFIG_DIR / "controllers" / name).is_file()
