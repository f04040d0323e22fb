"""The vehicle process over real UDP on loopback: several peers, junk datagrams."""

import math
import socket

import numpy as np
import pytest

from tests.test_vehicle_mavlink import _mutations
from tests.udp_helpers import connect, vehicle_process, wait_for
from tests.lockstep import Client, mavlink2 as M

pytestmark = pytest.mark.udp


def test_two_peers_at_once_both_get_telemetry_and_commands():
    with vehicle_process(4) as (proc, port):
        a, b = connect(port), connect(port)
        assert wait_for(a, "ATTITUDE") is not None and wait_for(b, "ATTITUDE") is not None
        a.mav.command_long_send(4, 1, M.MAV_CMD_DO_SET_MODE, 0, 1, 12, 0, 0, 0, 0, 0)
        hb = wait_for(b, "HEARTBEAT", lambda m: m.get_srcSystem() == 4 and m.custom_mode == 12,
                      timeout_s=5)
        assert hb is not None, "peer b did not see the mode change made by peer a"


def test_ten_thousand_junk_datagrams_at_the_port():
    with vehicle_process(2) as (proc, port):
        peer = connect(port)
        client = Client()
        frames = [client.pack(m) for m in (
            M.MAVLink_command_long_message(2, 1, M.MAV_CMD_DO_SET_MODE, 0, 1, 11, 0, 0, 0, 0, 0),
            M.MAVLink_set_attitude_target_message(0, 2, 1, 7, [0.9, 0.43, 0.0, 0.0], 0, 0, 0, 1.0),
            M.MAVLink_param_set_message(2, 1, b"FS_SHORT_TIMEOUT", 9.0, 9))]
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        rng = np.random.default_rng(3)
        for i, data in enumerate(_mutations(rng, frames)):
            sock.sendto(data, ("127.0.0.1", port))
            if i % 500 == 0:  # keep the vehicle's own peer alive and check it still answers
                peer.mav.heartbeat_send(6, 8, 0, 0, 0)
        sock.close()
        assert proc.poll() is None
        hb = wait_for(peer, "HEARTBEAT", lambda m: m.get_srcSystem() == 2, timeout_s=5)
        assert hb is not None and hb.custom_mode == 15  # still GUIDED
        att = wait_for(peer, "ATTITUDE", timeout_s=5)
        assert abs(att.roll) < math.radians(1.0) and abs(att.pitch) < math.radians(5.0)
        peer.mav.param_request_read_send(2, 1, b"FS_SHORT_TIMEOUT", -1)
        pv = wait_for(peer, "PARAM_VALUE", lambda m: m.param_id == "FS_SHORT_TIMEOUT")
        assert pv is not None and pv.param_value == pytest.approx(1.5)
        status = wait_for(peer, "SYS_STATUS", timeout_s=3)
        assert status.errors_comm > 1000  # the vehicle counted what it dropped


def test_a_first_datagram_that_is_a_request_is_answered():
    """A brand-new address (or one silent past peer_timeout_s: the same state) whose first
    datagram is MISSION_REQUEST_LIST gets MISSION_COUNT: the sender is registered as a peer
    before its message is handled."""
    with vehicle_process(3) as (proc, port):
        client = Client()
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sock.settimeout(0.5)
        parser = M.MAVLink(None)
        try:
            sock.sendto(client.pack(M.MAVLink_mission_request_list_message(3, 1, 0)),
                        ("127.0.0.1", port))
            count = None
            for _ in range(20):  # bounded: 20 x 0.5 s
                try:
                    data = sock.recv(65535)
                except socket.timeout:
                    continue
                for m in parser.parse_buffer(data) or []:
                    if m.get_type() == "MISSION_COUNT":
                        count = m
                if count is not None:
                    break
        finally:
            sock.close()
        assert count is not None, "no MISSION_COUNT for a first-datagram request"
        assert count.count == 1  # nothing uploaded: home alone at seq 0
