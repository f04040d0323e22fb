"""How the plant drives and reads each JSBSim aircraft type (``config/aircraft/types.yaml``;
docs/vehicle.md, "Aircraft types"): engines and tanks, the throttle command of full thrust, and
where the measured surface positions are. A type is flown only if the onboard model also reads
its XML (:func:`vehicle_sim.onboard_model.load_aircraft_data`); :func:`aircraft_type` checks
both and names what is missing."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from typing import Literal

from mission.configio import ConfigError, config_path, from_mapping, read_yaml, rng
from mission.scenario import DEFAULT_MODEL


@dataclass(frozen=True)
class AircraftType:
    """One entry of config/aircraft/types.yaml (its header says what each key means)."""

    engines: int = field(metadata=rng(1, 8))
    tanks: int = field(metadata=rng(1, 16))
    full_throttle_norm: float = field(metadata=rng(0.0, 2.0, lo_open=True))
    surface_positions: tuple[str, str, str]
    surface_unit: Literal["norm", "rad"]
    fuel_kg_per_tank: float | None = field(default=None, metadata=rng(0.0, 50_000.0))
    model: str = ""  # the JSBSim model name: the entry's key

    def thrust_to_throttle(self, thrust: float) -> float:
        """MAVLink thrust 0..1 (clipped) -> JSBSim ``fcs/throttle-cmd-norm``."""
        return min(max(thrust, 0.0), 1.0) * self.full_throttle_norm

    def throttle_to_thrust(self, throttle_norm: float) -> float:
        return throttle_norm / self.full_throttle_norm


@lru_cache(maxsize=1)
def _types() -> dict[str, AircraftType]:
    path = config_path("aircraft") / "types.yaml"
    raw = read_yaml(path)
    if not isinstance(raw, dict) or not raw:
        raise ConfigError(str(path), "", "a mapping of JSBSim model names to aircraft types")
    return {name: from_mapping(AircraftType, {**(body or {}), "model": name}, str(path), name)
            for name, body in raw.items()}


def known_models() -> tuple[str, ...]:
    """The model names of config/aircraft/types.yaml."""
    return tuple(_types())


@lru_cache(maxsize=None)
def aircraft_type(model: str = DEFAULT_MODEL) -> AircraftType:
    """The type of JSBSim ``model``; ConfigError naming the model and what is missing (no entry
    in types.yaml, or an XML the onboard model cannot read)."""
    from vehicle_sim.onboard_model import OnboardModelError, load_aircraft_data

    types = _types()
    try:
        load_aircraft_data(model)
        why = None
    except OnboardModelError as exc:
        why = str(exc)
    if model not in types:
        raise ConfigError(str(config_path("aircraft") / "types.yaml"), model,
                          f"one of the aircraft types {', '.join(types)}"
                          + (f" ({why})" if why else ""))
    if why:
        raise ConfigError(str(config_path("aircraft") / "types.yaml"), model,
                          f"an aircraft the onboard model can read ({why})")
    return types[model]


__all__ = ["AircraftType", "DEFAULT_MODEL", "aircraft_type", "known_models"]
