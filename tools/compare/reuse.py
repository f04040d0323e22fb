"""The runs of a committed data set that a family's flight keeps instead of flying them again.

A held-out family at its full seeds is hours of flying, more than one sitting holds, and the run
folders of an earlier sitting may be gone; its data set (``docs/results/data/<family>/``,
:mod:`tools.compare.evidence`) is committed. `formation compare --family FILE --data DATA_DIR`
keeps a row of ``DATA_DIR`` for a run it would fly when

- the family asks for the row's condition, scenario, controller and seed, with the same random
  draws (wind, turbulence, dispersion, model mismatch), duration and avoidance mode, and
- the row's commit is clean (not ``+dirty``) and the flight code, :data:`FLIGHT_CODE`, is the
  same at that commit as in this checkout (``git diff --quiet COMMIT -- PATHS``: the working tree
  counts). Those paths are everything a lockstep run reads (the station, the vehicle, the
  mission, the runtime and campaign engine, config/ with the installed gains, the dependency
  pins); the family, training and campaign files are not, since the draws are compared instead.

Without git, or with a commit the checkout does not hold, nothing is kept (the run is flown).
docs/tuning.md, "Evidence".
"""

from __future__ import annotations

import math
import subprocess
from functools import lru_cache
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FLIGHT_CODE = ("gcs", "vehicle_sim", "mission", "tools/runtime", "tools/campaign", "config",
               "pyproject.toml", ":(exclude)config/evaluation", ":(exclude)config/training",
               ":(exclude)config/campaigns")
DRAWN = ("wind_north_m_s", "wind_east_m_s", "wind_down_m_s", "dispersion_pos_m",
         "dispersion_alt_m", "dispersion_speed_m_s", "dispersion_heading_deg",
         "effectiveness_scale", "lift_scale", "duration_s")
SAME = ("turbulence", "apf")
REL_TOL = 1e-5  # the data set keeps 6 significant digits


@lru_cache(maxsize=64)
def same_flight_code(commit: str, root: Path = ROOT) -> bool:
    """Whether this checkout flies what ``commit`` flew (module doc)."""
    if not commit or commit == "unknown" or commit.endswith("+dirty"):
        return False
    try:
        r = subprocess.run(["git", "diff", "--quiet", commit, "--", *FLIGHT_CODE], cwd=root,
                           capture_output=True)
    except OSError:
        return False
    return r.returncode == 0


def run_id(condition: str, scenario: str, controller: str, seed: int) -> tuple:
    """The identity of one family run."""
    return condition, scenario, controller, int(seed)


def _close(a, b) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return math.isclose(float(a), float(b), rel_tol=REL_TOL, abs_tol=1e-9)


def same_draws(row: dict, spec) -> bool:
    """Whether a data-set ``row`` was flown with the inputs of campaign run ``spec``
    (:class:`tools.campaign.spec.RunSpec`)."""
    p = spec.params
    want = {k: getattr(p, k, None) for k in DRAWN}
    want["duration_s"] = spec.duration_s
    if not all(_close(row.get(k), v) for k, v in want.items()):
        return False
    return (row.get("turbulence") or None) == (p.turbulence or None) and \
        (row.get("apf") or None) == (spec.apf or None)


def kept_rows(rows, root: Path = ROOT) -> dict[tuple, dict]:
    """The rows (by :func:`run_id`) that finished and were flown with this checkout's flight
    code."""
    out = {}
    for r in rows:
        if r.get("status") == "ok" and same_flight_code(r.get("commit") or "", root):
            out[run_id(r["condition"], r["scenario"], r["controller"], r["seed"])] = r
    return out
