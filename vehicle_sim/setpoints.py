"""Validation of GUIDED setpoints: SET_ATTITUDE_TARGET and SET_POSITION_TARGET_GLOBAL_INT.

A setpoint is either turned into a validated value or rejected with a reason (the vehicle
counts reasons). Rules (docs/security.md):
- the quaternion must be finite and its norm within 1 % of 1 (corrupt, not normalised);
- thrust must be finite and in [0, 1] unless the throttle-ignore bit is set;
- a body rate that is NaN means "unset" (no feed-forward); inf or |rate| > 10 rad/s is rejected;
- attitude-ignore (rate-only) setpoints are not supported on this fixed wing: rejected;
- position targets need finite lat/lon in range and a finite altitude in a global frame.
"""

from __future__ import annotations

import math

from mission.flightmech import quaternion_to_euler

from .autopilot import AttitudeTarget
from mission.framing import mavlink2

_ROLL_RATE_IGNORE = mavlink2.ATTITUDE_TARGET_TYPEMASK_BODY_ROLL_RATE_IGNORE
_PITCH_RATE_IGNORE = mavlink2.ATTITUDE_TARGET_TYPEMASK_BODY_PITCH_RATE_IGNORE
_THROTTLE_IGNORE = mavlink2.ATTITUDE_TARGET_TYPEMASK_THROTTLE_IGNORE
_ATTITUDE_IGNORE = mavlink2.ATTITUDE_TARGET_TYPEMASK_ATTITUDE_IGNORE
MAX_RATE_RAD_S = 10.0
GLOBAL_FRAMES = (mavlink2.MAV_FRAME_GLOBAL_INT, mavlink2.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                 mavlink2.MAV_FRAME_GLOBAL, mavlink2.MAV_FRAME_GLOBAL_RELATIVE_ALT)


def _rate(value: float, ignored: bool) -> float | str:
    if ignored or math.isnan(value):
        return 0.0
    if not math.isfinite(value) or abs(value) > MAX_RATE_RAD_S:
        return "bad_rate"
    return value


def attitude_target(msg, last_thrust: float) -> AttitudeTarget | str:
    """SET_ATTITUDE_TARGET -> AttitudeTarget, or a rejection reason string."""
    mask = msg.type_mask
    if mask & _ATTITUDE_IGNORE:
        return "attitude_ignored_unsupported"
    w, x, y, z = msg.q
    isfinite = math.isfinite
    if not (isfinite(w) and isfinite(x) and isfinite(y) and isfinite(z)):
        return "quaternion_not_finite"
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    if abs(norm - 1.0) > 0.01:
        return "quaternion_not_unit"
    roll, pitch, _yaw = quaternion_to_euler(w / norm, x / norm, y / norm, z / norm)
    if mask & _THROTTLE_IGNORE:
        thrust = last_thrust
    else:
        thrust = msg.thrust
        if not math.isfinite(thrust) or not 0.0 <= thrust <= 1.0:
            return "thrust_out_of_range"
    p = _rate(msg.body_roll_rate, bool(mask & _ROLL_RATE_IGNORE))
    q_rate = _rate(msg.body_pitch_rate, bool(mask & _PITCH_RATE_IGNORE))
    if isinstance(p, str) or isinstance(q_rate, str):
        return "bad_rate"
    return AttitudeTarget(roll, pitch, thrust, p, q_rate)


def position_target(msg, home_alt_m: float) -> tuple[float, float, float] | str:
    """SET_POSITION_TARGET_GLOBAL_INT -> (lat_deg, lon_deg, alt_m MSL) or a rejection reason."""
    if msg.coordinate_frame not in (mavlink2.MAV_FRAME_GLOBAL_INT,
                                    mavlink2.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT):
        return "unsupported_frame"
    if msg.type_mask & 0b111:
        return "position_ignored_unsupported"
    lat, lon = msg.lat_int * 1e-7, msg.lon_int * 1e-7
    if not (-90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0):
        return "lat_lon_out_of_range"
    if not math.isfinite(msg.alt) or not -500.0 <= msg.alt <= 30000.0:
        return "alt_out_of_range"
    alt = msg.alt + (home_alt_m if msg.coordinate_frame
                     == mavlink2.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT else 0.0)
    return lat, lon, alt
