"""ADS-B emitter categories by name: MAVLink's ADSB_EMITTER_TYPE without its prefix
(``LIGHT``, ``SMALL``, ``LARGE``, ``HIGH_VORTEX_LARGE``, ``HEAVY``, ..., ``POINT_OBSTACLE``), as
a scenario names a mover's and config/gcs.yaml the threat radius it assumes for each
(docs/avoidance.md, "A threat's size")."""

from __future__ import annotations

from mission.framing import mavlink2

_PREFIX = "ADSB_EMITTER_TYPE_"
#: name -> ADSB_EMITTER_TYPE value (ENUM_END left out)
EMITTER_TYPES: dict[str, int] = {
    k[len(_PREFIX):]: v for k, v in vars(mavlink2).items()
    if k.startswith(_PREFIX) and k != _PREFIX + "ENUM_END"}
_NAMES = {v: k for k, v in EMITTER_TYPES.items()}
#: what a mover broadcasts unless its scenario names another category
DEFAULT_EMITTER = "POINT_OBSTACLE"


def emitter_type(name: str) -> int:
    """The ADSB_EMITTER_TYPE of category ``name``; ValueError listing the names otherwise."""
    try:
        return EMITTER_TYPES[name]
    except KeyError:
        raise ValueError(f"unknown ADS-B emitter category {name!r}: one of "
                         f"{', '.join(EMITTER_TYPES)}") from None


def emitter_name(value: int) -> str | None:
    """The category name of ADSB_EMITTER_TYPE ``value``; None for a value outside the enum."""
    return _NAMES.get(value)
