"""The GCS's link (gcs/link.py): one class for lockstep and UDP, each datagram parsed on its
own by mission.framing, bad bytes counted; the UDP socket on loopback (bounded waits)."""

import os
import select
import socket

import pytest

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

from gcs.link import Link, MemoryPipe, UdpSocket  # noqa: E402
from mission.endpoints import EndpointError  # noqa: E402
from tools.runtime.world import build_world  # noqa: E402

VEHICLE = mavlink2.MAVLink(None, 2, 1)


def _heartbeat(seq: int) -> bytes:
    VEHICLE.seq = seq
    return bytes(mavlink2.MAVLink_heartbeat_message(1, 3, 0, 15, 4, 3).pack(VEHICLE))


def test_the_lockstep_link_is_the_class_a_udp_run_uses():
    world = build_world("config/missions/quick_trio.yaml")
    for sysid, link in world.links.items():
        assert type(link) is Link and type(link.transport) is MemoryPipe, sysid
    assert type(Link.udp(2, "udpout:127.0.0.1:14562")) is Link  # what `formation gcs` builds


def test_each_datagram_is_parsed_alone_and_bad_bytes_are_counted():
    link = Link.in_memory(2, lambda frame: None)
    good = _heartbeat(0)
    link.transport.feed(good[:7])             # a datagram cut inside a frame
    link.transport.feed(good)                 # the next one is whole: it must not be swallowed
    link.transport.feed(b"\xfd" + bytes(30))  # garbage with a start byte
    msgs = link.poll(1.0)
    assert [m.get_type() for m in msgs] == ["HEARTBEAT"]
    c = link.framing.counters
    assert c["rx_ok"] == 1 and c["rx_truncated"] + c["rx_bad_data"] + c["rx_bad_crc"] >= 2
    assert link.health.last_heartbeat_s == 1.0


@pytest.mark.udp
def test_udp_socket_round_trip_on_loopback():
    vehicle = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    vehicle.bind(("127.0.0.1", 0))
    vehicle.settimeout(5.0)
    link = Link.udp(2, f"udpout:127.0.0.1:{vehicle.getsockname()[1]}")
    link.start()
    try:
        link.send(mavlink2.MAVLink_heartbeat_message(6, 8, 0, 0, 4, 3))
        data, gcs_addr = vehicle.recvfrom(65535)
        assert data[0] == 0xFD and data[5] == 255  # MAVLink 2 from sysid 255
        vehicle.sendto(_heartbeat(1)[:9], gcs_addr)
        vehicle.sendto(_heartbeat(2), gcs_addr)
        got = []
        for _ in range(50):  # bounded: at most 50 x 0.1 s
            select.select([link.fileno()], [], [], 0.1)
            got += link.poll(2.0)
            if got:
                break
        assert [m.get_type() for m in got] == ["HEARTBEAT"]
        assert link.health.received == 1
    finally:
        link.close()
        vehicle.close()


def test_udp_socket_rejects_a_bad_connection_string():
    for bad in ("tcp:127.0.0.1:5760", "udpout:127.0.0.1", "udpout:host:70000"):
        with pytest.raises(EndpointError, match="expected udpin:HOST:PORT"):
            UdpSocket(bad)


@pytest.mark.udp
def test_forwarder_mirrors_vehicle_traffic_and_routes_commands_by_target():
    from gcs.cli import Forwarder
    vehicles = {s: socket.socket(socket.AF_INET, socket.SOCK_DGRAM) for s in (2, 3)}
    qgc = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    for sock in (*vehicles.values(), qgc):
        sock.bind(("127.0.0.1", 0))
        sock.settimeout(5.0)
    links = {s: Link.udp(s, f"udpout:127.0.0.1:{v.getsockname()[1]}") for s, v in vehicles.items()}
    for link in links.values():
        link.start()
    fwd = Forwarder(f"udpout:127.0.0.1:{qgc.getsockname()[1]}", links)
    try:
        hb = mavlink2.MAVLink_heartbeat_message(1, 3, 0, 15, 4, 3)
        hb.pack(VEHICLE)  # framed as vehicle 2 sent it: the tap hands received frames over
        fwd.outgoing(hb)
        data, fwd_addr = qgc.recvfrom(65535)
        assert data == bytes(hb.get_msgbuf())
        qgc_mav = mavlink2.MAVLink(None, 255, 190)
        cmd = mavlink2.MAVLink_command_long_message(3, 1, 520, 0, 0, 0, 0, 0, 0, 0, 0)
        qgc.sendto(bytes(cmd.pack(qgc_mav)), fwd_addr)
        for _ in range(50):  # bounded: at most 50 x 0.1 s
            select.select([fwd.socket.fileno()], [], [], 0.1)
            fwd.pump()
            vehicles[3].settimeout(0.05)
            try:
                got, _ = vehicles[3].recvfrom(65535)
                break
            except socket.timeout:
                continue
        else:
            raise AssertionError("the command never reached vehicle 3")
        assert got == bytes(cmd.get_msgbuf())  # passed on unchanged
        vehicles[2].settimeout(0.2)
        with pytest.raises(socket.timeout):  # addressed to 3 only
            vehicles[2].recvfrom(65535)
    finally:
        fwd.close()
        for link in links.values():
            link.close()
        for sock in (*vehicles.values(), qgc):
            sock.close()
