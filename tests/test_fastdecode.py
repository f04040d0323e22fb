"""mission.fastdecode gives exactly what pymavlink's parser gives, or steps aside."""

import os
import random

import pytest

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

from mission.fastdecode import decode_datagram  # noqa: E402
from mission.framing import Framing  # noqa: E402
from tests.mavlink_random import every_message_type, random_message  # noqa: E402

def reference(data: bytes) -> list:
    p = mavlink2.MAVLink(None, 250, 1)
    p.robust_parsing = True
    return p.parse_buffer(data) or []


def same(a, b) -> bool:
    return (a.to_dict() == b.to_dict() and a._msgbuf == b._msgbuf and a._payload == b._payload
            and a._crc == b._crc and a._signed == b._signed and vars(a._header) == vars(b._header))


@pytest.mark.parametrize("seed", range(3))
def test_every_message_type_decodes_like_pymavlink(seed):
    _r, mav, messages = every_message_type(seed)
    for cls, msg in messages:
        data = bytes(msg.pack(mav))
        mav.seq = (mav.seq + 1) % 256
        got, ref = decode_datagram(data), reference(data)
        assert got is not None and len(got) == len(ref) == 1, cls.__name__
        assert same(got[0], ref[0]), cls.__name__


def test_several_frames_in_one_datagram():
    r = random.Random(7)
    mav = mavlink2.MAVLink(None, 3, 1)
    kinds = [mavlink2.MAVLink_attitude_message, mavlink2.MAVLink_global_position_int_message,
             mavlink2.MAVLink_statustext_message, mavlink2.MAVLink_set_attitude_target_message]
    data = b"".join(bytes(random_message(k, r).pack(mav)) for k in kinds)
    got, ref = decode_datagram(data), reference(data)
    assert len(got) == 4 and all(same(a, b) for a, b in zip(got, ref))


def test_anything_else_is_left_to_pymavlink():
    mav = mavlink2.MAVLink(None, 3, 1)
    good = bytes(mavlink2.MAVLink_attitude_message(1, 0.1, 0.2, 0.3, 0, 0, 0).pack(mav))
    bad_crc = good[:-1] + bytes([good[-1] ^ 0xFF])
    unknown = bytearray(good)
    unknown[7:10] = (0xFE, 0xFF, 0x00)  # no such message id (CRC is then wrong too)
    v1 = bytes(mavlink2.MAVLink_heartbeat_message(1, 3, 0, 0, 4, 3).pack(
        mavlink2.MAVLink(None, 3, 1), force_mavlink1=True))
    signed = bytearray(good)
    signed[2] = 0x01
    for data in (b"", good[:-3], bad_crc, bytes(unknown), v1, bytes(signed), b"\x00" + good,
                 good + b"\xfd", bytes(range(40))):
        assert (decode_datagram(data) is None) == (data != b""), data[:12]
    assert decode_datagram(b"") == []


def test_framing_counts_fast_and_fallback_alike():
    mav = mavlink2.MAVLink(None, 3, 1)
    good = bytes(mavlink2.MAVLink_attitude_message(1, 0.1, 0.2, 0.3, 0, 0, 0).pack(mav))
    f = Framing(250, 1, lambda b: None)
    assert len(f.parse(good, "a")) == 1  # fast path
    assert f.parse(good[:-1] + b"\x00", "a") == []  # bad CRC: pymavlink's path counts it
    assert f.counters["rx_ok"] == 1 and f.counters["rx_bad_crc"] == 1
