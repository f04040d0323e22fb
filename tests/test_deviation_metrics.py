"""The avoidance's deviation against what the geometry required, and the time to re-form
(gcs/deviation_metrics.py), on a synthetic series: a leader due north at 200 m/s, one follower
500 m behind, a static cylinder whose surface the slot path touches."""

from __future__ import annotations

import numpy as np
import pytest

from gcs.deviation_metrics import REFORM_HOLD_S, avoidance_deviation, reform_time_s, slot_paths
from mission.scenario import load_scenario

SCENARIO = """
name: dev_check
origin: {lat_deg: 31.2, lon_deg: 121.5, alt_m: 0.0}
aircraft:
  - {sysid: 1, role: leader,   initial: {x_m: 0,    y_m: 0, h_m: 3000}}
  - {sysid: 2, role: follower, initial: {x_m: -500, y_m: 0, h_m: 3000}}
formations:
  column: {slots: {2: {dx_m: -500, dy_m: 0}}}
initial_formation: column
route:
  waypoints: [{x_m: 40000, y_m: 0, h_m: 3000}]
  time_limit_s: 200
static_obstacles:
  - {x_m: 10000, y_m: OBSTACLE_Y, height_m: 5000, threat_radius_m: 100}
"""
D0_M = 200.0


def _flight(tmp_path, swerve_m=250.0, back_at_s=90.0, obstacle_y_m=100.0):
    p = tmp_path / "dev_check.yaml"
    p.write_text(SCENARIO.replace("OBSTACLE_Y", f"{obstacle_y_m:g}"))
    sc = load_scenario(p)
    t = np.arange(0.0, 150.0, 0.5)
    n = len(t)
    lead_x = 200.0 * t
    # the follower swerves right by swerve_m from t = 40 s to back_at_s, else on its slot
    off = np.where((t >= 40.0) & (t < back_at_s), swerve_m, 0.0)
    series = {"t": t, "follower_ids": np.array([2]), "sysids": np.array([1, 2]),
              "formation": np.ones(n), "chi": np.zeros((n, 2)),
              "x": np.column_stack([lead_x, lead_x - 500.0]),
              "y": np.column_stack([np.zeros(n), off]), "h": np.full((n, 2), 3000.0),
              "r_x": np.full((n, 1), -500.0), "r_y": off[:, None], "r_z": np.zeros((n, 1))}
    return series, sc


def test_the_slot_path_is_the_slot_on_the_leaders_track(tmp_path):
    series, sc = _flight(tmp_path)
    p = slot_paths(series, sc)
    np.testing.assert_allclose(p[:, 0, 0], series["x"][:, 0] - 500.0)
    np.testing.assert_allclose(p[:, 0, 1], 0.0)


def test_required_is_what_the_slot_path_lacks_of_d0_and_the_excess_what_was_flown_beyond(
        tmp_path):
    series, sc = _flight(tmp_path, swerve_m=250.0)
    dev = avoidance_deviation(series, sc, d0_static_m=D0_M, d0_dynamic_m=150.0)
    f = dev["followers"]["2"]
    assert f["required_m"] == pytest.approx(D0_M)     # the slot path touches the surface
    assert f["largest_m"] == pytest.approx(250.0)
    assert f["excess_m"] == pytest.approx(50.0)
    assert f["ratio"] == pytest.approx(1.25)
    # the slot path (x = 200 t - 500) is closest to the axis at x = 10 km: t = 52.5 s
    assert dev["last_threat_t_s"] == pytest.approx(52.5)
    assert dev["reform_s"] == pytest.approx(90.0 - 52.5)


def test_a_threat_beyond_d0_requires_nothing_and_starts_no_reform_clock(tmp_path):
    series, sc = _flight(tmp_path, swerve_m=0.0, obstacle_y_m=400.0)   # surface 300 m off
    dev = avoidance_deviation(series, sc, d0_static_m=D0_M, d0_dynamic_m=150.0)
    assert dev["followers"]["2"]["required_m"] == 0.0
    assert dev["followers"]["2"]["ratio"] is None
    assert dev["last_threat_t_s"] is None and dev["reform_s"] is None


def test_reform_needs_the_hold():
    t = np.arange(0.0, 30.0, 1.0)
    err = np.full((len(t), 2), 50.0)
    err[5:9] = 1.0                       # inside for 3 s only
    err[12:, 0] = 1.0
    err[14:, 1] = 1.0                    # both inside from t = 14 s to the end
    assert reform_time_s(t, err, 2.0) == pytest.approx(12.0)
    assert reform_time_s(t[:20], err[:20], 2.0) is None   # 5 s inside < REFORM_HOLD_S
    assert REFORM_HOLD_S == 10.0


def test_the_campaign_table_pools_followers_and_counts_reforms():
    from tools.campaign.obstacle_report import deviation_lines
    from tools.runtime.outcome import flatten_deviation

    def row(excess, reform, sep):
        dev = {"followers": {"2": {"required_m": 100.0, "largest_m": 100.0 + excess,
                                   "excess_m": excess, "ratio": (100.0 + excess) / 100.0}},
               "last_threat_t_s": 50.0, "reform_s": reform}
        return {**{f"truth.{k}": v for k, v in flatten_deviation(dev).items()},
                "truth.min_separation_overall_m": sep}

    rows = [row(10.0, 12.0, 300.0), row(30.0, None, 250.0), row(50.0, 40.0, 400.0)]
    head, _, body = deviation_lines(rows)
    assert "re-formed within 30 s" in head
    cells = [c.strip() for c in body.strip("|").split("|")]
    assert cells[0] == "3" and cells[2] == "30 / 48 / 50"
    assert cells[4] == "3" and cells[5] == "33.3 %" and cells[6] == "250"
    assert deviation_lines([{"status": "ok"}]) == []
