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
"""

from __future__ import annotations

import math

from mission.scenario import DEFAULT_MODEL

from .formation_turns import Envelope, load_envelope


class TypeTrims:
    """The types of a station's aircraft (sysid -> JSBSim model; missing: the f15)."""

    def __init__(self, models: dict[int, str], leader_sysid: int, follower_ids: tuple[int, ...]):
        self.leader_model = models.get(leader_sysid, DEFAULT_MODEL)
        self.follower_models = tuple(models.get(s, DEFAULT_MODEL) for s in follower_ids)
        members = tuple(dict.fromkeys((self.leader_model, *self.follower_models)))
        self.envelope: Envelope = load_envelope(models=members)
        self._own = ({m: load_envelope(models=(m,)) for m in members} if len(members) > 1
                     else {})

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


__all__ = ["TypeTrims"]
