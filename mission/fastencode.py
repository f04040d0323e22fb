"""Frame pymavlink message objects as unsigned MAVLink 2, byte for byte as pymavlink does.

pymavlink's ``MAVLink.send`` costs ~4 us a message (a header object, a bytearray grown three
times, the CRC over a copy, then the stats); a vehicle sends ~170 messages a second and the
GCS five setpoints every 20 ms, so in ``formation sim`` that was a tenth of the run.
:func:`encode` packs the same payload with the class's own ``struct`` (its wire order, arrays
flattened, char fields from the raw bytes the constructor kept), trims trailing zeros the way
``MAVLink_message._pack`` does (at least one byte kept), and adds the header and CRC (fastcrc,
the library pymavlink itself uses). The message gets the same ``_header``, ``_payload``,
``_msgbuf`` and ``_crc`` pymavlink would give it, so taps (tlog) see what was sent.

Only unsigned MAVLink 2: :class:`mission.framing.Framing` keeps pymavlink's packer for signed
links. ``tests/test_fastencode.py`` checks every message type of the dialect against
pymavlink's ``pack``.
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
_HDR = struct.Struct("<BBBBBBBHB")
_CRC = struct.Struct("<H")
_header = mavlink2.MAVLink_header


def _wire_values(cls) -> Callable[[object], tuple]:
    """The values ``cls.unpacker.pack`` takes, in wire order, from a message object."""
    names, spans, flat = [], [], True
    # array_lengths is in wire order, fieldtypes in declaration order
    for name, n in zip(cls.ordered_fieldnames, cls.array_lengths):
        if cls.fieldtypes[cls.fieldnames.index(name)] == "char":
            names.append(f"_{name}_raw" if n else name)  # char[n]: the bytes given (as pymavlink)
            spans.append(0)
        else:
            names.append(name)
            spans.append(n)
            flat = flat and n == 0
    get = operator.attrgetter(*names)
    if len(names) == 1:
        single = get
        get = lambda m: (single(m),)  # noqa: E731 - attrgetter of one name gives no tuple
    if flat:
        return get

    def expand(m) -> tuple:
        out: list = []
        for v, n in zip(get(m), spans):
            if n:
                out.extend(v[:n])
            else:
                out.append(v)
        return tuple(out)
    return expand


class _Spec:
    __slots__ = ("pack", "values", "extra", "id_lo", "id_hi")

    def __init__(self, cls):
        self.pack = cls.unpacker.pack
        self.values = _wire_values(cls)
        self.extra = bytes((cls.crc_extra,))
        self.id_lo, self.id_hi = cls.id & 0xFFFF, cls.id >> 16


_SPECS: dict[type, _Spec] = {}


def encode(msg, seq: int, src_system: int, src_component: int) -> bytes:
    """The unsigned MAVLink 2 frame of ``msg`` (what ``msg.pack(mav)`` returns for a MAVLink
    with that ``seq``, ``srcSystem``, ``srcComponent`` and no signing); sets the message's
    ``_header``, ``_payload``, ``_msgbuf`` and ``_crc`` as pymavlink does. Raises what
    ``struct.pack`` raises for a field its type cannot hold, as pymavlink does."""
    cls = type(msg)
    spec = _SPECS.get(cls)
    if spec is None:
        spec = _SPECS[cls] = _Spec(cls)
    payload = spec.pack(*spec.values(msg))
    trimmed = payload.rstrip(b"\x00") or payload[:1]
    mlen = len(trimmed)
    body = _HDR.pack(0xFD, mlen, 0, 0, seq, src_system, src_component, spec.id_lo,
                     spec.id_hi) + trimmed
    crc = _crc(body[1:] + spec.extra, 0xFFFF)
    frame = body + _CRC.pack(crc)
    msg._header = _header(cls.id, 0, 0, mlen, seq, src_system, src_component)
    msg._payload = trimmed
    msg._msgbuf = bytearray(frame)
    msg._crc = crc
    return frame
