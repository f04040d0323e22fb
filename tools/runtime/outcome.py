"""A run's outcome as batch runners read it: metrics.json's record flattened to one row.

compare, linktest, campaign and tune all flatten through :func:`flatten_metrics`; the measured
follower ("Follower 2") is :func:`mission.scenario.measured_follower`, named in metrics.json
as ``measured_follower`` and read back from a row by :func:`measured_follower_of`.
"""

from __future__ import annotations

import json

from mission.scenario import measured_follower


def flatten_metrics(m: dict) -> dict:
    """metrics.json's dict as flat columns (dotted names; lists as counts plus JSON text)."""
    row = {"sim_time_s": m.get("sim_time_s"), "sim_wall_time_s": m.get("wall_time_s"),
           "end_reason": m.get("end_reason"), "controller_flown": m.get("controller"),
           "measured_follower": m.get("measured_follower")}
    for sysid, axes in (m.get("formation_change") or {}).items():
        for axis, vals in axes.items():
            for name, v in vals.items():
                row[f"formation_change.{sysid}.{axis}.{name}"] = v
    seps = m.get("min_separation_m") or {}
    for pair, v in seps.items():
        row[f"min_separation_m.{pair}"] = v
    row["min_separation_overall_m"] = min((v for v in seps.values() if v is not None),
                                          default=None)
    obs = m.get("min_obstacle_distance_m") or {}
    flat_obs = []
    for a, inner in obs.items():
        for b, v in inner.items():
            row[f"min_obstacle_distance_m.{a}.{b}"] = v
            if v is not None:
                flat_obs.append(v)
    row["min_obstacle_distance_overall_m"] = min(flat_obs, default=None)
    slot = m.get("slot_error") or {}
    for sysid, st in slot.items():
        for name, v in st.items():
            row[f"slot_error.{sysid}.{name}"] = v
    row["slot_error_max_overall_m"] = max((st.get("max_m") for st in slot.values()
                                           if st.get("max_m") is not None), default=None)
    row.update(flatten_deviation(m.get("avoidance_deviation")))
    for sysid, st in (m.get("links") or {}).items():
        for name, v in st.items():
            row[f"links.{sysid}.{name}"] = v
    row.update(flatten_activity(m.get("fuzzy_activity")))
    viol = m.get("safety_violations") or []
    fs = m.get("failsafe_events") or []
    row["n_safety_violations"] = len(viol)
    row["safety_violations"] = json.dumps(viol)
    row["n_failsafe_events"] = len(fs)
    row["failsafe_events"] = json.dumps(fs)
    row["safe"] = not viol
    truth = m.get("truth")
    if truth:  # the same metrics from the plants' true states (lockstep runs)
        flat = flatten_metrics(truth)
        for k in ("sim_time_s", "sim_wall_time_s", "end_reason", "controller_flown",
                  "measured_follower", "n_failsafe_events", "failsafe_events"):
            flat.pop(k, None)
        row.update({f"truth.{k}": v for k, v in flat.items()})
    return row


def flatten_deviation(dev: dict | None) -> dict:
    """metrics.json's ``avoidance_deviation`` (:mod:`gcs.deviation_metrics`) as
    ``avoidance_deviation.<sysid>.<name>`` columns, the largest excess and ratio over the
    followers, ``last_threat_t_s`` and ``reform_s``; none for a run without it."""
    if not dev:
        return {}
    per = dev.get("followers") or {}
    row = {f"avoidance_deviation.{s}.{name}": v for s, vals in per.items()
           for name, v in vals.items()}
    for name in ("excess_m", "ratio"):
        vals = [v[name] for v in per.values() if v.get(name) is not None]
        row[f"avoidance_deviation.max_{name}"] = max(vals, default=None)
    row["avoidance_deviation.last_threat_t_s"] = dev.get("last_threat_t_s")
    row["avoidance_deviation.reform_s"] = dev.get("reform_s")
    return row


def flatten_activity(activity: dict | None) -> dict:
    """metrics.json's ``fuzzy_activity`` (:mod:`gcs.fuzzy_activity`) as
    ``fuzzy_activity.<channel>.<name>`` columns (fractions, ticks, AFFC's mean factor); none for
    PID (null) or a channel never flown."""
    return {f"fuzzy_activity.{ch}.{name}": v for ch, vals in (activity or {}).items()
            if vals for name, v in vals.items()}


def measured_follower_of(row: dict) -> str | None:
    """The measured follower's sysid (as a string) of a row or a record: its own
    ``measured_follower``, else the second follower of its formation-change metrics."""
    named = row.get("measured_follower")
    if named is not None:
        return str(named)
    if isinstance(row.get("formation_change"), dict):
        ids = row["formation_change"].keys()
    else:
        ids = {k.split(".")[1] for k in row if k.startswith("formation_change.")}
    sysid = measured_follower(ids)
    return None if sysid is None else str(sysid)
