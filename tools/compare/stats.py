"""The statistics of `formation compare --family`: bootstrap intervals, paired tests, Holm.

- **Intervals**: percentile bootstrap (``scipy.stats.bootstrap``, ``BOOT_RESAMPLES`` resamples,
  a fixed generator seed, so the same values give the same interval every time) of the median,
  and of the mean, at 95 %.
- **Paired differences**: per seed both controllers flew, d = a - b (the same wind, turbulence,
  dispersion and mismatch for both); the median of d with its bootstrap interval, how many d < 0
  (a lower), and the two-sided Wilcoxon signed-rank p on d (``scipy.stats.wilcoxon``, zero
  differences dropped; p = 1 when every d is 0).
- **Multiple tests**: Holm-Bonferroni adjusted p over a family of m tests (:func:`holm`): the
  i-th smallest p times (m - i + 1), made monotone, capped at 1 (neither scipy nor an installed
  statsmodels provides it).
"""

from __future__ import annotations

import math
from typing import Hashable, Mapping

import numpy as np

BOOT_RESAMPLES = 2000
BOOT_SEED = 0
CONFIDENCE = 0.95
ALPHA = 0.05           # the significance level the verdict reads Holm-adjusted p at


def finite(values) -> np.ndarray:
    """The finite numbers of ``values`` (None and NaN dropped) as a float array."""
    return np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)


def bootstrap_ci(x: np.ndarray, statistic, seed: int = BOOT_SEED) -> list[float] | None:
    """The 95 % percentile-bootstrap interval [low, high] of ``statistic`` over ``x``; the
    value itself twice when ``x`` has one value or no spread; None when empty."""
    from scipy.stats import bootstrap

    if x.size == 0:
        return None
    if x.size == 1 or np.ptp(x) == 0:
        v = float(statistic(x))
        return [v, v]
    res = bootstrap((x,), statistic, confidence_level=CONFIDENCE, n_resamples=BOOT_RESAMPLES,
                    method="percentile", rng=np.random.default_rng(seed))
    return [float(res.confidence_interval.low), float(res.confidence_interval.high)]


def summary(values, seed: int = BOOT_SEED, with_mean: bool = True) -> dict:
    """n, the median with its bootstrap interval, and (``with_mean``) the mean with its
    bootstrap interval."""
    x = finite(values)
    out = {"n": int(x.size), "median": float(np.median(x)) if x.size else None,
           "median_ci95": bootstrap_ci(x, np.median, seed)}
    if with_mean:
        out.update(mean=float(x.mean()) if x.size else None,
                   mean_ci95=bootstrap_ci(x, np.mean, seed))
    return out


def differences(a: Mapping[Hashable, float | None],
                b: Mapping[Hashable, float | None]) -> tuple[list, np.ndarray]:
    """(keys, a - b) over the keys (seeds) both define, keys sorted."""
    keys = sorted(k for k in a if a[k] is not None and b.get(k) is not None)
    return keys, np.array([a[k] - b[k] for k in keys], dtype=float)


def signed_rank_p(d: np.ndarray) -> float | None:
    """Two-sided Wilcoxon signed-rank p of the differences ``d`` (1 if every d is 0)."""
    from scipy.stats import wilcoxon

    if d.size == 0:
        return None
    if not np.any(d != 0.0):
        return 1.0
    return float(wilcoxon(d, zero_method="wilcox", alternative="two-sided").pvalue)


def difference_summary(d: np.ndarray, seed: int = BOOT_SEED) -> dict:
    """n, the median difference with its bootstrap interval, how many are < 0."""
    if d.size == 0:
        return {"n": 0, "median_diff": None, "median_diff_ci95": None, "wins": None}
    return {"n": int(d.size), "median_diff": float(np.median(d)),
            "median_diff_ci95": bootstrap_ci(d, np.median, seed), "wins": int(np.sum(d < 0))}


def paired(a: Mapping[int, float | None], b: Mapping[int, float | None],
           seed: int = BOOT_SEED) -> dict:
    """The paired comparison of a and b (seed -> value): the per-seed differences a - b
    (``diffs``, [seed, d] pairs), their summary and the signed-rank p (``p_holm`` is set later,
    over the family of tests, by :func:`holm`)."""
    keys, d = differences(a, b)
    return {**difference_summary(d, seed), "p": signed_rank_p(d), "p_holm": None,
            "diffs": [[k, float(v)] for k, v in zip(keys, d)]}


def holm(pvalues: list[float]) -> list[float]:
    """Holm-Bonferroni adjusted p of ``pvalues`` (one family of m tests), in their order."""
    m = len(pvalues)
    order = sorted(range(m), key=lambda i: pvalues[i])
    out = [0.0] * m
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * pvalues[i]))
        out[i] = running
    return out
