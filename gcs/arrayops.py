"""Element-wise numpy helpers for the GCS's per-tick arrays (a few followers x channels).

At these sizes the Python-level wrappers of some numpy functions cost more than their
arithmetic; these give the same values for less.
"""

from __future__ import annotations

import numpy as np


def clip(x, lo, hi) -> np.ndarray:
    """``np.clip(x, lo, hi)``'s values (NaN passes through; ``lo``/``hi`` broadcast) without
    its Python-level wrapper (~1.5 us a call at (4, 7))."""
    return np.minimum(np.maximum(x, lo), hi)
