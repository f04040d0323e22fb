"""Test harness: a Vehicle stepped in-process, talked to with real encoded MAVLink 2 bytes.

The client side packs messages with its own pymavlink MAVLink object (sysid 255, compid 190 by
default), hands the bytes to ``Vehicle.receive`` and parses everything the vehicle sends.
No sockets, no wall clock: time is the plant's.
"""

from __future__ import annotations

import math
import os

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

from mission.flightmech import euler_to_quaternion  # noqa: E402
from vehicle_sim.config import load_settings  # noqa: E402
from vehicle_sim.vehicle import Vehicle, VehicleSpec  # noqa: E402


class Client:
    """A MAVLink peer: packs what it sends, parses what it receives."""

    def __init__(self, sysid: int = 255, compid: int = 190):
        self.packer = mavlink2.MAVLink(None, sysid, compid)
        self.parser = mavlink2.MAVLink(None, 0, 0)
        self.parser.robust_parsing = True
        self.received: list = []

    def pack(self, msg) -> bytes:
        buf = bytes(msg.pack(self.packer))
        self.packer.seq = (self.packer.seq + 1) % 256
        return buf

    def feed(self, frame: bytes) -> None:
        for m in self.parser.parse_buffer(frame) or []:
            if m.get_type() != "BAD_DATA":
                self.received.append(m)

    def of_type(self, kind: str) -> list:
        return [m for m in self.received if m.get_type() == kind]


class Lockstep:
    def __init__(self, spec: VehicleSpec | None = None, settings=None, sysid: int = 1):
        self.client = Client()
        self.vehicle = Vehicle(spec or VehicleSpec(sysid=sysid), settings or load_settings(),
                               self.client.feed)
        self.vehicle.start()
        self.peer = ("127.0.0.1", 14550)

    @property
    def t(self) -> float:
        return self.vehicle.t_s

    def send(self, msg) -> None:
        self.vehicle.receive(self.client.pack(msg), self.peer)

    def run(self, seconds: float, every_step=None) -> None:
        n = int(round(seconds / self.vehicle.plant.dt_s))
        for _ in range(n):
            if every_step is not None:
                every_step(self)
            self.vehicle.step()

    def attitude_target(self, roll_rad: float, pitch_rad: float, thrust: float,
                        yaw_rad: float = 0.0, type_mask: int = 0b111):
        q = euler_to_quaternion(roll_rad, pitch_rad, yaw_rad)
        return mavlink2.MAVLink_set_attitude_target_message(
            int(self.t * 1000), self.vehicle.sysid, 1, type_mask, list(q), 0.0, 0.0, 0.0, thrust)

    def command_long(self, command: int, *params: float, target: int | None = None):
        p = list(params) + [0.0] * (7 - len(params))
        return mavlink2.MAVLink_command_long_message(
            self.vehicle.sysid if target is None else target, 1, command, 0, *p)

    def set_mode(self, mode: int) -> None:
        self.send(self.command_long(mavlink2.MAV_CMD_DO_SET_MODE,
                                    mavlink2.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, mode))

    def state(self):
        return self.vehicle.plant.state

    def deg(self, rad: float) -> float:
        return math.degrees(rad)


def mission_client(ls: Lockstep, **kw):
    """A MissionClient whose messages travel as bytes to the lockstep vehicle and back."""
    from mission.protocol import MissionClient

    cursor = {"i": len(ls.client.received)}

    def recv(timeout_s: float):
        end = ls.t + timeout_s
        while True:
            if cursor["i"] < len(ls.client.received):
                m = ls.client.received[cursor["i"]]
                cursor["i"] += 1
                return m
            if ls.t >= end:
                return None
            ls.vehicle.step()

    return MissionClient(ls.send, recv, lambda: ls.t, target_system=ls.vehicle.sysid,
                         own_sysid=255, **kw)
