"""Random, well-typed instances of any message class of the dialect (codec tests)."""

import os
import random

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402


_RANGES = {"int8_t": (-128, 127), "uint8_t": (0, 255), "int16_t": (-32768, 32767),
           "uint16_t": (0, 65535), "int32_t": (-2**31, 2**31 - 1), "uint32_t": (0, 2**32 - 1),
           "int64_t": (-2**63, 2**63 - 1), "uint64_t": (0, 2**64 - 1)}


def random_message(cls, r: random.Random):
    """An instance of ``cls`` with random field values of the right types."""
    return cls(*random_args(cls, r))


def random_args(cls, r: random.Random) -> list:
    """Constructor arguments of ``cls``: random field values of the right types."""
    args = []
    lengths = dict(zip(cls.ordered_fieldnames, cls.array_lengths))
    for name, ftype in zip(cls.fieldnames, cls.fieldtypes):
        n = lengths[name]
        if ftype == "char":
            size = n or 1
            args.append(bytes(r.randrange(32, 127) for _ in range(r.randrange(0, size + 1))))
            continue
        if ftype in ("float", "double"):
            gen = lambda: r.choice([0.0, r.uniform(-1e6, 1e6)])  # noqa: E731
        else:
            lo, hi = _RANGES[ftype]
            gen = lambda lo=lo, hi=hi: r.choice([0, r.randint(lo, hi)])  # noqa: E731
        args.append([gen() for _ in range(n)] if n else gen())
    return args


def every_message_type(seed: int):
    """(the generator, a packer with a random sysid/compid, [(class, random instance) for every
    message type of the dialect, in id order]), all drawn from ``random.Random(seed)``."""
    r = random.Random(seed)
    mav = mavlink2.MAVLink(None, r.randrange(1, 255), r.randrange(0, 255))
    return r, mav, [(cls, random_message(cls, r)) for _, cls in sorted(mavlink2.mavlink_map.items())]
