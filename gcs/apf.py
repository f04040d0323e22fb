"""The APF's configuration, ``config/apf.yaml`` (:class:`ApfConfig`), and its outputs as
references (docs/avoidance.md).

The file holds the default ``mode``, the shared Eq. 23 ``gains`` (Table 6), the other aircraft
as threats (``aircraft``), the command ``limits``, the paper mode's ``exponent_distance`` and
``min_rho_m`` and each mode's own section: ``lookahead`` (:class:`gcs.apf_lookahead.LookaheadConfig`)
and ``predictive`` (:class:`gcs.apf_field.FieldConfig`). The modes, one module each:

``predictive`` (default)
    The improved field along each aircraft's predicted path, summed over every threat and
    minimised over a 3-D shift of its reference: :mod:`gcs.apf_predictive` (the station's
    leader-first solve) on :mod:`gcs.apf_field` (the field and its solver).
``lookahead``
    A geometric closest-approach shift to a clearance target, Eq. 23 ranking the threats:
    :mod:`gcs.apf_lookahead`.
``paper``
    Eq. 23 literally, at the aircraft's current position: :mod:`gcs.apf_paper`.

What they share (Eq. 23, the time weight, self exclusion, the worst threat per aircraft, the
command type :class:`gcs.apf_kernel.AvoidanceCommand`) is :mod:`gcs.apf_kernel`;
:func:`gcs.avoidance.make_avoider` builds the station's avoider of a mode.

Output, one representation for all modes: a displacement of the aircraft's reference in its
horizontal track frame (``lateral_m`` right-positive, ``along_m`` forward; ``up_m`` in
predictive mode) plus ``speed_bias_m_s``. :func:`slot_reference` turns it into a modified slot
reference for a follower, :func:`leader_course` into a modified course (and speed) for the
leader.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

from mission.configio import config_path, load_yaml, rng

from .apf_field import FieldConfig
from .apf_kernel import AvoidanceCommand, as3
from .apf_lookahead import LookaheadConfig
from .obstacles import track_axes

_POS = rng(0.0, None, lo_open=True)


@dataclass(frozen=True)
class ApfGains:
    """Table 6: K_att, K_rep, influence radii d01 (static) / d02 (moving) in m, n, zeta."""

    k_att: float = field(default=0.8, metadata=rng(0.0, None))
    k_rep: float = field(default=1.2, metadata=rng(0.0, None))
    d0_static_m: float = field(default=200.0, metadata=_POS)
    d0_dynamic_m: float = field(default=150.0, metadata=_POS)
    n: float = field(default=1.6, metadata=rng(0.0, 10.0))
    zeta: float = field(default=0.4, metadata=rng(0.0, None))


@dataclass(frozen=True)
class AircraftRepulsion:
    """Other aircraft as moving points: influence radius, clearance aimed for, required minimum (m)."""

    influence_m: float = field(default=300.0, metadata=_POS)
    clearance_m: float = field(default=200.0, metadata=rng(0.0, None))
    min_separation_m: float = field(default=100.0, metadata=rng(0.0, None))
    head_on_side: Literal["left", "right"] = "right"


@dataclass(frozen=True)
class OutputLimits:
    """Command limits (m, m/s, rad) and the displacement <-> course conversion length L_c (m)."""

    max_lateral_m: float = field(default=1500.0, metadata=rng(0.0, None))
    max_along_m: float = field(default=500.0, metadata=rng(0.0, None))
    max_speed_bias_m_s: float = field(default=20.0, metadata=rng(0.0, None))
    max_course_bias_rad: float = field(default=1.0, metadata=rng(0.0, 1.5))
    course_lookahead_m: float = field(default=1500.0, metadata=_POS)


@dataclass(frozen=True)
class ApfConfig:
    """``config/apf.yaml`` (module doc): the default mode, the paper mode's Eq. 23 exponent
    normalisation and floor (m), the shared gains, aircraft and limits, each mode's section."""

    mode: Literal["predictive", "lookahead", "paper"] = "predictive"
    exponent_distance: Literal["d0", "metres"] = "d0"
    min_rho_m: float = field(default=1.0, metadata=_POS)
    gains: ApfGains = ApfGains()
    lookahead: LookaheadConfig = LookaheadConfig()
    aircraft: AircraftRepulsion = AircraftRepulsion()
    limits: OutputLimits = OutputLimits()
    predictive: FieldConfig = FieldConfig()

    def d0_by_kind(self) -> np.ndarray:
        """Influence radius d0 (m) indexed by obstacle kind (static, moving, aircraft)."""
        g = self.gains
        return np.array([g.d0_static_m, g.d0_dynamic_m, self.aircraft.influence_m])

    def clearance_by_kind(self) -> np.ndarray:
        """Look-ahead clearance target (m) indexed by obstacle kind."""
        la = self.lookahead
        return np.array([la.clearance_static_m, la.clearance_dynamic_m, self.aircraft.clearance_m])


def load_apf_config(path: str | Path | None = None) -> ApfConfig:
    """Load ``config/apf.yaml`` (or ``path``); raises :class:`mission.configio.ConfigError`."""
    return load_yaml(ApfConfig, config_path("apf.yaml") if path is None else path)


def slot_reference(ref_pos_m, course_rad, cmd: AvoidanceCommand) -> np.ndarray:
    """Follower slot references (N, 3; m) displaced by ``cmd`` in the track frame ``course_rad``
    (the leader's track angle, rad): ``ref + along_m t + lateral_m n``."""
    ref = as3(ref_pos_m).copy()
    t_hat, n_hat = track_axes(np.broadcast_to(np.asarray(course_rad, dtype=float), (ref.shape[0],)))
    ref[:, :2] += t_hat * cmd.along_m[:, None] + n_hat * cmd.lateral_m[:, None]
    return ref


def leader_course(pos_m, line_point_m, course_rad, cmd: AvoidanceCommand,
                  lookahead_m: float = 1500.0) -> tuple[np.ndarray, np.ndarray]:
    """Leader course (rad) and speed bias (m/s) to fly the route line displaced by ``cmd``.

    The route segment passes through ``line_point_m`` with track ``course_rad``; with ``e`` the
    aircraft's cross-track offset (m, right positive), the command is
    ``course_rad + atan2(lateral_m - e, lookahead_m)``.
    """
    p = as3(pos_m)
    lp = as3(line_point_m, p.shape[0])
    chi = np.broadcast_to(np.asarray(course_rad, dtype=float), (p.shape[0],))
    _, n_hat = track_axes(chi)
    e = np.einsum("ij,ij->i", p[:, :2] - lp[:, :2], n_hat)
    return chi + np.arctan2(cmd.lateral_m - e, lookahead_m), cmd.speed_bias_m_s.copy()
