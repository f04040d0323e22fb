"""GCS configuration (``config/gcs.yaml``): loop rate, links, leader guidance, failsafe logic."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from mission.adsb_emitter import EMITTER_TYPES, emitter_name
from mission.configio import config_path, load_yaml, rng

from .formation_turns import FormationTurnConfig


@dataclass(frozen=True)
class LeaderGuidanceConfig:
    """Route following for the leader (by attitude setpoints, like the followers)."""

    k_chi_1_s: float = field(metadata=rng(0.01, 5.0))  # course error -> turn rate
    max_bank_deg: float = field(metadata=rng(5.0, 80.0))
    cross_track_gain_1_m: float = field(metadata=rng(1e-5, 0.1))
    max_intercept_deg: float = field(metadata=rng(5.0, 90.0))
    altitude_time_constant_s: float = field(metadata=rng(1.0, 120.0))
    max_gamma_deg: float = field(metadata=rng(1.0, 30.0))
    k_gamma: float = field(metadata=rng(0.0, 10.0))  # rad alpha per rad gamma error
    ki_gamma_1_s: float = field(metadata=rng(0.0, 10.0))
    k_speed_1_m_s: float = field(metadata=rng(0.0, 1.0))  # thrust per m/s
    ki_speed: float = field(metadata=rng(0.0, 1.0))
    turn_bank_reserve: float = field(metadata=rng(0.0, 0.9))  # share of tan(bank) kept in turns
    max_alpha_deg: float = field(metadata=rng(1.0, 25.0))
    min_alpha_deg: float = field(metadata=rng(-10.0, 0.0))
    alpha_i_limit_deg: float = field(metadata=rng(0.0, 25.0))  # |flight-path integral|, deg alpha
    thrust_i_limit: float = field(metadata=rng(0.0, 1.0))  # |speed integral|, thrust


@dataclass(frozen=True)
class NavConfig:
    """How the GCS judges and uses each vehicle's navigation estimate (:mod:`gcs.nav_health`,
    the tracker's filter in :mod:`gcs.state`); defaults are config/gcs.yaml's."""

    recovery_s: float = field(default=3.0, metadata=rng(0.0, 600.0))
    report_timeout_s: float = field(default=3.0, metadata=rng(0.2, 600.0))
    jump_gate_m: float = field(default=20.0, metadata=rng(0.1, 100000.0))
    jump_gate_sigmas: float = field(default=5.0, metadata=rng(0.0, 100.0))
    jump_accel_m_s2: float = field(default=100.0, metadata=rng(0.0, 1000.0))
    degraded_margin_m: float = field(default=150.0, metadata=rng(0.0, 10000.0))
    accuracy_margin_sigmas: float = field(default=3.0, metadata=rng(0.0, 100.0))
    accel_noise_m_s2: float = field(default=3.0, metadata=rng(0.01, 1000.0))
    manoeuvre_noise: float = field(default=0.5, metadata=rng(0.0, 10.0))
    yaw_rate_filter_s: float = field(default=0.2, metadata=rng(0.0, 10.0))


@dataclass(frozen=True)
class GcsConfig:
    guidance_rate_hz: float = field(metadata=rng(1.0, 200.0))
    avoidance_rate_hz: float = field(metadata=rng(0.5, 200.0))
    telemetry_rate_hz: float = field(metadata=rng(1.0, 120.0))
    heartbeat_timeout_s: float = field(metadata=rng(0.2, 60.0))
    leader_dead_reckon_s: float = field(metadata=rng(0.0, 120.0))
    lost_obstacle_s: float = field(metadata=rng(0.0, 3600.0))
    bumpless_max_error_m: float = field(metadata=rng(0.0, 100000.0))
    trim_filter_s: float = field(metadata=rng(0.1, 600.0))  # low-pass of the leader's 1-g alpha
    adsb_obstacle_radius_m: float = field(metadata=rng(1.0, 10000.0))
    adsb_obstacle_safe_distance_m: float = field(metadata=rng(0.0, 10000.0))
    adsb_obstacle_height_m: float = field(metadata=rng(1.0, 30000.0))
    leader: LeaderGuidanceConfig
    formation_turns: FormationTurnConfig
    unused_streams: tuple[str, ...] = ()  # MAVLink message names turned off on every vehicle
    # by emitter category (mission.adsb_emitter names): the threat radius (m) assumed for an
    # ADS-B target of that category; any other category: adsb_obstacle_radius_m
    adsb_emitter_radius_m: dict[str, float] = field(default_factory=dict,
                                                    metadata=rng(1.0, 10000.0))
    # GPS_RAW_INT and EKF_STATUS_REPORT requested from every vehicle (the navigation health)
    nav_report_rate_hz: float = field(default=5.0, metadata=rng(0.5, 50.0))
    nav: NavConfig = field(default_factory=NavConfig)

    def __post_init__(self):
        from mission.framing import mavlink2

        for name in self.unused_streams:
            if not hasattr(mavlink2, f"MAVLINK_MSG_ID_{name}"):
                raise ValueError(f"unused_streams: {name!r} is not a MAVLink message name")
        for name in self.adsb_emitter_radius_m:
            if name not in EMITTER_TYPES:
                raise ValueError(f"adsb_emitter_radius_m: {name!r} is not an ADS-B emitter "
                                 f"category (one of {', '.join(EMITTER_TYPES)})")

    def traffic_radius_m(self, emitter: int | str) -> float:
        """The threat radius (m) assumed for an ADS-B target of emitter category ``emitter``
        (an ADSB_EMITTER_TYPE value or its name)."""
        name = emitter if isinstance(emitter, str) else emitter_name(emitter)
        return self.adsb_emitter_radius_m.get(name, self.adsb_obstacle_radius_m)


def load_gcs_config(path: str | Path | None = None) -> GcsConfig:
    return load_yaml(GcsConfig, path or config_path("gcs.yaml"))
