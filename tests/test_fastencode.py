"""mission.fastencode frames every message exactly as pymavlink's packer does."""

import os
import random

import pytest

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

from mission.fastencode import encode  # noqa: E402
from mission.framing import Framing  # noqa: E402
from tests.mavlink_random import random_message  # noqa: E402


@pytest.mark.parametrize("seed", range(3))
def test_every_message_type_encodes_like_pymavlink(seed):
    r = random.Random(seed)
    mav = mavlink2.MAVLink(None, r.randrange(1, 255), r.randrange(0, 255))
    for _msgid, cls in sorted(mavlink2.mavlink_map.items()):
        msg = random_message(cls, r)
        twin = random_message(cls, random.Random(0))  # same type, other values: state is per call
        encode(twin, 0, 1, 1)
        seq = r.randrange(256)
        mav.seq = seq
        ref = bytes(msg.pack(mav))
        ref_state = (vars(msg._header), msg._payload, bytes(msg._msgbuf), msg._crc)
        got = encode(msg, seq, mav.srcSystem, mav.srcComponent)
        assert got == ref, cls.__name__
        assert (vars(msg._header), msg._payload, bytes(msg._msgbuf), msg._crc) == ref_state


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
