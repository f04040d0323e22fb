"""What one guidance tick knows, built once per tick and read by guidance, avoidance and the
setpoints: :class:`FormationSnapshot`.

Every state is predicted to the tick time (:meth:`gcs.state.StateTracker.predict`); the slots
are the designed ones of the formation in force (the avoidance's shifts are its output, not
part of its input); the leader's reference is the route line it flies (course, cross-track
error and altitude); traffic is every ADS-B target as last reported, with named fields.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from .formation_frame import FormationFrame
from .state import AircraftState


@dataclass(frozen=True)
class Traffic:
    """One ADS-B target as last reported: ``t_s`` the report's time (s, on its sender's clock),
    position in the local frame (m; ``h_m`` its reported altitude), ground velocity (m/s) and
    the threat radius (m) the station assumes for its emitter category."""

    icao: int
    t_s: float
    x_m: float
    y_m: float
    h_m: float
    vn_m_s: float
    ve_m_s: float
    radius_m: float

    def position_at(self, t_s: float) -> tuple[float, float]:
        """(x_m, y_m) advanced on its reported velocity to ``t_s`` (s)."""
        return self.x_m + self.vn_m_s * (t_s - self.t_s), self.y_m + self.ve_m_s * (t_s - self.t_s)


@dataclass(frozen=True)
class LeaderReference:
    """The route line the leader flies: its course (rad; None before the leader's guidance has
    run), the leader's cross-track error from it (m, right positive), the route's altitude
    (m; None as the course) and the line's turn rate at the leader (rad/s, positive right: a
    planned turn's; 0 on a leg)."""

    course_rad: float | None = None
    cross_track_m: float = 0.0
    h_m: float | None = None
    rate_rad_s: float = 0.0


@dataclass(frozen=True, eq=False)
class SlotArrays:
    """The followers' designed slots (m, in the formation's frame: forward, right, up), one
    entry per follower in the station's follower order. Arrays are read-only."""

    dx_m: np.ndarray
    dy_m: np.ndarray
    dh_m: np.ndarray

    @staticmethod
    def of(slots: Mapping, ids) -> "SlotArrays":
        """From a formation's ``{sysid: Slot}`` for the followers ``ids``."""
        out = [np.array([getattr(slots[s], f) for s in ids], dtype=float)
               for f in ("dx_m", "dy_m", "dh_m")]
        for a in out:
            a.flags.writeable = False
        return SlotArrays(*out)


@dataclass(frozen=True, eq=False)
class FormationSnapshot:
    """One guidance tick's view of the formation.

    ``states``: every vehicle's state predicted to ``t_s`` (None: never heard), the leader's
    included; ``followers``: the predicted follower states in ``follower_ids`` order;
    ``guided``: whether each follower has a state, a live link and a sound navigation (the
    others' rows are left alone by the controller); ``formation_id`` and ``slots``: the
    formation in force and its designed slots; ``nav_margin_m``: sysid -> threat radius
    widening in the avoidance (m; only nonzero ones: empty with ideal sensors); ``nav_held``:
    the followers held on a safe course for a degraded navigation (:mod:`gcs.nav_health`);
    ``frame``: the slots' frame of this step.
    """

    t_s: float
    leader: AircraftState
    states: Mapping[int, AircraftState | None]
    follower_ids: tuple[int, ...]
    followers: tuple[AircraftState | None, ...]
    guided: tuple[bool, ...]
    formation_id: int
    slots: SlotArrays
    reference: LeaderReference
    traffic: tuple[Traffic, ...]
    nav_margin_m: Mapping[int, float] = field(default_factory=dict)
    nav_held: frozenset[int] = frozenset()
    frame: FormationFrame | None = None

    @property
    def slot_frame(self) -> FormationFrame:
        """The frame the slots are laid out on (:mod:`gcs.formation_frame`; the leader's track
        where the snapshot has none)."""
        return self.frame if self.frame is not None else FormationFrame.of_track(self.leader)

    def seen(self, max_age_s: float) -> dict[int, AircraftState]:
        """The states predicted no further than ``max_age_s`` (s) from their last sample."""
        return {k: v for k, v in self.states.items() if v is not None and v.age_s <= max_age_s}
