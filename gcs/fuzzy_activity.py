"""How much the fuzzy layer of FC / AFFC acts in a flight (docs/tuning.md, "Fuzzy activity").

Per channel of the error matrix, over the ticks a follower is flown: the fraction of ticks whose
Table 1 input is saturated (|k_e e| or |k_ec ec| at or beyond the table's half-width n = 3, so
the table reads its edge and the error's size no longer matters), and the mean |correction|
Table 1 adds to kp, ki and kd, as a fraction of the base gain and of the layer's full-scale
correction (dk*_max of fc.yaml); for AFFC also the mean Table 2 factor f. A layer that is saturated most of the time, or whose
corrections are small beside the base gains, does not act: the controller is the PID under it.
"""

from __future__ import annotations

import numpy as np

REPORTED = ("x", "y", "z")  # the position channels the formation change steps


class FuzzyActivity:
    """Accumulates one flight's fuzzy activity (module doc); ``levels``: Table 1's half-width,
    ``kp0, ki0, kd0`` (m,): the base gains of the error matrix's ``channels`` (m names)."""

    def __init__(self, levels: float, kp0: np.ndarray, ki0: np.ndarray, kd0: np.ndarray,
                 channels: tuple[str, ...]):
        self.levels = float(levels)
        self.channels = tuple(channels)
        self.base = np.stack([kp0, ki0, kd0]).astype(float)           # (3, 7)
        m = len(self.channels)
        self.ticks = np.zeros(m)
        self.sat_e = np.zeros(m)
        self.sat_ec = np.zeros(m)
        self.sat_any = np.zeros(m)
        self.abs_dk = np.zeros((3, m))
        self.factor = np.zeros(m)

    def add(self, e, ec, k_e, k_ec, kp, ki, kd, rows, factor=None) -> None:
        """One tick: errors ``e``, rates ``ec`` (n, m), the scales in force ``k_e``, ``k_ec``
        ((n, m) or (1, m)), the scheduled gains (n, m) or (1, m), the rows flown ``rows`` (n,)
        bool, AFFC's factor (n, m) or None."""
        if not rows.any():
            return
        e, ec = e[rows], ec[rows]
        se = np.abs(np.broadcast_to(k_e, rows.shape + (len(self.channels),))[rows] * e) >= self.levels
        sc = np.abs(np.broadcast_to(k_ec, rows.shape + (len(self.channels),))[rows] * ec) >= self.levels
        self.ticks += e.shape[0]
        self.sat_e += se.sum(axis=0)
        self.sat_ec += sc.sum(axis=0)
        self.sat_any += (se | sc).sum(axis=0)
        for k, g in enumerate((kp, ki, kd)):
            g = np.broadcast_to(g, rows.shape + (len(self.channels),))[rows]
            self.abs_dk[k] += np.abs(g - self.base[k]).sum(axis=0)
        if factor is not None:
            self.factor += np.asarray(factor)[rows].sum(axis=0)

    def summary(self, with_factor: bool, full_scale: np.ndarray) -> dict:
        """metrics.json's ``fuzzy_activity``: per reported channel the saturated fractions and
        the mean |dkp|, |dki|, |dkd| as fractions of the base gain (``*_of_base``; null where it
        is 0) and of the layer's full-scale correction ``full_scale`` (3, m: dk*_max, the
        correction at Table 1's edge; ``*_of_full``), and AFFC's mean factor."""
        out = {}
        for name in REPORTED:
            j = self.channels.index(name)
            n = self.ticks[j]
            if n == 0:
                out[name] = None
                continue
            row = {"ticks": int(n), "saturated_frac": float(self.sat_any[j] / n),
                   "e_saturated_frac": float(self.sat_e[j] / n),
                   "ec_saturated_frac": float(self.sat_ec[j] / n)}
            for k, gain in enumerate(("kp", "ki", "kd")):
                mean = self.abs_dk[k, j] / n
                base, full = self.base[k, j], full_scale[k, j]
                row[f"d{gain}_of_base"] = float(mean / base) if base > 0 else None
                row[f"d{gain}_of_full"] = float(mean / full) if full > 0 else None
            if with_factor:
                row["mean_factor"] = float(self.factor[j] / n)
            out[name] = row
        return out
