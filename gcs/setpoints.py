"""The setpoint the ground station sends: (alpha_c, mu_c, T_c) as SET_ATTITUDE_TARGET.

The wind-axis command becomes Euler angles from the aircraft's current flight-path angle and
track (:func:`mission.flightmech.attitude_from_wind_angles`) and a quaternion with its current
yaw; body rates are ignored (type_mask bits 0-2), thrust is clipped to 0..1 and
``time_boot_ms`` is the guidance time.
"""

from __future__ import annotations

from mission.flightmech import attitude_from_wind_angles, euler_to_quaternion
from mission.framing import mavlink2

from .leader import WindCommand
from .state import AircraftState

TYPE_MASK_IGNORE_RATES = 0b111


def attitude_target(sysid: int, s: AircraftState, cmd: WindCommand, t_s: float):
    """SET_ATTITUDE_TARGET for vehicle ``sysid`` flying ``s``, commanded ``cmd`` at ``t_s``."""
    roll, pitch, _ = attitude_from_wind_angles(cmd.alpha_rad, cmd.mu_rad, s.gamma_rad, s.chi_rad)
    q = euler_to_quaternion(roll, pitch, s.yaw_rad)
    return mavlink2.MAVLink_set_attitude_target_message(
        int(t_s * 1000) & 0xFFFFFFFF, sysid, 1, TYPE_MASK_IGNORE_RATES, list(q), 0.0, 0.0, 0.0,
        min(max(cmd.thrust, 0.0), 1.0))
