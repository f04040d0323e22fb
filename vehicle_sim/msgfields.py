"""SI values into MAVLink integer fields: rounded, clamped to the field's range."""

from __future__ import annotations


def i32(v: float) -> int:
    """An int32 field (round(float) is an int)."""
    return max(-2147483648, min(2147483647, round(v)))


def i16(v: float) -> int:
    """An int16 field."""
    return max(-32768, min(32767, round(v)))


def time_boot_ms(t_s: float) -> int:
    """A ``time_boot_ms`` field from the simulation time ``t_s`` (s), wrapping at 2^32 ms."""
    return int(t_s * 1000.0) & 0xFFFFFFFF
