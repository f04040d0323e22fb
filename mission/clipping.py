"""Limits: a scalar clipped to +-lim, and numpy arrays clipped element-wise."""

from __future__ import annotations

import numpy as np


def clip(x: float, lim: float) -> float:
    """``x`` limited to [-lim, lim] (a scalar; NaN passes through)."""
    return lim if x > lim else (-lim if x < -lim else x)


def clip_array(x, lo, hi) -> np.ndarray:
    """``np.clip(x, lo, hi)``'s values (NaN passes through; ``lo``/``hi`` broadcast) without
    its Python-level wrapper (~1.5 us a call at the GCS's (4, 7) arrays)."""
    return np.minimum(np.maximum(x, lo), hi)
