"""Time series of a flight as the GCS saw it, one row per guidance tick -> ``series.npz``.

Arrays (n_t rows; aircraft columns in ``sysids`` order, followers in ``follower_ids`` order):
``t`` s; ``x``, ``y``, ``h`` m; ``V`` m/s; ``roll``, ``pitch``, ``yaw``, ``gamma``, ``chi``,
``alpha``, ``mu`` rad; ``e_x``, ``e_y``, ``e_z`` m (slot error, desired - current, leader
track frame); ``r_x``, ``r_y``, ``r_z`` m (follower position relative to the leader, track
frame); ``cmd_alpha``, ``cmd_mu`` rad and ``cmd_thrust`` 0..1 per aircraft; ``formation`` id.

Where the recorder is given a ``truth`` source (the lockstep sim: the JSBSim plants' own state),
each row also holds the truth at the same tick: ``truth_x``, ``truth_y``, ``truth_h`` m per
aircraft (local frame) and ``truth_r_x``, ``truth_r_y``, ``truth_r_z`` m per follower (relative
to the true leader, in the formation's frame of the row, ``frame_chi``). :func:`truth_series`
turns such a series into one metrics can read as if the GCS had seen the truth (docs/tuning.md,
"Truth and estimate").
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np

from mission.atomicio import atomic_open
from mission.formation import relative_in_track_frame_1

TRUTH_FIELDS = ("truth_x", "truth_y", "truth_h", "truth_r_x", "truth_r_y", "truth_r_z")
# the avoidance's output in force: follower slot shifts (m, the slots' frame), the leader's
# course bias (rad) and altitude bias (m), and whether an obstacle (not an aircraft) is avoided (0/1)
AVOID_FIELDS = ("avoid_dx", "avoid_dy", "avoid_dh", "avoid_course", "avoid_h", "avoid_obstacle")
_AC_FIELDS = ("x", "y", "h", "V", "roll", "pitch", "yaw", "gamma", "chi", "alpha", "mu")
_ATTRS = ("x_m", "y_m", "h_m", "speed_m_s", "roll_rad", "pitch_rad", "yaw_rad", "gamma_rad",
          "chi_rad", "alpha_rad", "mu_rad")


class Recorder:
    def __init__(self, sysids: tuple[int, ...], leader_sysid: int, every_n_ticks: int = 1,
                 stale_s: float = 3.0, truth: Callable[[], dict] | None = None):
        """``truth()``: sysid -> (x_m, y_m, h_m, chi_rad) of the true state now, or None."""
        self.sysids = tuple(sysids)
        self.leader = leader_sysid
        self.every = every_n_ticks
        self._n = 0
        self.rows: dict[str, list] = {k: [] for k in (
            "t", "formation", *_AC_FIELDS, "e_x", "e_y", "e_z", "r_x", "r_y", "r_z", "frame_chi",
            "cmd_alpha", "cmd_mu", "cmd_thrust", *AVOID_FIELDS)}
        self.follower_ids: tuple[int, ...] = ()
        self.stale_s = stale_s  # states predicted further than this are not data: NaN
        self.truth = None
        if truth is not None:
            self.attach_truth(truth)

    def attach_truth(self, truth: Callable[[], dict]) -> None:
        """Record ``truth()`` (see ``__init__``) from the next row on; before the first row."""
        if self.rows["t"]:
            raise RuntimeError("attach the truth source before the first row")
        self.truth = truth
        self.rows.update({k: [] for k in TRUTH_FIELDS})

    def record(self, t: float, states: dict, errors: np.ndarray, follower_ids, commands: dict,
               formation_id: int, bias=None, frame_course_rad: float | None = None) -> None:
        """One row; ``bias``: the avoidance's :class:`gcs.avoider.AvoidanceBias` in force (None:
        no avoidance, recorded as zero shifts); ``frame_course_rad``: the course of the slots'
        frame (:mod:`gcs.formation_frame`; None: the leader's track), recorded as ``frame_chi``
        and the frame of ``r_*`` and ``truth_r_*``."""
        self._n += 1
        if (self._n - 1) % self.every:
            return
        self.follower_ids = tuple(follower_ids)
        nan = float("nan")
        states = {k: (v if v is not None and v.age_s <= self.stale_s else None)
                  for k, v in states.items()}
        r = self.rows
        r["t"].append(t)
        r["formation"].append(formation_id)
        for key, attr in zip(_AC_FIELDS, _ATTRS):
            r[key].append([getattr(states[s], attr) if states.get(s) else nan for s in self.sysids])
        r["e_x"].append(errors[:, 0].copy())
        r["e_y"].append(errors[:, 1].copy())
        r["e_z"].append(errors[:, 2].copy())
        lead = states.get(self.leader)
        chi_f = frame_course_rad if frame_course_rad is not None else (
            lead.chi_rad if lead is not None else nan)
        r["frame_chi"].append(chi_f)
        rel = []
        for s in self.follower_ids:
            f = states.get(s)
            if lead is None or f is None:
                rel.append((nan, nan, nan))
            else:
                rel.append(relative_in_track_frame_1(lead.x_m, lead.y_m, lead.h_m, chi_f,
                                                     f.x_m, f.y_m, f.h_m))
        rel = np.asarray(rel, dtype=float).reshape(len(self.follower_ids), 3)
        r["r_x"].append(rel[:, 0])
        r["r_y"].append(rel[:, 1])
        r["r_z"].append(rel[:, 2])
        if self.truth is not None:
            self._record_truth(self.truth(), frame_course_rad)
        for key, attr in (("cmd_alpha", "alpha_rad"), ("cmd_mu", "mu_rad"), ("cmd_thrust", "thrust")):
            r[key].append([getattr(commands[s], attr) if s in commands else nan for s in self.sysids])
        self._record_bias(bias)

    def _record_bias(self, bias) -> None:
        n_f = len(self.follower_ids)
        r = self.rows
        for key, attr in (("avoid_dx", "ddx_m"), ("avoid_dy", "ddy_m"), ("avoid_dh", "ddh_m")):
            v = np.zeros(n_f) if bias is None else np.asarray(getattr(bias, attr), dtype=float)
            r[key].append(v if v.shape == (n_f,) else np.full(n_f, np.nan))
        r["avoid_course"].append(0.0 if bias is None else float(bias.leader_course_rad))
        r["avoid_h"].append(0.0 if bias is None else float(bias.leader_h_m))
        r["avoid_obstacle"].append(float(bool(getattr(bias, "obstacle_acting", False))))

    def _record_truth(self, truth: dict, frame_course_rad: float | None) -> None:
        nan = float("nan")
        r = self.rows
        for k, key in enumerate(("truth_x", "truth_y", "truth_h")):
            r[key].append([truth[s][k] if s in truth else nan for s in self.sysids])
        lead = truth.get(self.leader)
        chi_f = lead[3] if frame_course_rad is None and lead is not None else frame_course_rad
        rel = [relative_in_track_frame_1(lead[0], lead[1], lead[2], chi_f, *truth[s][:3])
               if lead is not None and s in truth else (nan, nan, nan) for s in self.follower_ids]
        rel = np.asarray(rel, dtype=float).reshape(len(self.follower_ids), 3)
        for k, key in enumerate(("truth_r_x", "truth_r_y", "truth_r_z")):
            r[key].append(rel[:, k])

    def arrays(self) -> dict[str, np.ndarray]:
        out = {k: np.asarray(v, dtype=float) for k, v in self.rows.items()}
        out["sysids"] = np.asarray(self.sysids, dtype=int)
        out["follower_ids"] = np.asarray(self.follower_ids, dtype=int)
        out["leader"] = np.asarray(self.leader, dtype=int)
        return out

    def save(self, path: str | Path) -> Path:
        """Write ``series.npz`` atomically (temp file in the same folder, then rename)."""
        path = Path(path)
        with atomic_open(path, "wb") as f:
            np.savez_compressed(f, **self.arrays())
        return path


def truth_series(series: dict) -> dict | None:
    """``series`` with positions and slot errors taken from its truth columns (None if it has
    none): x, y, h and r_* become the truth's, e_* = e_* + r_* - truth_r_* (the GCS's desired
    slot, measured from where the aircraft truly are). Everything else is the GCS's record."""
    if "truth_x" not in series or len(series["truth_x"]) != len(series["t"]):
        return None
    out = dict(series)
    for a in ("x", "y", "h"):
        out[a] = series[f"truth_{a}"]
    for a in ("x", "y", "z"):
        out[f"r_{a}"] = series[f"truth_r_{a}"]
        out[f"e_{a}"] = series[f"e_{a}"] + series[f"r_{a}"] - series[f"truth_r_{a}"]
    return out
