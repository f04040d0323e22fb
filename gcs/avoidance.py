"""The station's obstacle avoidance by mode name: :func:`make_avoider`.

The one place a mode name is read: ``predictive`` (:class:`gcs.apf_predictive.PredictiveAvoider`),
``lookahead`` (:class:`gcs.apf_lookahead.LookaheadAvoider`), ``paper``
(:class:`gcs.apf_paper.PaperAvoider`) or ``off`` (none). Each is an
:class:`gcs.avoider.Avoider`, fed with what the GCS knows (:class:`gcs.avoider.StationScene`).
"""

from __future__ import annotations

import math

from mission.cliargs import APF_CHOICES

from .apf import ApfConfig, load_apf_config
from .apf_lookahead import LookaheadAvoider
from .apf_paper import PaperAvoider
from .apf_predictive import PredictiveAvoider
from .avoider import Avoider, StationScene
from .config import GcsConfig, load_gcs_config
from .formation_turns import Envelope, load_envelope


def make_avoider(mode: str | None, knowledge, gcs_cfg: GcsConfig | None = None,
                 apf_cfg: ApfConfig | None = None,
                 envelope: Envelope | None = None) -> Avoider | None:
    """The station's avoider for ``mode`` (one of ``predictive``, ``lookahead``, ``paper``,
    ``off`` -> None; None: ``apf_cfg``'s ``mode``) over ``knowledge`` (the downloaded mission:
    ``static_obstacles``, ``route``). Defaults: config/gcs.yaml, config/apf.yaml and the
    envelope of config/. Raises ValueError for any other mode."""
    if mode is None:
        apf_cfg = load_apf_config() if apf_cfg is None else apf_cfg
        mode = apf_cfg.mode
    if mode not in APF_CHOICES:
        raise ValueError(f"unknown avoidance mode {mode!r}: choose one of "
                         f"{', '.join(APF_CHOICES)}")
    if mode == "off":
        return None
    apf_cfg = load_apf_config() if apf_cfg is None else apf_cfg
    gcs_cfg = load_gcs_config() if gcs_cfg is None else gcs_cfg
    lc = gcs_cfg.leader
    scene = StationScene(knowledge, gcs_cfg.adsb_obstacle_safe_distance_m, gcs_cfg.lost_obstacle_s,
                         math.radians(lc.max_intercept_deg), lc.cross_track_gain_1_m)
    if mode == "paper":
        return PaperAvoider(apf_cfg, scene)
    if mode == "lookahead":
        return LookaheadAvoider(apf_cfg, scene)
    return PredictiveAvoider(apf_cfg, scene, lc, load_envelope() if envelope is None else envelope,
                             gcs_cfg.heartbeat_timeout_s,
                             math.radians(gcs_cfg.formation_turns.max_roll_rate_deg_s))
