"""`formation report --against`: the run-vs-sim figures on synthetic series."""

from __future__ import annotations

import numpy as np
import pytest

from tools.report.against import follower_agreement, sign_changes_per_min
from tools.report.data import RunData


def _run(t, e_x, cmd_mu, formation, metrics=None) -> RunData:
    n = t.size
    zeros = np.zeros((n, 1))
    series = {"t": t, "e_x": e_x.reshape(n, 1), "e_y": zeros, "e_z": zeros,
              "cmd_mu": np.stack([np.zeros(n), cmd_mu], axis=1), "formation": formation,
              "sysids": np.array([1, 2]), "follower_ids": np.array([2]), "leader": np.array(1)}
    return RunData(None, metrics or {}, series, None)


def test_sign_changes_per_minute():
    t = np.arange(0.0, 60.0, 0.02)
    assert sign_changes_per_min(t, np.sin(2 * np.pi * t / 10.0)) == pytest.approx(12.0, abs=1.1)
    assert sign_changes_per_min(t, np.full_like(t, np.nan)) is None


def test_rms_difference_leaves_out_the_slot_jump_of_a_formation_change():
    t = np.arange(0.0, 100.0, 0.02)
    change = 50.0
    sim_e = np.where(t < change, 0.0, 500.0)  # the slot jumps by 500 m at the change
    run_e = np.where(t < change + 0.02, 0.0, 500.0) + 1.0  # a tick later, and 1 m off
    form_s = np.where(t < change, 0, 1)
    form_r = np.where(t < change + 0.02, 0, 1)
    bank = np.sin(t)
    run = _run(t, run_e, bank, form_r,
               {"formation_change": {"2": {"dx": {"rise_time_s": 11.0, "settling_time_s": 20.0}}}})
    sim = _run(t, sim_e, np.sign(np.sin(t)) * 0.1, form_s,
               {"formation_change": {"2": {"dx": {"rise_time_s": 10.0, "settling_time_s": 20.0}}}})
    f = follower_agreement(run, sim, 2)
    assert f["rms_e_x_m"] == pytest.approx(1.0, abs=1e-9)
    assert f["rms_3d_m"] == pytest.approx(1.0, abs=1e-9)
    assert f["max_jump_run_m"] == pytest.approx(0.0)  # the slot's own jump is left out
    assert f["bank_sign_changes_ratio"] == pytest.approx(1.0, abs=0.05)
    assert f["dx_rise_time_s"] == (11.0, 10.0, pytest.approx(10.0))
    late = follower_agreement(run, sim, 2, start_s=60.0)
    assert late["overlap_s"] == pytest.approx(t[-1] - 60.0)


def _run_rel(t, slot_y, rel_y, formation) -> RunData:
    """A follower whose commanded slot (lateral) is ``slot_y`` and whose position is ``rel_y``,
    flying at 200 m/s."""
    n = t.size
    zeros = np.zeros((n, 1))
    series = {"t": t, "e_x": zeros, "e_y": (slot_y - rel_y).reshape(n, 1), "e_z": zeros,
              "r_x": zeros, "r_y": rel_y.reshape(n, 1), "r_z": zeros,
              "V": np.full((n, 2), 200.0), "cmd_mu": np.zeros((n, 2)), "formation": formation,
              "sysids": np.array([1, 2]), "follower_ids": np.array([2]), "leader": np.array(1)}
    return RunData(None, {}, series, None)


def test_a_shift_jump_both_flights_make_is_left_out_a_lone_one_stays_in():
    """The avoidance moves the slot by 700 m between two evaluations: made 3 ticks apart in the
    two flights, the ticks between compare two slots and are left out; a jump only the run
    makes is a different decision and counts in full."""
    t = np.arange(0.0, 100.0, 0.02)
    form = np.zeros(t.size)
    rel = -500.0 + 0.5 * np.sin(t)  # both fly the same path but for 0.5 m
    sim_slot = np.where(t < 40.0, -500.0, 200.0)
    run_slot = np.where(t < 40.06, -500.0, 200.0)
    run = _run_rel(t, run_slot, rel + 0.5, form)
    sim = _run_rel(t, sim_slot, rel, form)
    f = follower_agreement(run, sim, 2)
    assert f["jump_ticks_left_out"] == 3
    assert f["rms_e_y_m"] == pytest.approx(0.5, abs=1e-9)
    lone = _run_rel(t, np.where((t >= 70.0) & (t < 71.0), -500.0, run_slot), rel + 0.5, form)
    g = follower_agreement(lone, sim, 2)
    assert g["jump_ticks_left_out"] == 3
    assert g["rms_e_y_m"] > 50.0  # the lone jump's second stays in
