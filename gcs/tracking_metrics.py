"""Slot keeping over a whole flight and the leader's turns (docs/turns.md, "Metrics").

From the recorded series (:mod:`gcs.recorder`) and the scenario:

- ``slot_error``, per follower: the 3-D distance (m) from its position relative to the leader
  (the formation's frame, ``frame_chi``) to its nominal slot of the formation in force: ``mean_last_50s_m``
  (mean over the last 50 s of the run) and ``max_m`` (largest after the first 30 s, and after
  the first 60 s following each formation change, while the slot moves).
- ``turns``, one per route corner whose course change is >= 5 degrees: the new leg's course,
  ``heading_overshoot_deg`` (largest swing of the leader's track past the new leg's course,
  in the turn's direction; 0 if none), ``t_complete_s`` (the leader's track first within 3
  degrees of the new leg's), ``cross_track_after_30s_m`` (largest |cross-track| on the new leg
  from 30 s after that to the end of the leg), and ``max_slot_error_m`` per follower (largest
  3-D slot error from 10 s before the turn starts to 30 s after it completes).

The slot here is the nominal one: an avoidance manoeuvre counts as slot error.
"""

from __future__ import annotations

import math

import numpy as np

from mission.angles import wrap_pi

TURN_MIN_DEG = 5.0
COMPLETE_DEG = 3.0
SETTLE_AFTER_S = 30.0
CHANGE_GRACE_S = 60.0
LAST_WINDOW_S = 50.0
BEFORE_TURN_S = 10.0


def nominal_slots(series: dict, scenario) -> np.ndarray:
    """(n_t, n_followers, 3) nominal (dx, dy, dh) m of each follower at each tick."""
    followers = [int(s) for s in series["follower_ids"]]
    names = list(scenario.formations)  # formation ids are 1, 2, ... in file order
    table = np.array([[[scenario.formations[n].slots[s].dx_m, scenario.formations[n].slots[s].dy_m,
                        scenario.formations[n].slots[s].dh_m] for s in followers] for n in names],
                     dtype=float).reshape(len(names), len(followers), 3)
    fid = np.clip(np.asarray(series["formation"], dtype=int) - 1, 0, len(names) - 1)
    return table[fid]


def slot_error_3d(series: dict, scenario) -> np.ndarray:
    """(n_t, n_followers) 3-D distance (m) from each follower to its nominal slot."""
    rel = np.stack([series["r_x"], series["r_y"], series["r_z"]], axis=-1)
    return np.linalg.norm(rel - nominal_slots(series, scenario), axis=-1)


def _nanmax(a: np.ndarray) -> float | None:
    a = a[np.isfinite(a)]
    return float(a.max()) if a.size else None


def settled_mask(t: np.ndarray, scenario) -> np.ndarray:
    """The ticks after settling: past the first 30 s, and outside the first 60 s after each
    formation change (while the slot moves)."""
    settled = t >= t[0] + SETTLE_AFTER_S
    for change in scenario.formation_changes:
        settled &= ~((t >= change.t_s) & (t < change.t_s + CHANGE_GRACE_S))
    return settled


def slot_keeping(series: dict, scenario) -> dict:
    t = np.asarray(series["t"], dtype=float)
    followers = [int(s) for s in series["follower_ids"]]
    if t.size == 0 or not followers:
        return {}
    err = slot_error_3d(series, scenario)
    settled = settled_mask(t, scenario)
    last = t >= t[-1] - LAST_WINDOW_S
    out = {}
    for j, s in enumerate(followers):
        e_last = err[last, j]
        e_last = e_last[np.isfinite(e_last)]
        out[str(s)] = {"mean_last_50s_m": float(e_last.mean()) if e_last.size else None,
                       "max_m": _nanmax(err[settled, j])}
    return out


def route_corners(scenario) -> list[tuple[int, float, float, tuple[float, float]]]:
    """(waypoint index, old course rad, new course rad, corner (x, y) m) of each corner."""
    first = scenario.leader().initial
    pts = [(first.x_m, first.y_m)] + [(w.x_m, w.y_m) for w in scenario.route.waypoints]
    out = []
    for i in range(1, len(pts) - 1):
        c0 = math.atan2(pts[i][1] - pts[i - 1][1], pts[i][0] - pts[i - 1][0])
        c1 = math.atan2(pts[i + 1][1] - pts[i][1], pts[i + 1][0] - pts[i][0])
        if abs(math.degrees(wrap_pi(c1 - c0))) >= TURN_MIN_DEG:
            out.append((i - 1, c0, c1, pts[i]))
    return out


def leader_turns(series: dict, scenario) -> list[dict]:
    t = np.asarray(series["t"], dtype=float)
    sysids = [int(s) for s in series["sysids"]]
    followers = [int(s) for s in series["follower_ids"]]
    lead = sysids.index(int(series["leader"]))
    chi, x, y = series["chi"][:, lead], series["x"][:, lead], series["y"][:, lead]
    err = slot_error_3d(series, scenario) if followers else None
    corners = route_corners(scenario)
    out = []
    t_from = t[0] if t.size else 0.0
    for k, (wp, c0, c1, (cx, cy)) in enumerate(corners):
        turn = math.copysign(1.0, wrap_pi(c1 - c0))
        win = t >= t_from
        dev0 = np.abs(wrap_pi(chi - c0))
        started = np.nonzero(win & (dev0 > math.radians(1.0)))[0]
        rec: dict = {"waypoint": wp, "course_deg": math.degrees(c1) % 360.0,
                     "turn_deg": math.degrees(wrap_pi(c1 - c0)), "t_start_s": None,
                     "t_complete_s": None, "heading_overshoot_deg": None,
                     "cross_track_after_30s_m": None, "max_slot_error_m": {}}
        out.append(rec)
        if not started.size:
            continue
        i0 = started[0]
        rec["t_start_s"] = float(t[i0])
        dev1 = wrap_pi(chi - c1)
        done = np.nonzero((t >= t[i0]) & (np.abs(dev1) < math.radians(COMPLETE_DEG)))[0]
        if not done.size:
            continue
        i1 = done[0]
        rec["t_complete_s"] = float(t[i1])
        # the leg ends where the next corner's turn can start: half-way to it
        if k + 1 < len(corners):
            nx, ny = corners[k + 1][3]
            end_along = 0.5 * math.hypot(nx - cx, ny - cy)
        else:
            end_along = math.inf
        along = (x - cx) * math.cos(c1) + (y - cy) * math.sin(c1)
        on_leg = (t >= t[i0]) & (along <= end_along)
        past = turn * dev1[on_leg & (t >= t[i1])]
        rec["heading_overshoot_deg"] = max(0.0, math.degrees(float(np.nanmax(past)))) \
            if past.size else 0.0
        xt = -(x - cx) * math.sin(c1) + (y - cy) * math.cos(c1)
        late = on_leg & (t >= t[i1] + SETTLE_AFTER_S)
        rec["cross_track_after_30s_m"] = _nanmax(np.abs(xt[late]))
        if err is not None:
            span = (t >= t[i0] - BEFORE_TURN_S) & (t <= t[i1] + SETTLE_AFTER_S)
            rec["max_slot_error_m"] = {str(s): _nanmax(err[span, j])
                                       for j, s in enumerate(followers)}
        t_from = t[i1]
    return out
