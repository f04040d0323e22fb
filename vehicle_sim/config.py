"""Vehicle configuration: frozen dataclasses loaded from ``config/vehicle.yaml``,
``config/ndi.yaml`` and ``config/failsafe.yaml`` (the defaults live there, not here)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from mission.configio import config_path, load_yaml, rng


@dataclass(frozen=True)
class FastLoopConfig:
    """INDI body-rate loop: rate-error bandwidths (1/s) and the sensor/actuator sync filter."""

    k_p_1_s: float = field(metadata=rng(0.5, 40.0))
    k_q_1_s: float = field(metadata=rng(0.5, 40.0))
    k_r_1_s: float = field(metadata=rng(0.5, 40.0))
    sync_filter_hz: float = field(metadata=rng(1.0, 60.0))
    effectiveness_scale: float = field(default=1.0, metadata=rng(0.5, 2.0))


@dataclass(frozen=True)
class SlowLoopConfig:
    """Attitude loop: Euler-angle errors -> body-rate commands (kinematic inversion)."""

    k_roll_1_s: float = field(metadata=rng(0.1, 20.0))
    k_pitch_1_s: float = field(metadata=rng(0.1, 20.0))
    k_beta_1_s: float = field(metadata=rng(0.0, 20.0))
    max_roll_rate_deg_s: float = field(metadata=rng(1.0, 200.0))
    max_pitch_rate_deg_s: float = field(metadata=rng(1.0, 100.0))
    max_yaw_rate_deg_s: float = field(metadata=rng(1.0, 100.0))
    max_roll_deg: float = field(metadata=rng(5.0, 85.0))
    max_pitch_deg: float = field(metadata=rng(5.0, 60.0))
    max_alpha_deg: float = field(metadata=rng(5.0, 30.0))
    k_alpha_limit_1_s: float = field(metadata=rng(0.1, 20.0))


@dataclass(frozen=True)
class VerySlowLoopConfig:
    """Flight-path loop: (V, gamma, chi) -> (roll, pitch, thrust), onboard modes only."""

    k_gamma_1_s: float = field(metadata=rng(0.01, 10.0))
    ki_gamma_1_s2: float = field(metadata=rng(0.0, 5.0))
    k_chi_1_s: float = field(metadata=rng(0.01, 5.0))
    max_bank_deg: float = field(metadata=rng(5.0, 80.0))
    max_gamma_deg: float = field(metadata=rng(1.0, 30.0))
    k_speed_1_s: float = field(metadata=rng(0.0, 5.0))  # thrust per (m/s) of speed error
    ki_speed_1_s2: float = field(metadata=rng(0.0, 5.0))
    lift_scale: float = field(default=1.0, metadata=rng(0.5, 2.0))


@dataclass(frozen=True)
class SlowestLoopConfig:
    """Position loop: (x, y, h) -> (V, gamma, chi)."""

    altitude_time_constant_s: float = field(metadata=rng(1.0, 120.0))
    cross_track_gain_1_m: float = field(metadata=rng(1e-5, 0.1))
    max_intercept_deg: float = field(metadata=rng(10.0, 90.0))
    loiter_radius_m: float = field(metadata=rng(500.0, 50000.0))
    loiter_gain_1_m: float = field(metadata=rng(1e-5, 0.1))


@dataclass(frozen=True)
class NdiConfig:
    fast: FastLoopConfig
    slow: SlowLoopConfig
    very_slow: VerySlowLoopConfig
    slowest: SlowestLoopConfig


@dataclass(frozen=True)
class FailsafeConfig:
    """GCS-link failsafe (ArduPlane semantics; names as the parameters FS_*)."""

    short_timeout_s: float = field(metadata=rng(0.1, 60.0))
    long_timeout_s: float = field(metadata=rng(1.0, 600.0))
    short_action: Literal["hold_course", "none"] = "hold_course"
    long_action: Literal["rtl", "loiter", "none"] = "rtl"
    rtl_alt_m: float = field(default=3000.0, metadata=rng(100.0, 15000.0))
    rtl_alt_stack_m: float = field(default=150.0, metadata=rng(0.0, 2000.0))
    # RTL flies its entry course, wings level, until within this of its altitude, then turns
    # home (ArduPlane's RTL_CLIMB_MIN over the whole climb); 0: turn at once
    rtl_level_until_m: float = field(default=30.0, metadata=rng(0.0, 5000.0))

    def __post_init__(self):
        if self.long_timeout_s <= self.short_timeout_s:
            raise ValueError("long_timeout_s must be greater than short_timeout_s")


@dataclass(frozen=True)
class StreamRates:
    """Default telemetry rates (Hz); MAV_CMD_SET_MESSAGE_INTERVAL changes them at run time."""

    attitude_hz: float = field(metadata=rng(0.0, 120.0))
    global_position_int_hz: float = field(metadata=rng(0.0, 120.0))
    local_position_ned_hz: float = field(metadata=rng(0.0, 120.0))
    vfr_hud_hz: float = field(metadata=rng(0.0, 120.0))
    sys_status_hz: float = field(metadata=rng(0.0, 120.0))
    heartbeat_hz: float = field(metadata=rng(0.1, 10.0))
    mission_current_hz: float = field(metadata=rng(0.0, 50.0))
    adsb_vehicle_hz: float = field(metadata=rng(0.0, 50.0))
    gps_raw_int_hz: float = field(metadata=rng(0.0, 50.0))
    nav_controller_output_hz: float = field(metadata=rng(0.0, 50.0))
    servo_output_raw_hz: float = field(metadata=rng(0.0, 50.0))
    ekf_status_report_hz: float = field(metadata=rng(0.0, 50.0))
    home_position_hz: float = field(metadata=rng(0.0, 10.0))


@dataclass(frozen=True)
class VehicleConfig:
    """Plant set-up and the MAVLink endpoint's limits."""

    rate_hz: float = field(metadata=rng(50.0, 1000.0))
    initial_speed_m_s: float = field(metadata=rng(80.0, 500.0))
    initial_alt_m: float = field(metadata=rng(100.0, 15000.0))
    initial_heading_deg: float = field(metadata=rng(-360.0, 360.0))
    streams: StreamRates
    max_peers: int = field(default=8, metadata=rng(1, 64))
    peer_timeout_s: float = field(default=10.0, metadata=rng(1.0, 600.0))
    max_mission_items: int = field(default=700, metadata=rng(1, 10000))
    wp_acceptance_radius_m: float = field(default=500.0, metadata=rng(10.0, 10000.0))
    adsb_range_m: float = field(default=20000.0, metadata=rng(0.0, 500000.0))


@dataclass(frozen=True)
class VehicleSettings:
    """Everything the vehicle process reads from config/."""

    vehicle: VehicleConfig
    ndi: NdiConfig
    failsafe: FailsafeConfig


class Configured:
    """An object that owns a frozen config ``cfg`` and takes new values of its fields (the
    vehicle's parameters change them this way: :mod:`vehicle_sim.vehicle_params`)."""

    cfg: object

    def configure(self, **changes) -> None:
        """New values of fields of ``cfg`` (e.g. ``short_timeout_s=2.5``); ValueError, with
        nothing changed, if they break a rule of the config."""
        self.cfg = dataclasses.replace(self.cfg, **changes)


def load_settings(config_dir: str | Path | None = None) -> VehicleSettings:
    base = Path(config_dir) if config_dir else config_path()
    return VehicleSettings(
        vehicle=load_yaml(VehicleConfig, base / "vehicle.yaml"),
        ndi=load_yaml(NdiConfig, base / "ndi.yaml"),
        failsafe=load_yaml(FailsafeConfig, base / "failsafe.yaml"),
    )
