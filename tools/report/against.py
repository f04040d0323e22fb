"""Run-vs-sim agreement over the whole flight (`formation report RUN_DIR --against SIM_DIR`).

A real-time `formation run` should fly like `formation sim` of the same scenario, not only in
the formation-change step response. Per follower, on the time both series cover:

- the RMS difference of the slot-error series (e_x, e_y, e_z, m; the sim's series linearly
  interpolated onto the run's guidance ticks), per axis and as the 3-D norm; the ticks where
  the slot itself jumps are left out: at a formation change, and at a jump of the avoidance's
  slot shift that both flights make (a side change of the field: hundreds of metres between two
  evaluations, made a tick or two apart in the two runs' timing, see :func:`slot_jumps`). A
  jump only one of them makes is a different decision and stays in. ``jump_ticks_left_out``
  counts the ticks left out at shift jumps;
- the largest jump of the 3-D slot error between two consecutive ticks of one formation and
  one shift (m; a jump of the avoidance's shift left out), run and sim;
- bank-command sign changes per minute (``cmd_mu`` crossing zero), run and sim, and their
  ratio: a chattering command shows here long before it shows in a step response;
- rise and settling time of the formation change per axis, run and sim (from metrics.json).

Writes ``RUN_DIR/against.md`` (atomically) and returns its path.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mission.atomicio import write_text_atomic

from tools.report.data import RunData, fmt, load_run, md_table

AXES = ("e_x", "e_y", "e_z")
REL = ("r_x", "r_y", "r_z")


def sign_changes_per_min(t: np.ndarray, u: np.ndarray) -> float | None:
    """Zero crossings of ``u`` per minute of ``t`` (NaN and exact zeros skipped)."""
    ok = np.isfinite(u) & (u != 0.0)
    if ok.sum() < 2:
        return None
    s = np.sign(u[ok])
    span_min = (t[ok][-1] - t[ok][0]) / 60.0
    return float(np.count_nonzero(s[1:] != s[:-1]) / span_min) if span_min > 0 else None


def _max_jump(e: np.ndarray, formation: np.ndarray, t: np.ndarray | None = None,
              slot_jump_times: tuple = ()) -> float | None:
    """Largest change of the 3-D slot error between consecutive finite samples of the same
    formation (m): a formation change moves the slot itself, and so does a jump of the
    avoidance's shift (``slot_jump_times``: the times after each, :func:`slot_jumps`)."""
    ok = np.all(np.isfinite(e), axis=1)
    if ok.sum() < 2:
        return None
    jumps = np.linalg.norm(np.diff(e[ok], axis=0), axis=1)
    same = formation[ok][1:] == formation[ok][:-1]
    if t is not None and slot_jump_times:
        same &= ~np.isin(t[ok][1:], np.asarray(slot_jump_times))
    return float(np.max(jumps[same])) if same.any() else None


def avoidance_period_s() -> float:
    """Seconds between two evaluations of the avoidance (its output is held in between)."""
    from gcs.config import load_gcs_config

    return 1.0 / load_gcs_config().avoidance_rate_hz


def slot_jumps(data: RunData, sysid: int, hold_s: float) -> list[tuple[float, float, np.ndarray]]:
    """The jumps of follower ``sysid``'s commanded slot (slot error plus relative position:
    the slot with the avoidance's shift, in the formation's frame) within one formation:
    (time before, time after, the jump's vector, m) wherever it moves between two ticks by
    more than the follower flies in ``hold_s`` (one evaluation of the avoidance: a slot that
    moves that fast is no path to fly, it is a new decision)."""
    if any(k not in data.series for k in (*REL, "V")):
        return []  # a series without the relative positions: no slot to follow
    j = data.fcolumn(sysid)
    t = data.t
    slot = np.stack([data.series[a][:, j] + data.series[r][:, j] for a, r in zip(AXES, REL)],
                    axis=1)
    speed = data.series["V"][:, data.column(sysid)]
    step = np.diff(slot, axis=0)
    size = np.linalg.norm(step, axis=1)
    form = data.series["formation"]
    with np.errstate(invalid="ignore"):
        big = (size > speed[1:] * hold_s) & (form[1:] == form[:-1])
    return [(float(t[i]), float(t[i + 1]), step[i]) for i in np.nonzero(big)[0]]


def paired_jump_windows(run_jumps: list, sim_jumps: list, hold_s: float) -> list[tuple[float, float]]:
    """(start, end) s of each jump the two flights both make: a run jump and a sim jump less
    than two evaluations apart whose vectors agree to half the sim's; the window spans both
    (from the earlier tick before to the later tick after)."""
    windows, used = [], set()
    for rb, ra, rv in run_jumps:
        best = None
        for k, (sb, sa, sv) in enumerate(sim_jumps):
            if k in used or abs(ra - sa) > 2.0 * hold_s:
                continue
            if np.linalg.norm(rv - sv) > 0.5 * np.linalg.norm(sv):
                continue
            if best is None or abs(ra - sa) < abs(ra - sim_jumps[best][1]):
                best = k
        if best is not None:
            used.add(best)
            sb, sa, _ = sim_jumps[best]
            windows.append((min(rb, sb), max(ra, sa)))
    return windows


def follower_agreement(run: RunData, sim: RunData, sysid: int,
                       start_s: float | None = None) -> dict:
    """The agreement figures of follower ``sysid`` (see the module docstring), on the time
    both cover, from ``start_s`` if given."""
    tr, ts = run.t, sim.t
    jr, js = run.fcolumn(sysid), sim.fcolumn(sysid)
    lo, hi = max(tr[0], ts[0], start_s if start_s is not None else -np.inf), min(tr[-1], ts[-1])
    keep = (tr >= lo) & (tr <= hi)
    er = np.stack([run.series[a][keep, jr] for a in AXES], axis=1)
    es = np.stack([np.interp(tr[keep], ts, sim.series[a][:, js]) for a in AXES], axis=1)
    d = er - es
    # the slot itself jumps at a formation change: a tick where the two fly different
    # formations (a tick apart in timing) or where the sim's interpolation spans the jump
    # compares two slots, not two flights
    fr, fs = run.series["formation"][keep], sim.series["formation"]
    after = np.clip(np.searchsorted(ts, tr[keep]), 1, ts.size - 1)
    same_slot = (fs[after - 1] == fs[after]) & (fr == fs[after])
    hold_s = avoidance_period_s()
    jumps_r, jumps_s = slot_jumps(run, sysid, hold_s), slot_jumps(sim, sysid, hold_s)
    at_jump = np.zeros(tr[keep].size, dtype=bool)
    for a, b in paired_jump_windows(jumps_r, jumps_s, hold_s):
        at_jump |= (tr[keep] > a) & (tr[keep] < b)
    ok = np.all(np.isfinite(d), axis=1) & same_slot
    jump_out = int(np.count_nonzero(ok & at_jump))
    ok &= ~at_jump
    out: dict = {"overlap_s": float(hi - lo), "samples": int(ok.sum()),
                 "jump_ticks_left_out": jump_out}
    for k, a in enumerate(AXES):
        out[f"rms_{a}_m"] = float(np.sqrt(np.mean(d[ok, k] ** 2))) if ok.any() else None
    out["rms_3d_m"] = float(np.sqrt(np.mean(np.sum(d[ok] ** 2, axis=1)))) if ok.any() else None
    keep_s = (ts >= lo) & (ts <= hi)
    out["max_jump_run_m"] = _max_jump(er, fr, tr[keep], tuple(j[1] for j in jumps_r))
    out["max_jump_sim_m"] = _max_jump(
        np.stack([sim.series[a][keep_s, js] for a in AXES], axis=1), fs[keep_s], ts[keep_s],
        tuple(j[1] for j in jumps_s))
    cr = run.column(sysid)
    cs = sim.column(sysid)
    out["bank_sign_changes_per_min_run"] = sign_changes_per_min(tr[keep],
                                                                run.series["cmd_mu"][keep, cr])
    out["bank_sign_changes_per_min_sim"] = sign_changes_per_min(ts[keep_s],
                                                                sim.series["cmd_mu"][keep_s, cs])
    r, s = out["bank_sign_changes_per_min_run"], out["bank_sign_changes_per_min_sim"]
    out["bank_sign_changes_ratio"] = r / s if r is not None and s else None
    mr = (run.metrics.get("formation_change") or {}).get(str(sysid), {})
    ms = (sim.metrics.get("formation_change") or {}).get(str(sysid), {})
    for axis in ("dx", "dy", "dh"):
        for key in ("rise_time_s", "settling_time_s"):
            a, b = mr.get(axis, {}).get(key), ms.get(axis, {}).get(key)
            out[f"{axis}_{key}"] = (a, b, 100.0 * (a - b) / b if a is not None and b else None)
    return out


def after_join_s(run: RunData) -> float | None:
    """Where the "after the join" window starts: the scenario's first formation change.

    Before it the followers join their first slots from their initial positions, and a real
    run's GCS takes them over later than the lockstep sim's (after the mission upload and the
    download, ~3 s of flight at --speedup 1), so that join is the same transient shifted in time
    (docs/realtime.md)."""
    sc = run.scenario
    return sc.formation_changes[0].t_s if sc is not None and sc.formation_changes else None


def agreement(run_dir: str | Path, sim_dir: str | Path, scenario=None,
              start_s: float | None = None) -> dict[int, dict]:
    """Per follower sysid: :func:`follower_agreement` of ``run_dir`` against ``sim_dir``."""
    run, sim = load_run(run_dir, scenario), load_run(sim_dir, scenario)
    for r in (run, sim):
        if not r.has_series:
            raise FileNotFoundError(f"{r.run_dir}: no series.npz to compare")
    if run.metrics.get("scenario") != sim.metrics.get("scenario"):
        raise ValueError(f"{run.run_dir} flew {run.metrics.get('scenario')!r}, {sim.run_dir} "
                         f"flew {sim.metrics.get('scenario')!r}: not the same scenario")
    common = [s for s in sorted(run.followers) if s in sim.followers]
    return {s: follower_agreement(run, sim, s, start_s) for s in common}


def _rows(run: RunData, figures: dict[int, dict]) -> list[list[str]]:
    return [[run.label(s), fmt(f["overlap_s"], 0), fmt(f["rms_e_x_m"]), fmt(f["rms_e_y_m"]),
             fmt(f["rms_e_z_m"]), f"**{fmt(f['rms_3d_m'])}**", fmt(f["max_jump_run_m"]),
             fmt(f["max_jump_sim_m"]), fmt(f["bank_sign_changes_per_min_run"], 1),
             fmt(f["bank_sign_changes_per_min_sim"], 1), fmt(f["bank_sign_changes_ratio"], 2),
             str(f["jump_ticks_left_out"])]
            for s, f in figures.items()]


def write_against(run_dir: str | Path, sim_dir: str | Path, scenario=None) -> Path:
    """Write ``run_dir/against.md`` (the whole flight, and after the join); return its path."""
    figures = agreement(run_dir, sim_dir, scenario)
    run = load_run(run_dir, scenario)
    start = after_join_s(run)
    resp = []
    for s, f in figures.items():
        for axis in ("dx", "dy"):
            for key, name in (("rise_time_s", "t_r"), ("settling_time_s", "t_s")):
                a, b, pct = f[f"{axis}_{key}"]
                resp.append([run.label(s), axis, name, fmt(a), fmt(b), fmt(pct, 1, " %")])
    m = run.metrics
    heads = ["follower", "overlap (s)", "RMS Δe_x (m)", "RMS Δe_y (m)", "RMS Δe_z (m)",
             "RMS |Δe| (m)", "max jump run (m)", "max jump sim (m)", "bank sign changes/min run",
             "sim", "run/sim", "ticks left out at shift jumps"]
    later = ("" if start is None else
             f"\n\n## After the join (from the first formation change, t = {start:g} s)\n\n"
             + md_table(heads, _rows(run, agreement(run_dir, sim_dir, scenario, start)),
                        "l" + "r" * 11))
    text = "\n\n".join([
        f"# Run against sim: {m.get('scenario')}",
        md_table(["", ""], [["run", f"`{run.run_dir}`"], ["sim", f"`{Path(sim_dir)}`"],
                            ["controller", str(m.get("controller"))],
                            ["failsafe events (run)", str(len(m.get("failsafe_events") or []))]],
                 "ll"),
        "## Over the whole flight\n\nSlot-error RMS difference (run minus sim, the sim "
        "interpolated onto the run's ticks), the largest jump of the slot error between two "
        "ticks, and bank-command sign changes per minute. Left out: the ticks of a formation "
        "change, and the ticks between the two flights' instants of a jump of the avoidance's "
        "slot shift both make (counted in the last column).\n\n"
        + md_table(heads, _rows(run, figures), "l" + "r" * 11) + later,
        "## Formation change\n\n" + md_table(["follower", "axis", "metric", "run (s)", "sim (s)",
                                             "run vs sim"], resp, "lllrrr"),
    ]) + "\n"
    return write_text_atomic(Path(run_dir) / "against.md", text)
