"""Run-vs-sim agreement over the whole flight (`formation report RUN_DIR --against SIM_DIR`).

A real-time `formation run` should fly like `formation sim` of the same scenario, not only in
the formation-change step response. Per follower, on the time both series cover:

- the RMS difference of the slot-error series (e_x, e_y, e_z, m; the sim's series linearly
  interpolated onto the run's guidance ticks), per axis and as the 3-D norm; the ticks at a
  formation change, where the slot itself jumps, are left out;
- the largest jump of the 3-D slot error between two consecutive ticks of one formation (m),
  run and sim;
- bank-command sign changes per minute (``cmd_mu`` crossing zero), run and sim, and their
  ratio: a chattering command shows here long before it shows in a step response;
- rise and settling time of the formation change per axis, run and sim (from metrics.json).

Writes ``RUN_DIR/against.md`` (atomically) and returns its path.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .report_data import RunData, fmt, load_run, md_table, write_text_atomic

AXES = ("e_x", "e_y", "e_z")


def sign_changes_per_min(t: np.ndarray, u: np.ndarray) -> float | None:
    """Zero crossings of ``u`` per minute of ``t`` (NaN and exact zeros skipped)."""
    ok = np.isfinite(u) & (u != 0.0)
    if ok.sum() < 2:
        return None
    s = np.sign(u[ok])
    span_min = (t[ok][-1] - t[ok][0]) / 60.0
    return float(np.count_nonzero(s[1:] != s[:-1]) / span_min) if span_min > 0 else None


def _max_jump(e: np.ndarray, formation: np.ndarray) -> float | None:
    """Largest change of the 3-D slot error between consecutive finite samples of the same
    formation (m): a formation change moves the slot itself."""
    ok = np.all(np.isfinite(e), axis=1)
    if ok.sum() < 2:
        return None
    jumps = np.linalg.norm(np.diff(e[ok], axis=0), axis=1)
    same = formation[ok][1:] == formation[ok][:-1]
    return float(np.max(jumps[same])) if same.any() else None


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
    ok = np.all(np.isfinite(d), axis=1) & same_slot
    out: dict = {"overlap_s": float(hi - lo), "samples": int(ok.sum())}
    for k, a in enumerate(AXES):
        out[f"rms_{a}_m"] = float(np.sqrt(np.mean(d[ok, k] ** 2))) if ok.any() else None
    out["rms_3d_m"] = float(np.sqrt(np.mean(np.sum(d[ok] ** 2, axis=1)))) if ok.any() else None
    keep_s = (ts >= lo) & (ts <= hi)
    out["max_jump_run_m"] = _max_jump(er, fr)
    out["max_jump_sim_m"] = _max_jump(
        np.stack([sim.series[a][keep_s, js] for a in AXES], axis=1), fs[keep_s])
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
             fmt(f["bank_sign_changes_per_min_sim"], 1), fmt(f["bank_sign_changes_ratio"], 2)]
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
             "sim", "run/sim"]
    later = ("" if start is None else
             f"\n\n## After the join (from the first formation change, t = {start:g} s)\n\n"
             + md_table(heads, _rows(run, agreement(run_dir, sim_dir, scenario, start)),
                        "l" + "r" * 10))
    text = "\n\n".join([
        f"# Run against sim: {m.get('scenario')}",
        md_table(["", ""], [["run", f"`{run.run_dir}`"], ["sim", f"`{Path(sim_dir)}`"],
                            ["controller", str(m.get("controller"))],
                            ["failsafe events (run)", str(len(m.get("failsafe_events") or []))]],
                 "ll"),
        "## Over the whole flight\n\nSlot-error RMS difference (run minus sim, the sim "
        "interpolated onto the run's ticks), the largest jump of the slot error between two "
        "ticks, and bank-command sign changes per minute.\n\n"
        + md_table(heads, _rows(run, figures), "l" + "r" * 10) + later,
        "## Formation change\n\n" + md_table(["follower", "axis", "metric", "run (s)", "sim (s)",
                                             "run vs sim"], resp, "lllrrr"),
    ]) + "\n"
    return write_text_atomic(Path(run_dir) / "against.md", text)
