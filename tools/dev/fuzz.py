"""Fuzz a live MAVLink endpoint with random and mutated datagrams (docs/security.md).

    python -m tools.dev.fuzz --target udpin:127.0.0.1:14561 --count 100000 --seed 1 \
        [--sysid 1] [--stats vehicle-stats.json] [--mode vehicle|gcs]

``--target`` names the datagram socket to send to (``udpin:``/``udpout:``/``udp:HOST:PORT``
are all read as "the socket at HOST:PORT": the vehicle's own ``--link``). Datagrams, from a
seeded ``numpy`` Generator (the same seed, the same datagrams):

- random bytes; valid frames truncated; one CRC byte flipped; the length byte changed;
  unknown message ids; every float field of every handled message set to NaN, +inf, -inf or
  3e38 in turn; out-of-range enums (modes, frames, commands, mission types); valid messages
  for another target system; and frames of the stateful messages that are invalid by
  construction, so none of them may change the vehicle's mode, attitude target, parameters or
  mission.

Pacing: after every ``--batch`` datagrams a pymavlink monitor (its own socket) sends TIMESYNC
and waits for the vehicle's answer: the vehicle has then drained everything before it (one
socket, FIFO), so nothing is lost in the kernel buffer and the run goes as fast as the vehicle
parses. At the end the monitor checks: the vehicle still answers, its mode is unchanged, roll
and pitch stayed within ``--max-attitude-change-deg`` of the start, and -- with ``--stats`` (the
file ``formation vehicle --stats-file`` writes) -- its framing counters grew by exactly what a
local :class:`~mission.framing.Framing` (the same parser) counts for the same datagrams, and no
setpoint or parameter write was accepted.

``--mode gcs``: the GCS talks over ``udpout:`` links, i.e. from an ephemeral local socket that
accepts datagrams from anyone; find it with ``ss -uanp | grep <gcs pid>`` and pass it as
``--target``; frames then claim ``--sysid`` (a vehicle's id), and the check is that the GCS
process ``--pid`` is still alive (the GCS keeps no counters a peer can read).
Exit status: 0 all checks passed, 1 a check failed, 2 bad usage.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import socket
import struct
import sys
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

from mission.endpoints import EndpointError, UdpEndpoint  # noqa: E402
from mission.framing import Framing  # noqa: E402
from mission.modes import Mode  # noqa: E402

CHECKED = ("rx_bad_crc", "rx_bad_data", "rx_unknown_id", "rx_truncated", "rx_malformed")
SPECIALS = (math.nan, math.inf, -math.inf, 3e38, -3e38)
CATEGORIES = ("random", "truncated", "bad_crc", "wrong_length", "unknown_id", "nonfinite",
              "out_of_range", "wrong_target", "invalid_stateful")


def _cl(target, cmd, *p):
    p = list(p) + [0.0] * (7 - len(p))
    return mavlink2.MAVLink_command_long_message(target, 1, cmd, 0, *p)


def stateful_templates(sysid: int, rng: np.random.Generator) -> list:
    """Messages addressed to ``sysid`` that are invalid by construction: no effect allowed."""
    bad_q = [float(rng.uniform(0.2, 0.9)), 0.0, 0.0, 0.0]  # norm far from 1
    nan = math.nan
    return [
        mavlink2.MAVLink_set_attitude_target_message(0, sysid, 1, 0, bad_q, 0, 0, 0, 0.5),
        mavlink2.MAVLink_set_attitude_target_message(0, sysid, 1, 0, [1, 0, 0, 0], 0, 0, 0,
                                                     float(rng.uniform(1.01, 1e6))),
        mavlink2.MAVLink_set_attitude_target_message(0, sysid, 1, 0b10000000, [1, 0, 0, 0],
                                                     0, 0, 0, 0.5),  # attitude ignored
        mavlink2.MAVLink_set_position_target_global_int_message(
            0, sysid, 1, 99, 0, 900000000, 0, 3000, 0, 0, 0, 0, 0, 0, 0, 0),
        mavlink2.MAVLink_set_position_target_global_int_message(
            0, sysid, 1, 6, 0, 312000000, 1215000000, nan, 0, 0, 0, 0, 0, 0, 0, 0),
        _cl(sysid, mavlink2.MAV_CMD_DO_SET_MODE, 1, float(rng.integers(16, 1000))),
        _cl(sysid, mavlink2.MAV_CMD_DO_SET_MODE, 1, nan),
        _cl(sysid, mavlink2.MAV_CMD_DO_SET_MODE, 0, Mode.LOITER),  # custom-mode flag missing
        _cl(sysid, mavlink2.MAV_CMD_COMPONENT_ARM_DISARM, 0, 0),  # disarm without force
        _cl(sysid, mavlink2.MAV_CMD_COMPONENT_ARM_DISARM, nan, 21196),
        _cl(sysid, mavlink2.MAV_CMD_DO_CHANGE_SPEED, 0, nan, nan),
        _cl(sysid, mavlink2.MAV_CMD_DO_CHANGE_SPEED, 0, float(rng.uniform(500, 1e9))),
        _cl(sysid, mavlink2.MAV_CMD_MISSION_START, nan, nan),  # no mission stored: denied
        _cl(sysid, mavlink2.MAV_CMD_DO_SET_HOME, 0, 0, 0, 0, nan, nan, nan),
        _cl(sysid, int(rng.integers(50000, 60000)), *rng.normal(0, 1e6, 7)),  # unknown cmd
        mavlink2.MAVLink_set_mode_message(sysid, 1, int(rng.integers(1000, 2 ** 31))),
        mavlink2.MAVLink_set_mode_message(sysid, 0, Mode.LOITER),
        mavlink2.MAVLink_param_set_message(sysid, 1, b"WP_RADIUS", nan, 9),
        mavlink2.MAVLink_param_set_message(sysid, 1, b"FS_SHORT_TIMEOUT",
                                           float(rng.uniform(61, 1e30)), 9),
        mavlink2.MAVLink_param_set_message(sysid, 1, b"SYSID_THISMAV", 7, 6),  # read-only
        mavlink2.MAVLink_param_set_message(sysid, 1, b"NO_SUCH_PARAM", 1, 9),
        mavlink2.MAVLink_mission_count_message(sysid, 1, 60000, 0),  # NO_SPACE
        mavlink2.MAVLink_mission_count_message(sysid, 1, 5, 77),  # unsupported type
        mavlink2.MAVLink_mission_item_int_message(sysid, 1, 3, 6, 16, 0, 1, nan, nan, nan, nan,
                                                  0, 0, nan, 0),  # stray item
        mavlink2.MAVLink_mission_set_current_message(sysid, 1, 999),
        mavlink2.MAVLink_request_data_stream_message(sysid, 1, 200, 0, 1),
        mavlink2.MAVLink_setup_signing_message(sysid, 1, [int(b) for b in rng.integers(
            0, 256, 32)], 1),  # refused: signing off and no --allow-setup-signing
    ]


def _retarget(msg, target: int):
    if hasattr(msg, "target_system"):
        msg.target_system = target
    return msg


def _float_fields(msg) -> list[tuple[str, int | None]]:
    out = []
    for name, ftype in zip(msg.fieldnames, msg.fieldtypes):
        if ftype not in ("float", "double"):
            continue
        value = getattr(msg, name)
        if isinstance(value, (list, tuple)):
            out.extend((name, i) for i in range(len(value)))
        else:
            out.append((name, None))
    return out


@dataclass
class Fuzzer:
    sysid: int
    seed: int
    packer: mavlink2.MAVLink = field(init=False)
    rng: np.random.Generator = field(init=False)
    sent: Counter = field(default_factory=Counter)

    def __post_init__(self):
        self.rng = np.random.default_rng(self.seed)
        self.packer = mavlink2.MAVLink(None, 255, 190)

    def pack(self, msg) -> bytes:
        try:
            buf = bytes(msg.pack(self.packer))
        except (struct.error, OverflowError, ValueError, TypeError) as exc:
            raise RuntimeError(f"fuzz template {msg.get_type()} does not pack: {exc}") from exc
        self.packer.seq = (self.packer.seq + 1) % 256
        return buf

    def _stateful(self) -> list:
        return stateful_templates(self.sysid, self.rng)

    def _valid_frame(self) -> bytes:
        tpl = self._stateful()
        return self.pack(tpl[int(self.rng.integers(len(tpl)))])

    def datagram(self) -> tuple[str, bytes]:
        r = self.rng
        cat = CATEGORIES[int(r.integers(len(CATEGORIES)))]
        if cat == "random":
            n = int(r.integers(1, 300))
            data = bytes(r.integers(0, 256, n, dtype=np.uint8))
        elif cat == "truncated":
            f = self._valid_frame()
            data = f[:int(r.integers(1, len(f)))]
        elif cat == "bad_crc":
            f = bytearray(self._valid_frame())
            crc_at = 10 + f[1]  # CRC follows the header (10) and the payload
            if len(f) < crc_at + 2:
                crc_at = len(f) - 2
            f[crc_at + int(r.integers(2))] ^= int(r.integers(1, 256))
            data = bytes(f)
        elif cat == "wrong_length":
            f = bytearray(self._valid_frame())
            f[1] = (f[1] + int(r.integers(1, 255))) % 256
            data = bytes(f)
        elif cat == "unknown_id":
            mid = int(r.integers(60000, 1 << 24))
            while mid in mavlink2.mavlink_map:
                mid = int(r.integers(60000, 1 << 24))
            payload = bytes(r.integers(0, 256, int(r.integers(1, 64)), dtype=np.uint8))
            hdr = struct.pack("<BBBBBBBHB", 0xFD, len(payload), 0, 0, 0, 255, 190,
                              mid & 0xFFFF, mid >> 16)
            data = hdr + payload + bytes(r.integers(0, 256, 2, dtype=np.uint8))
        elif cat == "nonfinite":
            tpl = self._stateful()
            msg = tpl[int(r.integers(len(tpl)))]
            fields = _float_fields(msg)
            if fields and self._nonfinite_is_safe(msg):
                name, idx = fields[int(r.integers(len(fields)))]
                value = SPECIALS[int(r.integers(len(SPECIALS)))]
                if idx is None:
                    setattr(msg, name, value)
                else:
                    arr = list(getattr(msg, name))
                    arr[idx] = value
                    setattr(msg, name, arr)
            else:
                _retarget(msg, (self.sysid % 250) + 1)
            data = self.pack(msg)
        elif cat == "out_of_range":
            msg = [mavlink2.MAVLink_set_mode_message(self.sysid, 1, 77),
                   _cl(self.sysid, mavlink2.MAV_CMD_DO_SET_MODE, 1, float(r.integers(16, 255))),
                   mavlink2.MAVLink_set_position_target_global_int_message(
                       0, self.sysid, 1, int(r.integers(12, 256)), 0, 0, 0, 0, 0, 0, 0, 0, 0,
                       0, 0, 0),
                   mavlink2.MAVLink_mission_count_message(self.sysid, 1, 3,
                                                          int(r.integers(3, 255))),
                   mavlink2.MAVLink_param_set_message(self.sysid, 1, b"FS_LONG_ACTN", 9, 6),
                   ][int(r.integers(5))]
            data = self.pack(msg)
        elif cat == "wrong_target":
            valid = [mavlink2.MAVLink_set_attitude_target_message(0, 0, 1, 7, [1, 0, 0, 0], 0,
                                                                  0, 0, 0.5),
                     _cl(0, mavlink2.MAV_CMD_NAV_RETURN_TO_LAUNCH),
                     _cl(0, mavlink2.MAV_CMD_DO_SET_MODE, 1, Mode.LOITER),
                     mavlink2.MAVLink_set_mode_message(0, 1, Mode.RTL),
                     mavlink2.MAVLink_param_set_message(0, 1, b"WP_RADIUS", 777, 9),
                     mavlink2.MAVLink_mission_clear_all_message(0, 1, 0),
                     mavlink2.MAVLink_mission_count_message(0, 1, 0, 0)]
            other = int(r.integers(1, 256))
            while other == self.sysid:
                other = int(r.integers(1, 256))
            data = self.pack(_retarget(valid[int(r.integers(len(valid)))], other))
        else:
            data = self._valid_frame()
        self.sent[cat] += 1
        return cat, data

    @staticmethod
    def _nonfinite_is_safe(msg) -> bool:
        """Setting one float to NaN/inf keeps these invalid (a NaN body rate would be 'unset')."""
        kind = msg.get_type()
        if kind == "SET_ATTITUDE_TARGET":
            q = msg.q
            return abs(math.sqrt(sum(c * c for c in q)) - 1) > 0.05 or msg.thrust > 1 \
                or msg.type_mask & 0b10000000
        return kind not in ("COMMAND_LONG",) or msg.command not in (
            mavlink2.MAV_CMD_DO_SET_HOME, mavlink2.MAV_CMD_MISSION_START)


class Monitor:
    """A pymavlink peer: heartbeats, TIMESYNC round trips, the vehicle's mode and attitude."""

    def __init__(self, host: str, port: int, sysid: int):
        from pymavlink import mavutil

        self.sysid = sysid
        self.conn = mavutil.mavlink_connection(f"udpout:{host}:{port}", source_system=255,
                                               source_component=191, dialect="ardupilotmega")
        self.last: dict[str, object] = {}
        self._ts = 0
        self.sync_timeouts = 0

    def pump(self, timeout_s: float = 0.0, want_ts: int | None = None) -> bool:
        """Read what arrived (for up to ``timeout_s``); True once TIMESYNC ``want_ts`` is back."""
        end = time.monotonic() + timeout_s
        while True:
            left = end - time.monotonic()
            m = self.conn.recv_match(blocking=left > 0, timeout=max(0.001, left))
            if m is None:
                if time.monotonic() >= end:
                    return False
                continue
            if m.get_srcSystem() != self.sysid:
                continue
            self.last[m.get_type()] = m
            if want_ts is not None and m.get_type() == "TIMESYNC" and m.ts1 == want_ts:
                return True

    def beat(self) -> None:
        self.conn.mav.heartbeat_send(6, 8, 0, 0, 4)

    def sync(self, timeout_s: float = 3.0) -> bool:
        self._ts += 1
        ts = 10 ** 15 + self._ts
        self.conn.mav.timesync_send(0, ts)
        ok = self.pump(timeout_s, ts)
        if not ok:
            self.sync_timeouts += 1
        return ok

    def wait_state(self, timeout_s: float = 5.0) -> bool:
        self.beat()
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            self.pump(0.2)
            if "HEARTBEAT" in self.last and "ATTITUDE" in self.last:
                return True
            self.beat()
        return False


def _target(conn: str) -> tuple[str, int]:
    try:
        return UdpEndpoint.parse(conn).address
    except EndpointError as exc:
        raise ValueError(f"--target: {exc}") from None


def _read_stats(path: Path | None) -> dict:
    if path is None:
        return {}
    for _ in range(50):
        try:
            return json.loads(path.read_text())
        except (OSError, ValueError):
            time.sleep(0.1)
    return {}


def run_fuzz(target: str, count: int, seed: int, sysid: int = 1, stats: Path | None = None,
             batch: int = 250, mode: str = "vehicle", pid: int | None = None,
             max_attitude_change_deg: float = 3.0, out=sys.stdout) -> dict:
    """Send ``count`` datagrams; returns a result dict with ``ok`` and the numbers."""
    host, port = _target(target)
    fz = Fuzzer(sysid, seed)
    reference = Framing(sysid, 1, lambda b: None)
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 16)
    result: dict = {"ok": True, "failures": [], "sent": 0}
    mon = Monitor(host, port, sysid) if mode == "vehicle" else None
    if mon is not None and not mon.wait_state():
        return {"ok": False, "failures": ["the vehicle does not answer before fuzzing"]}
    if mon is not None:
        mon.sync()
        time.sleep(1.1)  # the stats file is written once a second
    before = _read_stats(stats)
    start = {k: (mon.last[k] if mon else None) for k in ("HEARTBEAT", "ATTITUDE")}
    t0 = time.monotonic()
    next_beat = t0
    for i in range(count):
        _cat, data = fz.datagram()
        reference.parse(data, "fuzz")
        try:
            sock.sendto(data, (host, port))
        except OSError:
            pass
        result["sent"] += 1
        if mon is not None and (i + 1) % batch == 0:
            mon.sync()
            if time.monotonic() >= next_beat:
                mon.beat()
                next_beat = time.monotonic() + 1.0
        elif mon is None and (i + 1) % batch == 0:
            time.sleep(0.001)
    wall = time.monotonic() - t0
    result["wall_s"] = round(wall, 2)
    result["rate_per_s"] = round(count / wall) if wall > 0 else None
    result["sent_by_category"] = dict(fz.sent)
    result["expected"] = {k: int(reference.counters[k]) for k in CHECKED}
    result["expected"]["rx_ok"] = int(reference.counters["rx_ok"])
    if mon is None:
        alive = pid is None or _alive(pid)
        if not alive:
            result["ok"] = False
            result["failures"].append(f"process {pid} is gone")
        print(json.dumps(result), file=out)
        return result
    if not mon.sync(5.0) or not mon.wait_state():
        result["ok"] = False
        result["failures"].append("the vehicle stopped answering")
    mon.pump(0.5)
    hb0, hb1 = start["HEARTBEAT"], mon.last.get("HEARTBEAT")
    if hb1 is None or hb1.custom_mode != hb0.custom_mode or \
            (hb1.base_mode & 128) != (hb0.base_mode & 128):
        result["ok"] = False
        result["failures"].append(f"mode/arming changed: {hb0} -> {hb1}")
    att0, att1 = start["ATTITUDE"], mon.last.get("ATTITUDE")
    if att1 is not None:
        droll = math.degrees(abs(att1.roll - att0.roll))
        dpitch = math.degrees(abs(att1.pitch - att0.pitch))
        result["attitude_change_deg"] = [round(droll, 2), round(dpitch, 2)]
        if max(droll, dpitch) > max_attitude_change_deg:
            result["ok"] = False
            result["failures"].append(f"attitude changed by {droll:.1f}/{dpitch:.1f} deg")
    result["sync_timeouts"] = mon.sync_timeouts
    if stats is not None:
        time.sleep(1.2)
        after = _read_stats(stats)
        got = {k: after.get(k, 0) - before.get(k, 0) for k in CHECKED}
        result["got"] = got
        for k in CHECKED:
            if got[k] != result["expected"][k]:
                result["ok"] = False
                result["failures"].append(f"{k}: vehicle counted {got[k]}, "
                                          f"expected {result['expected'][k]}")
        for k in ("setpoint_ok", "param_set_ok"):
            d = after.get(k, 0) - before.get(k, 0)
            if d:
                result["ok"] = False
                result["failures"].append(f"{k} grew by {d}")
        result["handler_rejections"] = {
            k: after.get(k, 0) - before.get(k, 0)
            for k in ("rx_wrong_target", "setpoint_rejected", "command_denied",
                      "command_unsupported", "mission_rejected", "param_set_rejected",
                      "setup_signing_rejected", "rx_handler_error")}
        if after.get("mode") != before.get("mode"):
            result["ok"] = False
            result["failures"].append(f"mode {before.get('mode')} -> {after.get('mode')}")
    mon.conn.close()
    sock.close()
    print(json.dumps(result), file=out)
    return result


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
        return True
    except OSError:
        return False


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.dev.fuzz", description=__doc__.split("\n")[0])
    p.add_argument("--target", required=True, help="udpin:HOST:PORT of the vehicle (or GCS)")
    p.add_argument("--count", type=int, default=100000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--sysid", type=int, default=1, help="the vehicle's system id")
    p.add_argument("--stats", type=Path, help="the vehicle's --stats-file, for counter checks")
    p.add_argument("--batch", type=int, default=250, help="datagrams between TIMESYNC syncs")
    p.add_argument("--mode", choices=("vehicle", "gcs"), default="vehicle")
    p.add_argument("--pid", type=int, help="--mode gcs: the GCS process to check is alive")
    p.add_argument("--max-attitude-change-deg", type=float, default=3.0)
    args = p.parse_args(argv)
    if args.count < 1 or args.batch < 1:
        print("tools.dev.fuzz: --count and --batch must be positive", file=sys.stderr)
        return 2
    try:
        res = run_fuzz(args.target, args.count, args.seed, args.sysid, args.stats, args.batch,
                       args.mode, args.pid, args.max_attitude_change_deg)
    except ValueError as exc:
        print(f"tools.dev.fuzz: {exc}", file=sys.stderr)
        return 2
    for f in res.get("failures", []):
        print(f"FAIL: {f}", file=sys.stderr)
    return 0 if res.get("ok") else 1


if __name__ == "__main__":
    sys.exit(main())
