"""Tune the formation controllers' base gains and fuzzy scalings against the JSBSim f15.

    python -m tools.tune --controller pid  [--budget 40] [--scenario config/missions/tune_trio.yaml]
    python -m tools.tune --controller fc   ...
    python -m tools.tune --controller affc ...
    python -m tools.tune --controller pid --evaluate          # score the current config only

What it does (docs/tuning.md has the method, the results and the reasoning):

- Round 2 (docs/tuning.md): the default is the full paper scenario
  (config/missions/paper_wedge.yaml, ``--apf lookahead --duration 155``, exactly what
  ``formation compare ... --duration 155`` flies); round 1's reduced setting below is
  ``--scenario config/missions/tune_trio.yaml --apf off --duration 150``.
- Each evaluation flies a short lockstep simulation (tools.sim.build_world / fly, the same
  vehicle and GCS code as ``formation sim``) of a reduced paper scenario with APF off, seed 0
  (deterministic): default ``config/missions/tune_trio.yaml`` = leader + Follower 2 (sysid 3,
  the Table 7 aircraft: +500 m dx, -500 m dy) + Follower 4 (sysid 5: +1000 m dx, -1000 m dy,
  the largest step, which shows overshoot), 150 s, the column -> wedge change at t = 50 s.
  The candidate config is written to a temporary folder; the repository is not touched
  until the end (``--write``, default on, writes the tuned YAML into config/controllers/).
- Objective (lower is better), from gcs.metrics (t_r, t_s, OS, e_ss on [t_c, t_c + 100 s]):
  for sysid 3, dx and dy: t_r + t_s + W_ESS * e_ss + W_OS * max(0, OS - 0.5 %);
  for the other tuning followers: W_OS_OTHER * OS + W_TS_OTHER * t_s;
  for every follower: W_DH * e_ss(dh) (hold the altitude).
  An unsettled response counts t_s = T_UNSETTLED.
  FC and AFFC add a dominance penalty (``dominance_penalty``): W_DOM * (shortfall + margin)
  for each sysid-3 t_r, t_s, e_ss (dx, dy) that is not better than the controller they add a
  layer to (FC over PID, AFFC over FC, flown once at the start with the current configs); a
  fuzzy layer is only worth having if it improves on what it is added to (``--no-dominate``
  drops it).
- Parameters (``PARAMS``): per controller kind, the parameters that kind adds:
  pid  -> base gains of pid.yaml (shared by all three controllers): kp/ki of x, y, kp of the
          damping channels v and chi, the y-channel limit (largest intercept angle), z/gamma;
  fc   -> the Table 1 scalings of fc.yaml (e_max, ec_max, dkp/dki/dkd_max of x and y, dkp_max
          of v and chi) over the tuned pid.yaml;
  affc -> the same Table 1 scalings, but as the nominal factors of the AFFC (affc_fc.yaml,
          referenced by affc.yaml), with Table 2 adapting them online; over the tuned pid.yaml.
  The rule tables (config/fuzzy/) are the paper's and are never changed.
- Search: deterministic coordinate search with multiplicative steps: for each parameter in
  turn try value * s and value / s, keep the best; after a sweep without improvement s shrinks
  (s <- sqrt(s)); stop after ``--budget`` evaluations. Same search, start step and budget for
  every controller kind (the same tuning effort for each). PID starts from the first-principles
  gains documented in pid.yaml; FC and AFFC from the fc.yaml first values.
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import sys
import tempfile
import time
from pathlib import Path

import yaml

from gcs.avoidance import make_avoidance
from gcs.config import load_gcs_config
from gcs.controllers import CONTROLLER_DIR, make_controller
from gcs.metrics import compute_metrics
from gcs.recorder import Recorder
from mission.configio import config_path, read_yaml
from mission.scenario import load_scenario

from .sim import build_world, fly

DEFAULT_SCENARIO = "config/missions/paper_wedge.yaml"   # the full paper scenario (round 2)
TARGET = "3"                 # Follower 2 of the paper (Table 7)
W_ESS = 20.0                 # s per m of steady-state error
W_OS = 20.0                  # s per % of overshoot above 0.5 % (sysid 3)
W_OS_OTHER = 1.0             # s per % of overshoot (other followers)
W_TS_OTHER = 0.25            # s per s of settling time (other followers)
OS_OTHER_HI = 3.0            # % of overshoot above which the other followers pay more
W_OS_OTHER_HI = 5.0          # s per % of overshoot above OS_OTHER_HI (other followers)
W_DH = 2.0                   # s per m of altitude steady-state error (every follower)
T_UNSETTLED = 120.0          # settling time counted for "never settled" (s)
RUN = {"duration_s": 150.0, "apf": "off"}     # per-evaluation flight (command line)

PARAMS = {
    "pid": ("pid:x.kp", "pid:v.kp", "pid:x.ki", "pid:x.lim", "pid:y.kp", "pid:chi.kp",
            "pid:y.ki", "pid:y.lim", "pid:z.kp", "pid:gamma.kp"),
    "fc": ("fc:x.e_max", "fc:x.ec_max", "fc:x.dkp_max", "fc:x.dki_max", "fc:x.dkd_max",
           "fc:y.e_max", "fc:y.ec_max", "fc:y.dkp_max", "fc:y.dki_max", "fc:y.dkd_max",
           "fc:v.dkp_max", "fc:chi.dkp_max"),
}
PARAMS["affc"] = tuple(p.replace("fc:", "affc:") for p in PARAMS["fc"]) + ("t2:out.spread",)
T2_SPREAD_MAX = 1.4          # keeps the lowest Table 2 output peak (1 - 0.6 s) above 0.16
FILES = {"pid": "pid.yaml", "fc": "fc.yaml", "affc": "affc_fc.yaml"}


# -- candidate configs ------------------------------------------------------------------------
def load_configs(src: Path = CONTROLLER_DIR) -> dict:
    """The three editable config mappings: pid, fc (FC scalings), affc (AFFC nominal scalings)."""
    affc_fc = src / FILES["affc"]
    t2 = read_yaml(config_path("fuzzy", "table2_factor.yaml"))
    peaks = [st["params"][1] for st in t2["outputs"][0]["sets"]]
    return {"pid": read_yaml(src / FILES["pid"]), "fc": read_yaml(src / FILES["fc"]),
            "affc": read_yaml(affc_fc if affc_fc.exists() else src / FILES["fc"]),
            "t2_spread": (max(peaks) - min(peaks)) / 1.2}     # 1.0 = peaks 0.4 ... 1.6


def table2_with_spread(spread: float) -> dict:
    """config/fuzzy/table2_factor.yaml with its output sets placed at 1 + spread (p - 1),
    p = the paper-shaped peaks 0.4, 0.6, ..., 1.6 (spread 1). Only the membership placement of
    the output universe changes; the rules are the paper's."""
    t2 = read_yaml(config_path("fuzzy", "table2_factor.yaml"))
    peaks = [0.4 + 0.2 * k for k in range(7)]
    f = [round(1.0 + spread * (p - 1.0), 6) for p in peaks]
    out = t2["outputs"][0]
    out["universe"] = [f[0], f[-1]]
    out["step"] = round((f[-1] - f[0]) / 120.0, 6)
    for k, st in enumerate(out["sets"]):
        st["params"] = [f[max(k - 1, 0)], f[k], f[min(k + 1, 6)]]
    return t2


def get_param(cfgs: dict, name: str) -> float:
    if name == "t2:out.spread":
        return float(cfgs.get("t2_spread", 1.0))
    f, path = name.split(":")
    ch, key = path.split(".")
    c = cfgs[f]["channels"][ch]
    return float(c["out_max"] if key == "lim" else c[key])


def set_param(cfgs: dict, name: str, value: float) -> None:
    if name == "t2:out.spread":
        cfgs["t2_spread"] = min(float(value), T2_SPREAD_MAX)
        return
    f, path = name.split(":")
    ch, key = path.split(".")
    c = cfgs[f]["channels"][ch]
    if key == "lim":                       # symmetric channel limit
        c["out_min"], c["out_max"] = -float(value), float(value)
    else:
        c[key] = float(value)


def _g(v):
    """Number text YAML 1.1 reads as a float (a mantissa with a dot: 5.0e-05, not 5e-05)."""
    if not isinstance(v, float):
        return v
    t = f"{v:.6g}"
    if "e" in t and "." not in t.split("e")[0]:
        m, x = t.split("e")
        t = f"{m}.0e{x}"
    elif "e" not in t and "." not in t and "n" not in t:
        t += ".0"
    return t


def _flow(d: dict) -> str:
    return "{" + ", ".join(f"{k}: {_g(v)}" for k, v in d.items()) + "}"


def dump(cfg: dict, header: str = "") -> str:
    """YAML text of a controller mapping, one flow line per channel / command."""
    lines = [f"# {h}" if h else "#" for h in header.splitlines()] if header else []
    for k, v in cfg.items():
        if isinstance(v, dict) and all(isinstance(x, dict) for x in v.values()):
            lines.append(f"{k}:")
            w = max(len(n) for n in v) + 1
            lines += [f"  {(n + ':').ljust(w)} {_flow(x)}" for n, x in v.items()]
        else:
            lines.append(f"{k}: {json.dumps(v) if isinstance(v, str) else v}")
    return "\n".join(lines) + "\n"


def write_folder(cfgs: dict, folder: Path) -> None:
    """pid.yaml, fc.yaml, affc_fc.yaml, affc.yaml in ``folder`` (tables by absolute path)."""
    t1 = str(config_path("fuzzy", "table1_pid_gains.yaml"))
    t2 = str(config_path("fuzzy", "table2_factor.yaml"))
    if abs(cfgs.get("t2_spread", 1.0) - 1.0) > 1e-9:
        t2 = str(folder / "table2_factor.yaml")
        Path(t2).write_text(yaml.safe_dump(table2_with_spread(cfgs["t2_spread"]),
                                           sort_keys=False))
    (folder / "pid.yaml").write_text(dump(cfgs["pid"]))
    for key in ("fc", "affc"):
        c = dict(cfgs[key], pid_config="pid.yaml", gain_table=t1)
        (folder / FILES[key]).write_text(dump(c))
    affc = read_yaml(CONTROLLER_DIR / "affc.yaml")
    affc.update(fc_config=FILES["affc"], factor_table=t2)
    (folder / "affc.yaml").write_text(dump(affc))


# -- one evaluation ---------------------------------------------------------------------------
_GCS = []


def _gcs_config():
    """config/gcs.yaml, read once per tuning run (all candidates see the same GCS settings)."""
    if not _GCS:
        _GCS.append(load_gcs_config())
    return _GCS[0]


def fly_once(kind: str, cfgs: dict, scenario: str, duration_s: float | None = None,
             seed: int = 0, apf: str | None = None) -> dict:
    """Fly ``scenario`` with controller ``kind`` built from ``cfgs``; gcs.metrics' dict.

    ``duration_s`` defaults to RUN["duration_s"], ``apf`` to RUN["apf"] (set from the command
    line: ``off`` for the reduced tuning scenarios, ``lookahead`` for the full paper one)."""
    duration_s = RUN["duration_s"] if duration_s is None else duration_s
    apf = RUN["apf"] if apf is None else apf
    sc = load_scenario(scenario)
    with tempfile.TemporaryDirectory(prefix="tune-") as tmp:
        folder = Path(tmp)
        write_folder(cfgs, folder)
        path = folder / f"{kind}.yaml"
        rec = Recorder(tuple(sorted(a.sysid for a in sc.aircraft)), sc.leader().sysid)
        cfg = _gcs_config()
        world = build_world(scenario, seed, lambda n: make_controller(kind, n, path), cfg, rec)
        world.station.avoidance = make_avoidance(apf, world.station.knowledge, cfg)
        fly(world, duration_s)
    LAST["series"] = rec.arrays()
    return compute_metrics(LAST["series"], sc)


LAST: dict = {}              # the last evaluation's time series (for inspection)
DOMINATE = {"pid": None, "fc": "pid", "affc": "fc"}   # the layer each one must beat
W_DOM = {"rise_time_s": 20.0, "settling_time_s": 20.0, "steady_state_error_m": 200.0}
DOM_MARGIN = {"rise_time_s": 0.1, "settling_time_s": 0.1, "steady_state_error_m": 0.01}


def dominance_penalty(m: dict, ref: dict | None, target: str = TARGET) -> float:
    """W_DOM * (shortfall + margin) for every sysid-3 t_r, t_s, e_ss (dx, dy) not better than
    in ``ref`` (the metrics of the controller this one adds a layer to)."""
    if ref is None:
        return 0.0
    j = 0.0
    for ax in ("dx", "dy"):
        c, r = m["formation_change"][target][ax], ref["formation_change"][target][ax]
        for k, w in W_DOM.items():
            cv = c[k] if c[k] is not None else T_UNSETTLED
            rv = r[k] if r[k] is not None else T_UNSETTLED
            if cv > rv - DOM_MARGIN[k]:
                j += w * (cv - rv + DOM_MARGIN[k])
    return j


def score(m: dict, target: str = TARGET, ref: dict | None = None) -> float:
    """The objective (module doc); lower is better."""
    j = dominance_penalty(m, ref, target)
    for s, fc in m["formation_change"].items():
        for ax in ("dx", "dy"):
            r = fc[ax]
            if r["rise_time_s"] is None and r["overshoot_pct"] is None:
                continue                                     # no step on this axis
            ts = r["settling_time_s"] if r["settling_time_s"] is not None else T_UNSETTLED
            os_ = r["overshoot_pct"] or 0.0
            if s == target:
                tr = r["rise_time_s"] if r["rise_time_s"] is not None else T_UNSETTLED
                j += tr + ts + W_ESS * (r["steady_state_error_m"] or 0.0) \
                    + W_OS * max(0.0, os_ - 0.5)
            else:
                j += W_OS_OTHER * os_ + W_TS_OTHER * ts \
                    + W_OS_OTHER_HI * max(0.0, os_ - OS_OTHER_HI)
        j += W_DH * (fc["dh"]["steady_state_error_m"] or 0.0)
    return j


def summary(m: dict) -> str:
    out = []
    for s, fc in m["formation_change"].items():
        parts = []
        for ax in ("dx", "dy"):
            r = fc[ax]
            if r["rise_time_s"] is None and r["overshoot_pct"] is None:
                continue
            f = lambda v: "  -  " if v is None else f"{v:5.1f}"       # noqa: E731
            parts.append(f"{ax} tr {f(r['rise_time_s'])} ts {f(r['settling_time_s'])} "
                         f"os {f(r['overshoot_pct'])} ess {r['steady_state_error_m']:.2f}")
        out.append(f"  {s}: " + " | ".join(parts)
                   + f" | dh ess {fc['dh']['steady_state_error_m']:.2f}")
    return "\n".join(out)


# -- search -----------------------------------------------------------------------------------
def coordinate_search(kind: str, cfgs: dict, scenario: str, budget: int, step: float = 1.5,
                      min_step: float = 1.05, log=print,
                      ref: dict | None = None) -> tuple[dict, float, dict]:
    """Multiplicative coordinate search over PARAMS[kind]; returns (cfgs, score, metrics)."""
    names = [p for p in PARAMS[kind] if get_param(cfgs, p) > 0.0]
    best = copy.deepcopy(cfgs)
    m = fly_once(kind, best, scenario)
    j_best, m_best, n = score(m, ref=ref), m, 1
    log(f"[0] start J={j_best:.2f}\n{summary(m)}")
    while n < budget and step > min_step:
        improved = False
        for p in names:
            v0 = get_param(best, p)
            for v in (v0 * step, v0 / step):
                if n >= budget:
                    break
                cand = copy.deepcopy(best)
                set_param(cand, p, v)
                try:
                    m = fly_once(kind, cand, scenario)
                    j = score(m, ref=ref)
                except Exception as exc:                 # a config the loader refuses
                    log(f"[{n}] {p}={v:.4g} failed: {exc}")
                    continue                             # not counted in the budget
                n += 1
                log(f"[{n}] {p}={v:.4g} J={j:.2f} (best {j_best:.2f})")
                if j < j_best - 1e-6:
                    best, j_best, m_best, improved = cand, j, m, True
                    log(summary(m))
                    break
        if not improved:
            step = math.sqrt(step)
            log(f"step -> {step:.3f}")
    return best, j_best, m_best


HEADERS = {
    "pid": "Base PID formation controller (SPEC section 2, Eq. 12), loaded by gcs/controllers.py;\n"
           "also the base gains of FC (fc.yaml) and AFFC (affc_fc.yaml).",
    "fc": "Fuzzy PID (FC, SPEC section 2): pid.yaml base gains plus Table 1 corrections.\n"
          "Per channel: e* = k_e e, ec* = k_ec ec, k_e = 3/e_max, k_ec = 3/ec_max; Table 1 gives\n"
          "(dKp, dKi, dKd) in [-3, 3], times k_u = (dkp_max, dki_max, dkd_max)/3, added to the\n"
          "base gains (floored at 0). Units: e_max error units, ec_max error units/s, dk*_max\n"
          "gain units of pid.yaml.",
    "affc": "Nominal quantisation factors of the AFFC (same format as fc.yaml; referenced by\n"
            "affc.yaml): k_e0 = 3/e_max, k_ec0 = 3/ec_max, k_u0 = dk*_max/3, which Table 2\n"
            "adapts online (k_e = f k_e0, k_ec = f k_ec0, k_u = k_u0/f).",
}


def write_tuned(kind: str, cfgs: dict, j: float, m: dict, argv: list[str],
                dest: Path = CONTROLLER_DIR) -> Path:
    key = kind
    c = dict(cfgs[key])
    if key != "pid":
        c = {"description": c.get("description", ""), "pid_config": "pid.yaml",
             "gain_table": "../fuzzy/table1_pid_gains.yaml",
             "error_sign": c.get("error_sign", "magnitude"), "channels": c["channels"]}
    header = (HEADERS[key] + "\n\nTUNED by tools/tune.py (docs/tuning.md): python -m tools.tune "
              + " ".join(argv) + f"\nobjective J = {j:.2f} on the tuning scenario; sysid 3 etc.:\n"
              + summary(m).replace("  ", " ") + "\nUnits of the channel keys: see "
              "gcs/pid.py (PIDChannelConfig) and gcs/controllers.py.")
    out = dest / FILES[key]
    out.write_text(dump(c, header))
    if key == "affc":
        affc = read_yaml(dest / "affc.yaml")
        if affc.get("fc_config") != FILES["affc"]:
            affc.update(fc_config=FILES["affc"], description="AFFC over its own nominal "
                        "scalings (affc_fc.yaml, tuned by tools/tune.py)")
            (dest / "affc.yaml").write_text(dump(affc, "AFFC (SPEC section 2): the FC of "
                                                 "fc_config with Table 2 adaptive factors."))
        spread = cfgs.get("t2_spread", 1.0)
        if abs(spread - 1.0) > 1e-9:       # membership placement only; the rules untouched
            sets = table2_with_spread(spread)["outputs"][0]
            print("Table 2 output universe to set in config/fuzzy/table2_factor.yaml:",
                  sets["universe"], [st["params"] for st in sets["sets"]])
    return out


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser(prog="python -m tools.tune", description=__doc__.split("\n\n")[0])
    ap.add_argument("--controller", choices=("pid", "fc", "affc"), required=True)
    ap.add_argument("--scenario", default=DEFAULT_SCENARIO)
    ap.add_argument("--budget", type=int, default=40, help="simulations (default 40)")
    ap.add_argument("--apf", choices=("lookahead", "paper", "off"), default="lookahead",
                    help="avoidance during the evaluations (default lookahead, as the paper "
                         "scenario is flown; off for the reduced tune_*.yaml scenarios)")
    ap.add_argument("--duration", type=float, default=155.0,
                    help="simulated time per evaluation, s (default 155: the formation-change "
                         "metrics are judged on [50, 150] s)")
    ap.add_argument("--step", type=float, default=1.5, help="first multiplicative step")
    ap.add_argument("--evaluate", action="store_true", help="score the current config only")
    ap.add_argument("--no-write", action="store_true", help="do not write the tuned YAML")
    ap.add_argument("--no-dominate", action="store_true",
                    help="drop the penalty for not beating the underlying controller")
    a = ap.parse_args(argv)
    RUN.update(duration_s=a.duration, apf=a.apf)
    cfgs = load_configs()
    t0 = time.perf_counter()
    if a.evaluate:
        m = fly_once(a.controller, cfgs, a.scenario)
        print(f"J={score(m):.2f}\n{summary(m)}")
        return 0
    ref = None
    if DOMINATE[a.controller] and not a.no_dominate:
        ref = fly_once(DOMINATE[a.controller], cfgs, a.scenario)
        print(f"reference {DOMINATE[a.controller]}:\n{summary(ref)}", flush=True)
    best, j, m = coordinate_search(a.controller, cfgs, a.scenario, a.budget, a.step,
                                   log=lambda s: print(s, flush=True), ref=ref)
    print(f"best J={j:.2f} after {time.perf_counter() - t0:.0f} s\n{summary(m)}")
    for p in PARAMS[a.controller]:
        print(f"  {p} = {get_param(best, p):.4g}")
    if not a.no_write:
        print("wrote", write_tuned(a.controller, best, j, m, argv))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
