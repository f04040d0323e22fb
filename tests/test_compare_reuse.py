"""Keeping a data set's runs instead of flying them again (tools/compare/reuse.py)."""

import subprocess
from pathlib import Path
from types import SimpleNamespace

from tools.compare.reuse import kept_rows, same_draws, same_flight_code


def _git(root: Path, *args: str) -> str:
    return subprocess.run(["git", *args], cwd=root, check=True, capture_output=True,
                          text=True).stdout.strip()


def _repo(tmp_path: Path) -> tuple[Path, str]:
    root = tmp_path / "repo"
    for rel in ("gcs/station.py", "config/controllers/pid.yaml", "config/evaluation/fam.yaml",
                "docs/a.md"):
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text("one\n")
    _git(root, "init", "-q")
    _git(root, "add", ".")
    _git(root, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "c")
    return root, _git(root, "rev-parse", "HEAD")


def test_a_row_is_kept_only_while_the_flight_code_is_its_commits(tmp_path):
    root, commit = _repo(tmp_path)
    check = same_flight_code.__wrapped__
    assert check(commit, root)
    for rel in ("docs/a.md", "config/evaluation/fam.yaml"):   # not flight code
        (root / rel).write_text("two\n")
    assert check(commit, root)
    (root / "config/controllers/pid.yaml").write_text("kp: 2\n")  # the installed gains are
    assert not check(commit, root)
    _git(root, "checkout", "-q", "--", "config")
    (root / "gcs/station.py").write_text("two\n")
    assert not check(commit, root)
    _git(root, "checkout", "-q", "--", "gcs")
    assert check(commit, root)
    assert not check(commit + "+dirty", root)
    assert not check("0" * 40, root)                     # a commit the checkout does not hold
    assert not check("unknown", root)
    rows = [{"condition": "clean", "scenario": "s", "controller": "pid", "seed": 3,
             "status": "ok", "commit": commit},
            {"condition": "clean", "scenario": "s", "controller": "fc", "seed": 3,
             "status": "failed", "commit": commit}]
    same_flight_code.cache_clear()
    assert list(kept_rows(rows, root)) == [("clean", "s", "pid", 3)]
    same_flight_code.cache_clear()


def test_a_row_is_kept_only_for_the_draws_it_was_flown_with():
    params = SimpleNamespace(wind_north_m_s=1.23456789, wind_east_m_s=None, wind_down_m_s=None,
                             dispersion_pos_m=20.0, dispersion_alt_m=10.0,
                             dispersion_speed_m_s=0.0, dispersion_heading_deg=0.0,
                             effectiveness_scale=0.9, lift_scale=1.1, turbulence="light")
    spec = SimpleNamespace(params=params, duration_s=None, apf=None)
    row = {"wind_north_m_s": 1.23457, "wind_east_m_s": None, "wind_down_m_s": None,
           "dispersion_pos_m": 20.0, "dispersion_alt_m": 10.0, "dispersion_speed_m_s": 0.0,
           "dispersion_heading_deg": 0.0, "effectiveness_scale": 0.9, "lift_scale": 1.1,
           "duration_s": None, "turbulence": "light", "apf": None}
    assert same_draws(row, spec)                          # 6 significant digits kept
    for k, v in (("wind_north_m_s", 1.3), ("lift_scale", 0.9), ("turbulence", "none"),
                 ("wind_east_m_s", 0.0), ("duration_s", 60.0), ("apf", "paper")):
        assert not same_draws({**row, k: v}, spec), k
