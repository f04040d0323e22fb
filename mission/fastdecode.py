"""Decode well-formed, unsigned MAVLink 2 frames straight into pymavlink message objects.

pymavlink's parser takes ~6.5 us a frame (a byte-stream state machine, then a generic decode);
at 50 Hz x 2 streams x 5 aircraft that is most of what the GCS spends on its input. A datagram
usually holds whole frames, so :func:`decode_datagram` walks it frame by frame and builds each
message exactly as ``MAVLink.decode`` does (the same field order, arrays, string trimming,
``_header``, ``_msgbuf``, ``_payload``, ``_crc``, ``_signed``), about 3 times faster.

It decodes only what it can do identically: a datagram of complete MAVLink 2 frames with
incompat_flags 0 (unsigned), known message ids and good CRCs. Anything else -- a signed frame,
junk, a truncated or bad-CRC frame, an unknown id, MAVLink 1 -- returns None and the caller
hands the whole datagram to pymavlink's parser, which keeps its counters and BAD_DATA
semantics. The CRC is fastcrc's (pymavlink uses the same library when installed).
"""

from __future__ import annotations

import operator
import os
import struct
from typing import Callable

from fastcrc import crc16

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

_crc = crc16.mcrf4xx
_header = mavlink2.MAVLink_header
_HDR = struct.Struct("<BBBBBBBHB")


class _Spec:
    """What decoding one message id needs, precomputed from its pymavlink class."""

    __slots__ = ("cls", "unpack", "size", "extra", "fields")

    def __init__(self, cls):
        self.cls = cls
        self.unpack = cls.unpacker.unpack
        self.size = cls.unpacker.size
        self.extra = bytes((cls.crc_extra,))
        self.fields = _field_getter(cls)


def tuple_getter(getter: Callable, keys) -> Callable:
    """``getter(*keys)`` (operator.itemgetter / attrgetter) that always returns a tuple, also
    for a single key (where the operator module returns the bare value)."""
    get = getter(*keys)
    if len(keys) == 1:
        return lambda x: (get(x),)
    return get


def _field_getter(cls) -> Callable[[tuple], list]:
    """The constructor arguments from the unpacked wire tuple, as ``MAVLink.decode`` makes
    them (wire order -> declaration order, arrays as lists, char arrays NUL-trimmed)."""
    orders, lengths = cls.orders, cls.lengths
    if sum(lengths) == len(lengths):
        # which declared fields are char arrays is fixed per class: found once, not per frame
        chars = tuple(i for i, ftype in enumerate(cls.fieldtypes) if ftype == "char")
        pick = tuple_getter(operator.itemgetter, orders)
        if not chars:
            return pick

        def plain(t: tuple) -> list:
            out = list(pick(t))
            for i in chars:
                out[i] = out[i].rstrip(b"\x00")
            return out
        return plain
    # per declared field: where it starts in the wire tuple and how it is made; char arrays
    # unpack as one bytes value (length 1 in ``lengths``)
    plan = []
    for i, order in enumerate(orders):
        n = lengths[order]
        tip = sum(lengths[:order])
        kind = "char" if cls.fieldtypes[i] == "char" else ("array" if n > 1 else "scalar")
        plan.append((tip, n, kind))

    def arrays(t: tuple) -> list:
        out = []
        for tip, n, kind in plan:
            if kind == "scalar":
                out.append(t[tip])
            elif kind == "array":
                out.append(list(t[tip:tip + n]))
            else:
                out.append(t[tip].rstrip(b"\x00"))
        return out
    return arrays


_SPECS: dict[int, _Spec | None] = {}


def _spec(msgid: int) -> _Spec | None:
    try:
        return _SPECS[msgid]
    except KeyError:
        cls = mavlink2.mavlink_map.get(msgid)
        s = _SPECS[msgid] = _Spec(cls) if cls is not None else None
        return s


def decode_datagram(data: bytes) -> list | None:
    """Every message of ``data`` if it is whole, unsigned MAVLink 2 frames of known ids with
    good CRCs; else None (let pymavlink's parser have it)."""
    out = []
    i, n = 0, len(data)
    while i < n:
        if n - i < 12 or data[i] != 0xFD or data[i + 2] != 0:
            return None
        end = i + 12 + data[i + 1]
        if end > n:
            return None
        _, mlen, incompat, compat, seq, src_sys, src_comp, id_lo, id_hi = _HDR.unpack_from(data, i)
        msgid = id_lo | (id_hi << 16)
        spec = _SPECS.get(msgid) or _spec(msgid)
        if spec is None:
            return None
        crc = data[end - 2] | (data[end - 1] << 8)
        if _crc(data[i + 1:end - 2] + spec.extra, 0xFFFF) != crc:
            return None
        msgbuf = bytearray(data[i:end])
        payload = data[i + 10:end - 2]
        if mlen < spec.size:
            payload += bytes(spec.size - mlen)
        elif mlen > spec.size:
            payload = payload[:spec.size]
        try:
            m = spec.cls(*spec.fields(spec.unpack(payload)))
        except Exception:  # as MAVLink.decode: a payload its class cannot take is not ours
            return None
        m._signed = False
        m._msgbuf = msgbuf
        m._payload = msgbuf[6:-2]
        m._crc = crc
        m._header = _header(msgid, incompat, compat, mlen, seq, src_sys, src_comp)
        out.append(m)
        i = end
    return out
