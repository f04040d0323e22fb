"""Metrics of a flight (docs/model.md), from the recorded series and the scenario.

Formation-change response, per follower and axis (dx, dy, dh of the formation's frame,
:mod:`gcs.formation_frame`),
measured from the command time t_c of the scenario's first formation change on the follower's
position relative to the leader, r(t), which moves from the old slot r0 to the new slot r1:
- rise time t_r: first time r reaches 90 % of the step (null if never, or no step);
- settling time t_s: time after which |r - r1| stays within 2 % of |step| (null if it never
  settles, if it is not inside the band for the whole e_ss window, or no step);
- overshoot: largest excursion past r1 as % of |step| (0 if none; null if no step);
- steady-state error e_ss: mean |r - r1| over [t_c + 90 s, t_c + 100 s] (the paper's
  [140, 150] s for its change at 50 s, before the first obstacle); null if the run is shorter.
All four are judged on [t_c, t_c + 100 s] only, so that the later obstacle passage (where the
APF displaces the slots on purpose) does not count as a failure to settle. Where the avoidance
starts moving slots (or biasing the leader) inside that window, the response is censored there:
only the samples before the onset count, and what they cannot establish (an e_ss window not
covered, a settling not seen through it) is null, with ``formation_change_censored_at_s``
saying why.
Distances: between every pair of aircraft (3-D), and from every aircraft to every obstacle's
threat surface (horizontal distance to the axis minus threat radius while below the top;
above it, the distance to the top disc's edge). Obstacles are numbered static first, then
moving, from 1, as in the scenario file (:mod:`gcs.obstacle_geometry`).
The avoidance's deviation against what the geometry required, and the time to re-form:
:mod:`gcs.deviation_metrics` (``avoidance_deviation``).
"""

from __future__ import annotations

import numpy as np

from .apf import load_apf_config
from .deviation_metrics import avoidance_deviation
from .obstacle_geometry import cylinder_distance, obstacle_tracks
from .tracking_metrics import leader_turns, slot_keeping

SETTLE_BAND = 0.02
RISE_LEVEL = 0.9
ESS_WINDOW_S = (90.0, 100.0)


def avoidance_onset_s(series: dict) -> float | None:
    """The first time (s) the recorded avoidance output moved a slot or biased the leader for an
    obstacle (ticks where only other aircraft are avoided, as in a formation change's
    deconfliction, do not count where the series says so); None if it never did (or the series
    has no avoidance columns)."""
    if "avoid_dy" not in series or len(series["avoid_dy"]) != len(series["t"]):
        return None
    acting = np.zeros(len(series["t"]), dtype=bool)
    for key in ("avoid_dx", "avoid_dy", "avoid_dh"):
        v = np.asarray(series[key], dtype=float)
        if v.ndim == 2 and v.shape[1]:
            acting |= np.any(np.abs(v) > 0.0, axis=1)
    for key in ("avoid_course", "avoid_h"):
        acting |= np.abs(np.asarray(series[key], dtype=float)) > 0.0
    if "avoid_obstacle" in series and len(series["avoid_obstacle"]) == len(series["t"]):
        acting &= np.asarray(series["avoid_obstacle"], dtype=float) > 0.0
    first = np.flatnonzero(acting)
    return float(series["t"][first[0]]) if first.size else None


def step_response(t: np.ndarray, r: np.ndarray, t_c: float, r0: float, r1: float,
                  censor_s: float | None = None) -> dict:
    """Rise/settling/overshoot/e_ss of one axis, judged on [t_c, t_c + 100 s]; samples from
    ``censor_s`` (s) on do not count (module doc)."""
    step = r1 - r0
    end = t_c + ESS_WINDOW_S[1] + 1e-6
    after = (t >= t_c) & (t <= end) & (t < (np.inf if censor_s is None else censor_s))
    tt, rr = t[after] - t_c, r[after]
    e_ss = None
    lo, hi = ESS_WINDOW_S
    win = (tt >= lo) & (tt <= hi) & np.isfinite(rr)
    covered = bool(np.any(win)) and tt[-1] >= hi - 0.1  # the window is seen (to a tick or so)
    if covered:
        e_ss = float(np.mean(np.abs(rr[win] - r1)))
    if abs(step) < 1e-6 or tt.size == 0:
        return {"rise_time_s": None, "settling_time_s": None, "overshoot_pct": None,
                "steady_state_error_m": e_ss}
    progress = (rr - r0) / step
    reached = np.nonzero(progress >= RISE_LEVEL)[0]
    rise = float(tt[reached[0]]) if reached.size else None
    outside = np.nonzero(~(np.abs(rr - r1) <= SETTLE_BAND * abs(step)))[0]
    if outside.size == 0:
        settle = 0.0
    elif outside[-1] == tt.size - 1:
        settle = None
    else:
        settle = float(tt[outside[-1] + 1])
    if settle is not None and (settle > ESS_WINDOW_S[0] or not covered):
        settle = None  # not seen inside the band for the whole e_ss window: not settled
    finite = progress[np.isfinite(progress)]
    overshoot = float(max(0.0, finite.max() - 1.0) * 100.0) if finite.size else None
    return {"rise_time_s": rise, "settling_time_s": settle, "overshoot_pct": overshoot,
            "steady_state_error_m": e_ss}


def compute_metrics(series: dict, scenario) -> dict:
    """Every metric of the module docstring (the deviation metrics with the influence radii of
    config/apf.yaml)."""
    t = series["t"]
    sysids = [int(s) for s in series["sysids"]]
    followers = [int(s) for s in series["follower_ids"]]
    x, y, h = series["x"], series["y"], series["h"]
    out: dict = {"formation_change": {}, "min_separation_m": {}, "min_obstacle_distance_m": {},
                 "safety_violations": []}
    onset = avoidance_onset_s(series)
    out["avoidance_onset_s"] = onset
    out["formation_change_censored_at_s"] = None
    if scenario.formation_changes:
        change = scenario.formation_changes[0]
        censor = (onset if onset is not None and onset < change.t_s + ESS_WINDOW_S[1]
                  else None)
        out["formation_change_censored_at_s"] = censor
        old = scenario.formations[scenario.initial_formation].slots
        new = scenario.formations[change.formation].slots
        for j, s in enumerate(followers):
            fc = {}
            for axis, key, attr in (("dx", "r_x", "dx_m"), ("dy", "r_y", "dy_m"),
                                    ("dh", "r_z", "dh_m")):
                fc[axis] = step_response(t, series[key][:, j], change.t_s,
                                         getattr(old[s], attr), getattr(new[s], attr), censor)
            out["formation_change"][str(s)] = fc
    for a in range(len(sysids)):
        for b in range(a + 1, len(sysids)):
            d = np.sqrt((x[:, a] - x[:, b]) ** 2 + (y[:, a] - y[:, b]) ** 2
                        + (h[:, a] - h[:, b]) ** 2)
            if not np.any(np.isfinite(d)):
                continue
            k = int(np.nanargmin(d))
            key = f"{min(sysids[a], sysids[b])}-{max(sysids[a], sysids[b])}"
            out["min_separation_m"][key] = float(d[k])
            if d[k] < scenario.min_separation_m:
                out["safety_violations"].append({"kind": "separation", "t_s": float(t[k]),
                                                 "who": key, "distance_m": float(d[k])})
    for k, (cx, cy, radius, top, safe, _moving) in enumerate(obstacle_tracks(scenario, t),
                                                             start=1):
        per = {}
        for a, s in enumerate(sysids):
            d = cylinder_distance(x[:, a], y[:, a], h[:, a], cx, cy, radius, top)
            if not np.any(np.isfinite(d)):
                continue
            i = int(np.nanargmin(d))
            per[str(s)] = float(d[i])
            if d[i] < safe:
                out["safety_violations"].append({"kind": "obstacle", "t_s": float(t[i]),
                                                 "who": f"{s}-obstacle{k}", "distance_m": float(d[i])})
        out["min_obstacle_distance_m"][str(k)] = per
    out["slot_error"] = slot_keeping(series, scenario)
    g = load_apf_config().gains
    out["avoidance_deviation"] = avoidance_deviation(series, scenario, g.d0_static_m,
                                                     g.d0_dynamic_m)
    out["turns"] = leader_turns(series, scenario)
    return out
