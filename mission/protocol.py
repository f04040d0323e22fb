"""The MAVLink mission protocol (https://mavlink.io/en/services/mission.html), both sides.

Facade over :mod:`mission.protocol_server` (:class:`MissionServer`, the vehicle side: atomic
uploads, downloads, clear, set current, MISSION_ITEM_REACHED) and :mod:`mission.protocol_client`
(:class:`MissionClient`, the blocking ground side). Both are transport agnostic: pymavlink
message objects in and out through injected ``send``/``recv`` callables, time from an injected
``clock`` (seconds). Mission types MISSION and FENCE; others get MAV_MISSION_UNSUPPORTED.

Timing (the spec's and QGroundControl's defaults): 1.5 s for handshake steps, 0.25 s per item,
5 retries; see the two modules for where each applies.
"""

from mission.protocol_client import MissionClient, MissionProtocolError, Progress
from mission.protocol_server import (DEFAULT_ITEM_TIMEOUT_S, DEFAULT_RETRIES, DEFAULT_TIMEOUT_S,
                                     PATIENT_RETRIES,
                                     GLOBAL_FRAMES, MISSION_TYPE_ALL, SUPPORTED_FRAMES,
                                     SUPPORTED_MISSION_TYPES, MissionServer, check_item_msg,
                                     legacy_item_msg, mission_type_name, result_name)

__all__ = [
    "MissionClient", "MissionProtocolError", "MissionServer", "Progress",
    "DEFAULT_TIMEOUT_S", "DEFAULT_ITEM_TIMEOUT_S", "DEFAULT_RETRIES", "PATIENT_RETRIES",
    "GLOBAL_FRAMES", "SUPPORTED_FRAMES", "SUPPORTED_MISSION_TYPES", "MISSION_TYPE_ALL",
    "check_item_msg", "legacy_item_msg", "mission_type_name", "result_name",
]
