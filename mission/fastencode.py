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

import inspect
import operator
import os
import struct
from typing import Callable

from fastcrc import crc16

from .fastdecode import tuple_getter

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

_crc = crc16.mcrf4xx
_HDR = struct.Struct("<BBBBBBBHB")
_CRC = struct.Struct("<H")
_header = mavlink2.MAVLink_header


def _layout(cls) -> tuple[list[str], list[int], list[int]]:
    """Per wire-order field: the attribute pymavlink packs, its array length (0 for scalars
    and char arrays, which pack as one bytes value) and its constructor argument index."""
    names, spans, ctor = [], [], []
    # array_lengths is in wire order, fieldtypes in declaration (constructor) order
    for name, n in zip(cls.ordered_fieldnames, cls.array_lengths):
        k = cls.fieldnames.index(name)
        if cls.fieldtypes[k] == "char":
            names.append(f"_{name}_raw" if n else name)  # char[n]: the bytes given (as pymavlink)
            spans.append(0)
        else:
            names.append(name)
            spans.append(n)
        ctor.append(k)
    return names, spans, ctor


def _flattener(get: Callable, spans: list[int]) -> Callable[[object], tuple]:
    """``get`` (-> one value per field) with array fields expanded in place."""
    if not any(spans):
        return get

    def expand(x) -> tuple:
        out: list = []
        for v, n in zip(get(x), spans):
            if n:
                out.extend(v[:n])
            else:
                out.append(v)
        return tuple(out)
    return expand


def _defaults(cls) -> tuple[tuple, int]:
    """The constructor's default per argument (extension fields have them; None: required)
    and how many arguments are required."""
    params = list(inspect.signature(cls.__init__).parameters.values())[1:]
    required = sum(1 for p in params if p.default is inspect.Parameter.empty)
    return tuple(None if p.default is inspect.Parameter.empty else p.default
                 for p in params), required


class _Spec:
    __slots__ = ("pack", "values", "args", "defaults", "n_args", "n_required", "extra", "id_lo",
                 "id_hi")

    def __init__(self, cls):
        names, spans, ctor = _layout(cls)
        self.defaults, self.n_required = _defaults(cls)
        self.n_args = len(self.defaults)
        self.pack = cls.unpacker.pack
        # the packed values from a message object / from its constructor arguments
        self.values = _flattener(tuple_getter(operator.attrgetter, names), spans)
        self.args = _flattener(tuple_getter(operator.itemgetter, ctor), spans)
        self.extra = bytes((cls.crc_extra,))
        self.id_lo, self.id_hi = cls.id & 0xFFFF, cls.id >> 16


_SPECS: dict[type, _Spec] = {}


def _spec(cls) -> _Spec:
    spec = _SPECS.get(cls)
    if spec is None:
        spec = _SPECS[cls] = _Spec(cls)
    return spec


def _frame(spec: _Spec, payload: bytes, seq: int, src_system: int, src_component: int
           ) -> tuple[bytes, bytes, int]:
    """(frame, trimmed payload, crc) for a packed payload."""
    trimmed = payload.rstrip(b"\x00") or payload[:1]
    body = _HDR.pack(0xFD, len(trimmed), 0, 0, seq, src_system, src_component, spec.id_lo,
                     spec.id_hi) + trimmed
    crc = _crc(body[1:] + spec.extra, 0xFFFF)
    return body + _CRC.pack(crc), trimmed, crc


def encode(msg, seq: int, src_system: int, src_component: int) -> bytes:
    """The unsigned MAVLink 2 frame of ``msg`` (what ``msg.pack(mav)`` returns for a MAVLink
    with that ``seq``, ``srcSystem``, ``srcComponent`` and no signing); sets the message's
    ``_header``, ``_payload``, ``_msgbuf`` and ``_crc`` as pymavlink does. Raises what
    ``struct.pack`` raises for a field its type cannot hold, as pymavlink does."""
    cls = type(msg)
    spec = _spec(cls)
    frame, trimmed, crc = _frame(spec, spec.pack(*spec.values(msg)), seq, src_system,
                                 src_component)
    msg._header = _header(cls.id, 0, 0, len(trimmed), seq, src_system, src_component)
    msg._payload = trimmed
    msg._msgbuf = bytearray(frame)
    msg._crc = crc
    return frame


def encode_args(cls, args: tuple, seq: int, src_system: int, src_component: int) -> bytes:
    """The frame of ``cls(*args)`` without building the message object (for periodic
    telemetry, where nobody keeps the object): the same bytes as :func:`encode`."""
    spec = _spec(cls)
    if len(args) != spec.n_args:
        if not spec.n_required <= len(args) <= spec.n_args:  # as the constructor would
            raise TypeError(f"{cls.__name__} takes {spec.n_required} to {spec.n_args} "
                            f"arguments, got {len(args)}")
        args = tuple(args) + spec.defaults[len(args):]  # extension fields: their defaults
    return _frame(spec, spec.pack(*spec.args(args)), seq, src_system, src_component)[0]
