"""ArduPlane's flight modes, as the vehicle reports them and the ground station asks for them.

:class:`Mode` holds ArduPlane's ``custom_mode`` numbers (the numbers pymavlink's mode map gives
``MAV_TYPE_FIXED_WING``, which MAVProxy and DroneKit use). :func:`set_mode_command` is the
request every client sends: COMMAND_LONG ``MAV_CMD_DO_SET_MODE`` with the custom-mode flag.
"""

from __future__ import annotations

import enum
import os

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402


class Mode(enum.IntEnum):
    """ArduPlane custom_mode numbers."""

    MANUAL = 0
    CIRCLE = 1
    FBWA = 5
    CRUISE = 7
    AUTO = 10
    RTL = 11
    LOITER = 12
    GUIDED = 15


def set_mode_command(target_system: int, mode: Mode,
                     target_component: int = 1) -> mavlink2.MAVLink_command_long_message:
    """COMMAND_LONG DO_SET_MODE asking ``target_system`` for ``mode``."""
    return mavlink2.MAVLink_command_long_message(
        target_system, target_component, mavlink2.MAV_CMD_DO_SET_MODE, 0,
        mavlink2.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, int(mode), 0, 0, 0, 0, 0)
