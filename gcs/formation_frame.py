"""The formation's frame: the course its slots are laid out on and the rate it turns at
(docs/avoidance.md, "The formation's frame").

The slots sit on the leader's position, on its *reference* course (the route leg or planned
turn it flies, :class:`gcs.snapshot.LeaderReference`), not on its instantaneous track. A
leader that sidesteps an obstacle, or captures its line, flies up to its intercept angle off
that course; a formation laid on its track would rotate about it by as much, swinging a slot
1 km behind by 1000 sin(angle) m although that slot's own path needed nothing. On the
reference course the formation translates with the leader instead.

:class:`FrameTracker` follows the reference course at no more than the turn rate of the bank
limit (a leg switch without a planned turn, or the first reference after the leader's
handover, is slewed to rather than stepped; a planned turn is never faster, so the frame is
the reference exactly in normal flight) and reports the rate it turned at. Without a
reference (no route yet) the frame is the leader's track and measured turn rate. On the
reference the frame turns at the reference's own rate (a planned turn's, 0 on a leg), not at
a rate differentiated from its course.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from mission.angles import wrap_pi
from mission.flightmech import coordinated_turn_rate_rad_s

from .state import AircraftState, turn_rate_rad_s

if TYPE_CHECKING:
    from .snapshot import LeaderReference


@dataclass(frozen=True)
class FormationFrame:
    """The slots' frame: ``course_rad`` (rad from north) and ``rate_rad_s`` (rad/s, positive
    to the right), the rate the frame turns at."""

    course_rad: float
    rate_rad_s: float

    @staticmethod
    def of_track(leader: AircraftState) -> "FormationFrame":
        """The leader's own track frame: its track and measured turn rate."""
        return FormationFrame(leader.chi_rad, turn_rate_rad_s(leader))


class FrameTracker:
    """The :class:`FormationFrame` of each guidance step (module doc); ``max_bank_rad``: the
    bank whose coordinated turn bounds the frame's rate."""

    def __init__(self, max_bank_rad: float):
        self.max_bank_rad = max_bank_rad
        self.frame: FormationFrame | None = None

    def update(self, leader: AircraftState, reference: LeaderReference,
               step_s: float) -> FormationFrame:
        """The frame after a guidance step of ``step_s`` (s) towards the ``reference`` line
        (its course None: the leader's track): on it, turning at its rate, when it is within
        this step's slew; slewed towards it otherwise."""
        if reference.course_rad is None:
            self.frame = FormationFrame.of_track(leader)
            return self.frame
        prev = self.frame.course_rad if self.frame is not None else leader.chi_rad
        bound = coordinated_turn_rate_rad_s(max(leader.speed_m_s, 50.0), self.max_bank_rad)
        gap = wrap_pi(reference.course_rad - prev)
        if abs(gap) <= bound * step_s:
            self.frame = FormationFrame(reference.course_rad, reference.rate_rad_s)
        else:
            turn = math.copysign(bound * step_s, gap)
            self.frame = FormationFrame(wrap_pi(prev + turn), turn / step_s)
        return self.frame
