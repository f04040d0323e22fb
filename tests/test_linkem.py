"""`formation linkem` as a real process between a test client and a test echo "vehicle".

Measured from outside: the added delay (median RTT with the delay minus the median RTT through
the same proxy with none), the one-way loss over 10,000 datagrams (the echo server counts what
arrives), and cut/restore over the control socket.
"""

from __future__ import annotations

import json
import os
import select
import signal
import socket
import struct
import subprocess
import threading
import time

import numpy as np
import pytest

from tests.udp_helpers import ROOT, formation_cmd, free_udp_port
from tools.runtime.impairment import LinkImpairment, LinkProfile, SettingError
from tools.links.linkem import LinkEmulator, parse_udp

PING = struct.Struct(">cId")  # kind, seq, client send time


class EchoVehicle(threading.Thread):
    """Echoes b"P" datagrams; counts the distinct b"L" sequence numbers it receives."""

    def __init__(self, port: int):
        super().__init__(daemon=True)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
        self.sock.bind(("127.0.0.1", port))
        self.sock.settimeout(0.1)
        self.loss_seqs: set[int] = set()
        self.running = True

    def run(self):
        while self.running:
            try:
                data, addr = self.sock.recvfrom(2048)
            except (TimeoutError, socket.timeout):
                continue
            if data[:1] == b"P":
                self.sock.sendto(data, addr)
            elif data[:1] == b"L":
                self.loss_seqs.add(PING.unpack(data)[1])

    def stop(self):
        self.running = False
        self.join(2)
        self.sock.close()


class Client:
    def __init__(self, linkem_port: int, control_port: int):
        self.to = ("127.0.0.1", linkem_port)
        self.ctl_to = ("127.0.0.1", control_port)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
        self.sock.bind(("127.0.0.1", 0))
        self.ctl = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.ctl.settimeout(3.0)
        self.seq = 0

    def control(self, text: str) -> dict:
        self.ctl.sendto(text.encode(), self.ctl_to)
        reply = json.loads(self.ctl.recvfrom(65535)[0])
        assert reply["ok"], reply
        return reply

    def rtts(self, n: int, spacing_s: float = 0.01, tail_s: float = 0.4) -> np.ndarray:
        """Send n pings, spaced; return the round-trip times of those that came back."""
        sent, out = {}, []
        t_next = time.perf_counter()
        end = t_next + n * spacing_s + tail_s
        while (now := time.perf_counter()) < end:
            if len(sent) < n and now >= t_next:
                self.seq += 1
                sent[self.seq] = now
                self.sock.sendto(PING.pack(b"P", self.seq, now), self.to)
                t_next += spacing_s
            wait = max(0.0, min(t_next, end) - time.perf_counter())
            if select.select([self.sock], [], [], wait)[0]:
                data = self.sock.recv(2048)
                t = time.perf_counter()
                kind, seq, _ = PING.unpack(data)
                if kind == b"P" and seq in sent:
                    out.append(t - sent.pop(seq))
        return np.array(out)

    def blast(self, n: int, per_batch: int = 20, batch_s: float = 0.01) -> None:
        """n one-way datagrams, paced in small batches (n = 10,000 takes ~5 s)."""
        t_next = time.perf_counter()
        for i in range(n):
            if i % per_batch == 0:  # the proxy under test runs on wall time: pace on it too
                time.sleep(max(0.0, t_next - time.perf_counter()))
                t_next += batch_s
            self.sock.sendto(PING.pack(b"L", i, 0.0), self.to)

    def barrier(self, attempts: int = 10, timeout_s: float = 1.0) -> None:
        """Return once a ping sent now has come back. The proxy keeps order (no jitter, no
        reordering set) and the echo vehicle reads its socket in order, so everything sent
        before the ping has then arrived. A ping lost either way is sent again."""
        for _ in range(attempts):
            self.seq += 1
            self.sock.sendto(PING.pack(b"P", self.seq, 0.0), self.to)
            end = time.perf_counter() + timeout_s
            while (wait := end - time.perf_counter()) > 0 and select.select(
                    [self.sock], [], [], wait)[0]:
                kind, seq, _ = PING.unpack(self.sock.recv(2048))
                if kind == b"P" and seq == self.seq:
                    return
        raise AssertionError(f"no ping came back through linkem in {attempts} tries")

    def close(self):
        self.sock.close()
        self.ctl.close()


def read_json_line(proc: subprocess.Popen, timeout_s: float = 5.0) -> dict:
    if not select.select([proc.stdout], [], [], timeout_s)[0]:
        raise TimeoutError("no line from linkem")
    return json.loads(proc.stdout.readline())


@pytest.mark.udp
@pytest.mark.slow
def test_linkem_delay_loss_and_control_measured_from_outside():
    lport, vport, cport = free_udp_port(), free_udp_port(), free_udp_port()
    vehicle = EchoVehicle(vport)
    vehicle.start()
    proc = subprocess.Popen(
        formation_cmd("linkem", "--listen", f"udpin:127.0.0.1:{lport}",
                      "--to", f"udpout:127.0.0.1:{vport}", "--delay", "100ms", "--loss", "5%",
                      "--seed", "3", "--control", f"udpin:127.0.0.1:{cport}"),
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)})
    client = Client(lport, cport)
    try:
        line = proc.stdout.readline()
        assert line.startswith("linkem "), (line, proc.stderr.read() if proc.poll() else "")

        both = np.median(client.rtts(150))          # 100 ms each way
        client.control("set down delay 0")
        up_only = np.median(client.rtts(150))       # 100 ms on the way up only
        client.control("set delay 0")
        base = np.median(client.rtts(150))          # the same proxy, no delay
        added_one_way = up_only - base
        added_both = both - base
        print(f"\nlinkem delay: base RTT {base * 1e3:.2f} ms; up-only added "
              f"{added_one_way * 1e3:.2f} ms (set 100); both added {added_both * 1e3:.2f} ms "
              f"(set 2 x 100)")
        assert abs(added_one_way - 0.100) < 0.005
        assert abs(added_both - 0.200) < 0.010

        before = client.control("stats")["up"]
        client.blast(10_000)
        client.barrier()  # every datagram of the blast has arrived or been dropped
        after = client.control("stats")["up"]
        arrived = len(vehicle.loss_seqs)
        loss = 1.0 - arrived / 10_000
        submitted = after["submitted"] - before["submitted"]
        print(f"linkem loss: {arrived} of 10000 arrived, measured loss {loss * 100:.2f} % "
              f"(set 5 %); linkem saw {submitted} and dropped "
              f"{after['dropped'].get('loss', 0) - before['dropped'].get('loss', 0)}")
        assert abs(loss - 0.05) < 0.02

        client.control("cut")
        assert len(client.rtts(20, tail_s=0.2)) == 0
        cut_stats = client.control("stats")
        assert cut_stats["up"]["cut"] and cut_stats["up"]["dropped"]["cut"] >= 15
        client.control("restore")
        assert len(client.rtts(20, tail_s=0.2)) >= 14  # 5 % loss each way

        proc.send_signal(signal.SIGUSR1)
        stats = read_json_line(proc)
        assert stats["event"] == "stats" and stats["up"]["submitted"] >= 10_000
        proc.send_signal(signal.SIGTERM)
        final = read_json_line(proc)
        assert final["event"] == "final" and final["io"]["rx_client"] >= 10_000
        assert proc.wait(timeout=5) == 0
    finally:
        client.close()
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        vehicle.stop()


def test_linkem_bad_argument_names_the_option():
    r = subprocess.run(formation_cmd("linkem", "--listen", "udpin:127.0.0.1:9",
                                     "--to", "udpout:127.0.0.1:9", "--loss", "120%"),
                       cwd=ROOT, capture_output=True, text=True, timeout=30,
                       env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert r.returncode == 2
    assert "argument --loss" in r.stderr and "expected a percentage" in r.stderr


def test_connection_strings():
    assert parse_udp("udpin:0.0.0.0:14550", ("udpin", "udp"), "--listen") == ("0.0.0.0", 14550)
    for bad in ("udpout:127.0.0.1:1", "udpin:127.0.0.1", "tcp:127.0.0.1:5760", "udpin::99999"):
        with pytest.raises(SettingError, match="--listen: expected udpin:HOST:PORT"):
            parse_udp(bad, ("udpin", "udp"), "--listen")


def test_control_commands_without_sockets():
    emu = LinkEmulator(("127.0.0.1", 1), ("127.0.0.1", 2), LinkImpairment(LinkProfile()))
    assert emu.handle_command("set up delay 200ms", 0.0)["ok"]
    assert emu.link.up.params.delay_s == 0.2 and emu.link.down.params.delay_s == 0.0
    assert emu.handle_command("set burst 1%,25%", 0.0)["ok"]
    assert emu.link.down.params.burst.p_bad_to_good == 0.25
    assert emu.handle_command("cut down", 1.0)["ok"] and emu.link.down.is_cut
    assert not emu.link.up.is_cut
    assert emu.handle_command("restore", 2.0)["ok"] and not emu.link.down.is_cut
    bad = emu.handle_command("set loss lots", 0.0)
    assert not bad["ok"] and "expected a percentage" in bad["error"]
    assert not emu.handle_command("launch", 0.0)["ok"]
    stats = emu.handle_command("stats", 0.0)
    assert stats["up"]["submitted"] == 0 and "io" in stats


def test_clock_on_simulation_time():
    """With the vehicles' epoch and speed-up (what `formation run` passes), the proxy's clock
    reads their simulation time, so a profile's outages fall where `formation sim` puts them."""
    wall = [100.0]
    emu = LinkEmulator(("127.0.0.1", 1), ("127.0.0.1", 2), LinkImpairment(LinkProfile()),
                       clock=lambda: wall[0], clock_origin_s=42.0, speedup=4.0)
    assert emu.now_s() == 42.0
    wall[0] += 2.5
    assert emu.now_s() == 52.0
