"""Formations of several aircraft types (docs/turns.md, "Mixed types"): the envelope the
formation flies (the most limited member's, :meth:`gcs.formation_turns.Envelope.most_limited`)
and each follower's trims relative to the leader's.

The follower feed-forward (:func:`gcs.slot_errors.error_rows`) is the formation's 1-g alpha and
thrust trim, measured on the leader. A follower of another type trims elsewhere at the same
altitude and speed (config/aircraft/<model>_envelope.yaml, the measured level trims): its alpha
feed-forward is moved by the difference of the two types' trim alphas there (a ratio would
scale each type's zero-lift alpha too), its thrust scaled by the ratio of their trim thrusts;
0 and 1 where either is not measured. A follower of the leader's type keeps the leader's trims
(exactly 0 and 1).

The controllers' gains were tuned on one type (``TUNED_MODEL``, the training set's). A
follower of another type gets them scaled, per channel, by the ratio of the two types' control
authority at the flight condition, so that each loop keeps the tuned dynamics (the gain times
the plant's acceleration per unit of command, :func:`control_authority`):

- x and v (thrust): ``b_x = |a_idle| / T_trim``, the idle deceleration over the trim thrust
  (the side of the trim with less authority for these aircraft, as in the neutral design,
  docs/tuning.md);
- z and gamma (alpha): ``b_z = qbar S CL_alpha / m``, read from the level trims: at one
  altitude ``alpha = alpha_0 + k / V^2`` with ``k = 2 m g / (rho S CL_alpha)``, so
  ``b_z = g V^2 / k``, ``k`` the slope of the trim alpha over ``1 / V^2`` between the
  measured trims either side of ``V``;
- y, chi and mu (bank): 1, the lateral acceleration per rad of bank is ``g`` for every type.

A scale is 1 where either type's trims are not measured there.
"""

from __future__ import annotations

import math

import numpy as np

from mission.angles import G0_M_S2
from mission.scenario import DEFAULT_MODEL

from .controllers import CHANNELS
from .formation_turns import Envelope, load_envelope

# the error-matrix columns each authority ratio scales (module doc)
_THRUST_COLUMNS = [CHANNELS.index("x"), CHANNELS.index("v")]
_ALPHA_COLUMNS = [CHANNELS.index("z"), CHANNELS.index("gamma")]


#: the aircraft type the installed controller gains were tuned on (the training set's)
TUNED_MODEL = DEFAULT_MODEL


def control_authority(envelope: Envelope, alt_m: float, speed_m_s: float
                      ) -> tuple[float, float]:
    """(b_x m/s^2 per unit thrust, b_z m/s^2 per rad of alpha) of a type at (alt_m,
    speed_m_s), from its measured level trims and accelerations (module doc); NaN where not
    measured."""
    _alpha, thrust = envelope.trims(alt_m, speed_m_s)
    _acc, dec = envelope.accelerations(alt_m, speed_m_s)
    b_x = -dec / thrust if thrust > 0.0 else math.nan
    # the measured speeds either side of V: the law is exact between grid points, where a
    # linear interpolation over V is not
    grid = np.asarray(envelope.speeds, dtype=np.float64)
    j = int(np.clip(np.searchsorted(grid, speed_m_s, side="right"), 1, len(grid) - 1))
    v1, v2 = float(grid[j - 1]), float(grid[j])
    a1, a2 = envelope.trims(alt_m, v1)[0], envelope.trims(alt_m, v2)[0]
    k = (a1 - a2) / (1.0 / (v1 * v1) - 1.0 / (v2 * v2))
    b_z = G0_M_S2 * speed_m_s * speed_m_s / k if k > 0.0 else math.nan
    return b_x, b_z


class TypeTrims:
    """The types of a station's aircraft (sysid -> JSBSim model; missing: the f15)."""

    def __init__(self, models: dict[int, str], leader_sysid: int, follower_ids: tuple[int, ...]):
        self.leader_model = models.get(leader_sysid, DEFAULT_MODEL)
        self.follower_models = tuple(models.get(s, DEFAULT_MODEL) for s in follower_ids)
        members = tuple(dict.fromkeys((self.leader_model, *self.follower_models)))
        self.envelope: Envelope = load_envelope(models=members)
        self._own = ({m: load_envelope(models=(m,)) for m in members} if len(members) > 1
                     else {})
        self._scaled = any(m != TUNED_MODEL for m in self.follower_models)
        self._scales: tuple[tuple, np.ndarray] | None = None
        if self._scaled:
            for m in (TUNED_MODEL, *self.follower_models):
                self._own.setdefault(m, load_envelope(models=(m,)))

    def factors(self, alt_m: float, speed_m_s: float) -> list[tuple[float, float]] | None:
        """Per follower (alpha offset rad, thrust factor) at (alt_m, speed_m_s); None when
        every follower is of the leader's type."""
        if not self._own:
            return None
        lead = self._own[self.leader_model].trims(alt_m, speed_m_s)
        out = []
        for m in self.follower_models:
            if m == self.leader_model:
                out.append((0.0, 1.0))
                continue
            (a_f, t_f), (a_l, t_l) = self._own[m].trims(alt_m, speed_m_s), lead
            out.append((a_f - a_l if math.isfinite(a_f) and math.isfinite(a_l) else 0.0,
                        t_f / t_l if math.isfinite(t_f) and math.isfinite(t_l) and t_l > 0.0
                        else 1.0))
        return out

    def drag_rises(self, alt_m: float, speed_m_s: float) -> list[float]:
        """Per follower its type's drag rise with load factor at (alt_m, speed_m_s)
        (:meth:`gcs.formation_turns.Envelope.drag_rise`; NaN where not measured)."""
        return [(self._own.get(m) or self.envelope).drag_rise(alt_m, speed_m_s)
                for m in self.follower_models]

    def gain_scales(self, alt_m: float, speed_m_s: float) -> np.ndarray | None:
        """Per follower and error channel (n, 7: x y z v gamma chi mu) the factor on the
        tuned gains at (alt_m, speed_m_s) (module doc); None when every follower is of the
        tuned type."""
        if not self._scaled:
            return None
        key = (round(alt_m / 100.0), round(speed_m_s))  # re-derived per 100 m and per m/s
        if self._scales is not None and self._scales[0] == key:
            return self._scales[1]
        tuned = control_authority(self._own[TUNED_MODEL], alt_m, speed_m_s)
        out = np.ones((len(self.follower_models), len(CHANNELS)))
        for i, m in enumerate(self.follower_models):
            if m == TUNED_MODEL:
                continue
            own = control_authority(self._own[m], alt_m, speed_m_s)
            sx, sz = (t / o if math.isfinite(t) and math.isfinite(o) and o > 0.0 else 1.0
                      for t, o in zip(tuned, own))
            out[i, _THRUST_COLUMNS] = sx
            out[i, _ALPHA_COLUMNS] = sz
        self._scales = key, out
        return out


__all__ = ["TypeTrims", "control_authority"]
