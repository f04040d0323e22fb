"""How far the avoidance moved each follower, against what the geometry required
(docs/avoidance.md, "Deviation metrics").

From the recorded series (:mod:`gcs.recorder`; the truth's or the estimate's alike) and the
scenario:

- The **slot path** of a follower: its nominal slot of the formation in force
  (:func:`gcs.tracking_metrics.nominal_slots`) placed on the leader's actual position in the
  slots' frame (``frame_chi``, the frame of ``r_x``, ``r_y``, ``r_z``; the leader's track in a
  series without it), so that the leader's own avoidance moves it.
- Per follower and obstacle the slot path's closest approach to the threat surface
  (:func:`gcs.obstacle_geometry.cylinder_distance`; moving obstacles where they are at each tick),
  ``miss_m``. The field passes a threat about its influence radius ``d0`` from the surface
  (docs/avoidance.md, "The resulting clearance"; ``config/apf.yaml`` ``d0_static_m``,
  ``d0_dynamic_m``), so the **required deviation** is what the slot path lacks of it:
  ``required_m = max over obstacles of max(0, d0 - miss_m)``.
- ``largest_m``: the follower's largest slot error after settling
  (:func:`gcs.tracking_metrics.settled_mask`, as ``slot_error.max_m``); ``excess_m = largest_m - required_m`` and
  ``ratio = largest_m / required_m`` (None where nothing was required).
- ``last_threat_t_s``: the latest closest approach among the (aircraft, obstacle) pairs whose
  path (a follower's slot path, the leader's own) came within ``d0`` of the threat surface;
  None if none did. ``reform_s``: from then until every follower is within
  :data:`REFORM_M` of its slot and stays so for :data:`REFORM_HOLD_S` (None: not before the
  run ended).
"""

from __future__ import annotations

import numpy as np

from gcs.obstacle_geometry import cylinder_distance, obstacle_tracks
from gcs.tracking_metrics import nominal_slots, settled_mask, slot_error_3d

REFORM_M = 10.0        # every follower within this of its slot (m) ...
REFORM_HOLD_S = 10.0   # ... for this long (s): the formation has re-formed


def slot_paths(series: dict, scenario) -> np.ndarray:
    """(n_t, n_followers, 3) local (x north, y east, h up; m) positions of the nominal slots on
    the leader's position in the slots' frame (module doc)."""
    slots = nominal_slots(series, scenario)
    c = np.asarray(series["frame_chi"] if "frame_chi" in series else series["chi"][:, 0],
                   dtype=float)
    cos, sin = np.cos(c)[:, None], np.sin(c)[:, None]
    x0 = np.asarray(series["x"], dtype=float)[:, [0]]
    y0 = np.asarray(series["y"], dtype=float)[:, [0]]
    h0 = np.asarray(series["h"], dtype=float)[:, [0]]
    dx, dy, dh = slots[..., 0], slots[..., 1], slots[..., 2]
    return np.stack([x0 + dx * cos - dy * sin, y0 + dx * sin + dy * cos, h0 + dh], axis=-1)


def reform_time_s(t: np.ndarray, err: np.ndarray, t_from: float) -> float | None:
    """Seconds from ``t_from`` until every column of ``err`` (m) is within :data:`REFORM_M`
    and stays so for :data:`REFORM_HOLD_S`; None if that does not happen in the series."""
    inside = np.all(np.nan_to_num(err, nan=np.inf) <= REFORM_M, axis=1)
    i = int(np.searchsorted(t, t_from))
    while i < len(t):
        if not inside[i]:
            i += 1
            continue
        j = i
        while j < len(t) and inside[j]:
            j += 1
        if t[j - 1] - t[i] >= REFORM_HOLD_S:
            return float(t[i] - t_from)
        i = j
    return None


def avoidance_deviation(series: dict, scenario, d0_static_m: float,
                        d0_dynamic_m: float) -> dict:
    """The deviation metrics of the module docstring: ``followers`` (sysid -> required_m,
    largest_m, excess_m, ratio), ``last_threat_t_s`` and ``reform_s``."""
    t = np.asarray(series["t"], dtype=float)
    followers = [int(s) for s in series["follower_ids"]]
    if t.size == 0 or not followers:
        return {"followers": {}, "last_threat_t_s": None, "reform_s": None}
    paths = slot_paths(series, scenario)
    lead = [np.asarray(series[k], dtype=float)[:, 0] for k in ("x", "y", "h")]
    err = slot_error_3d(series, scenario)
    settled = settled_mask(t, scenario)
    required = np.zeros(len(followers))
    last = None
    tracks = [(paths[:, j, 0], paths[:, j, 1], paths[:, j, 2]) for j in range(len(followers))]
    tracks.append(tuple(lead))                  # the leader's own path last
    for cx, cy, radius, top, _safe, moving in obstacle_tracks(scenario, t):
        d0 = d0_dynamic_m if moving else d0_static_m
        for k, (px, py, ph) in enumerate(tracks):
            d = cylinder_distance(px, py, ph, cx, cy, radius, top)
            if not np.any(np.isfinite(d)):
                continue
            i = int(np.nanargmin(d))
            if k < len(followers):
                required[k] = max(required[k], d0 - float(d[i]))
            if d[i] < d0:
                last = float(t[i]) if last is None else max(last, float(t[i]))
    out = {}
    for j, s in enumerate(followers):
        e = err[settled, j]
        e = e[np.isfinite(e)]
        largest = float(e.max()) if e.size else None
        req = float(required[j])
        out[str(s)] = {"required_m": req, "largest_m": largest,
                       "excess_m": None if largest is None else largest - req,
                       "ratio": None if largest is None or req <= 0.0 else largest / req}
    return {"followers": out, "last_threat_t_s": last,
            "reform_s": None if last is None else reform_time_s(t, err, last)}


__all__ = ["REFORM_HOLD_S", "REFORM_M", "avoidance_deviation", "reform_time_s", "slot_paths"]
