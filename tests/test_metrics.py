"""Metric definitions (docs/model.md) against analytic responses."""

import numpy as np
from numpy.testing import assert_allclose

from gcs.metrics import step_response
from gcs.obstacle_geometry import cylinder_distance


def test_first_order_step_response():
    t = np.arange(0.0, 300.0, 0.02)
    tau = 5.0
    r = np.where(t < 50, -1000.0, -1000.0 + 500.0 * (1 - np.exp(-(t - 50) / tau)))
    m = step_response(t, r, 50.0, -1000.0, -500.0)
    assert_allclose(m["rise_time_s"], tau * np.log(10), atol=0.03)
    assert_allclose(m["settling_time_s"], tau * np.log(50), atol=0.03)
    assert m["overshoot_pct"] == 0.0
    assert m["steady_state_error_m"] < 1e-4


def test_overshoot_and_never_settling():
    t = np.arange(0.0, 200.0, 0.1)
    r = np.where(t < 10, 0.0, 500.0 * (1 - np.exp(-(t - 10) / 3) * np.cos(0.5 * (t - 10))))
    m = step_response(t, r, 10.0, 0.0, 500.0)
    assert 10.0 < m["overshoot_pct"] < 30.0
    wobble = np.where(t < 10, 0.0, 500.0 + 50 * np.sin(t))
    assert step_response(t, wobble, 10.0, 0.0, 500.0)["settling_time_s"] is None


def test_no_step_axis_reports_only_ess_and_short_run_has_no_ess():
    t = np.arange(0.0, 200.0, 0.1)
    m = step_response(t, np.full_like(t, 3.0), 50.0, 0.0, 0.0)
    assert m["rise_time_s"] is None and m["overshoot_pct"] is None
    assert_allclose(m["steady_state_error_m"], 3.0)
    short = step_response(t[t < 100], np.zeros(1000), 50.0, 0.0, 500.0)
    assert short["steady_state_error_m"] is None and short["rise_time_s"] is None


def test_cylinder_distance_beside_and_above():
    assert_allclose(cylinder_distance(1000.0, 0.0, 100.0, 0.0, 0.0, 200.0, 4000.0), 800.0)
    assert_allclose(cylinder_distance(100.0, 0.0, 4300.0, 0.0, 0.0, 200.0, 4000.0), 300.0)
    assert_allclose(cylinder_distance(600.0, 0.0, 4300.0, 0.0, 0.0, 200.0, 4000.0), 500.0)
    assert cylinder_distance(50.0, 0.0, 100.0, 0.0, 0.0, 200.0, 4000.0) < 0


def test_avoidance_onset_censors_the_step_response():
    """docs/model.md, "Formation-change metrics": samples from the onset on do not count."""
    from gcs.metrics import avoidance_onset_s
    t = np.arange(0.0, 200.0, 0.1)
    r = np.where(t < 50, 0.0, 500.0 * (1 - np.exp(-(t - 50) / 3)))
    shift = np.where(t >= 120.0, 40.0, 0.0)[:, None]
    series = {"t": t, "avoid_dx": np.zeros_like(shift), "avoid_dy": shift,
              "avoid_dh": np.zeros_like(shift), "avoid_course": np.zeros_like(t),
              "avoid_h": np.zeros_like(t)}
    onset = avoidance_onset_s(series)
    assert_allclose(onset, 120.0)
    m = step_response(t, r, 50.0, 0.0, 500.0, censor_s=onset)
    assert m["rise_time_s"] is not None          # reached before the onset
    assert m["settling_time_s"] is None and m["steady_state_error_m"] is None
    full = step_response(t, r, 50.0, 0.0, 500.0)
    assert full["settling_time_s"] is not None and full["steady_state_error_m"] is not None
    assert avoidance_onset_s({"t": t}) is None
    quiet = dict(series, avoid_dy=np.zeros_like(shift))
    assert avoidance_onset_s(quiet) is None
    # a shift for another aircraft only (a formation change's deconfliction) is not an onset
    aircraft_only = dict(series, avoid_obstacle=np.where(t >= 150.0, 1.0, 0.0))
    assert_allclose(avoidance_onset_s(aircraft_only), 150.0)
