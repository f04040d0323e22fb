"""The MAVLink mission item as the project stores it: one frozen value per MISSION_ITEM_INT.

Both the vehicle (mission server, AUTO mode) and the GCS (mission client, formation schedule)
hold missions as tuples of :class:`MissionItem`; conversion to and from pymavlink messages lives
here so that nothing else touches MISSION_ITEM_INT fields by hand.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from pymavlink.dialects.v20 import ardupilotmega as mavlink2

MISSION_TYPE_MISSION = mavlink2.MAV_MISSION_TYPE_MISSION  # 0
MISSION_TYPE_FENCE = mavlink2.MAV_MISSION_TYPE_FENCE  # 1
MISSION_TYPE_RALLY = mavlink2.MAV_MISSION_TYPE_RALLY  # 2

# Project-specific commands (docs/missions.md).
CMD_FORMATION_SLOT = mavlink2.MAV_CMD_USER_1  # 31010
CMD_FORMATION_CHANGE = mavlink2.MAV_CMD_USER_2  # 31011


@dataclass(frozen=True)
class MissionItem:
    """One MISSION_ITEM_INT. ``x``/``y`` are degE7 for global frames, raw ints otherwise; ``z`` m."""

    seq: int
    frame: int
    command: int
    current: int = 0
    autocontinue: int = 1
    param1: float = 0.0
    param2: float = 0.0
    param3: float = 0.0
    param4: float = 0.0
    x: int = 0
    y: int = 0
    z: float = 0.0
    mission_type: int = MISSION_TYPE_MISSION

    @property
    def lat_deg(self) -> float:
        return self.x * 1e-7

    @property
    def lon_deg(self) -> float:
        return self.y * 1e-7

    def with_seq(self, seq: int) -> "MissionItem":
        return replace(self, seq=seq)

    def to_msg(self, target_system: int, target_component: int) -> mavlink2.MAVLink_mission_item_int_message:
        return mavlink2.MAVLink_mission_item_int_message(
            target_system, target_component, self.seq, self.frame, self.command, self.current,
            self.autocontinue, self.param1, self.param2, self.param3, self.param4, self.x, self.y,
            self.z, self.mission_type)

    @classmethod
    def from_msg(cls, msg) -> "MissionItem":
        """From MISSION_ITEM_INT, or legacy MISSION_ITEM (float lat/lon converted to degE7)."""
        x, y = msg.x, msg.y
        if msg.get_type() == "MISSION_ITEM":
            x = int(round(x * 1e7)) if math.isfinite(x) else 0
            y = int(round(y * 1e7)) if math.isfinite(y) else 0
        return cls(seq=msg.seq, frame=msg.frame, command=msg.command, current=msg.current,
                   autocontinue=msg.autocontinue, param1=msg.param1, param2=msg.param2,
                   param3=msg.param3, param4=msg.param4, x=int(x), y=int(y), z=msg.z,
                   mission_type=getattr(msg, "mission_type", MISSION_TYPE_MISSION))

    def same_content(self, other: "MissionItem") -> bool:
        """Equal apart from ``current``, with NaN == NaN (as a download compares to an upload)."""
        def eq(a: float, b: float) -> bool:
            return (math.isnan(a) and math.isnan(b)) or a == b
        return (self.seq == other.seq and self.frame == other.frame and self.command == other.command
                and self.autocontinue == other.autocontinue and self.x == other.x and self.y == other.y
                and self.mission_type == other.mission_type
                and all(eq(getattr(self, f), getattr(other, f))
                        for f in ("param1", "param2", "param3", "param4", "z")))
