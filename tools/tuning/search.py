"""The coordinate search of `formation tune` and the parameters it moves (docs/tuning.md,
"Protocol", "Search").

A parameter is named ``<kind>:<channel>.<key>`` (a channel key of pid.yaml or fc.yaml; ``lim``
is a channel's symmetric output limit) or ``<kind>:<key>`` (a top-level key of affc.yaml).
Each controller kind owns the layer :data:`PARAMS` lists. The search moves each parameter in
turn by x s and / s (:data:`ADDITIVE` ones by +-(s - 1)), keeps a move that improves J,
and shrinks s to sqrt(s) after a sweep without improvement.
"""

from __future__ import annotations

import copy
import math
from typing import Callable

PARAMS = {
    "pid": ("pid:x.kp", "pid:x.ki", "pid:x.kd", "pid:x.lim", "pid:v.kp",
            "pid:y.kp", "pid:y.ki", "pid:y.kd", "pid:y.lim", "pid:chi.kp", "pid:mu.kp",
            "pid:z.kp", "pid:z.ki", "pid:z.kd", "pid:gamma.kp"),
    "fc": ("fc:x.e_max", "fc:x.ec_max", "fc:x.dkp_max", "fc:x.dki_max", "fc:x.dkd_max",
           "fc:y.e_max", "fc:y.ec_max", "fc:y.dkp_max", "fc:y.dki_max", "fc:y.dkd_max",
           "fc:z.dkp_max", "fc:z.dki_max", "fc:z.dkd_max", "fc:v.dkp_max", "fc:chi.dkp_max"),
    "affc": ("affc:factor_center", "affc:factor_spread"),
}
ADDITIVE = frozenset({"affc:factor_spread"})   # searched by +-(s - 1): it may start at 0


# -- parameters of the candidate configs ------------------------------------------------------
def _channel_param(cfgs: dict, name: str) -> tuple[dict, str]:
    kind, path = name.split(":")
    if "." not in path:
        return cfgs[kind], path
    ch, key = path.split(".")
    return cfgs[kind]["channels"][ch], key


def get_param(cfgs: dict, name: str) -> float:
    d, key = _channel_param(cfgs, name)
    return float(d["out_max"] if key == "lim" else d.get(key, 0.0))


def set_param(cfgs: dict, name: str, value: float) -> None:
    d, key = _channel_param(cfgs, name)
    if key == "lim":                       # a symmetric channel limit
        d["out_min"], d["out_max"] = -float(value), float(value)
    else:
        d[key] = float(value)


def start_value(cfgs: dict, name: str) -> float | None:
    """A parameter's first value: its own, or for a zero kd of a channel with kp and ki the
    Ziegler-Nichols kd = kp^2 / (4 ki); None if it cannot be searched multiplicatively."""
    v = get_param(cfgs, name)
    if v > 0.0:
        return v
    if name.endswith(".kd"):
        d, _ = _channel_param(cfgs, name)
        if d.get("kp", 0.0) > 0.0 and d.get("ki", 0.0) > 0.0:
            return d["kp"] ** 2 / (4.0 * d["ki"])
    return None


def searchable(cfgs: dict, name: str) -> bool:
    """Whether the search can move parameter ``name`` from its value in ``cfgs``."""
    return name in ADDITIVE or start_value(cfgs, name) is not None


def moves(cfgs: dict, name: str, step: float) -> list[float]:
    """The values one sweep flies for ``name`` at step ``step``: value * s and value / s; for a
    zero gain its :func:`start_value`; for an :data:`ADDITIVE` parameter value + (s - 1) and
    value - (s - 1), the latter floored at 0 and left out at 0."""
    v = get_param(cfgs, name)
    if name in ADDITIVE:
        d = step - 1.0
        return [v + d] + ([max(v - d, 0.0)] if v > 0.0 else [])
    if v > 0.0:
        return [v * step, v / step]
    return [start_value(cfgs, name)]


def params_of(kind: str, cfgs: dict) -> dict:
    return {p: get_param(cfgs, p) for p in PARAMS[kind]}


def coordinate_search(kind: str, cfgs: dict, evaluate: Callable, budget: int, step: float = 1.5,
                      min_step: float = 1.05, log=print, record=None, *,
                      admissible: Callable | None = None, start: tuple | None = None,
                      label: str | None = None, first_n: int = 0) -> dict:
    """The search of the module doc; returns {cfgs, score, evaluations, start_score}.

    ``admissible(cfgs)``: None, or why a candidate may not be flown (it is then skipped and
    costs nothing). ``start``: the (score, rows) of ``cfgs`` already flown; then the start
    costs nothing and ``budget`` counts this call's evaluations only. ``label`` tags the log
    and the records; ``first_n``: evaluations made before this call (their numbering goes
    on)."""
    names = [p for p in PARAMS[kind] if searchable(cfgs, p)]
    best = copy.deepcopy(cfgs)
    tag = f"{label}: " if label else ""
    extra = {"start": label} if label else {}
    if start is None:
        (j_best, rows), = evaluate([best])
        n = 1
        if record:
            record({"n": first_n + n, "param": None, "value": None, "score": j_best,
                    "accepted": True, "params": params_of(kind, best), "runs": rows, **extra})
        log(f"[{first_n + 1}] {tag}start J={j_best:.2f}")
    else:
        (j_best, _), n = start, 0
    j0 = j_best
    while n < budget and step >= min_step:
        improved = False
        for p in names:
            if n >= budget:
                break
            cands, values = [], []
            for v in moves(best, p, step):
                c = copy.deepcopy(best)
                set_param(c, p, v)
                why = admissible(c) if admissible else None
                if why:
                    log(f"    {tag}{p}={v:.4g} not flown: {why}")
                    continue
                cands.append(c)
                values.append(v)
            cands, values = cands[:budget - n], values[:budget - n]
            if not cands:
                continue
            results = evaluate(cands)
            k_best = min(range(len(cands)), key=lambda k: results[k][0])
            accepted = results[k_best][0] < j_best - 1e-6
            for k, ((j, rows), v, c) in enumerate(zip(results, values, cands)):
                n += 1
                log(f"[{first_n + n}] {tag}{p}={v:.4g} J={j:.2f} (best {j_best:.2f})")
                if record:
                    record({"n": first_n + n, "param": p, "value": v, "score": j,
                            "accepted": accepted and k == k_best,
                            "params": params_of(kind, c), "runs": rows, **extra})
            if accepted:
                best, j_best, improved = cands[k_best], results[k_best][0], True
        if not improved:
            step = math.sqrt(step)
            log(f"{tag}step -> {step:.4f}")
    return {"cfgs": best, "score": j_best, "evaluations": n, "start_score": j0}



__all__ = ["ADDITIVE", "PARAMS", "coordinate_search", "get_param", "moves", "params_of",
           "searchable", "set_param", "start_value"]
