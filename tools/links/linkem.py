"""`formation linkem`: a UDP proxy that impairs a MAVLink link (tools/runtime/impairment.py's model).

    GCS / MAVProxy  --->  --listen udpin:H:P  [linkem]  socket  --->  --to udpout:H:P  vehicle
                    <---      (down impairment)                (up impairment)    <---

Datagrams from the client to the vehicle go through the ``up`` impairment, the vehicle's replies
through ``down``. The client is whoever last sent to the listen address (as pymavlink's udpin).
One thread, one select loop; ``time.monotonic()`` is read here and passed to the model, whose
outage times count from the proxy's start.

Runtime control (``--control udpin:127.0.0.1:PORT``): UDP text commands, one per datagram, each
answered with one JSON line: ``cut [up|down|both]``, ``restore [up|down|both]``,
``set [up|down|both] SETTING VALUE`` (settings as the options: delay, jitter, loss, burst,
duplicate, reorder, rate, outage), ``stats``, ``help``. SIGUSR1 prints a stats line to stdout;
SIGINT / SIGTERM stop it after a final stats line.
"""

from __future__ import annotations

import argparse
import json
import math
import select
import signal
import socket
import sys
import time
from typing import Any, TextIO

from mission.cliargs import add_flight_args
from mission.configio import ConfigError
from mission.endpoints import EndpointError, UdpEndpoint

from tools.runtime.impairment import (SETTINGS, LinkImpairment, LinkProfile, SettingError, load_link_profiles,
                         parse_setting)

MAX_DATAGRAM = 65535
RX_BURST = 256            # datagrams read per socket per loop turn
MAX_IN_FLIGHT = 50_000    # per direction
IDLE_S = 0.5
RCVBUF = 4 << 20


def parse_udp(text: str, kinds: tuple[str, ...], option: str) -> tuple[str, int]:
    """``udpin:127.0.0.1:14550`` -> ("127.0.0.1", 14550), the prefix being one of ``kinds``."""
    try:
        return UdpEndpoint.parse(text, kinds).address
    except EndpointError as exc:
        raise SettingError(f"{option}: {exc}") from None


class LinkEmulator:
    """The proxy: sockets open in :meth:`start`; :meth:`serve` runs until ``stop()``."""

    def __init__(self, listen: tuple[str, int], to: tuple[str, int], link: LinkImpairment,
                 control: tuple[str, int] | None = None, out: TextIO = sys.stdout,
                 clock=time.monotonic, clock_origin_s: float = 0.0, speedup: float = 1.0):
        self.listen_addr, self.to_addr, self.control_addr = listen, to, control
        self.link = link
        self.out = out
        self.clock = clock
        self.t0 = clock()
        # the model's time base: clock_origin_s + speedup * (wall seconds since start); with
        # the vehicles' simulation time at start and their speed-up, a profile's delays and
        # outages are in simulation time, as in `formation sim`
        self.clock_origin_s = clock_origin_s
        self.speedup = speedup
        self.client: tuple[str, int] | None = None
        self.io = {"rx_client": 0, "rx_vehicle": 0, "no_client": 0, "send_errors": 0,
                   "control_commands": 0}
        self._socks: dict[str, socket.socket] = {}
        self._wake_r = self._wake_w = None
        self._stop = False
        self._want_stats = False

    def now_s(self) -> float:
        return self.clock_origin_s + self.speedup * (self.clock() - self.t0)

    def _udp(self, bind: tuple[str, int] | None) -> socket.socket:
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RCVBUF)
        except OSError:
            pass
        if bind is not None:
            s.bind(bind)
        s.setblocking(False)
        return s

    def start(self) -> None:
        try:
            self._socks["client"] = self._udp(self.listen_addr)
            self._socks["vehicle"] = self._udp(None)
            self.to_addr = (socket.gethostbyname(self.to_addr[0]), self.to_addr[1])
            if self.control_addr is not None:
                self._socks["control"] = self._udp(self.control_addr)
        except OSError:
            self.close()
            raise
        self._wake_r, self._wake_w = socket.socketpair()
        for s in (self._wake_r, self._wake_w):
            s.setblocking(False)
        self.t0 = self.clock()

    def close(self) -> None:
        for s in list(self._socks.values()) + [self._wake_r, self._wake_w]:
            if s is not None:
                s.close()
        self._socks.clear()
        self._wake_r = self._wake_w = None

    def wakeup_fd(self) -> int:
        """For ``signal.set_wakeup_fd``: a signal wakes the select loop at once."""
        return self._wake_w.fileno()

    def stop(self) -> None:
        self._stop = True

    def request_stats(self) -> None:
        self._want_stats = True

    # --- the loop -------------------------------------------------------------------------
    def serve(self) -> None:
        by_fd = {s.fileno(): name for name, s in self._socks.items()}
        rlist = list(self._socks.values()) + [self._wake_r]
        while not self._stop:
            now = self.now_s()
            nxt = [t for t in (self.link.up.next_due_s(), self.link.down.next_due_s())
                   if t is not None]
            timeout = min([IDLE_S] + [max(0.0, t - now) for t in nxt])
            try:
                ready, _, _ = select.select(rlist, [], [], timeout)
            except InterruptedError:
                ready = []
            for s in ready:
                if s is self._wake_r:
                    self._drain_wakeups()
                else:
                    self._receive(by_fd[s.fileno()], s)
            self._deliver(self.now_s())
            if self._want_stats:
                self._want_stats = False
                self.print_stats("stats")

    def _drain_wakeups(self) -> None:
        try:
            while self._wake_r.recv(512):
                pass
        except BlockingIOError:
            pass

    def _receive(self, name: str, s: socket.socket) -> None:
        for _ in range(RX_BURST):
            try:
                data, addr = s.recvfrom(MAX_DATAGRAM)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:  # e.g. ICMP port unreachable reported on a later recv
                self.io["send_errors"] += 1
                continue
            now = self.now_s()
            if name == "client":
                self.client = addr
                self.io["rx_client"] += 1
                self.link.up.submit(data, now)
            elif name == "vehicle":
                self.io["rx_vehicle"] += 1
                self.link.down.submit(data, now)
            else:
                self.io["control_commands"] += 1
                reply = self.handle_command(data.decode("utf-8", "replace"), now)
                self._send(s, (json.dumps(reply) + "\n").encode(), addr)

    def _send(self, s: socket.socket, data: bytes, addr) -> None:
        try:
            s.sendto(data, addr)
        except OSError:
            self.io["send_errors"] += 1

    def _deliver(self, now: float) -> None:
        vehicle = self._socks["vehicle"]
        for d in self.link.up.due(now):
            self._send(vehicle, d, self.to_addr)
        down = self.link.down.due(now)
        if down and self.client is None:
            self.io["no_client"] += len(down)
            return
        client = self._socks["client"]
        for d in down:
            self._send(client, d, self.client)

    # --- control --------------------------------------------------------------------------
    def stats(self) -> dict[str, Any]:
        return {"t_s": round(self.now_s(), 6),
                "client": f"{self.client[0]}:{self.client[1]}" if self.client else None,
                **self.link.stats(), "io": dict(self.io)}

    def print_stats(self, event: str) -> None:
        print(json.dumps({"event": event, **self.stats()}), file=self.out, flush=True)

    def handle_command(self, text: str, now_s: float) -> dict[str, Any]:
        """One control command -> its JSON reply (``ok`` false with ``error`` when refused)."""
        words = text.split()
        if not words:
            return {"ok": False, "error": "empty command; try help"}
        cmd, rest = words[0].lower(), words[1:]
        which = "both"
        if rest and rest[0] in ("up", "down", "both"):
            which, rest = rest[0], rest[1:]
        try:
            if cmd == "stats" and not rest:
                return {"ok": True, **self.stats()}
            if cmd in ("cut", "restore") and not rest:
                getattr(self.link, cmd)(now_s, which)
                return {"ok": True, "cmd": cmd, "direction": which, "t_s": round(now_s, 6)}
            if cmd == "set" and len(rest) == 2:
                changes = parse_setting(rest[0].lower(), rest[1])
                self.link.update(which, **changes)
                return {"ok": True, "cmd": "set", "direction": which, "setting": rest[0],
                        "value": rest[1]}
            if cmd == "help":
                return {"ok": True, "commands": [
                    "cut [up|down|both]", "restore [up|down|both]",
                    f"set [up|down|both] {{{'|'.join(SETTINGS)}}} VALUE", "stats", "help"]}
        except (SettingError, ValueError) as exc:
            return {"ok": False, "error": str(exc)}
        return {"ok": False, "error": f"unknown command {text.strip()!r}; try help"}


# --- CLI ----------------------------------------------------------------------------------
def _typed(name: str):
    """argparse ``type=`` for a setting: a SettingError becomes "argument --X: <expected>"."""
    def conv(text: str):
        try:
            return parse_setting(name, text)
        except SettingError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    conv.__name__ = name
    return conv


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "linkem", help="UDP proxy that adds latency, loss, bursts, outages to a MAVLink link",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Impair a MAVLink UDP link, as tc netem would, between a GCS and a vehicle.\n"
                    "Point the GCS at --listen; linkem forwards to --to. 'up' = GCS -> vehicle,\n"
                    "'down' = vehicle -> GCS. Options apply to both directions and override a\n"
                    "--profile's values; use the control socket for per-direction changes.",
        epilog="""values:
  durations 100ms, 1.5s, 250us (or 0); percentages 5% or fractions 0.05; rates 64kbit,
  1mbit, 9600bit (SI, bits per second); outage START+DURATION, e.g. 120s+30s, counted from
  linkem's start (repeatable).
  --burst P,R[,K,H]: Gilbert-Elliott chain stepped per datagram. P = P(good -> bad),
  R = P(bad -> good), K = P(delivered | good) (default 100%), H = P(delivered | bad)
  (default 0%). Mean loss = P/(P+R) with the defaults, mean burst 1/R datagrams:
  --burst 1.3%,25% loses ~5% in bursts of ~4.
  Jitter is uniform in [-J, +J] around the delay (clamped at 0) and keeps datagram order;
  --reorder holds a datagram back 50 ms more so later ones overtake it.

control socket (--control udpin:127.0.0.1:PORT), one text command per datagram, JSON reply:
  cut [up|down|both]   restore [up|down|both]   stats   help
  set [up|down|both] delay|jitter|loss|burst|duplicate|reorder|rate|outage VALUE
  (burst/rate/outage accept 'off'). SIGUSR1 prints stats; SIGINT/SIGTERM stop with a final
  stats line. Example:
  formation linkem --listen udpin:127.0.0.1:14600 --to udpout:127.0.0.1:14563 \\
      --delay 100ms --jitter 10ms --loss 5% --control udpin:127.0.0.1:14700
  echo 'set up loss 20%' | nc -u -w1 127.0.0.1 14700""")
    p.add_argument("--listen", required=True, metavar="CONN",
                   help="where the GCS side sends: udpin:HOST:PORT")
    p.add_argument("--to", required=True, metavar="CONN", help="the vehicle: udpout:HOST:PORT")
    p.add_argument("--delay", type=_typed("delay"), metavar="T", help="one-way latency, e.g. 100ms")
    p.add_argument("--jitter", type=_typed("jitter"), metavar="T",
                   help="uniform jitter half-width, e.g. 20ms")
    p.add_argument("--loss", type=_typed("loss"), metavar="PCT", help="Bernoulli loss, e.g. 5%%")
    p.add_argument("--burst", type=_typed("burst"), metavar="P,R[,K,H]",
                   help="Gilbert-Elliott burst loss (see below)")
    p.add_argument("--duplicate", type=_typed("duplicate"), metavar="PCT",
                   help="duplication probability")
    p.add_argument("--reorder", type=_typed("reorder"), metavar="PCT",
                   help="probability a datagram is held back and overtaken")
    p.add_argument("--rate", type=_typed("rate"), metavar="RATE",
                   help="bandwidth limit, e.g. 64kbit (queue of 100 datagrams, tail drop)")
    p.add_argument("--outage", type=_typed("outage"), action="append", metavar="START+DUR",
                   help="scheduled outage, e.g. 120s+30s (repeatable)")
    p.add_argument("--profile", metavar="FILE",
                   help="link profile YAML (config/links/NAME.yaml or a name such as burst)")
    p.add_argument("--sysid", type=int, help="use the profile's entry for this aircraft")
    p.add_argument("--control", metavar="CONN", help="control socket: udpin:HOST:PORT")
    add_flight_args(p, "seed", "speedup")  # delays and outages in simulation time
    p.add_argument("--sim-epoch", type=float, metavar="UNIX_S",
                   help="the wall time (Unix seconds) at which the vehicles' simulation time was "
                        "0: the proxy's clock then reads simulation time (`formation run` passes "
                        "it, so outages fall where `formation sim` puts them); default: the "
                        "proxy's clock starts at 0")
    p.set_defaults(func=run)
    return p


def build_link(args) -> LinkImpairment:
    profile = (load_link_profiles(args.profile).for_sysid(args.sysid) if args.profile
               else LinkProfile())
    changes: dict[str, Any] = {}
    for name in SETTINGS:
        value = getattr(args, name)
        if name == "outage" and value:
            changes["outages_s"] = tuple(w for v in value for w in v["outages_s"])
        elif value is not None and name != "outage":
            changes.update(value)
    profile = LinkProfile(profile.up.with_changes(**changes), profile.down.with_changes(**changes))
    return LinkImpairment(profile, args.seed, args.sysid or 0, max_in_flight=MAX_IN_FLIGHT)


def run(args) -> int:
    try:
        listen = parse_udp(args.listen, ("udpin", "udp"), "--listen")
        to = parse_udp(args.to, ("udpout",), "--to")
        control = parse_udp(args.control, ("udpin", "udp"), "--control") if args.control else None
        link = build_link(args)
    except ConfigError:  # tools.cli prints it with the file and key
        raise
    except (SettingError, ValueError) as exc:
        print(f"formation linkem: {exc}", file=sys.stderr)
        return 2
    if not (args.speedup > 0.0 and math.isfinite(args.speedup)):
        print(f"formation linkem: --speedup: expected a positive number, got {args.speedup}",
              file=sys.stderr)
        return 2
    emu = LinkEmulator(listen, to, link, control, speedup=args.speedup)
    try:
        if args.sim_epoch is not None:
            emu.clock_origin_s = args.speedup * (time.time() - args.sim_epoch)
        emu.start()
    except OSError as exc:
        print(f"formation linkem: cannot open sockets ({exc.strerror})", file=sys.stderr)
        return 1
    old = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGUSR1)}
    old_wake = signal.set_wakeup_fd(emu.wakeup_fd(), warn_on_full_buffer=False)
    signal.signal(signal.SIGINT, lambda *_: emu.stop())
    signal.signal(signal.SIGTERM, lambda *_: emu.stop())
    signal.signal(signal.SIGUSR1, lambda *_: emu.request_stats())
    print(f"linkem listen={args.listen} to={args.to} control={args.control or '-'} "
          f"seed={args.seed}", flush=True)
    try:
        emu.serve()
    finally:
        signal.set_wakeup_fd(old_wake)
        for sig, handler in old.items():
            signal.signal(sig, handler)
        emu.print_stats("final")
        emu.close()
    return 0
