"""The vehicle's parameter table: views onto its live settings (see :mod:`vehicle_sim.params`).

Names follow ArduPlane where a counterpart exists (FS_SHORT_TIMEOUT, FS_LONG_TIMEOUT,
FS_SHORT_ACTN, FS_LONG_ACTN, WP_RADIUS, WP_LOITER_RAD, SYSID_THISMAV); the NDI gains are ours.
FS_SHORT_ACTN: 0 none, 1 hold course (CRUISE). FS_LONG_ACTN: 0 none, 1 RTL, 2 LOITER.
"""

from __future__ import annotations

from typing import Callable

from .autopilot import Autopilot
from .config import Configured
from .params import INT32, ParamSpec, ParamTable
from .sensors import SensorSettings, sensor_param_specs
from .telemetry import (ID_ATTITUDE, ID_GLOBAL_POSITION_INT, ID_LOCAL_POSITION_NED, ID_SYS_STATUS,
                        ID_VFR_HUD, StreamScheduler)

SHORT_ACTIONS = ("none", "hold_course")
LONG_ACTIONS = ("none", "rtl", "loiter")


def build_params(sysid: int, failsafe: Configured, vehicle: Configured, autopilot: Autopilot,
                 streams: StreamScheduler, trim_thrust: float,
                 rx_counters: Callable[[], dict[str, int]], send: Callable[[object], None],
                 sensors: SensorSettings | None = None) -> ParamTable:
    """The parameters of vehicle ``sysid``: views onto the live settings of their owners, each
    changed through its owner's ``configure``: the ``failsafe``'s FailsafeConfig (FS_*, RTL_*),
    the ``vehicle``'s VehicleConfig (WP_RADIUS), the ``autopilot``'s NDI loops (NDI_*) and
    loiter radius; the telemetry ``streams``' rates (SR_*); read-only: the trim thrust (0..1)
    and the receive counters (``rx_counters()``); the ``sensors``' models (SIM_*, as ArduPilot
    SITL's). PARAM_VALUEs go out through ``send``."""
    ap = autopilot

    def config_field(owner: Configured, name: str, cast=float):
        """(getter, setter) of the field ``name`` of ``owner.cfg``."""
        def setter(value: float) -> None:
            owner.configure(**{name: cast(value)})
        return (lambda: getattr(owner.cfg, name)), setter

    def fs_field(name: str, cast=float):
        return config_field(failsafe, name, cast)

    def stream(mid: int):
        def get() -> float:
            return streams.streams[mid].hz

        def setter(hz: float) -> None:
            streams.set_interval_us(mid, 1e6 / hz if hz > 0 else -1)
        return get, setter

    def set_loiter(value: float) -> None:
        ap.loiter_radius_m = value

    _, set_short = fs_field("short_action", lambda x: SHORT_ACTIONS[int(x)])
    _, set_long = fs_field("long_action", lambda x: LONG_ACTIONS[int(x)])
    specs = [
        ParamSpec("SYSID_THISMAV", lambda: sysid, None, 1, 255, INT32, "this vehicle's sysid"),
        ParamSpec("FS_SHORT_TIMEOUT", *fs_field("short_timeout_s"), 0.1, 60.0, doc="s"),
        ParamSpec("FS_LONG_TIMEOUT", *fs_field("long_timeout_s"), 1.0, 600.0, doc="s"),
        ParamSpec("FS_SHORT_ACTN", lambda: SHORT_ACTIONS.index(failsafe.cfg.short_action),
                  set_short, 0, len(SHORT_ACTIONS) - 1, INT32),
        ParamSpec("FS_LONG_ACTN", lambda: LONG_ACTIONS.index(failsafe.cfg.long_action),
                  set_long, 0, len(LONG_ACTIONS) - 1, INT32),
        ParamSpec("RTL_ALT_M", *fs_field("rtl_alt_m"), 100.0, 15000.0, doc="m"),
        ParamSpec("RTL_ALT_STACK_M", *fs_field("rtl_alt_stack_m"), 0.0, 2000.0,
                  doc="m per sysid"),
        ParamSpec("WP_RADIUS", *config_field(vehicle, "wp_acceptance_radius_m"), 10.0, 10000.0,
                  doc="m"),
        ParamSpec("WP_LOITER_RAD", lambda: ap.loiter_radius_m, set_loiter, 500.0, 50000.0,
                  doc="m"),
        ParamSpec("TRIM_THROTTLE", lambda: round(100 * trim_thrust), None, 0, 100, INT32,
                  "trim thrust, % of the 0..1 setpoint"),
    ]
    for pname, key in (("RX_BAD_CRC", "rx_bad_crc"), ("RX_MALFORMED", "rx_malformed"),
                       ("RX_WRONG_TARGET", "rx_wrong_target"), ("RX_UNSIGNED", "rx_unsigned"),
                       ("RX_BAD_SIGNATURE", "rx_bad_signature"),
                       ("RX_SP_REJECTED", "setpoint_rejected")):
        # read-only views of the receive counters (dropped or refused input, by reason)
        specs.append(ParamSpec(pname, lambda k=key: float(rx_counters().get(k, 0)), None, 0,
                               2 ** 31 - 1, INT32))
    for pname, loop, field in (
            ("NDI_P_BW", ap.fast, "k_p_1_s"), ("NDI_Q_BW", ap.fast, "k_q_1_s"),
            ("NDI_R_BW", ap.fast, "k_r_1_s"), ("NDI_ROLL_BW", ap.slow, "k_roll_1_s"),
            ("NDI_PITCH_BW", ap.slow, "k_pitch_1_s"), ("NDI_BETA_BW", ap.slow, "k_beta_1_s"),
            ("NDI_GAMMA_BW", ap.path, "k_gamma_1_s"), ("NDI_CHI_BW", ap.path, "k_chi_1_s")):
        get, setter = config_field(loop, field)
        specs.append(ParamSpec(pname, get, setter, 0.01, 40.0, doc="1/s"))
    for pname, mid in (("SR_ATTITUDE_HZ", ID_ATTITUDE), ("SR_POSITION_HZ", ID_GLOBAL_POSITION_INT),
                       ("SR_LOCAL_POS_HZ", ID_LOCAL_POSITION_NED), ("SR_VFR_HUD_HZ", ID_VFR_HUD),
                       ("SR_SYS_STATUS_HZ", ID_SYS_STATUS)):
        get, setter = stream(mid)
        specs.append(ParamSpec(pname, get, setter, 0.0, 120.0, doc="Hz"))
    if sensors is not None:
        specs += sensor_param_specs(sensors)
    return ParamTable(specs, send)
