"""AFFC tuned as FC's nested model (docs/tuning.md, "Protocol", "AFFC as FC's nested model").

With factor_center 1 and factor_spread 0 the factor is f = 1 and the AFFC is exactly the FC.
:func:`affc_search` flies the FC point, Table 2 as written and Table 2 at half its range
anchored at f(0, 0) = 1 first, then a coordinate search from each with an equal share of the
rest of the budget, and keeps the best of everything flown, so J(AFFC) <= J(FC point) in
sample; a result worse than the FC point raises :class:`TuningError`. Candidates whose largest
factor exceeds :func:`factor_bound` are not flown.
"""

from __future__ import annotations

import copy
from typing import Callable

from gcs.metrics import SETTLE_BAND
from mission.configio import config_path

from tools.tuning.search import coordinate_search, get_param, params_of, set_param


class TuningError(RuntimeError):
    """A tuning whose result breaks the protocol (an AFFC worse than its FC point); ``result``
    holds what the search found."""

    def __init__(self, message: str, result: dict | None = None):
        super().__init__(message)
        self.result = result


HALF_SPREAD = 0.5   # the third start: Table 2 at half its range, anchored at f(0, 0) = 1


def _factor_table():
    from gcs.fuzzy import load_table

    return load_table(config_path("fuzzy", "table2_factor.yaml"))


def affc_starts(f_at_zero: float) -> dict[str, tuple[float, float]]:
    """The AFFC search's start points, name -> (factor_center, factor_spread): the FC point
    (f = 1), Table 2 as written, and Table 2 at half its range with f(0, 0) = 1 (the AFFC is
    the FC on the slot and adapts only away from it); ``f_at_zero``: Table 2's f(0, 0)."""
    return {"fc_point": (1.0, 0.0), "table2_as_written": (1.0, 1.0),
            "table2_half_anchored": (1.0 - HALF_SPREAD * (f_at_zero - 1.0), HALF_SPREAD)}


def factor_bound(fc_cfg: dict, steps) -> float:
    """The largest factor f under which Table 1 still grades the errors the metrics see: the
    quantised error f k_e0 e = 3 f e / e_max of the settling band (SETTLE_BAND of the typical
    step, ``steps`` a :class:`tools.tuning.neutral.TypicalSteps`) stays inside Table 1's
    universe on every position channel: f <= min over x, y, z of e_max / (SETTLE_BAND s)."""
    ch = fc_cfg["channels"]
    return min(float(ch[c]["e_max"]) / (SETTLE_BAND * s)
               for c, s in (("x", steps.x_m), ("y", steps.y_m), ("z", steps.z_m)))


def factor_range(center: float, spread: float, table) -> tuple[float, float]:
    """(lowest output set, largest attained factor) of Table 2 at (center, spread): center +
    spread (p - 1) for the lowest output peak p, and for the table's largest value."""
    return (center + spread * (min(table.output_ranges[0]) - 1.0),
            center + spread * (float(table.values.max()) - 1.0))


def affc_admissible(table, f_max: float) -> Callable:
    """The candidate filter of the AFFC search (None: may be flown; else why not)."""
    def check(cfgs: dict) -> str | None:
        c, s = get_param(cfgs, "affc:factor_center"), get_param(cfgs, "affc:factor_spread")
        if s == 0.0 and c == 1.0:
            return None                               # the FC point itself
        lowest, highest = factor_range(c, s, table)
        if lowest <= 0.0:
            return f"Table 2's lowest output {lowest:.3g} <= 0"
        if highest > f_max:
            return f"largest factor {highest:.4g} > the bound {f_max:.4g}"
        return None
    return check


def affc_budget_needed(start: str) -> int:
    """The smallest affc budget: its start points (with the installed one for ``installed``)."""
    return len(affc_starts(1.0)) + (start == "installed")


def _split(total: int, parts: int) -> list[int]:
    return [total // parts + (1 if i < total % parts else 0) for i in range(parts)]


def _with_factor(cfgs: dict, center: float, spread: float) -> dict:
    c = copy.deepcopy(cfgs)
    set_param(c, "affc:factor_center", center)
    set_param(c, "affc:factor_spread", spread)
    return c


def affc_search(cfgs: dict, evaluate: Callable, budget: int, f_max: float, step: float = 1.5,
                min_step: float = 1.05, log=print, record=None, table=None,
                extra_starts: dict | None = None) -> dict:
    """AFFC's multi-start search (module doc) over the FC of ``cfgs``.

    The start points (:func:`affc_starts`, plus ``extra_starts`` name -> (center, spread)) are
    flown first, together; the FC point and Table 2 as written always, the others if
    :func:`affc_admissible`. Then a :func:`coordinate_search` from each admissible start with
    an equal share of the rest of ``budget``. Returns the best of everything flown with
    ``points`` (each start's params, score, admissible) and ``searches`` (each search's best);
    raises :class:`TuningError` if the best is worse than the FC point."""
    table = table or _factor_table()
    points = dict(affc_starts(float(table.evaluate(0.0, 0.0)[0])), **(extra_starts or {}))
    if budget < len(points):
        raise ValueError(f"affc: a budget of at least {len(points)} (its start points)")
    check = affc_admissible(table, f_max)
    cands = {n: _with_factor(cfgs, *cs) for n, cs in points.items()}
    why = {n: check(c) for n, c in cands.items()}
    flown = [n for n in points if why[n] is None or n in ("fc_point", "table2_as_written")]
    for name in points:
        if name not in flown:
            log(f"    {name} {points[name]} not flown: {why[name]}")
    results = dict(zip(flown, evaluate([cands[n] for n in flown])))
    n_used = 0
    for name in flown:
        n_used += 1
        j, rows = results[name]
        note = f" ({why[name]}: a reference, not a candidate)" if why[name] else ""
        log(f"[{n_used}] {name} {points[name]} J={j:.2f}{note}")
        if record:
            record({"n": n_used, "param": None, "value": None, "score": j, "accepted": True,
                    "params": params_of("affc", cands[name]), "runs": rows, "start": name})
    starts = [n for n in flown if why[n] is None]
    searches = []
    for name, share in zip(starts, _split(budget - n_used, len(starts))):
        res = coordinate_search("affc", cands[name], evaluate, share, step, min_step, log,
                                record, admissible=check, start=results[name], label=name,
                                first_n=n_used)
        n_used += res["evaluations"]
        searches.append({"start": name, **res})
    best = min(searches, key=lambda r: r["score"])
    j_fc = results["fc_point"][0]
    out = {"cfgs": best["cfgs"], "score": best["score"], "evaluations": n_used,
           "start_score": j_fc, "f_max": f_max,
           "points": {n: {"params": params_of("affc", cands[n]),
                          "score": results[n][0] if n in results else None,
                          "admissible": why[n] is None, "why_not": why[n]} for n in points},
           "searches": [{"start": r["start"], "score": r["score"],
                         "evaluations": r["evaluations"], "best": params_of("affc", r["cfgs"])}
                        for r in searches]}
    check_nested(out)
    return out


def check_nested(result: dict) -> None:
    """Raise :class:`TuningError` if an AFFC search's best is worse than its FC point's J."""
    j_fc, j = result["points"]["fc_point"]["score"], result["score"]
    if not j <= j_fc:
        raise TuningError(f"affc: the best J {j:.4g} is worse than the FC point's {j_fc:.4g}: "
                          "the AFFC holds the FC (f = 1), so it cannot be worse in sample",
                          result)



def affc_summary(res: dict) -> dict:
    """J of the FC point, of Table 2 as written and of the best, side by side."""
    pts = res["points"]
    return {"fc_point": pts["fc_point"], "table2_as_written": pts["table2_as_written"],
            "best": {"params": params_of("affc", res["cfgs"]), "score": res["score"]},
            "others": {n: v for n, v in pts.items()
                       if n not in ("fc_point", "table2_as_written")},
            "searches": res["searches"], "f_max": res["f_max"]}



__all__ = ["HALF_SPREAD", "TuningError", "affc_admissible", "affc_budget_needed", "affc_search",
           "affc_starts", "affc_summary", "check_nested", "factor_bound", "factor_range"]
