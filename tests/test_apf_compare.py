"""`formation apf-compare`: run folders side by side, the paper's Tables 8 and 9 beside them."""

from __future__ import annotations

import json
import subprocess
import sys

from tools.dev.apf_compare import PAPER_TABLE8, PAPER_TABLE9, compare


def _run(tmp_path, name, sep, obs, viol=()):
    d = tmp_path / name
    d.mkdir()
    (d / "metrics.json").write_text(json.dumps({
        "scenario": "paper_wedge", "end_reason": "target_reached", "sim_time_s": 346.0,
        "min_separation_m": sep, "min_obstacle_distance_m": obs,
        "safety_violations": list(viol), "slot_error": {"2": {"max_m": 12.4}}}))
    return d


def test_side_by_side_with_the_papers_tables(tmp_path):
    a = _run(tmp_path, "predictive", {"3-5": 657.2, "1-2": 499.6}, {"2": {"5": 191.2}})
    b = _run(tmp_path, "paper", {"3-5": 400.0}, {"2": {"5": -199.0}},
             viol=[{"kind": "obstacle"}])
    text = compare([a, b])
    assert "| | predictive | paper | paper's |" in text
    assert "| safety violations | 0 | 1 | 0 |" in text
    assert f"| F2-F4 | 657 | 400 | {PAPER_TABLE8['3-5']} |" in text
    assert "| Leader-F1 | 500 | - | 500 |" in text
    assert f"| 2 | F4 | 191.2 | -199.0 | {PAPER_TABLE9['2']['5']} |" in text
    assert "| F1 | 12 | 12 |" in text


def test_not_a_run_folder_is_a_clean_error(tmp_path):
    r = subprocess.run([sys.executable, "-m", "tools.cli", "apf-compare", str(tmp_path)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "no metrics.json" in r.stderr
