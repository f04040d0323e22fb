"""`formation fleet`: one vehicle per aircraft, all stopped on SIGTERM, no orphans."""

import os
import signal
import select
import subprocess

import pytest

from tests.udp_helpers import ROOT, connect, formation_cmd


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie still "exists": look at its state
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split()[2] != "Z"
    except FileNotFoundError:
        return False


def _wait_exit(pid: int, timeout_s: float) -> None:
    """Block until process ``pid`` (not our child) has exited, or ``timeout_s``: a pidfd
    becomes readable at the exit, so nothing polls."""
    try:
        fd = os.pidfd_open(pid)
    except ProcessLookupError:
        return  # already gone
    try:
        select.select([fd], [], [], timeout_s)
    finally:
        os.close(fd)


@pytest.mark.udp
def test_fleet_starts_every_aircraft_and_stops_them_all():
    proc = subprocess.Popen(formation_cmd("fleet", "config/missions/quick_trio.yaml"), cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        lines = [proc.stdout.readline() for _ in range(3)]
        pids = [int(line.rsplit("pid ", 1)[1].rstrip(")\n")) for line in lines]
        ports = [int(line.split(":")[-1].split()[0]) for line in lines]
        assert [line.split(":")[0] for line in lines] == ["sysid 1", "sysid 2", "sysid 3"]
        for port in ports:
            m = connect(port)
            hb = m.recv_match(type="HEARTBEAT", blocking=True, timeout=3)
            assert hb is not None
            m.close()
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=15) == 0
        assert "fleet stopped" in proc.stdout.read()
        for pid in pids:
            _wait_exit(pid, 5.0)
        assert not any(_alive(pid) for pid in pids)
    finally:
        if proc.poll() is None:
            proc.kill()
