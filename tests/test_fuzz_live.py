"""A live vehicle process under fuzzing and flooding (docs/security.md).

- 100,000 random and mutated datagrams (tools/dev/fuzz.py): no crash, no mode or attitude change,
  and the vehicle's framing counters equal what a local parser counts for the same datagrams;
- a flood of about 100,000 datagrams per second for 5 s: the vehicle's RSS stays bounded (every
  queue has a limit; the kernel socket buffer drops what the vehicle cannot read), and it
  still answers afterwards.
"""

from __future__ import annotations

import io
import json
import socket
import time

import pytest

from tests.udp_helpers import connect, vehicle_process, wait_for
from tools.dev.fuzz import Fuzzer, run_fuzz

pytestmark = [pytest.mark.slow, pytest.mark.udp]


def rss_kb(pid: int) -> int:
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS")


@pytest.mark.timeout(90)
def test_fuzz_100k_datagrams_at_a_live_vehicle(tmp_path):
    stats = tmp_path / "stats.json"
    with vehicle_process(1, None, "--stats-file", str(stats)) as (proc, port):
        out = io.StringIO()
        t0 = time.monotonic()
        res = run_fuzz(f"udpin:127.0.0.1:{port}", 100_000, seed=7, sysid=1, stats=stats,
                       out=out)
        wall = time.monotonic() - t0
        print(f"fuzz: {json.dumps(res)} in {wall:.1f} s")
        assert proc.poll() is None, "the vehicle died"
        assert res["ok"], res["failures"]
        assert res["sent"] == 100_000
        assert res["got"] == {k: res["expected"][k] for k in res["got"]}
        assert sum(res["got"].values()) > 30_000  # most datagrams really were bad frames
        assert res["handler_rejections"]["rx_handler_error"] == 0
        assert res["sync_timeouts"] == 0


def _flood_datagrams(n: int = 2000) -> list[bytes]:
    fz = Fuzzer(1, 99)
    return [fz.datagram()[1] for _ in range(n)]


@pytest.mark.timeout(60)
def test_flood_100k_per_second_memory_bounded(tmp_path):
    datagrams = _flood_datagrams()
    with vehicle_process(1) as (proc, port):
        conn = connect(port)
        wait_for(conn, "HEARTBEAT", lambda m: m.get_srcSystem() == 1, 5.0)  # settled: a second on
        rss0 = rss_kb(proc.pid)
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sent, t0 = 0, time.monotonic()
        addr = ("127.0.0.1", port)
        while (now := time.monotonic()) - t0 < 5.0:
            due = int((now - t0) * 100_000)  # paced at 100,000 per second
            while sent < due:
                try:
                    sock.sendto(datagrams[sent % len(datagrams)], addr)
                except OSError:
                    pass
                sent += 1
        flood_s = time.monotonic() - t0
        rss1 = rss_kb(proc.pid)
        sock.close()
        # still alive and answering, still in its mode
        conn.mav.heartbeat_send(6, 8, 0, 0, 4)
        hb = wait_for(conn, "HEARTBEAT", lambda m: m.get_srcSystem() == 1, 5.0)
        ts = None
        for _ in range(5):  # a request may meet a socket buffer still full of the flood: resend
            conn.mav.timesync_send(0, 12345)
            ts = wait_for(conn, "TIMESYNC", lambda m: m.ts1 == 12345, 1.0)
            if ts is not None:
                break
        rss2 = rss_kb(proc.pid)
        print(f"flood: {sent} datagrams in {flood_s:.2f} s ({sent / flood_s:.0f}/s); vehicle RSS "
              f"{rss0} kB before, {rss1} kB at the end, {rss2} kB after")
        conn.close()
        assert proc.poll() is None
        assert hb is not None and hb.custom_mode == 15 and ts is not None
        assert sent / flood_s > 80_000
        assert rss1 - rss0 < 20_000 and rss2 - rss0 < 20_000  # kB


def test_oversize_mission_gets_no_space():
    from mission.framing import mavlink2
    from tests.lockstep import Lockstep

    ls = Lockstep()
    limit = ls.vehicle.settings.vehicle.max_mission_items
    ls.send(mavlink2.MAVLink_mission_count_message(1, 1, limit + 1, 0))
    acks = ls.client.of_type("MISSION_ACK")
    assert acks and acks[-1].type == mavlink2.MAV_MISSION_NO_SPACE
    assert not ls.client.of_type("MISSION_REQUEST") and not ls.client.of_type("MISSION_REQUEST_INT")
    ls.send(mavlink2.MAVLink_mission_count_message(1, 1, 65535, 1))  # fence, largest count
    assert ls.client.of_type("MISSION_ACK")[-1].type == mavlink2.MAV_MISSION_NO_SPACE
    v = ls.vehicle  # nothing stored: home alone at seq 0 (docs/vehicle.md, "Missions")
    assert v.mission.items(0) == (v.home.item(),) and not v.mission.upload_in_progress
