"""Sensor models driven by the plant's true state (docs/vehicle.md, "Sensors and the
navigation estimate"): GNSS, barometer, airspeed, IMU and control-input noise, with
ArduPilot SITL's SIM_* parameters."""

from .gnss import GnssFix, GnssModel, gps_raw_int_fields
from .models import AirspeedModel, BaroModel, ControlNoise, ImuModel
from .settings import (DEFAULT, IDEAL, PARAM_NAMES, PRESETS, SensorParams, SensorSettings,
                       load_sensor_params, load_sensors, preset, sensor_param_specs)
from .suite import SensorReadings, SensorSuite
from .truth import GRAVITY_M_S2, TruthSample, TruthTracker, body_to_ned

__all__ = ["AirspeedModel", "BaroModel", "ControlNoise", "DEFAULT", "GRAVITY_M_S2", "GnssFix",
           "GnssModel", "IDEAL", "ImuModel", "PARAM_NAMES", "PRESETS", "SensorParams",
           "SensorReadings", "SensorSettings", "SensorSuite", "TruthSample", "TruthTracker",
           "body_to_ned", "gps_raw_int_fields", "load_sensor_params", "load_sensors", "preset",
           "sensor_param_specs"]
