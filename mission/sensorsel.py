"""Which sensor models a flight uses: a preset name or a sensors YAML file (docs/vehicle.md,
"Sensors and the navigation estimate").

A scenario's ``sensors`` (for every aircraft, or one aircraft's own) and ``--sensors`` take
``ideal`` (the plant's truth: no sensor models), ``default`` (``config/sensors.yaml``: the
receiver class and sensors docs/vehicle.md names) or a YAML file of sensor parameters (a path,
or a name under ``config/sensors/``). This module only names and finds them (the scenario and
the command lines check a choice before a flight starts); ``vehicle_sim.sensors`` reads them.
"""

from __future__ import annotations

from pathlib import Path

from mission.configio import config_path

#: the presets, as vehicle_sim.sensors.PRESETS defines them (tests/test_sensors.py checks)
SENSOR_PRESETS = ("ideal", "default")
DEFAULT_SENSORS = "default"


def sensors_choice(value: str) -> str | Path:
    """A preset name as it is, else the sensors file ``value`` names: a path, or a name (with
    or without ``.yaml``) under ``config/sensors/``. ValueError naming what was looked for."""
    if value in SENSOR_PRESETS:
        return value
    p = Path(value)
    candidates = [p, config_path("sensors") / p, config_path("sensors") / f"{value}.yaml"]
    for c in candidates:
        if c.is_file():
            return c
    raise ValueError(f"{value!r} is neither a sensor preset ({', '.join(SENSOR_PRESETS)}) nor "
                     f"a sensors file (looked for {', '.join(str(c) for c in candidates)})")
