"""The leader's ride: the part of its planned avoidance shift it has flown, which moves every
slot already (the slots sit on the leader).

The predictive field asks the leader for a shift (right, up; m) off its route line and adds to
every slot the part it has not flown yet (docs/avoidance.md, "The formation: the leader's shift
and the slots", point 3). The station's shaper (:mod:`gcs.shift_shaper`) moves the slots'
shifts off the leader's route line, so it needs the flown part too, with its rate and its
sideways acceleration: :func:`leader_ride`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mission.angles import G0_M_S2, wrap_pi

from .obstacles import track_axes


def leader_flown_m(plan_m, cross_track_m: float, above_route_m: float) -> np.ndarray:
    """The part (2,: right, up; m) of the leader's planned shift ``plan_m`` (right, up; m) it
    has flown: its cross-track error and its height above the route's altitude (m), each
    clipped between 0 and the plan."""
    plan = np.asarray(plan_m, dtype=float)
    return np.clip(np.array([cross_track_m, above_route_m]), np.minimum(plan, 0.0),
                   np.maximum(plan, 0.0))


def in_slot_frame(shift_m, leader_course_rad: float, frame_course_rad: float
                  ) -> tuple[np.ndarray, np.ndarray]:
    """A leader's (right, up; m) shift off its reference course ``leader_course_rad`` as a
    horizontal displacement (2,: north, east; m) and in the slots' frame of course
    ``frame_course_rad`` (3,: forward, right, up; m)."""
    _, n_l = track_axes(leader_course_rad)
    t_hat, n_hat = track_axes(frame_course_rad)
    xy = np.ravel(n_l) * shift_m[0]
    return xy, np.array([xy @ np.ravel(t_hat), xy @ np.ravel(n_hat), shift_m[1]])


@dataclass(frozen=True)
class Ride:
    """The leader's flown part of its shift in the slots' frame (forward, right, up): offset
    ``offset_m`` (3,) m, its rate ``rate_m_s`` (3,) m/s and acceleration ``accel_m_s2`` (3,)
    m/s^2; the leader's speed ``speed_m_s`` (m/s): a ride that moves faster has moved with its
    route line or its plan, not with the leader."""

    offset_m: np.ndarray
    rate_m_s: np.ndarray
    accel_m_s2: np.ndarray
    speed_m_s: float


def leader_ride(snap, plan_m) -> Ride:
    """The leader's :class:`Ride` in snapshot ``snap`` (:class:`gcs.snapshot.FormationSnapshot`)
    for its planned shift ``plan_m`` (right, up; m). While the leader flies inside its plan the
    ride moves with it: its velocity off the route line and its sideways acceleration (its
    bank's, less the line's own turn); clipped at 0 or at the plan, it does not move."""
    ref, lead = snap.reference, snap.leader
    course = ref.course_rad if ref.course_rad is not None else lead.chi_rad
    frame_course = snap.slot_frame.course_rad
    plan = np.asarray(plan_m, dtype=float)
    off = np.array([ref.cross_track_m, lead.h_m - ref.h_m if ref.h_m is not None else 0.0])
    part = leader_flown_m(plan, *off)
    inside = (part == off) & (plan != 0.0)
    rate = np.where(inside, [lead.speed_m_s * math.sin(wrap_pi(lead.chi_rad - course)),
                             -lead.vd_m_s], 0.0)
    accel = np.where(inside, [G0_M_S2 * math.tan(lead.mu_rad)
                              - lead.speed_m_s * ref.rate_rad_s, 0.0], 0.0)
    return Ride(*(in_slot_frame(v, course, frame_course)[1] for v in (part, rate, accel)),
                float(lead.speed_m_s))
