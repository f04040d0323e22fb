"""mission.fastencode frames every message exactly as pymavlink's packer does."""

import inspect
import os
import random

import pytest

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

from mission.fastencode import encode, encode_args  # noqa: E402
from mission.framing import Framing  # noqa: E402
from tests.mavlink_random import every_message_type, random_args, random_message  # noqa: E402


@pytest.mark.parametrize("seed", range(3))
def test_every_message_type_encodes_like_pymavlink(seed):
    r, mav, messages = every_message_type(seed)
    for cls, msg in messages:
        twin = random_message(cls, random.Random(0))  # same type, other values: state is per call
        encode(twin, 0, 1, 1)
        seq = r.randrange(256)
        mav.seq = seq
        ref = bytes(msg.pack(mav))
        ref_state = (vars(msg._header), msg._payload, bytes(msg._msgbuf), msg._crc)
        got = encode(msg, seq, mav.srcSystem, mav.srcComponent)
        assert got == ref, cls.__name__
        assert (vars(msg._header), msg._payload, bytes(msg._msgbuf), msg._crc) == ref_state


@pytest.mark.parametrize("seed", range(3))
def test_every_message_type_encodes_from_its_arguments_like_pymavlink(seed):
    r = random.Random(100 + seed)
    for _msgid, cls in sorted(mavlink2.mavlink_map.items()):
        args = random_args(cls, r)
        seq = r.randrange(256)
        mav = mavlink2.MAVLink(None, 7, 9)
        mav.seq = seq
        assert encode_args(cls, tuple(args), seq, 7, 9) == bytes(cls(*args).pack(mav)), cls.__name__
        n_required = sum(1 for d in inspect.signature(cls.__init__).parameters.values()
                         if d.default is inspect.Parameter.empty) - 1  # self
        short = tuple(args[:n_required])  # extension fields left to the constructor's defaults
        mav.seq = seq
        assert encode_args(cls, short, seq, 7, 9) == bytes(cls(*short).pack(mav)), cls.__name__


def test_all_zero_payload_keeps_one_byte():
    msg = mavlink2.MAVLink_heartbeat_message(0, 0, 0, 0, 0, 0)
    mav = mavlink2.MAVLink(None, 0, 0)
    assert encode(msg, 0, 0, 0) == bytes(msg.pack(mav))
    assert len(msg._payload) == 1


def test_out_of_range_field_raises_as_pymavlink():
    msg = mavlink2.MAVLink_attitude_target_message(2**40, [1, 0, 0, 0], 0, 0, 0, 0.5, 0)
    with pytest.raises(Exception) as ref:
        msg.pack(mavlink2.MAVLink(None, 1, 1))
    with pytest.raises(type(ref.value)):
        encode(msg, 0, 1, 1)


def test_framing_sends_the_same_bytes_with_and_without_the_fast_path():
    out = []
    f = Framing(3, 1, out.append)
    ref = mavlink2.MAVLink(None, 3, 1)
    r = random.Random(5)
    expected = []
    for k in range(300):  # sequence numbers wrap
        msg = random_message(mavlink2.MAVLink_attitude_message, r)
        f.send(msg)
        expected.append(bytes(msg.pack(ref)))
        ref.seq = (ref.seq + 1) % 256
    assert out == expected


def test_send_args_sends_what_send_sends():
    out_a, out_b = [], []
    a, b = Framing(4, 1, out_a.append), Framing(4, 1, out_b.append)
    r = random.Random(9)
    for cls in (mavlink2.MAVLink_global_position_int_message, mavlink2.MAVLink_attitude_message,
                mavlink2.MAVLink_set_attitude_target_message, mavlink2.MAVLink_statustext_message):
        args = random_args(cls, r)
        a.send_args(cls, *args)
        b.send(cls(*args))
    assert out_a == out_b


def test_encode_args_refuses_what_the_constructor_refuses():
    args = (1, 0.1, 0.2, 0.3, 0.0, 0.0, 0.0)
    with pytest.raises(TypeError):
        mavlink2.MAVLink_attitude_message(*args, 5)
    with pytest.raises(TypeError):
        encode_args(mavlink2.MAVLink_attitude_message, args + (5,), 0, 1, 1)
    with pytest.raises(TypeError):  # a required argument missing: struct cannot pack None
        encode_args(mavlink2.MAVLink_attitude_message, args[:3], 0, 1, 1)


def test_the_fast_path_is_checked_and_can_be_switched_off(monkeypatch):
    from mission import fastcheck, framing
    assert fastcheck.fast_codecs_ok() == (True, "ok")
    monkeypatch.setenv(fastcheck.ENV_SWITCH, "0")
    assert fastcheck.fast_codecs_ok() == (False, "FORMATION_FAST_CODECS=0")
    monkeypatch.delenv(fastcheck.ENV_SWITCH)
    # a fast encoder that disagreed with pymavlink (as after a pymavlink change) is refused
    monkeypatch.setattr(fastcheck, "encode", lambda msg, seq, s, c: b"\xfd")
    ok, reason = fastcheck.fast_codecs_ok()
    assert not ok and "HEARTBEAT: encoded bytes differ" in reason
    # with the fast path off, the framing packs and parses with pymavlink: the same bytes
    msgs = [mavlink2.MAVLink_attitude_message(1000, 0.1, 0.2, 0.3, 0.0, 0.0, 0.0),
            mavlink2.MAVLink_statustext_message(6, b"hello", 0, 0)]
    out = {}
    for fast in (True, False):
        monkeypatch.setattr(framing, "FAST_CODECS", fast)
        sent = []
        f = Framing(1, 1, sent.append)
        for m in msgs:
            f.send(m)
        f.send_args(mavlink2.MAVLink_heartbeat_message, 1, 3, 0, 15, 4, 3)
        got = [g.to_dict() for d in sent for g in Framing(255, 190, None).parse(d, "p")]
        out[fast] = (sent, got)
    assert out[True] == out[False]
