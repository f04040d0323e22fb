"""`formation report` and `formation compare`: tables, plots, graceful degradation.

A synthetic run folder (series.npz + metrics.json + scenario.yaml written by hand, with a
moving obstacle) exercises every figure quickly; `compare` flies quick_trio for 40 s with each
controller (about 25 s on one core).
"""

import json
import re

import numpy as np
import pytest
import yaml

from gcs.metrics import compute_metrics
from mission.scenario import load_scenario
from tools.cli import build_parser
from tools.compare.scenario import compare
from tools.report.run_report import write_report

SCENARIO = {
    "name": "synthetic_trio",
    "aircraft": [
        {"sysid": 1, "role": "leader", "initial": {"x_m": 0, "y_m": 0, "h_m": 3000}},
        {"sysid": 2, "role": "follower", "initial": {"x_m": -500, "y_m": 0, "h_m": 3000}},
        {"sysid": 3, "role": "follower", "initial": {"x_m": -1000, "y_m": 0, "h_m": 3000}},
    ],
    "formations": {
        "column": {"slots": {2: {"dx_m": -500, "dy_m": 0}, 3: {"dx_m": -1000, "dy_m": 0}}},
        "vee": {"slots": {2: {"dx_m": -500, "dy_m": 500}, 3: {"dx_m": -500, "dy_m": -500}}},
    },
    "initial_formation": "column",
    "formation_changes": [{"t_s": 10.0, "formation": "vee"}],
    "route": {"waypoints": [{"x_m": 40000, "y_m": 0, "h_m": 3000}], "time_limit_s": 200},
    "static_obstacles": [{"x_m": 6000, "y_m": 900, "height_m": 4000, "threat_radius_m": 200}],
    "moving_obstacles": [{"x_m": 9000, "y_m": -4000, "vx_m_s": 0, "vy_m_s": 50,
                          "radius_m": 150, "height_m": 5000}],
}
FIGURES = ("fig07_trajectories_3d.png", "fig08_top_view.png", "fig09_moving_obstacle_2.png",
           "fig10_states.png", "fig11_relative_tracking.png", "fig12_follower2_response.png",
           "fig13_offset_errors.png", "fig14_obstacle_distances.png")


def _synthetic_run(folder):
    """A 60 s flight north at 200 m/s; followers ease into the vee with a 5 s time constant."""
    (folder / "scenario.yaml").write_text(yaml.safe_dump(SCENARIO))
    scenario = load_scenario(folder / "scenario.yaml")
    t = np.arange(0.02, 60.0, 0.05)
    n = t.size
    lead = np.column_stack((200.0 * t, np.zeros(n), np.full(n, 3000.0)))
    old = np.array([[-500.0, 0.0], [-1000.0, 0.0]])
    new = np.array([[-500.0, 500.0], [-500.0, -500.0]])
    ease = np.where(t < 10.0, 0.0, 1.0 - np.exp(-(t - 10.0) / 5.0))[:, None, None]
    rel = old[None] + ease * (new - old)[None]  # (n, follower, axis)
    slot = np.where((t < 10.0)[:, None, None], old[None], new[None])
    x = np.column_stack((lead[:, 0], lead[:, 0:1] + rel[:, :, 0]))
    y = np.column_stack((lead[:, 1], rel[:, :, 1]))
    h = np.full((n, 3), 3000.0)
    zero3 = np.zeros((n, 3))
    series = {"t": t, "formation": np.where(t < 10.0, 0.0, 1.0), "x": x, "y": y, "h": h,
              "V": np.full((n, 3), 200.0), "roll": zero3, "pitch": zero3 + 0.03, "yaw": zero3,
              "gamma": zero3, "chi": zero3, "alpha": zero3 + 0.03, "mu": zero3,
              "e_x": slot[:, :, 0] - rel[:, :, 0], "e_y": slot[:, :, 1] - rel[:, :, 1],
              "e_z": np.zeros((n, 2)), "r_x": rel[:, :, 0], "r_y": rel[:, :, 1],
              "r_z": np.zeros((n, 2)), "cmd_alpha": zero3, "cmd_mu": zero3,
              "cmd_thrust": zero3 + 0.6, "sysids": np.array([1, 2, 3]),
              "follower_ids": np.array([2, 3]), "leader": np.array(1)}
    np.savez_compressed(folder / "series.npz", **series)
    metrics = {"scenario": "synthetic_trio", "controller": "affc", "mode": "sim", "seed": 0,
               "sim_time_s": 60.0, "wall_time_s": 1.5, "end_reason": "time_limit",
               **compute_metrics(series, scenario), "failsafe_events": [],
               "links": {"1": {"sent": 10, "received": 30, "loss_pct": 0.0,
                               "rtt_ms_median": None}}}
    (folder / "metrics.json").write_text(json.dumps(metrics))
    return metrics


def test_report_of_a_synthetic_run(tmp_path):
    metrics = _synthetic_run(tmp_path)
    path = write_report(tmp_path)
    text = path.read_text()
    assert path == tmp_path / "report.md"
    for heading in ("## Table 7", "## Table 8", "## Table 9", "## Safety violations",
                    "## Failsafe events", "## Links"):
        assert heading in text, heading
    # header and the paper's values beside ours
    assert "synthetic_trio" in text and "AFFC" in text and "PASS" in text
    assert "20.36" in text and "13.29" in text  # paper's AFFC t_r
    assert "at 165 m" in text and "at 71 m" in text  # paper's Table 8 and 9 smallest
    assert "**Follower 2 (sysid 3)**" in text
    assert "Follower 1 (sysid 2)" in text and "Leader (sysid 1)" in text
    rise = metrics["formation_change"]["3"]["dy"]["rise_time_s"]
    assert f"{rise:.2f}" in text
    assert "obstacle 2 (moving)" in text
    for name in FIGURES:
        png = tmp_path / name
        assert png.is_file() and png.stat().st_size > 10_000, name
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"]({name})" in text, name
    assert not list(tmp_path.glob("*.tmp")) and not list(tmp_path.glob(".*"))


def test_table7_says_where_the_avoidance_censored_it(tmp_path):
    """A response the avoidance cut short reads "censored" with the onset beside the table."""
    metrics = _synthetic_run(tmp_path)
    metrics["formation_change_censored_at_s"] = 45.0
    for axes in metrics["formation_change"].values():
        for m in axes.values():
            m["steady_state_error_m"] = None
            m["settling_time_s"] = None
    (tmp_path / "metrics.json").write_text(json.dumps(metrics))
    text = write_report(tmp_path).read_text()
    assert "Censored at t = 45.0 s" in text
    table = text[text.index("## Table 7"):text.index("## Table 8")]
    assert "**censored**" in table


def test_report_degrades_without_series_or_scenario(tmp_path):
    fc = {"rise_time_s": None, "settling_time_s": None, "overshoot_pct": None,
          "steady_state_error_m": None}
    (tmp_path / "metrics.json").write_text(json.dumps({
        "scenario": "no_such_scenario", "controller": "pid", "mode": "run", "seed": 3,
        "sim_time_s": 5.0, "wall_time_s": 5.0, "end_reason": "stopped",
        "formation_change": {"2": {"dx": fc, "dy": fc, "dh": fc}},
        "min_separation_m": {"1-2": 80.0}, "min_obstacle_distance_m": {},
        "safety_violations": [{"kind": "separation", "t_s": 4.0, "who": "1-2",
                               "distance_m": 80.0}],
        "failsafe_events": [{"sysid": 2, "t_s": 3.0, "action": "hold_course"}], "links": {}}))
    text = write_report(tmp_path).read_text()
    assert "FAIL" in text and "hold_course" in text and "scenario file not found" in text
    assert "No time series" in text and "—" in text
    assert not list(tmp_path.glob("*.png"))


def test_report_requires_a_run_folder(tmp_path):
    with pytest.raises(FileNotFoundError):
        write_report(tmp_path)


def test_cli_registers_report_and_compare():
    parser = build_parser()
    args = parser.parse_args(["report", "runs/x", "--recompute"])
    assert args.func.__module__ == "tools.report.run_report" and args.recompute
    args = parser.parse_args(["compare", "quick_trio", "--seed", "2", "--duration", "40",
                              "--apf", "off", "--out", "d"])
    assert args.func.__module__ == "tools.compare.scenario" and args.seed == 2 and args.duration == 40


@pytest.mark.slow
def test_compare_quick_trio(tmp_path):
    path = compare("config/missions/quick_trio.yaml", tmp_path, duration_s=40.0,
                   show_progress=False)
    text = path.read_text()
    header = next(line for line in text.splitlines() if line.startswith("| metric | axis"))
    for name in ("PID", "FC", "AFFC"):
        assert f"{name} ours" in header and f"{name} paper" in header
    rows = [line for line in text.splitlines() if re.match(r"\| (t_r|t_s|overshoot|e_ss)", line)]
    assert len(rows) == 8 and all(r.count("|") == 9 for r in rows)
    assert "## Safety per controller" in text
    png = tmp_path / "compare_follower2_response.png"
    assert png.is_file() and png.stat().st_size > 10_000
    for c in ("pid", "fc", "affc"):
        assert (tmp_path / c / "report.md").is_file()
        assert json.loads((tmp_path / c / "metrics.json").read_text())["controller"] == c
        assert (tmp_path / c / "fig12_follower2_response.png").stat().st_size > 0
