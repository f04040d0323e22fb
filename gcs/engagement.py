"""Which followers the formation controller flies, how it takes one over, and what it is told
when the formation changes."""

from __future__ import annotations

from typing import Callable

import numpy as np

from .slot_errors import N_ERRORS
from .state import AircraftState


class Engagement:
    """The followers ``follower_ids`` (row order of the error matrix) and the ``controller``
    that flies them; ``formations``: formation id -> follower sysid -> slot."""

    def __init__(self, controller, follower_ids: tuple[int, ...], formations: dict,
                 bumpless_max_error_m: float):
        self.controller = controller
        self.follower_ids = follower_ids
        self.formations = formations
        self.bumpless_max_error_m = bumpless_max_error_m
        self.engaged: set[int] = set()
        self._fid: int | None = None  # the formation the followers were last guided to
        self._shifts: np.ndarray | None = None  # the avoidance's slot shifts last step (n, 3)
        self._turning = False  # the leader is flying a planned turn (position channels held)

    def release(self, sysid: int) -> None:
        """``sysid`` is no longer flown (its link was lost): the next take-over engages it."""
        self.engaged.discard(sysid)

    def engage(self, i: int, sysid: int, f: AircraftState, errors: np.ndarray,
               rates: np.ndarray, ff: np.ndarray, thrust: Callable[[int], float]) -> None:
        """Take over follower ``i`` (at start, or when it rejoins after a link loss) from the
        state ``f`` it flies; ``thrust(sysid)``: the thrust (0..1) it flies now.

        Near its slot the take-over is bumpless (integrators set so the first command equals
        the alpha/thrust/bank it flies now). Far from it (a rejoin), bumpless would park the
        whole proportional action in integrators that, outside their zone, never unwind: the
        controller restarts from zero integrators instead and the vehicle's attitude loop
        smooths the step.
        """
        mask = np.zeros(len(self.follower_ids), dtype=bool)
        mask[i] = True
        self.engaged.add(sysid)
        if np.nanmax(np.abs(errors[i, :3])) > self.bumpless_max_error_m:
            self.controller.reset(mask)
            return
        current = np.array([f.alpha_rad, thrust(sysid), f.mu_rad])
        self.controller.handover(current, mask, errors=errors, error_rates=rates, feedforward=ff)

    def note_formation(self, fid: int) -> None:
        """At a formation change, tell the controller which followers' slot set-points stepped
        (x, y, z channels of the error matrix) so that their integrators wait out the approach,
        and their other position channels while it lasts (gcs/pid.py, "Set-point steps")."""
        if fid == self._fid:
            return
        old, self._fid = self._fid, fid
        if old is None:
            return
        a, b = self.formations[old], self.formations[fid]
        stepped = np.zeros((len(self.follower_ids), N_ERRORS), dtype=bool)
        for i, s in enumerate(self.follower_ids):
            if s in a and s in b:
                stepped[i, :3] = (a[s].dx_m != b[s].dx_m, a[s].dy_m != b[s].dy_m,
                                  a[s].dh_m != b[s].dh_m)
        self._begin(stepped)

    def note_shifts(self, ddx_m: np.ndarray, ddy_m: np.ndarray, ddh_m: np.ndarray,
                    resolution_m: float = 0.0) -> None:
        """The avoidance's slot shifts (m, one per follower) of this guidance step. A shift
        that changed by more than ``resolution_m`` (m: what the avoidance resolves, its
        solver's tolerance) since the last change counted is a set-point step of that
        channel, as a formation change is: its integrator, and the follower's other position
        channels, wait out the approach (gcs/pid.py, "Set-point steps"), so an avoidance
        manoeuvre, and the return to the slot after it, are not integrated as trim. A channel
        still approaching an earlier change is not restarted, so a shift that keeps moving
        does not hold it for ever; nor does a shift that settles by a fraction of a metre a
        step, or rounding noise (1e-14 m) on an along-track shift of 0: they are no step, and
        the position channels integrate a trim error while the shift is held."""
        shifts = np.column_stack([ddx_m, ddy_m, ddh_m]).astype(np.float64)
        prev = self._shifts
        if prev is None or prev.shape != shifts.shape:
            prev = np.zeros_like(shifts)
        changed = np.abs(shifts - prev) > resolution_m
        self._shifts = np.where(changed, shifts, prev)
        stepped = np.zeros((len(self.follower_ids), N_ERRORS), dtype=bool)
        stepped[:, :3] = changed
        self._begin(stepped, restart=False)

    def note_turn(self, turning: bool) -> None:
        """While the leader flies a planned turn every slot's path curves, and the followers'
        lag behind it is a transient, not a trim: their position channels are held for as
        long as the turn lasts (gcs/pid.py, "Holds"; docs/turns.md, "Integral action")."""
        if turning != self._turning:
            self._turning = turning
            held = np.zeros((len(self.follower_ids), N_ERRORS), dtype=bool)
            held[:, :3] = turning
            self.controller.hold(held)

    def _begin(self, stepped: np.ndarray, restart: bool = True) -> None:
        if stepped.any():
            # the position channels of a follower whose slot moved are disturbed by its
            # manoeuvre whether or not their own offset changed (gcs/pid.py, "Set-point steps")
            coupled = np.zeros_like(stepped)
            coupled[:, :3] = stepped[:, :3].any(axis=1, keepdims=True)
            self.controller.begin_approach(stepped, coupled, restart)
