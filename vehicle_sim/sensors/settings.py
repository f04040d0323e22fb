"""The sensor models' parameters: one frozen dataclass, its presets, its YAML loader and the
parameter-protocol view of it (SIM_* names, as ArduPilot SITL's).

Names and meanings follow ArduPilot SITL (libraries/SITL/SITL.cpp and SIM_GPS.cpp, master of
2025: the GPS group is ``SIM_GPS1_*``, the IMU ``SIM_GYR1_*`` / ``SIM_ACC1_*``) where it has a
counterpart; the parameters ArduPilot has no counterpart for are ours and say so in their doc.
As in ArduPilot, the ``*_RND`` noises are uniform on +-amplitude (standard deviation
amplitude / sqrt(3)), and so are the GPS velocity errors ``SIM_GPS1_VERR_*``.

The models read :attr:`SensorSettings.cfg` at every step, so a PARAM_SET (through
:func:`sensor_param_specs`) takes effect on the next sample.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

from mission.configio import ConfigError, config_path, from_mapping, read_yaml, rng
from mission.sensorsel import sensors_choice

from ..config import Configured
from ..params import INT32, REAL32, ParamSpec


@dataclass(frozen=True)
class SensorParams:
    """Every sensor-model parameter (SI units in the names; the ArduPilot name beside each)."""

    # --- GNSS receiver 1 --------------------------------------------------------------------
    gps1_enable: int = field(default=1, metadata=rng(0, 1))  # SIM_GPS1_ENABLE; 0: no fix
    gps1_lag_ms: int = field(default=0, metadata=rng(0, 1000))  # SIM_GPS1_LAG_MS
    gps1_hz: int = field(default=120, metadata=rng(1, 120))  # SIM_GPS1_HZ
    gps1_numsats: int = field(default=10, metadata=rng(0, 40))  # SIM_GPS1_NUMSATS
    gps1_fix_type: int = field(default=6, metadata=rng(0, 6))  # SIM_GPS1_FIXTYPE (GPS_FIX_TYPE)
    gps1_lock_time_s: float = field(default=0.0, metadata=rng(0.0, 600.0))  # SIM_GPS1_LCKTIME
    gps1_glitch_lat_deg: float = field(default=0.0, metadata=rng(-1.0, 1.0))  # SIM_GPS1_GLTCH_X
    gps1_glitch_lon_deg: float = field(default=0.0, metadata=rng(-1.0, 1.0))  # SIM_GPS1_GLTCH_Y
    gps1_glitch_alt_m: float = field(default=0.0, metadata=rng(-10000.0, 10000.0))  # _GLTCH_Z
    gps1_vglitch_n_m_s: float = field(default=0.0, metadata=rng(-100.0, 100.0))  # SIM_GPS1_GLTV_X
    gps1_vglitch_e_m_s: float = field(default=0.0, metadata=rng(-100.0, 100.0))  # SIM_GPS1_GLTV_Y
    gps1_vglitch_d_m_s: float = field(default=0.0, metadata=rng(-100.0, 100.0))  # SIM_GPS1_GLTV_Z
    gps1_drift_alt_m: float = field(default=0.0, metadata=rng(0.0, 1000.0))  # SIM_GPS1_DRFTALT
    gps1_alt_ofs_m: float = field(default=0.0, metadata=rng(-1000.0, 1000.0))  # SIM_GPS1_ALT_OFS
    gps1_noise_m: float = field(default=0.0, metadata=rng(0.0, 100.0))  # SIM_GPS1_NOISE
    gps1_hnoise_m: float = field(default=0.0, metadata=rng(0.0, 100.0))  # SIM_GPS1_HNSE
    gps1_own_h_m: float = field(default=0.0, metadata=rng(0.0, 100.0))  # ours
    gps1_own_v_m: float = field(default=0.0, metadata=rng(0.0, 100.0))  # ours
    gps1_wander_tau_s: float = field(default=60.0, metadata=rng(0.1, 10000.0))  # ours
    gps1_white_h_m: float = field(default=0.0, metadata=rng(0.0, 100.0))  # ours
    gps1_white_v_m: float = field(default=0.0, metadata=rng(0.0, 100.0))  # ours
    gps1_verr_n_m_s: float = field(default=0.0, metadata=rng(0.0, 50.0))  # SIM_GPS1_VERR_X
    gps1_verr_e_m_s: float = field(default=0.0, metadata=rng(0.0, 50.0))  # SIM_GPS1_VERR_Y
    gps1_verr_d_m_s: float = field(default=0.0, metadata=rng(0.0, 50.0))  # SIM_GPS1_VERR_Z
    gps1_acc_m: float = field(default=0.0, metadata=rng(0.0, 100.0))  # SIM_GPS1_ACC
    # --- barometer ----------------------------------------------------------------------------
    baro_rnd_m: float = field(default=0.0, metadata=rng(0.0, 100.0))  # SIM_BARO_RND
    baro_drift_m_s: float = field(default=0.0, metadata=rng(-10.0, 10.0))  # SIM_BARO_DRIFT
    baro_glitch_m: float = field(default=0.0, metadata=rng(-10000.0, 10000.0))  # SIM_BARO_GLITCH
    baro_disable: int = field(default=0, metadata=rng(0, 1))  # SIM_BARO_DISABLE
    baro_freeze: int = field(default=0, metadata=rng(0, 1))  # SIM_BARO_FREEZE
    # --- airspeed (CAS) -----------------------------------------------------------------------
    arspd_rnd_m_s: float = field(default=0.0, metadata=rng(0.0, 50.0))  # SIM_ARSPD_RND
    arspd_fail_m_s: float = field(default=0.0, metadata=rng(0.0, 500.0))  # SIM_ARSPD_FAIL
    arspd_freeze: int = field(default=0, metadata=rng(0, 1))  # ours (as SIM_BARO_FREEZE)
    # --- IMU (body axes x forward, y right, z down) -------------------------------------------
    gyr_rnd_deg_s: float = field(default=0.0, metadata=rng(0.0, 100.0))  # SIM_GYR1_RND
    acc_rnd_m_s2: float = field(default=0.0, metadata=rng(0.0, 100.0))  # SIM_ACC1_RND
    gyr_bias_x_rad_s: float = field(default=0.0, metadata=rng(-1.0, 1.0))  # SIM_GYR1_BIAS_X
    gyr_bias_y_rad_s: float = field(default=0.0, metadata=rng(-1.0, 1.0))  # SIM_GYR1_BIAS_Y
    gyr_bias_z_rad_s: float = field(default=0.0, metadata=rng(-1.0, 1.0))  # SIM_GYR1_BIAS_Z
    acc_bias_x_m_s2: float = field(default=0.0, metadata=rng(-10.0, 10.0))  # SIM_ACC1_BIAS_X
    acc_bias_y_m_s2: float = field(default=0.0, metadata=rng(-10.0, 10.0))  # SIM_ACC1_BIAS_Y
    acc_bias_z_m_s2: float = field(default=0.0, metadata=rng(-10.0, 10.0))  # SIM_ACC1_BIAS_Z
    # --- control inputs (ours; normalised surfaces -1..1, JSBSim throttle 0..2) ---------------
    ctl_rnd: float = field(default=0.0, metadata=rng(0.0, 0.5))  # SIM_CTL_RND
    ctl_ail_bias: float = field(default=0.0, metadata=rng(-0.5, 0.5))  # SIM_CTL_AIL_BIAS
    ctl_ele_bias: float = field(default=0.0, metadata=rng(-0.5, 0.5))  # SIM_CTL_ELE_BIAS
    ctl_rud_bias: float = field(default=0.0, metadata=rng(-0.5, 0.5))  # SIM_CTL_RUD_BIAS
    thr_rnd: float = field(default=0.0, metadata=rng(0.0, 1.0))  # SIM_THR_RND
    thr_bias: float = field(default=0.0, metadata=rng(-1.0, 1.0))  # SIM_THR_BIAS


#: every perfect: fixes at the plant rate with no lag, no noise, no bias, no fault
IDEAL = SensorParams()

#: u-blox M8/M9-class single-band GNSS at ArduPilot's 5 Hz, a calibrated MEMS IMU, an
#: MS5611-class barometer, a pitot-static airspeed sensor (docs/vehicle.md gives the basis)
DEFAULT = SensorParams(
    gps1_lag_ms=120, gps1_hz=5, gps1_numsats=16, gps1_fix_type=3,
    gps1_noise_m=2.0, gps1_hnoise_m=1.4, gps1_own_h_m=0.5, gps1_own_v_m=0.7,
    gps1_wander_tau_s=120.0,
    gps1_white_h_m=0.3, gps1_white_v_m=0.5,
    gps1_verr_n_m_s=0.1, gps1_verr_e_m_s=0.1, gps1_verr_d_m_s=0.15, gps1_acc_m=0.3,
    baro_rnd_m=0.3, baro_drift_m_s=0.001,
    arspd_rnd_m_s=0.5,
    gyr_rnd_deg_s=0.1, acc_rnd_m_s2=0.05,
    gyr_bias_x_rad_s=0.001, gyr_bias_y_rad_s=-0.0005, gyr_bias_z_rad_s=0.0008,
    acc_bias_x_m_s2=0.02, acc_bias_y_m_s2=-0.015, acc_bias_z_m_s2=0.03,
    ctl_rnd=0.002, thr_rnd=0.002,
)

PRESETS = {"ideal": IDEAL, "default": DEFAULT}


def preset(name: str) -> SensorParams:
    """The named preset ("ideal" or "default"); KeyError naming the choices otherwise."""
    try:
        return PRESETS[name]
    except KeyError:
        raise KeyError(f"unknown sensor preset {name!r}: one of {', '.join(PRESETS)}") from None


def load_sensor_params(path: str | Path | None = None, base: str = "default") -> SensorParams:
    """Sensor parameters from YAML ``path`` (default ``config/sensors.yaml``): a mapping of
    :class:`SensorParams` fields, with an optional ``preset`` key naming the preset the other
    keys override (``base`` when absent). Unknown keys and out-of-range values raise
    :class:`mission.configio.ConfigError`."""
    p = Path(path) if path is not None else config_path("sensors.yaml")
    data = read_yaml(p) or {}
    if not isinstance(data, dict):
        raise ConfigError(str(p), "", "a mapping of sensor parameters", data)
    data = dict(data)
    name = data.pop("preset", base)
    if name not in PRESETS:
        raise ConfigError(str(p), "preset", "one of " + ", ".join(PRESETS), name)
    merged = {**dataclasses.asdict(PRESETS[name]), **data}
    return from_mapping(SensorParams, merged, str(p))


def load_sensors(choice: str | Path) -> SensorParams:
    """The parameters of a sensors choice (:func:`mission.sensorsel.sensors_choice`): ``ideal``
    the preset, ``default`` ``config/sensors.yaml``, a path that file."""
    resolved = sensors_choice(str(choice))
    if resolved == "ideal":
        return IDEAL
    return load_sensor_params(None if resolved == "default" else resolved)


class SensorSettings(Configured):
    """The live sensor parameters of one aircraft (``cfg``, changed through ``configure``)."""

    def __init__(self, params: SensorParams = DEFAULT):
        self.cfg = params


# field -> (ArduPilot-style name, doc); the range and type come from the field's metadata
PARAM_NAMES: dict[str, tuple[str, str]] = {
    "gps1_enable": ("SIM_GPS1_ENABLE", "0: receiver lost (no fix), 1: on"),
    "gps1_lag_ms": ("SIM_GPS1_LAG_MS", "ms, a fix reports the truth of this long ago"),
    "gps1_hz": ("SIM_GPS1_HZ", "Hz, fix rate"),
    "gps1_numsats": ("SIM_GPS1_NUMSATS", "satellites used"),
    "gps1_fix_type": ("SIM_GPS1_FIXTYPE", "GPS_FIX_TYPE reported with a fix (<2: no fix)"),
    "gps1_lock_time_s": ("SIM_GPS1_LCKTIME", "s, no fix before this simulation time"),
    "gps1_glitch_lat_deg": ("SIM_GPS1_GLTCH_X", "deg, latitude jump"),
    "gps1_glitch_lon_deg": ("SIM_GPS1_GLTCH_Y", "deg, longitude jump"),
    "gps1_glitch_alt_m": ("SIM_GPS1_GLTCH_Z", "m, altitude jump"),
    "gps1_vglitch_n_m_s": ("SIM_GPS1_GLTV_X", "m/s, velocity glitch north (position follows)"),
    "gps1_vglitch_e_m_s": ("SIM_GPS1_GLTV_Y", "m/s, velocity glitch east (position follows)"),
    "gps1_vglitch_d_m_s": ("SIM_GPS1_GLTV_Z", "m/s, velocity glitch down (position follows)"),
    "gps1_drift_alt_m": ("SIM_GPS1_DRFTALT", "m, amplitude of a slow (0.02 rad/s) altitude sine"),
    "gps1_alt_ofs_m": ("SIM_GPS1_ALT_OFS", "m, altitude offset"),
    "gps1_noise_m": ("SIM_GPS1_NOISE", "m, 1-sigma vertical wander of the sky (Gauss-Markov)"),
    "gps1_hnoise_m": ("SIM_GPS1_HNSE", "m, RMS radius of the sky's horizontal wander"),
    "gps1_own_h_m": ("SIM_GPS1_OWN_H", "m, RMS radius of this receiver's own wander (ours)"),
    "gps1_own_v_m": ("SIM_GPS1_OWN_V", "m, 1-sigma vertical own wander (ours)"),
    "gps1_wander_tau_s": ("SIM_GPS1_TAU_S", "s, wander correlation time (ours)"),
    "gps1_white_h_m": ("SIM_GPS1_WHT_H", "m, 1-sigma white noise per horizontal axis (ours)"),
    "gps1_white_v_m": ("SIM_GPS1_WHT_V", "m, 1-sigma white noise vertical (ours)"),
    "gps1_verr_n_m_s": ("SIM_GPS1_VERR_X", "m/s, velocity error amplitude north (uniform)"),
    "gps1_verr_e_m_s": ("SIM_GPS1_VERR_Y", "m/s, velocity error amplitude east (uniform)"),
    "gps1_verr_d_m_s": ("SIM_GPS1_VERR_Z", "m/s, velocity error amplitude down (uniform)"),
    "gps1_acc_m": ("SIM_GPS1_ACC", "m, accuracy floor added to the reported h/v accuracy"),
    "baro_rnd_m": ("SIM_BARO_RND", "m, noise amplitude (uniform)"),
    "baro_drift_m_s": ("SIM_BARO_DRIFT", "m/s, altitude drift rate"),
    "baro_glitch_m": ("SIM_BARO_GLITCH", "m, altitude jump"),
    "baro_disable": ("SIM_BARO_DISABLE", "1: no baro samples"),
    "baro_freeze": ("SIM_BARO_FREEZE", "1: frozen at the last altitude"),
    "arspd_rnd_m_s": ("SIM_ARSPD_RND", "m/s, airspeed noise amplitude (uniform)"),
    "arspd_fail_m_s": ("SIM_ARSPD_FAIL", "m/s, nonzero: the sensor reads this value"),
    "arspd_freeze": ("SIM_ARSPD_FREEZE", "1: frozen at the last reading (ours)"),
    "gyr_rnd_deg_s": ("SIM_GYR1_RND", "deg/s, gyro noise amplitude (uniform)"),
    "acc_rnd_m_s2": ("SIM_ACC1_RND", "m/s/s, accelerometer noise amplitude (uniform)"),
    "gyr_bias_x_rad_s": ("SIM_GYR1_BIAS_X", "rad/s"),
    "gyr_bias_y_rad_s": ("SIM_GYR1_BIAS_Y", "rad/s"),
    "gyr_bias_z_rad_s": ("SIM_GYR1_BIAS_Z", "rad/s"),
    "acc_bias_x_m_s2": ("SIM_ACC1_BIAS_X", "m/s/s"),
    "acc_bias_y_m_s2": ("SIM_ACC1_BIAS_Y", "m/s/s"),
    "acc_bias_z_m_s2": ("SIM_ACC1_BIAS_Z", "m/s/s"),
    "ctl_rnd": ("SIM_CTL_RND", "surface command noise amplitude, normalised (ours)"),
    "ctl_ail_bias": ("SIM_CTL_AIL_BIAS", "aileron command bias, normalised (ours)"),
    "ctl_ele_bias": ("SIM_CTL_ELE_BIAS", "elevator command bias, normalised (ours)"),
    "ctl_rud_bias": ("SIM_CTL_RUD_BIAS", "rudder command bias, normalised (ours)"),
    "thr_rnd": ("SIM_THR_RND", "throttle noise amplitude, JSBSim 0..2 (ours)"),
    "thr_bias": ("SIM_THR_BIAS", "throttle bias, JSBSim 0..2 (ours)"),
}


def sensor_param_specs(settings: SensorSettings) -> list[ParamSpec]:
    """ParamSpecs (SIM_*) viewing ``settings.cfg``, each set through ``settings.configure``,
    with the field's range; integer fields are INT32."""
    hints = {f.name: f for f in dataclasses.fields(SensorParams)}
    specs = []
    for fname, (pname, doc) in PARAM_NAMES.items():
        f = hints[fname]
        lo, hi, _, _ = f.metadata["range"]
        is_int = f.type in (int, "int")
        cast = int if is_int else float

        def setter(value: float, fname=fname, cast=cast) -> None:
            settings.configure(**{fname: cast(value)})

        specs.append(ParamSpec(pname, lambda fname=fname: getattr(settings.cfg, fname), setter,
                               lo, hi, INT32 if is_int else REAL32, doc))
    return specs


def _check_names() -> None:
    fields = {f.name for f in dataclasses.fields(SensorParams)}
    if fields != set(PARAM_NAMES):
        raise RuntimeError(f"PARAM_NAMES and SensorParams differ: {fields ^ set(PARAM_NAMES)}")


_check_names()
