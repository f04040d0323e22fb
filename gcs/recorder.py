"""Time series of a flight as the GCS saw it, one row per guidance tick -> ``series.npz``.

Arrays (n_t rows; aircraft columns in ``sysids`` order, followers in ``follower_ids`` order):
``t`` s; ``x``, ``y``, ``h`` m; ``V`` m/s; ``roll``, ``pitch``, ``yaw``, ``gamma``, ``chi``,
``alpha``, ``mu`` rad; ``e_x``, ``e_y``, ``e_z`` m (slot error, desired - current, leader
track frame); ``r_x``, ``r_y``, ``r_z`` m (follower position relative to the leader, track
frame); ``cmd_alpha``, ``cmd_mu`` rad and ``cmd_thrust`` 0..1 per aircraft; ``formation`` id.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from mission.formation import relative_in_track_frame_1

_AC_FIELDS = ("x", "y", "h", "V", "roll", "pitch", "yaw", "gamma", "chi", "alpha", "mu")
_ATTRS = ("x_m", "y_m", "h_m", "speed_m_s", "roll_rad", "pitch_rad", "yaw_rad", "gamma_rad",
          "chi_rad", "alpha_rad", "mu_rad")


class Recorder:
    def __init__(self, sysids: tuple[int, ...], leader_sysid: int, every_n_ticks: int = 1,
                 stale_s: float = 3.0):
        self.sysids = tuple(sysids)
        self.leader = leader_sysid
        self.every = every_n_ticks
        self._n = 0
        self.rows: dict[str, list] = {k: [] for k in ("t", "formation", *_AC_FIELDS, "e_x", "e_y",
                                                       "e_z", "r_x", "r_y", "r_z", "cmd_alpha",
                                                       "cmd_mu", "cmd_thrust")}
        self.follower_ids: tuple[int, ...] = ()
        self.stale_s = stale_s  # states predicted further than this are not data: NaN

    def record(self, t: float, states: dict, errors: np.ndarray, follower_ids, commands: dict,
               formation_id: int) -> None:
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
        rel = []
        for s in self.follower_ids:
            f = states.get(s)
            if lead is None or f is None:
                rel.append((nan, nan, nan))
            else:
                rel.append(relative_in_track_frame_1(lead.x_m, lead.y_m, lead.h_m, lead.chi_rad,
                                                     f.x_m, f.y_m, f.h_m))
        rel = np.asarray(rel, dtype=float).reshape(len(self.follower_ids), 3)
        r["r_x"].append(rel[:, 0])
        r["r_y"].append(rel[:, 1])
        r["r_z"].append(rel[:, 2])
        for key, attr in (("cmd_alpha", "alpha_rad"), ("cmd_mu", "mu_rad"), ("cmd_thrust", "thrust")):
            r[key].append([getattr(commands[s], attr) if s in commands else nan for s in self.sysids])

    def arrays(self) -> dict[str, np.ndarray]:
        out = {k: np.asarray(v, dtype=float) for k, v in self.rows.items()}
        out["sysids"] = np.asarray(self.sysids, dtype=int)
        out["follower_ids"] = np.asarray(self.follower_ids, dtype=int)
        out["leader"] = np.asarray(self.leader, dtype=int)
        return out

    def save(self, path: str | Path) -> Path:
        """Write ``series.npz`` atomically (temp file in the same folder, then rename)."""
        path = Path(path)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".npz.tmp")
        os.close(fd)
        with open(tmp, "wb") as f:
            np.savez_compressed(f, **self.arrays())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
        return path
