"""MAVLink 2 signing (docs/security.md): keys, the vehicle's gate, replay window, SETUP_SIGNING, GCS links.

In lockstep: a vehicle with a key, fed frames packed by pymavlink with the right key, another
key, no key, or replayed; what took effect is read from the vehicle, what was refused from its
counters. Keys never show in repr, errors or argparse output.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import time

import pytest

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

from gcs.link import Link  # noqa: E402
from mission.signing import (ENV_KEY, SigningKey, SigningKeyError, key_from_args,  # noqa: E402
                             key_from_bytes, key_from_file, key_from_passphrase, wall_timestamp)
from tests.lockstep import Client  # noqa: E402
from tests.udp_helpers import ROOT  # noqa: E402
from mission.modes import Mode  # noqa: E402
from vehicle_sim.config import load_settings  # noqa: E402
from vehicle_sim.vehicle import Vehicle, VehicleSpec  # noqa: E402

PASS = "correct-horse-battery-staple"  # MAVProxy takes one word: no spaces
KEY = key_from_passphrase(PASS)
OTHER = key_from_passphrase("not the key")
T0 = 1.8e9  # a fixed Unix time for the signing clocks (2027)


class Signer:
    """A client packer signing with ``key`` (None: unsigned) on signing link ``link_id``."""

    def __init__(self, key: SigningKey | None, link_id: int = 7, sysid: int = 255,
                 compid: int = 190, t_s: float = T0):
        self.mav = mavlink2.MAVLink(None, sysid, compid)
        if key is not None:
            self.mav.signing.secret_key = key.secret
            self.mav.signing.sign_outgoing = True
            self.mav.signing.link_id = link_id
            self.mav.signing.timestamp = wall_timestamp(t_s)

    def pack(self, msg) -> bytes:
        buf = bytes(msg.pack(self.mav))
        self.mav.seq = (self.mav.seq + 1) % 256
        return buf


class Rig:
    def __init__(self, key=KEY, allow_setup_signing=False):
        self.clock = {"t": T0}
        self.client = Client()
        self.client.parser.signing.secret_key = KEY.secret  # to verify what the vehicle signs
        self.v = Vehicle(VehicleSpec(sysid=1), load_settings(), self.client.feed,
                         signing_key=key, allow_setup_signing=allow_setup_signing,
                         signing_clock=lambda: self.clock["t"])
        self.v.start()

    def send(self, signer: Signer, msg, peer=("127.0.0.1", 14550)) -> bytes:
        frame = signer.pack(msg)
        self.v.receive(frame, peer)
        return frame

    def rx(self, name: str) -> int:
        return self.v.rx_counters().get(name, 0)


def set_mode(mode: int):
    return mavlink2.MAVLink_command_long_message(1, 1, mavlink2.MAV_CMD_DO_SET_MODE, 0,
                                                 mavlink2.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
                                                 mode, 0, 0, 0, 0, 0)


def force_disarm():
    return mavlink2.MAVLink_command_long_message(1, 1, mavlink2.MAV_CMD_COMPONENT_ARM_DISARM, 0,
                                                 0, 21196, 0, 0, 0, 0, 0)


def level_setpoint():
    return mavlink2.MAVLink_set_attitude_target_message(0, 1, 1, 0b111, [1, 0, 0, 0], 0, 0, 0, 0.6)


def param_set(name: str, value: float):
    return mavlink2.MAVLink_param_set_message(1, 1, name.encode(), value,
                                              mavlink2.MAV_PARAM_TYPE_REAL32)


def mission_count(n: int = 0):
    return mavlink2.MAVLink_mission_count_message(1, 1, n, 0)


# --- keys ------------------------------------------------------------------------------------

def test_passphrase_hashes_as_mavproxy_does():
    from MAVProxy.modules.mavproxy_signing import SigningModule

    assert KEY.secret == SigningModule.passphrase_to_key(None, PASS)
    assert KEY.secret == hashlib.sha256(PASS.encode("ascii")).digest()


def test_key_files_raw_and_hex(tmp_path):
    raw = tmp_path / "raw.key"
    raw.write_bytes(KEY.secret)
    hexf = tmp_path / "hex.key"
    hexf.write_text(KEY.hex().upper() + "\n")
    assert key_from_file(raw).secret == KEY.secret == key_from_file(hexf).secret
    bad = tmp_path / "bad.key"
    bad.write_text(KEY.hex()[:60])
    with pytest.raises(SigningKeyError) as exc:
        key_from_file(bad)
    assert KEY.hex()[:60] not in str(exc.value)
    with pytest.raises(SigningKeyError):
        key_from_args(str(raw), PASS)
    assert key_from_args(None, None, {ENV_KEY: KEY.hex()}).secret == KEY.secret
    assert key_from_args(None, None, {}) is None
    with pytest.raises(SigningKeyError):
        key_from_bytes(b"\x00" * 31, "test")


def test_key_never_in_repr_or_str():
    for text in (repr(KEY), str(KEY), repr([KEY]), f"{KEY}"):
        assert KEY.hex() not in text and PASS not in text and str(KEY.secret) not in text


# --- the vehicle's gate ----------------------------------------------------------------------

def test_unsigned_and_wrongly_signed_commands_setpoints_writes_rejected_per_reason():
    r = Rig()
    wp_radius = r.v.params.value("WP_RADIUS")
    for signer, reason in ((Signer(None), "rx_unsigned"), (Signer(OTHER), "rx_bad_signature")):
        for msg in (set_mode(Mode.LOITER.value), force_disarm(), level_setpoint(),
                    param_set("WP_RADIUS", 900.0), mission_count(0),
                    mavlink2.MAVLink_mission_clear_all_message(1, 1, 0)):
            r.send(signer, msg)
        assert r.rx(reason) == 6, r.v.rx_counters()
    r.v.step()
    assert r.v.mode == Mode.GUIDED and r.v.armed
    assert r.v.autopilot.attitude_target is None
    assert r.v.params.value("WP_RADIUS") == wp_radius
    assert r.rx("setpoint_ok") == 0 and r.rx("param_set_ok") == 0
    assert r.rx("rx_rejected_signing") == 12
    assert not r.client.of_type("COMMAND_ACK")  # refused before any handler: no ACK at all


def test_signed_with_the_key_commands_and_everything_sent_is_signed():
    r = Rig()
    good = Signer(KEY)
    r.send(good, set_mode(Mode.LOITER.value))
    assert r.v.mode == Mode.LOITER
    r.send(good, param_set("WP_RADIUS", 900.0))
    assert r.v.params.value("WP_RADIUS") == 900.0
    r.send(good, set_mode(Mode.GUIDED.value))
    r.send(good, level_setpoint())
    assert r.rx("setpoint_ok") == 1
    r.v.step()
    acks = r.client.of_type("COMMAND_ACK")
    assert acks and all(a.get_signed() for a in acks)  # checked against KEY by the client
    assert all(m.get_signed() for m in r.client.received)
    assert r.rx("rx_rejected_signing") == 0


def test_heartbeat_adsb_radio_status_accepted_unsigned():
    r = Rig()
    unsigned = Signer(None)
    before = r.rx("rx_ok")
    r.send(unsigned, mavlink2.MAVLink_heartbeat_message(6, 8, 0, 0, 4, 3))
    r.send(unsigned, mavlink2.MAVLink_adsb_vehicle_message(
        0xABC, 312000000, 1215000000, 0, 3000000, 0, 0, 0, b"TFC1", 0, 1, 0, 0))
    r.send(unsigned, mavlink2.MAVLink_radio_status_message(200, 180, 90, 10, 10, 0, 0))
    r.send(Signer(OTHER), mavlink2.MAVLink_heartbeat_message(6, 8, 0, 0, 4, 3))
    assert r.rx("rx_ok") == before + 4
    assert r.rx("rx_rejected_signing") == 0


def test_replay_rejected_on_any_peer_stream_timestamps_shared():
    r = Rig()
    good = Signer(KEY)
    frame = r.send(good, set_mode(Mode.LOITER.value), peer=("127.0.0.1", 1))
    assert r.v.mode == Mode.LOITER
    r.send(good, set_mode(Mode.GUIDED.value), peer=("127.0.0.1", 1))
    for peer in (("127.0.0.1", 1), ("10.0.0.9", 2)):  # the same frame from elsewhere
        r.v.receive(frame, peer)
    assert r.v.mode == Mode.GUIDED
    assert r.rx("rx_replay") == 2


def test_one_minute_window_for_a_new_stream():
    r = Rig()
    stale = Signer(KEY, link_id=20, t_s=T0 - 120.0)
    r.send(stale, set_mode(Mode.LOITER.value))
    assert r.v.mode == Mode.GUIDED and r.rx("rx_replay") == 1
    recent = Signer(KEY, link_id=21, t_s=T0 - 30.0)
    r.send(recent, set_mode(Mode.LOITER.value))
    assert r.v.mode == Mode.LOITER


def test_streams_are_per_link_id_sysid_compid():
    r = Rig()
    a = Signer(KEY, link_id=1, t_s=T0 + 10)  # later clock
    b = Signer(KEY, link_id=2, t_s=T0)  # earlier, but another stream
    r.send(a, set_mode(Mode.LOITER.value))
    r.send(b, set_mode(Mode.RTL.value))
    assert r.v.mode == Mode.RTL
    c = Signer(KEY, link_id=1, compid=191, t_s=T0)
    r.send(c, set_mode(Mode.CIRCLE.value))
    assert r.v.mode == Mode.CIRCLE


def test_forged_future_timestamp_does_not_lock_out_the_key_holder():
    """pymavlink stores a stream timestamp before comparing signatures; ours compares first."""
    r = Rig()
    forger = Signer(OTHER, link_id=7, t_s=T0 + 86400 * 365)
    r.send(forger, set_mode(Mode.RTL.value))
    assert r.rx("rx_bad_signature") == 1
    r.send(Signer(KEY, link_id=7), set_mode(Mode.LOITER.value))
    assert r.v.mode == Mode.LOITER


def test_truncated_signature_block_and_flipped_bits():
    r = Rig()
    frame = Signer(KEY).pack(set_mode(Mode.LOITER.value))
    r.v.receive(frame[:-3], "p")  # truncated signature: partial frame
    flipped = bytearray(frame)
    flipped[-1] ^= 0x40
    r.v.receive(bytes(flipped), "p")
    assert r.v.mode == Mode.GUIDED
    assert r.rx("rx_truncated") == 1 and r.rx("rx_bad_signature") == 1


# --- SETUP_SIGNING ----------------------------------------------------------------------------

def setup_signing(key: bytes, ts: int = 0):
    return mavlink2.MAVLink_setup_signing_message(1, 1, list(key), ts)


def test_setup_signing_only_when_signed_with_the_current_key():
    r = Rig()
    r.send(Signer(None), setup_signing(OTHER.secret, 1))
    r.send(Signer(OTHER), setup_signing(OTHER.secret, 1))
    assert r.v.framing.signing.key.secret == KEY.secret
    r.send(Signer(KEY), setup_signing(OTHER.secret, wall_timestamp(T0)))
    assert r.v.framing.signing.key.secret == OTHER.secret
    r.send(Signer(KEY, link_id=9), set_mode(Mode.LOITER.value))
    assert r.v.mode == Mode.GUIDED  # the old key no longer works
    r.send(Signer(OTHER, link_id=9), set_mode(Mode.LOITER.value))
    assert r.v.mode == Mode.LOITER
    r.send(Signer(OTHER, link_id=9, t_s=T0 + 1), setup_signing(bytes(32), 0))  # zero: off
    assert not r.v.framing.signing_required
    r.send(Signer(None), set_mode(Mode.RTL.value))
    assert r.v.mode == Mode.RTL


def test_setup_signing_with_signing_off_needs_allow_setup_signing():
    r = Rig(key=None)
    r.send(Signer(None), setup_signing(KEY.secret, wall_timestamp(T0)))
    assert not r.v.framing.signing_required and r.rx("setup_signing_rejected") == 1
    r = Rig(key=None, allow_setup_signing=True)
    r.send(Signer(None), setup_signing(KEY.secret, wall_timestamp(T0)))
    assert r.v.framing.signing_required
    r.send(Signer(None), set_mode(Mode.LOITER.value))
    assert r.v.mode == Mode.GUIDED and r.rx("rx_unsigned") == 1
    r.send(Signer(None), setup_signing(OTHER.secret, wall_timestamp(T0)))  # now must be signed
    assert r.v.framing.signing.key.secret == KEY.secret


# --- GCS links -------------------------------------------------------------------------------

def _pair(vehicle_key, gcs_key):
    holder = {}
    link = Link.in_memory(1, lambda frame: holder["v"].receive(frame, "gcs"), signing_key=gcs_key)
    v = Vehicle(VehicleSpec(sysid=1), load_settings(), link.transport.feed, signing_key=vehicle_key)
    holder["v"] = v
    v.start()
    for _ in range(130):
        v.step()
    return v, link


def test_gcs_link_signs_and_accepts_only_signed_telemetry():
    v, link = _pair(KEY, KEY)
    link.send(set_mode(Mode.LOITER.value))
    assert v.mode == Mode.LOITER
    msgs = link.poll(0.0)
    assert {m.get_type() for m in msgs} >= {"HEARTBEAT", "ATTITUDE", "COMMAND_ACK"}
    assert all(m.get_signed() for m in msgs)

    v, link = _pair(None, KEY)  # an impostor without the key: nothing reaches the station
    assert link.poll(0.0) == []
    assert link.signing_counters["rx_unsigned"] > 50
    v, link = _pair(OTHER, KEY)
    assert link.poll(0.0) == [] and link.signing_counters["rx_bad_signature"] > 50


def test_tlog_and_logs_hold_no_key(tmp_path):
    from gcs.tlog import TlogWriter

    v, link = _pair(KEY, KEY)
    tlog = TlogWriter(tmp_path / "gcs.tlog")
    tlog.start()
    link.send(set_mode(Mode.LOITER.value))
    for m in link.poll(0.0):
        tlog.write(m, time.time())
    tlog.close()
    data = (tmp_path / "gcs.tlog").read_bytes()
    assert len(data) > 1000 and KEY.secret not in data and KEY.hex().encode() not in data


def test_cli_never_echoes_the_key(tmp_path):
    """Bad key file, and argparse errors: no key material on stdout/stderr."""
    keyfile = tmp_path / "k"
    keyfile.write_text("zz" + KEY.hex()[2:])  # 64 chars, not hex
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-m", "tools.cli", "vehicle", "--sysid", "1",
                          "--signing-key", str(keyfile), "--duration", "0.1"],
                         cwd=ROOT, env=env, capture_output=True, text=True, timeout=30)
    assert out.returncode == 2 and "signing key" in out.stderr
    assert KEY.hex()[2:] not in out.stdout + out.stderr
    out = subprocess.run([sys.executable, "-m", "tools.cli", "vehicle", "--sysid", "x",
                          "--signing-passphrase", PASS], cwd=ROOT, env=env,
                         capture_output=True, text=True, timeout=30)
    assert out.returncode == 2 and PASS not in out.stdout + out.stderr


# --- MAVProxy against a signing vehicle process -----------------------------------------------

MP_SYSID = 9


def _wpl(path) -> None:
    path.write_text("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t31.2\t121.5\t0\t1\n"
                    "1\t0\t3\t16\t0\t500\t0\t0\t31.25\t121.5\t3000\t1\n"
                    "2\t0\t3\t16\t0\t500\t0\t0\t31.25\t121.55\t3000\t1\n")


def _stats(path, obs) -> dict:
    """The vehicle's stats file (written atomically each second; absent before the first
    write): between tries, wait for the vehicle's next heartbeat, not a fixed time."""
    import json

    for _ in range(10):
        try:
            return json.loads(path.read_text())
        except (OSError, ValueError):
            obs.wait("HEARTBEAT", timeout_s=1.5)
    raise AssertionError(f"no stats in {path}")


@pytest.fixture(scope="module")
def signing_vehicle(tmp_path_factory):
    from tests.client_helpers import MAVPROXY, Observer
    from tests.udp_helpers import vehicle_process

    assert MAVPROXY.exists()
    work = tmp_path_factory.mktemp("signing")
    stats = work / "stats.json"
    with vehicle_process(MP_SYSID, None, "--signing-passphrase", PASS, "--stats-file",
                         str(stats)) as (proc, port):
        obs = Observer(port, MP_SYSID)  # unsigned: its heartbeats pass, it reads telemetry
        try:
            yield proc, port, obs, stats, work
        finally:
            obs.close()


def _mavproxy_session(signing_vehicle, passphrase: str | None, tag: str):
    """MAVProxy: optional `signing setup`, then mode LOITER, disarm force, wp load.

    Returns (observed effects, counters before, counters after, transcript)."""
    from tests.client_helpers import MavproxySession

    _proc, port, obs, stats, work = signing_vehicle
    wpl = work / f"{tag}.waypoints"
    _wpl(wpl)
    workdir = work / tag
    workdir.mkdir()
    # one stats period first: the counters of an earlier session's last frames (a client
    # still sending while it quits) are written before this session's baseline is read
    obs.idle(1.2)
    before = _stats(stats, obs)
    mp = MavproxySession(f"udpout:127.0.0.1:{port}", workdir).start()
    seen = {}
    try:
        assert mp.expect(rf"Detected vehicle {MP_SYSID}:1", 0, 15, obs.idle), mp.transcript
        if passphrase is not None:
            since = mp.send(f"signing setup {passphrase}")
            assert mp.expect(r"Setup signing key", since, 5, obs.idle), mp.transcript
        since = mp.send("mode LOITER")
        seen["loiter"] = obs.wait_mode(Mode.LOITER.value, timeout_s=3.0) is not None
        seen["loiter_ack"] = mp.expect(r"Got COMMAND_ACK: DO_SET_MODE: ACCEPTED", since, 1,
                                       obs.idle) is not None
        mp.send("disarm force")
        seen["disarmed"] = obs.wait("HEARTBEAT", lambda m: not m.base_mode & 128, 3.0) is not None
        if seen["disarmed"]:
            mp.send("arm throttle")
            obs.wait("HEARTBEAT", lambda m: m.base_mode & 128, 3.0)
        since = mp.send(f"wp load {wpl}")
        seen["mission"] = obs.wait("MISSION_CURRENT", lambda m: m.total == 3, 4.0) is not None
        obs.idle(1.2)  # one stats period
    finally:
        mp.stop()
    return seen, before, _stats(stats, obs), mp.transcript


@pytest.mark.udp
@pytest.mark.clients
@pytest.mark.timeout(60)
def test_mavproxy_without_the_key_has_no_effect(signing_vehicle):
    seen, before, after, tr = _mavproxy_session(signing_vehicle, None, "nokey")
    assert not any(seen.values()), (seen, tr[-30:])
    assert after["mode"] == "GUIDED"
    refused = after["rx_unsigned"] - before.get("rx_unsigned", 0)
    print(f"MAVProxy without the key: {refused} unsigned frames refused")
    assert refused >= 3  # at least the mode, disarm and MISSION_COUNT frames


@pytest.mark.udp
@pytest.mark.clients
@pytest.mark.timeout(60)
def test_mavproxy_with_another_key_has_no_effect(signing_vehicle):
    seen, before, after, tr = _mavproxy_session(signing_vehicle, "some other passphrase", "other")
    assert not any(seen.values()), (seen, tr[-30:])
    bad = after.get("rx_bad_signature", 0) - before.get("rx_bad_signature", 0)
    print(f"MAVProxy with another key: {bad} wrongly signed frames refused")
    assert bad >= 3


@pytest.mark.udp
@pytest.mark.clients
@pytest.mark.timeout(60)
def test_mavproxy_signing_setup_commands_the_vehicle(signing_vehicle):
    seen, before, after, tr = _mavproxy_session(signing_vehicle, PASS, "key")
    assert seen["loiter"] and seen["loiter_ack"], (seen, before, after, tr[-40:])
    assert seen["disarmed"] and seen["mission"], (seen, tr[-40:])
    # MAVProxy's own SETUP_SIGNING goes out unsigned (before it sets its key): refused
    assert after["rx_unsigned"] > before.get("rx_unsigned", 0)
    assert after.get("rx_bad_signature", 0) == before.get("rx_bad_signature", 0)


@pytest.mark.udp
@pytest.mark.timeout(60)
def test_fleet_hands_the_key_over_the_environment_not_argv():
    from tools.runtime.fleet import Fleet

    fleet = Fleet("config/missions/quick_trio.yaml", signing_key=KEY)
    try:
        fleet.start()
        for m in fleet.members:
            cmdline = open(f"/proc/{m.proc.pid}/cmdline", "rb").read()
            environ = open(f"/proc/{m.proc.pid}/environ", "rb").read()
            assert KEY.hex().encode() not in cmdline and PASS.encode() not in cmdline
            assert f"{ENV_KEY}={KEY.hex()}".encode() in environ
    finally:
        fleet.stop()
