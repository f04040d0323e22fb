"""The report's PNG plots, one function per paper figure (Gong et al. 2024, Figures 7-14).

Drawn with matplotlib's object API on the Agg canvas (no pyplot, no screen, no global state),
saved atomically (temp file + rename). Frames: x north, y east, h up (m); offsets dx forward,
dy right, dh up in the formation's frame (the leader's reference course). Top views are true
views from above with north to the right, so east (the right of the track) is *down* the page.
Every time plot marks the formation change(s) (grey dashed) and each obstacle's closest
approach (red dotted).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from matplotlib.ticker import MaxNLocator

from mission.atomicio import atomic_open

from tools.report.data import CONTROLLER_NAMES, PAPER_TABLE7, RunData

DPI = 110
FOLLOWER_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink",
                   "tab:olive", "tab:cyan", "tab:gray")
CONTROLLER_COLORS = {"pid": "tab:red", "fc": "tab:blue", "affc": "tab:green",
                     "affc_t2": "tab:olive"}
AXES = (("dx", "r_x", 0), ("dy", "r_y", 1))
_LABEL_BOX = {"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8}


def save_figure(fig: Figure, path: Path) -> Path:
    """Save a PNG via a temp file in the same folder and a rename."""
    with atomic_open(path, "wb") as f:
        fig.savefig(f, format="png", dpi=DPI)
    return path


def color(run: RunData, sysid: int) -> str:
    if sysid == run.leader:
        return "black"
    order = sorted(run.followers)
    k = order.index(sysid) if sysid in order else len(order)
    return FOLLOWER_COLORS[k % len(FOLLOWER_COLORS)]


def passages(run: RunData) -> list[tuple[int, float, float]]:
    """(obstacle number, time of the closest approach by any aircraft, that distance)."""
    out = []
    for ob in run.obstacles():
        best = (np.inf, np.nan)
        for s in run.sysids:
            d = run.obstacle_distance(ob, s)
            if np.any(np.isfinite(d)):
                i = int(np.nanargmin(d))
                best = min(best, (float(d[i]), float(run.t[i])))
        if np.isfinite(best[0]):
            out.append((ob.number, best[1], best[0]))
    return out


def mark_time(ax, run: RunData, label: bool = True) -> None:
    """Formation changes (grey dashed) and obstacle passages (red dotted) on a time axis."""
    tr = ax.get_xaxis_transform()
    for ev in run.formation_events():
        ax.axvline(ev.t_s, color="0.4", ls="--", lw=1.0)
        if label:
            ax.text(ev.t_s, 0.97, f" {ev.label}", transform=tr, fontsize=8, ha="left", va="top",
                    color="0.3", bbox=_LABEL_BOX)
    for number, t_s, _ in passages(run):
        ax.axvline(t_s, color="tab:red", ls=":", lw=1.0)
        if label:
            ax.text(t_s, 0.97, f"obst. {number}", transform=tr, fontsize=8, ha="center",
                    va="top", color="tab:red", bbox=_LABEL_BOX)


def draw_obstacles(ax, run: RunData, i: int | None, track: bool = True) -> None:
    """Obstacles on a top view (x km right, y km): threat disc, safe ring, moving track."""
    for ob in run.obstacles():
        k = i if i is not None else (_closest_index(run, ob.number) if ob.moving else 0)
        if k is None:
            k = 0
        cx, cy = ob.x_m[k] / 1e3, ob.y_m[k] / 1e3
        ax.add_patch(Circle((cx, cy), ob.radius_m / 1e3, color="tab:red", alpha=0.35, lw=0))
        ax.add_patch(Circle((cx, cy), (ob.radius_m + ob.safe_distance_m) / 1e3, fill=False,
                            color="tab:red", ls="--", lw=0.8))
        name = f"{ob.number}" + (f" (t={run.t[k]:.0f} s)" if ob.moving and i is None else "")
        ax.annotate(name, (cx, cy - (ob.radius_m + ob.safe_distance_m) / 1e3), fontsize=8,
                    color="darkred", ha="center", va="bottom", xytext=(0, 2),
                    textcoords="offset points")
        if ob.moving and track:
            ax.plot(ob.x_m / 1e3, ob.y_m / 1e3, color="tab:red", ls="--", lw=0.9)


def _closest_index(run: RunData, number: int) -> int | None:
    for n, t_s, _ in passages(run):
        if n == number:
            return int(np.argmin(np.abs(run.t - t_s)))
    return None


def fig_trajectories_3d(run: RunData, path: Path) -> Path:
    """Figure 7: 3-D trajectories with the obstacles (clipped to the flight band)."""
    s = run.series
    fig = Figure(figsize=(12, 5.5))
    ax = fig.add_subplot(projection="3d")
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.0, top=1.0)
    ylim = _track_ylim(run)
    for sysid in run.sysids:
        a = run.column(sysid)
        ax.plot(s["x"][:, a] / 1e3, s["y"][:, a] / 1e3, s["h"][:, a], color=color(run, sysid),
                lw=1.2, label=run.label(sysid))
    h_lo, h_hi = np.nanmin(s["h"]) - 100.0, np.nanmax(s["h"]) + 100.0
    th = np.linspace(0, 2 * np.pi, 40)
    for ob in run.obstacles():
        k = _closest_index(run, ob.number) if ob.moving else 0
        if k is None:
            continue
        top = min(ob.height_m, h_hi)
        if top <= h_lo:
            continue
        z = np.array([h_lo, top])
        X = (ob.x_m[k] + ob.radius_m * np.cos(th))[None, :] / 1e3 + 0 * z[:, None]
        Y = (ob.y_m[k] + ob.radius_m * np.sin(th))[None, :] / 1e3 + 0 * z[:, None]
        ax.plot_surface(X, Y, np.repeat(z[:, None], th.size, 1), color="tab:red", alpha=0.35,
                        lw=0)
        ax.text(ob.x_m[k] / 1e3, ob.y_m[k] / 1e3, top + 20, f"obst. {ob.number}"
                + (f" @ t={run.t[k]:.0f} s" if ob.moving else ""), fontsize=8, color="darkred")
        if ob.moving:
            inside = (ob.y_m >= ylim[0]) & (ob.y_m <= ylim[1])
            ax.plot(ob.x_m[inside] / 1e3, ob.y_m[inside] / 1e3, np.full(inside.sum(), h_lo),
                    color="tab:red", ls="--", lw=0.8)
    ax.set_ylim(ylim[1] / 1e3, ylim[0] / 1e3)  # east on the viewer's right, looking north
    ax.set_zlim(h_lo, h_hi)
    ax.set_box_aspect((4.0, 1.3, 0.9), zoom=1.45)
    ax.view_init(elev=24, azim=-70)
    ax.yaxis.set_major_locator(MaxNLocator(5))
    ax.set_xlabel("x north (km)")
    ax.set_ylabel("y east (km)")
    ax.set_zlabel("h (m)")
    fig.suptitle("3-D trajectories (obstacle cylinders clipped to the flight band; the moving "
                 "obstacle at its closest approach, its track dashed)", y=0.96)
    fig.legend(*ax.get_legend_handles_labels(), loc="upper left", fontsize=8,
               bbox_to_anchor=(0.01, 0.92))
    return save_figure(fig, path)


def _track_ylim(run: RunData, margin_m: float = 700.0) -> tuple[float, float]:
    y = run.series["y"]
    lo, hi = float(np.nanmin(y)), float(np.nanmax(y))
    for ob in run.obstacles():
        if not ob.moving:
            lo, hi = min(lo, ob.y_m[0] - ob.radius_m), max(hi, ob.y_m[0] + ob.radius_m)
    return lo - margin_m, hi + margin_m


def fig_top_view(run: RunData, path: Path) -> Path:
    """Figure 8: top view of the whole flight, and a true-scale zoom on the static obstacles."""
    s = run.series
    statics = [ob for ob in run.obstacles() if not ob.moving]
    fig = Figure(figsize=(13, 8.5 if statics else 5), layout="constrained")
    axs = fig.subplots(2 if statics else 1, 1, squeeze=False)[:, 0]
    for n, ax in enumerate(axs):
        for sysid in run.sysids:
            a = run.column(sysid)
            ax.plot(s["x"][:, a] / 1e3, s["y"][:, a] / 1e3, color=color(run, sysid), lw=1.1,
                    label=run.label(sysid))
        draw_obstacles(ax, run, None)
        for ev in run.formation_events():
            i = int(np.argmin(np.abs(run.t - ev.t_s)))
            xl = s["x"][i, run.column(run.leader)] / 1e3 if run.leader in run.sysids else None
            if xl is not None and n == 0:
                ax.axvline(xl, color="0.4", ls="--", lw=1.0)
                ax.text(xl, 0.02, f" {ev.label} (t={ev.t_s:.0f} s)", transform=ax.get_xaxis_transform(),
                        fontsize=8, color="0.3")
        ax.set_xlabel("x north (km)")
        ax.set_ylabel("y east (km)")
        ax.grid(alpha=0.3)
    lo, hi = _track_ylim(run)
    axs[0].set_ylim(hi / 1e3, lo / 1e3)
    axs[0].set_title("Top view (north to the right, east down; obstacles: threat disc and "
                     "safe-distance ring; moving obstacle's track dashed)")
    axs[0].legend(loc="upper left", fontsize=8, ncol=3)
    if statics:
        ax = axs[1]
        x0 = min(ob.x_m[0] for ob in statics) - 4000.0
        x1 = max(ob.x_m[0] for ob in statics) + 5000.0
        win = (s["x"] >= x0) & (s["x"] <= x1)
        ys = np.where(win, s["y"], np.nan)
        y0 = min(np.nanmin(ys) if np.any(win) else 0.0, min(ob.y_m[0] for ob in statics)) - 600
        y1 = max(np.nanmax(ys) if np.any(win) else 0.0, max(ob.y_m[0] for ob in statics)) + 600
        ax.set_xlim(x0 / 1e3, x1 / 1e3)
        ax.set_ylim(y1 / 1e3, y0 / 1e3)
        ax.set_aspect("equal")
        ax.set_title("Static obstacles, true scale")
    return save_figure(fig, path)


def fig_moving_snapshots(run: RunData, path: Path, number: int) -> Path | None:
    """Figure 9: four snapshots of the formation around a moving obstacle's crossing."""
    k0 = _closest_index(run, number)
    if k0 is None:
        return None
    s, t = run.series, run.t
    t0 = float(t[k0])
    times = sorted({float(np.clip(t0 + dt, t[0], t[-1])) for dt in (-25.0, -10.0, 0.0, 15.0)})
    ob = next(o for o in run.obstacles() if o.number == number)
    fig = Figure(figsize=(13, 8.5), layout="constrained")
    axs = fig.subplots(2, 2).ravel()
    for ax, ts in zip(axs, times):
        i = int(np.argmin(np.abs(t - ts)))
        past = (t >= ts - 40.0) & (t <= ts)
        for sysid in run.sysids:
            a = run.column(sysid)
            ax.plot(s["x"][past, a] / 1e3, s["y"][past, a] / 1e3, color=color(run, sysid), lw=1.1)
            ax.plot(s["x"][i, a] / 1e3, s["y"][i, a] / 1e3, "o", color=color(run, sysid), ms=6,
                    label=run.label(sysid))
        draw_obstacles(ax, run, i)
        px = np.append(s["x"][i], ob.x_m[i])
        py = np.append(s["y"][i], ob.y_m[i])
        cx, cy = (np.nanmin(px) + np.nanmax(px)) / 2, (np.nanmin(py) + np.nanmax(py)) / 2
        hx = max(5500.0, (np.nanmax(px) - np.nanmin(px)) / 2 + 1500.0)
        hy = max(3000.0, (np.nanmax(py) - np.nanmin(py)) / 2 + 1000.0, hx * 3.0 / 5.5)
        hx = max(hx, hy * 5.5 / 3.0)
        ax.set_xlim((cx - hx) / 1e3, (cx + hx) / 1e3)
        ax.set_ylim((cy + hy) / 1e3, (cy - hy) / 1e3)
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
        ax.set_title(f"t = {t[i]:.1f} s  (closest approach {t[i] - t0:+.0f} s)", fontsize=10)
        ax.set_xlabel("x north (km)")
        ax.set_ylabel("y east (km)")
    for ax in axs[len(times):]:
        ax.set_visible(False)
    axs[0].legend(loc="upper left", fontsize=7)
    fig.suptitle(f"Moving obstacle {number}: formation at four times around its crossing "
                 "(last 40 s of track; obstacle track dashed)")
    return save_figure(fig, path)


def fig_states(run: RunData, path: Path) -> Path:
    """Figure 10: airspeed and Euler angles vs time, all aircraft."""
    s, t = run.series, run.t
    rows = (("V", "V (m/s)", 1.0), ("roll", "roll φ (deg)", np.degrees(1.0)),
            ("pitch", "pitch θ (deg)", np.degrees(1.0)), ("yaw", "yaw ψ (deg)", np.degrees(1.0)))
    fig = Figure(figsize=(12, 10), layout="constrained")
    axs = fig.subplots(len(rows), 1, sharex=True)
    for ax, (key, ylabel, scale) in zip(axs, rows):
        for sysid in run.sysids:
            v = s[key][:, run.column(sysid)]
            if key == "yaw":
                ok = np.isfinite(v)
                v = v.copy()
                v[ok] = np.unwrap(v[ok])
            ax.plot(t, v * scale, color=color(run, sysid), lw=0.9, label=run.label(sysid))
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        mark_time(ax, run, label=ax is axs[0])
    fig.legend(*axs[0].get_legend_handles_labels(), loc="outside lower center", fontsize=8,
               ncol=len(run.sysids))
    axs[-1].set_xlabel("t (s)")
    fig.suptitle("Airspeed and Euler angles (grey dashed: formation change; red dotted: closest "
                 "approach to each obstacle)")
    return save_figure(fig, path)


def fig_relative_tracking(run: RunData, path: Path) -> Path:
    """Figure 11: each follower's position relative to the leader vs its commanded slot."""
    s, t = run.series, run.t
    n = len(run.followers)
    fig = Figure(figsize=(13, 1.0 + 2.3 * n), layout="constrained")
    axs = fig.subplots(n, 2, sharex=True, squeeze=False)
    for r, sysid in enumerate(sorted(run.followers)):
        j = run.fcolumn(sysid)
        nominal = run.slot_at(sysid, t)
        for c, (axis, key, q) in enumerate(AXES):
            ax = axs[r, c]
            ax.plot(t, s[key][:, j], color=color(run, sysid), lw=1.2, label="actual")
            cmd_key = "e_" + key[-1]
            ax.plot(t, s[key][:, j] + s[cmd_key][:, j], color="black", ls="--", lw=0.9,
                    label="commanded (slot + APF)")
            if nominal is not None:
                ax.plot(t, nominal[:, q], color="0.55", ls=":", lw=1.2, label="formation slot")
            ax.set_ylabel(f"{axis} (m)")
            ax.set_title(f"{run.label(sysid)}: {axis} relative to the leader", fontsize=9)
            ax.grid(alpha=0.3)
            mark_time(ax, run, label=r == 0)
    axs[0, 0].legend(loc="best", fontsize=7)
    for ax in axs[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle("Relative position tracking (formation's frame: dx forward, dy right)")
    return save_figure(fig, path)


def draw_response(axs, run: RunData, sysid: int, line_color: str, label: str,
                  guides: bool = True, paper: str | None = None,
                  marker_labels: bool = True) -> bool:
    """Offset error r1 - r(t) on dx and dy after the first formation change.

    ``axs``: 2 x 2 (row 0 full scale, row 1 zoom on the +-2 % band; columns dx, dy). Rise and
    settling times (vertical lines in ``line_color``) come from metrics.json; ``guides`` draws
    the +-2 % band and the 10 % level (once per figure); ``paper``: a controller whose paper
    t_r/t_s to draw in grey; ``marker_labels``: t_r/t_s in the legend. Returns False if there is no change to show.
    """
    step = run.change_step(sysid)
    if step is None or not run.has_series:
        return False
    t_c, r0, r1 = step
    fc = run.metrics.get("formation_change", {}).get(str(sysid), {})
    t = run.t - t_c
    win = (t >= -10.0) & (t <= 110.0)
    j = run.fcolumn(sysid)
    for c, (axis, key, q) in enumerate(AXES):
        size = r1[q] - r0[q]
        err = r1[q] - run.series[key][win, j]
        m = fc.get(axis, {})
        for row in (0, 1):
            ax = axs[row, c]
            ax.plot(t[win], err, color=line_color, lw=1.3, label=label)
            for key_m, ls, name in (("rise_time_s", ":", "t_r"), ("settling_time_s", "--", "t_s")):
                v = m.get(key_m)
                if v is not None and v <= 110.0:
                    ax.axvline(v, color=line_color, ls=ls, lw=1.0,
                               label=f"{name} = {v:.1f} s" if row == 0 and marker_labels
                               else None)
            if paper and axis in PAPER_TABLE7.get(paper, {}):
                pm = PAPER_TABLE7[paper][axis]
                for key_m, ls, name in (("rise_time_s", ":", "t_r"),
                                        ("settling_time_s", "--", "t_s")):
                    ax.axvline(pm[key_m], color="0.6", ls=ls, lw=1.6, alpha=0.8,
                               label=f"paper {CONTROLLER_NAMES.get(paper, paper)} {name} = "
                                     f"{pm[key_m]:.1f} s" if row == 0 else None)
        if abs(size) > 1e-6:
            band = 0.02 * abs(size)
            for row in (0, 1) if guides else ():
                ax = axs[row, c]
                ax.axhspan(-band, band, color="tab:green", alpha=0.15,
                           label="±2 % band" if row == 0 else None)
                ax.axhline(0.1 * size, color="0.5", lw=0.8, ls="-.",
                           label="10 % of step (rise)" if row == 0 else None)
            axs[1, c].set_ylim(-6 * band, 6 * band)
        axs[0, c].set_title(f"{axis}: step {r0[q]:+.0f} → {r1[q]:+.0f} m at t = {t_c:.0f} s",
                            fontsize=10)
    return True


def fig_f2_response(run: RunData, path: Path) -> Path | None:
    """Figure 12: Follower 2's error response to the formation change."""
    sysid = run.focus()
    if sysid is None or run.change_step(sysid) is None:
        return None
    fig = Figure(figsize=(13, 8), layout="constrained")
    axs = fig.subplots(2, 2, sharex=True)
    ctrl = run.metrics.get("controller")
    paper = ctrl if run.metrics.get("scenario") == "paper_wedge" and ctrl in PAPER_TABLE7 else None
    draw_response(axs, run, sysid, color(run, sysid), run.label(sysid), paper=paper)
    finish_response_axes(fig, axs, f"{run.label(sysid)}: offset error after the formation change "
                                   f"({CONTROLLER_NAMES.get(ctrl, ctrl)})")
    return save_figure(fig, path)


def finish_response_axes(fig: Figure, axs, title: str) -> None:
    for c in range(2):
        axs[0, c].set_ylabel("slot error r₁ − r (m)")
        axs[1, c].set_ylabel("zoom on ±2 % band (m)")
        axs[1, c].set_xlabel("time since the formation change (s)")
        for row in (0, 1):
            axs[row, c].grid(alpha=0.3)
        axs[0, c].legend(loc="best", fontsize=7)
    fig.suptitle(title)


def fig_offset_errors(run: RunData, path: Path) -> Path:
    """Figure 13: slot errors per axis for all followers (symlog: the step and the residual)."""
    s, t = run.series, run.t
    fig = Figure(figsize=(12, 9), layout="constrained")
    axs = fig.subplots(3, 1, sharex=True)
    for ax, (key, name) in zip(axs, (("e_x", "x (forward)"), ("e_y", "y (right)"),
                                     ("e_z", "z (up)"))):
        for sysid in sorted(run.followers):
            ax.plot(t, s[key][:, run.fcolumn(sysid)], color=color(run, sysid), lw=0.9,
                    label=run.label(sysid))
        ax.set_yscale("symlog", linthresh=10.0)
        ax.axhspan(-10, 10, color="tab:green", alpha=0.08)
        ax.set_ylabel(f"error {name} (m)")
        ax.grid(alpha=0.3)
        mark_time(ax, run, label=ax is axs[0])
    fig.legend(*axs[0].get_legend_handles_labels(), loc="outside lower center", fontsize=8,
               ncol=len(run.followers))
    axs[-1].set_xlabel("t (s)")
    fig.suptitle("Offset errors (commanded slot − actual, formation's frame; "
                 "symmetric log scale, linear within ±10 m, shaded)")
    return save_figure(fig, path)


def fig_obstacle_distances(run: RunData, path: Path) -> Path | None:
    """Figure 14: distance of every aircraft to each obstacle's threat surface vs time.

    Left: the whole run (symmetric log scale); right: +-30 s around the closest approach,
    linear, with each aircraft's minimum marked.
    """
    obstacles = run.obstacles()
    if not obstacles:
        return None
    t = run.t
    when = {n: t_s for n, t_s, _ in passages(run)}
    fig = Figure(figsize=(13, 1.2 + 3.0 * len(obstacles)), layout="constrained")
    axs = fig.subplots(len(obstacles), 2, squeeze=False, width_ratios=(1.1, 1.0))
    for (full, zoom), ob in zip(axs, obstacles):
        t0 = when.get(ob.number, float(t[len(t) // 2]))
        near = (t >= t0 - 30.0) & (t <= t0 + 30.0)
        lows = []
        for n, sysid in enumerate(run.sysids):
            d = run.obstacle_distance(ob, sysid)
            c = color(run, sysid)
            full.plot(t, d, color=c, lw=1.0, label=run.label(sysid))
            zoom.plot(t[near], d[near], color=c, lw=1.2)
            if np.any(np.isfinite(d)):
                i = int(np.nanargmin(d))
                lows.append(float(d[i]))
                zoom.plot(t[i], d[i], "o", color=c, ms=5)
                zoom.annotate(f"{d[i]:.0f} m", (t[i], d[i]), textcoords="offset points",
                              xytext=(6, -12 + 9 * (n % 3)), fontsize=8, color=c,
                              bbox=_LABEL_BOX)
        kind = "moving" if ob.moving else "static"
        for ax in (full, zoom):
            ax.axhline(ob.safe_distance_m, color="tab:red", ls="--", lw=1.0,
                       label=f"safe distance {ob.safe_distance_m:.0f} m" if ax is full else None)
            ax.axhline(0.0, color="darkred", lw=1.0)
            ax.grid(alpha=0.3)
        full.set_yscale("symlog", linthresh=100.0)
        full.set_ylabel("to threat surface (m)")
        full.set_title(f"Obstacle {ob.number} ({kind}, threat radius {ob.radius_m:.0f} m): "
                       "whole run, symlog", fontsize=10)
        mark_time(full, run)
        zoom.set_ylim(min([0.0] + lows) - 60.0, max([1000.0] + [1.5 * v + 300.0 for v in lows]))
        full.set_ylim(bottom=min([0.0] + lows) - 60.0)
        zoom.set_title(f"Obstacle {ob.number}: ±30 s around the closest approach "
                       f"(t = {t0:.1f} s), linear", fontsize=10)
    for ax in axs[-1]:
        ax.set_xlabel("t (s)")
    fig.legend(*axs[0, 0].get_legend_handles_labels(), loc="outside lower center", fontsize=8,
               ncol=len(run.sysids) + 1)
    fig.suptitle("Distance to each obstacle's threat surface (dots: minimum per aircraft)")
    return save_figure(fig, path)


def all_figures(run: RunData, out_dir: Path) -> list[tuple[str, Path]]:
    """Draw every figure the data allows; [(caption, path)] in the paper's order."""
    if not run.has_series:
        return []
    out: list[tuple[str, Path | None]] = [
        ("Figure 7 — 3-D trajectories", fig_trajectories_3d(run, out_dir / "fig07_trajectories_3d.png")),
        ("Figure 8 — top view with obstacles", fig_top_view(run, out_dir / "fig08_top_view.png")),
    ]
    for ob in run.obstacles():
        if ob.moving:
            out.append((f"Figure 9 — moving obstacle {ob.number} snapshots", fig_moving_snapshots(
                run, out_dir / f"fig09_moving_obstacle_{ob.number}.png", ob.number)))
    out += [
        ("Figure 10 — airspeed and Euler angles", fig_states(run, out_dir / "fig10_states.png")),
    ]
    if run.followers:
        out += [
            ("Figure 11 — relative position tracking",
             fig_relative_tracking(run, out_dir / "fig11_relative_tracking.png")),
            ("Figure 12 — Follower 2 error response",
             fig_f2_response(run, out_dir / "fig12_follower2_response.png")),
            ("Figure 13 — offset errors per axis",
             fig_offset_errors(run, out_dir / "fig13_offset_errors.png")),
        ]
    out.append(("Figure 14 — distances to obstacles",
                fig_obstacle_distances(run, out_dir / "fig14_obstacle_distances.png")))
    return [(c, p) for c, p in out if p is not None]
