"""Whether the fast codecs (:mod:`mission.fastencode`, :mod:`mission.fastdecode`) may be used.

They rebuild what pymavlink does from the dialect's own classes, so a pymavlink release that
packs or parses differently would make them disagree with it. At import, :func:`fast_codecs_ok`
frames a fixed set of messages both ways (scalars, arrays, char fields, extension fields, every
wire type the GCS and the vehicle send) and parses the frames both ways; on any difference
:mod:`mission.framing` falls back to pymavlink's packer and parser, with a warning. The
environment variable ``FORMATION_FAST_CODECS=0`` turns the fast path off outright.
"""

from __future__ import annotations

import logging
import os

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

from .fastdecode import decode_datagram  # noqa: E402
from .fastencode import encode, encode_args  # noqa: E402

log = logging.getLogger("mission.framing")
ENV_SWITCH = "FORMATION_FAST_CODECS"


def _samples() -> list[tuple[type, tuple]]:
    """(class, constructor arguments) of the messages checked."""
    m = mavlink2
    return [
        (m.MAVLink_heartbeat_message, (1, 3, 217, 15, 4, 3)),
        (m.MAVLink_attitude_message, (123456, 0.1, -0.2, 3.0, 0.01, -0.02, 0.003)),
        (m.MAVLink_global_position_int_message, (123456, 312000000, 1215000000, 3000000,
                                                 2999000, 20000, -150, 3, 35999)),
        (m.MAVLink_set_attitude_target_message, (123456, 2, 1, 7, [0.99, 0.01, -0.02, 0.1],
                                                 0.0, 0.0, 0.0, 0.55)),
        (m.MAVLink_command_long_message, (2, 1, m.MAV_CMD_DO_SET_MODE, 0, 1, 15, 0, 0, 0, 0, 0)),
        (m.MAVLink_statustext_message, (6, b"formation-sitl self-check", 7, 1)),
        (m.MAVLink_param_value_message, (b"FS_SHORT_TIMEOUT", 1.5, 9, 120, 33)),
        (m.MAVLink_mission_item_int_message, (1, 190, 3, 6, 16, 0, 1, 0.0, 500.0, 0.0,
                                              float("nan"), 312000000, 1215000000, 3000.0, 0)),
        (m.MAVLink_timesync_message, (0, 1_234_567_890_123)),
        (m.MAVLink_adsb_vehicle_message, (0xABCDEF, 312000000, 1215000000, 0, 3000000, 9000,
                                          200, 0, b"FORM01", 14, 1, 0x1FF, 0)),
        (m.MAVLink_vfr_hud_message, (200.0, 199.5, 359, 55, 3000.0, -0.1)),
    ]


def fast_codecs_ok() -> tuple[bool, str]:
    """(ok, reason): True when the fast codecs give pymavlink's bytes and messages."""
    if os.environ.get(ENV_SWITCH, "1").strip() in ("0", "false", "no", "off"):
        return False, f"{ENV_SWITCH}=0"
    try:
        packer = mavlink2.MAVLink(None, 1, 1)
        for seq, (cls, args) in enumerate(_samples()):
            packer.seq = seq
            ref = bytes(cls(*args).pack(packer))
            name = cls.msgname
            if encode(cls(*args), seq, 1, 1) != ref:
                return False, f"{name}: encoded bytes differ from pymavlink's"
            if encode_args(cls, args, seq, 1, 1) != ref:
                return False, f"{name}: encode_args differs from pymavlink's"
            parser = mavlink2.MAVLink(None, 255, 190)
            expect = parser.parse_buffer(ref) or []
            got = decode_datagram(ref)
            if got is None or len(got) != 1 or len(expect) != 1 \
                    or str(got[0].to_dict()) != str(expect[0].to_dict()) \
                    or bytes(got[0].get_msgbuf()) != bytes(expect[0].get_msgbuf()):
                return False, f"{name}: decoded message differs from pymavlink's"
    except Exception as exc:  # noqa: BLE001 - any failure means: use pymavlink's
        return False, f"self-check raised {type(exc).__name__}: {exc}"
    return True, "ok"


def fast_codecs_enabled() -> bool:
    """:func:`fast_codecs_ok`, logging why when the fast path is off."""
    ok, reason = fast_codecs_ok()
    if not ok and reason != f"{ENV_SWITCH}=0":
        log.warning("fast MAVLink codecs disabled, using pymavlink's: %s", reason)
    return ok
