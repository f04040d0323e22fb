"""A run folder (docs/model.md, "metrics.json") loaded for reporting: metrics, series, scenario, names.

Shared by :mod:`tools.report.run_report` (``report.md``), :mod:`tools.report.plots` (the PNGs) and
:mod:`tools.compare.scenario`. Everything degrades gracefully: a run folder whose scenario file cannot be
found is reported without obstacles and nominal slots; null metrics print as a dash.

Also holds the paper's reference values (docs/model.md, Tables 7-9) that the report sets
beside ours.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gcs.metrics import compute_metrics
from gcs.obstacle_geometry import cylinder_distance
from gcs.runfolder import read_metrics, read_series
from mission.configio import ConfigError
from mission.scenario import Scenario, load_scenario, measured_follower

# Table 7 of the paper, Follower 2 (our sysid 3) after the t = 50 s column -> wedge change:
# controller -> axis -> metric -> value (s, s, %, m).
PAPER_TABLE7: dict[str, dict[str, dict[str, float]]] = {
    "pid": {"dx": {"rise_time_s": 47.85, "settling_time_s": 60.25, "overshoot_pct": 0.11,
                   "steady_state_error_m": 1.4},
            "dy": {"rise_time_s": 44.29, "settling_time_s": 51.65, "overshoot_pct": 0.37,
                   "steady_state_error_m": 1.3}},
    "fc": {"dx": {"rise_time_s": 28.59, "settling_time_s": 34.12, "overshoot_pct": 0.16,
                  "steady_state_error_m": 0.6},
           "dy": {"rise_time_s": 27.67, "settling_time_s": 29.78, "overshoot_pct": 0.0,
                  "steady_state_error_m": 0.3}},
    "affc": {"dx": {"rise_time_s": 20.36, "settling_time_s": 23.78, "overshoot_pct": 0.28,
                    "steady_state_error_m": 0.1},
             "dy": {"rise_time_s": 13.29, "settling_time_s": 16.82, "overshoot_pct": 0.56,
                    "steady_state_error_m": 0.0}},
}
PAPER_SEPARATION = ("3-5", 165.0)  # Table 8's smallest pair: Follower 2 - Follower 4, m
PAPER_OBSTACLE = ("1", "3", 71.0)  # Table 9's smallest: Leader (sysid 1) - obstacle 3, m

METRICS = (("rise_time_s", "t_r (s)"), ("settling_time_s", "t_s (s)"),
           ("overshoot_pct", "overshoot (%)"), ("steady_state_error_m", "e_ss (m)"))
CONTROLLER_NAMES = {"pid": "PID", "fc": "FC", "affc": "AFFC", "affc_t2": "AFFC (Table 2)"}


@dataclass(frozen=True)
class Obstacle:
    """An obstacle's axis over the run's time base (m), numbered as in the scenario file."""

    number: int
    moving: bool
    x_m: np.ndarray
    y_m: np.ndarray
    radius_m: float
    height_m: float
    safe_distance_m: float


@dataclass(frozen=True)
class FormationEvent:
    t_s: float
    label: str  # e.g. "column → wedge"


@dataclass
class RunData:
    """One run folder, loaded. ``series`` is empty if series.npz is missing."""

    run_dir: Path
    metrics: dict
    series: dict
    scenario: Scenario | None

    # -- aircraft -------------------------------------------------------------------------
    @property
    def t(self) -> np.ndarray:
        return self.series.get("t", np.zeros(0))

    @property
    def has_series(self) -> bool:
        return self.t.size > 1

    @property
    def sysids(self) -> list[int]:
        if "sysids" in self.series:
            return [int(s) for s in np.atleast_1d(self.series["sysids"])]
        ids = set(self.metrics.get("links", {})) | set(self.metrics.get("formation_change", {}))
        return sorted(int(s) for s in ids)

    @property
    def followers(self) -> list[int]:
        """Follower sysids in the series' column order."""
        if "follower_ids" in self.series:
            return [int(s) for s in np.atleast_1d(self.series["follower_ids"])]
        return sorted(int(s) for s in self.metrics.get("formation_change", {}))

    @property
    def leader(self) -> int | None:
        if "leader" in self.series:
            return int(np.asarray(self.series["leader"]).ravel()[0])
        if self.scenario is not None:
            return self.scenario.leader().sysid
        rest = [s for s in self.sysids if s not in self.followers]
        return rest[0] if rest else None

    def label(self, sysid: int | str, short: bool = False) -> str:
        """'Leader (sysid 1)', 'Follower 2 (sysid 3)'; short: 'L', 'F2'."""
        sysid = int(sysid)
        if sysid == self.leader:
            return "L" if short else f"Leader (sysid {sysid})"
        order = sorted(self.followers)
        if sysid in order:
            k = order.index(sysid) + 1
            return f"F{k}" if short else f"Follower {k} (sysid {sysid})"
        return f"#{sysid}" if short else f"sysid {sysid}"

    def focus(self) -> int | None:
        """The follower Table 7 is about (:func:`mission.scenario.measured_follower`)."""
        return measured_follower(self.followers)

    def column(self, sysid: int) -> int:
        return self.sysids.index(int(sysid))

    def fcolumn(self, sysid: int) -> int:
        return self.followers.index(int(sysid))

    # -- metrics -------------------------------------------------------------------------
    def recomputed(self) -> dict | None:
        """The distance/response metrics recomputed by :mod:`gcs.metrics` from series.npz."""
        if self.scenario is None or not self.has_series:
            return None
        try:
            return compute_metrics(self.series, self.scenario)
        except (KeyError, ValueError, IndexError):
            return None

    def stale_keys(self, fresh: dict | None) -> list[str]:
        """metrics.json keys whose values differ from ``fresh`` (beyond rounding)."""
        if fresh is None:
            return []
        return [k for k in RECOMPUTED_KEYS if not _close(self.metrics.get(k), fresh.get(k))]

    # -- scenario ------------------------------------------------------------------------
    def obstacles(self) -> list[Obstacle]:
        if self.scenario is None:
            return []
        t = self.t
        out = []
        for o in self.scenario.static_obstacles:
            out.append(Obstacle(len(out) + 1, False, np.full_like(t, o.x_m),
                                np.full_like(t, o.y_m), o.threat_radius_m, o.height_m,
                                o.safe_distance_m))
        for o in self.scenario.moving_obstacles:
            out.append(Obstacle(len(out) + 1, True, o.x_m + o.vx_m_s * t, o.y_m + o.vy_m_s * t,
                                o.radius_m, o.height_m, o.safe_distance_m))
        return out

    def obstacle_distance(self, ob: Obstacle, sysid: int) -> np.ndarray:
        """Distance (m) of an aircraft to an obstacle's threat surface over time."""
        a = self.column(sysid)
        s = self.series
        return cylinder_distance(s["x"][:, a], s["y"][:, a], s["h"][:, a], ob.x_m, ob.y_m,
                                 ob.radius_m, ob.height_m)

    def formation_events(self) -> list[FormationEvent]:
        if self.scenario is not None:
            names = [self.scenario.initial_formation]
            out = []
            for ch in self.scenario.formation_changes:
                out.append(FormationEvent(ch.t_s, f"{names[-1]} → {ch.formation}"))
                names.append(ch.formation)
            return out
        f = self.series.get("formation")
        if f is None or f.size < 2:
            return []
        idx = np.nonzero(np.diff(f) != 0)[0] + 1
        return [FormationEvent(float(self.t[i]), f"formation {f[i - 1]:.0f} → {f[i]:.0f}")
                for i in idx]

    def slot_at(self, sysid: int, t: np.ndarray) -> np.ndarray | None:
        """Nominal slot (dx, dy, dh) of a follower over time from the scenario: (n, 3) m."""
        if self.scenario is None:
            return None
        sc = self.scenario
        out = np.empty((np.size(t), 3))
        sched = [(float("-inf"), sc.initial_formation)] + [(c.t_s, c.formation)
                                                           for c in sc.formation_changes]
        for t0, name in sched:
            slot = sc.formations[name].slots.get(int(sysid))
            if slot is None:
                return None
            out[np.asarray(t) >= t0] = (slot.dx_m, slot.dy_m, slot.dh_m)
        return out

    def change_step(self, sysid: int) -> tuple[float, np.ndarray, np.ndarray] | None:
        """(t_c, old slot, new slot) of the first formation change for a follower."""
        sc = self.scenario
        if sc is None or not sc.formation_changes:
            return None
        ch = sc.formation_changes[0]
        old = sc.formations[sc.initial_formation].slots.get(int(sysid))
        new = sc.formations[ch.formation].slots.get(int(sysid))
        if old is None or new is None:
            return None
        return (ch.t_s, np.array([old.dx_m, old.dy_m, old.dh_m]),
                np.array([new.dx_m, new.dy_m, new.dh_m]))


RECOMPUTED_KEYS = ("formation_change", "formation_change_censored_at_s", "min_separation_m",
                   "min_obstacle_distance_m", "safety_violations")


def _close(a, b, rel: float = 1e-3) -> bool:
    """Deep comparison of JSON-like values; numbers within ``rel`` (metrics.json is rounded)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_close(a[k], b[k], rel) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_close(x, y, rel) for x, y in zip(a, b))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return abs(a - b) <= rel * max(1.0, abs(a), abs(b))
    return a == b


def _find_scenario(run_dir: Path, metrics: dict, scenario) -> Scenario | None:
    if isinstance(scenario, Scenario):
        return scenario
    candidates = [scenario] if scenario else []
    candidates += [run_dir / "scenario.yaml", metrics.get("scenario_path"), metrics.get("scenario")]
    for c in candidates:
        if not c:
            continue
        try:
            return load_scenario(c)
        except (ConfigError, OSError):
            continue
    return None


def load_run(run_dir: str | Path, scenario: str | Path | Scenario | None = None) -> RunData:
    """Load a run folder; ``scenario`` overrides where the scenario file is looked for.

    Without it: ``RUN_DIR/scenario.yaml``, then the scenario name in metrics.json as a name under
    ``config/missions/``. FileNotFoundError if the folder has no metrics.json.
    """
    run_dir = Path(run_dir)
    metrics = read_metrics(run_dir)
    series = read_series(run_dir)
    return RunData(run_dir, metrics, series, _find_scenario(run_dir, metrics, scenario))


def fmt(value, digits: int = 2, unit: str = "") -> str:
    """A metric for a table: '—' for null/NaN."""
    if value is None:
        return "—"
    try:
        v = float(value)
    except (TypeError, ValueError):
        return str(value)
    if not np.isfinite(v):
        return "—"
    return f"{v:.{digits}f}{unit}"


def md_table(headers: list[str], rows: list[list[str]], align: str | None = None) -> str:
    """A GitHub markdown table; ``align`` one char per column ('l', 'r', 'c')."""
    align = align or "l" + "r" * (len(headers) - 1)
    marks = {"l": ":---", "r": "---:", "c": ":---:"}
    lines = ["| " + " | ".join(headers) + " |",
             "|" + "|".join(marks[a] for a in align) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)
