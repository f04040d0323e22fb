"""`formation tune --controller K`: tune one controller on the training set, for its own objective.

What it does (docs/tuning.md, "Protocol", has the method and the results):

- **What is searched.** Each controller kind owns a layer of parameters (``PARAMS``):
  ``pid`` the base gains of pid.yaml (kp, ki, kd of x, y, z; kp of the damping channels v, chi,
  gamma and of mu; the x and y output limits), which FC and AFFC are built on; ``fc`` the
  Table 1 scalings of fc.yaml (e_max, ec_max, dkp/dki/dkd_max of x and y, dkp/dki/dkd_max of
  z, dkp_max of v and chi: the channels whose base gains pid searches) over pid.yaml; ``affc`` only its adaptive layer, Table 2's output range (factor_center,
  factor_spread of affc.yaml) over fc.yaml. The rule tables are the paper's and never change.
- **Where.** Every candidate flies every run of the training set (config/training/, see
  :mod:`tools.tuning.protocol`) in lockstep on the campaign engine (Dask; a LocalCluster of one
  process per core by default), with the truth of the JSBSim plants scored. A training set
  holding an evaluation scenario is refused before anything flies.
- **The objective**, the same for every kind and with no term that refers to another
  controller: the mean over the training runs of, for every follower and axis (dx, dy, dh)
  whose slot steps, t_r + t_s + W_OS * overshoot% + W_ESS * e_ss; for an axis that holds,
  W_ESS * e_ss; T_UNSETTLED for a t_r or t_s never reached; W_UNSAFE per safety violation;
  J_FAILED for a run that did not fly. Lower is better.
- **The start** (``--start``): ``neutral`` (default), the kind's layer derived from the
  aircraft and the training set's slot geometry (:mod:`tools.tuning.neutral`) over the
  installed lower layers; ``installed``, the installed file as it is. tune.json records which.
- **The search**, the same for every kind: a deterministic coordinate search with
  multiplicative steps. For each parameter in turn, value * s and value / s are flown (two
  evaluations, together), and the better replaces the best if it improves on it; after a sweep
  without improvement s <- sqrt(s); stop at ``--budget`` evaluations or when s < ``min_step``.
  A gain at 0 with a nonzero ki starts at kd = kp T_i / 4 = kp^2 / (4 ki) (Ziegler-Nichols'
  T_d = T_i / 4), so that a zero derivative gain is searchable. Table 2's spread moves by
  additive steps +-(s - 1) (:data:`tools.tuning.search.ADDITIVE`), so that it can leave 0.
- **AFFC, FC's nested model** (:mod:`tools.tuning.affc`): with factor_center 1 and
  factor_spread 0 the AFFC is the FC (f = 1). Its search starts from the FC point, from
  Table 2 as written (1, 1) and from Table 2 at half its range anchored at f(0, 0) = 1; the
  start points are flown first, then a coordinate search from each with an equal share of the
  rest of the budget; the best of everything flown is kept, so J(AFFC) <= J(FC point) in
  sample, and a result worse than the FC point fails the tuning. Candidates whose largest
  factor exceeds ``factor_bound`` (Table 1's inputs saturated by the settling band) are not
  flown.
- **Score only** (``--score-only``): the start's files flown once over the training set,
  scored and recorded, no search.
- **The tuning folder** (``--out``, default runs/tune/<controller>-<time>/): tune.json (the
  controller, budget, evaluations used, search settings, objective weights, the training set,
  the commit, the start (neutral or installed) and best parameters and scores, wall time; for
  affc the FC point's, Table 2's and the best's J side by side), evaluations.jsonl (every
  evaluation: parameters, score, each run's score), best/ (the controller files of the best
  candidate). ``--write`` installs the tuned kind's file into config/controllers/.
"""

from __future__ import annotations

import argparse
import copy
import hashlib
import itertools
import json
import subprocess
import sys
import time
from pathlib import Path
from typing import Callable

from gcs.controllers import CONTROLLER_DIR
from mission.cliargs import CONTROLLERS, add_flight_args
from mission.configio import config_path, read_yaml
from mission.scenario import load_scenario

from tools.tuning import neutral
from tools.tuning.affc import (TuningError, affc_budget_needed, affc_search, affc_summary,
                               factor_bound)
from tools.tuning.protocol import (DEFAULT_FAMILY, DEFAULT_TRAINING, ProtocolError, TrainingSet,
                                   check_disjoint, load_family, load_training_set, training_dict)
# the search's names, used here and part of this module's interface
from tools.tuning.search import (ADDITIVE, PARAMS, coordinate_search, get_param, params_of,
                                 set_param, start_value)

KINDS = CONTROLLERS
FILES = {"pid": "pid.yaml", "fc": "fc.yaml", "affc": "affc.yaml"}
W_OS = 2.0            # s per % of overshoot
W_ESS = 20.0          # s per m of steady-state error
T_UNSETTLED = 120.0   # s counted for a rise or settling never reached in the 100 s window
W_UNSAFE = 1000.0     # per safety violation
J_FAILED = 5000.0     # a run that did not fly
WEIGHTS = {"W_OS": W_OS, "W_ESS": W_ESS, "T_UNSETTLED": T_UNSETTLED, "W_UNSAFE": W_UNSAFE,
           "J_FAILED": J_FAILED}
STARTS = ("neutral", "installed")
FILE_REFERENCES = ("pid_config", "gain_table", "fc_config", "factor_table")  # keys naming files


# -- candidate configs ------------------------------------------------------------------------
def load_configs(src: Path = CONTROLLER_DIR) -> dict:
    """The editable mappings ``{"pid": ..., "fc": ..., "affc": ...}`` of config/controllers/."""
    return {k: read_yaml(src / f) for k, f in FILES.items()}


def _g(v):
    """Number text YAML 1.1 reads as a float (a mantissa with a dot: 5.0e-05, not 5e-05)."""
    if not isinstance(v, float):
        return json.dumps(v) if isinstance(v, str) else v
    t = f"{v:.6g}"
    if "e" in t and "." not in t.split("e")[0]:
        m, x = t.split("e")
        t = f"{m}.0e{x}"
    elif "e" not in t and "." not in t and "n" not in t:
        t += ".0"
    return t


def dump(cfg: dict, header: str = "") -> str:
    """YAML text of a controller mapping, one flow line per channel or command."""
    lines = [f"# {h}" if h else "#" for h in header.splitlines()] if header else []
    for k, v in cfg.items():
        if isinstance(v, dict) and all(isinstance(x, dict) for x in v.values()):
            lines.append(f"{k}:")
            w = max(len(n) for n in v) + 1
            lines += [f"  {(n + ':').ljust(w)} "
                      + "{" + ", ".join(f"{a}: {_g(b)}" for a, b in x.items()) + "}"
                      for n, x in v.items()]
        else:
            lines.append(f"{k}: {_g(v)}")
    return "\n".join(lines) + "\n"


def controller_files(cfgs: dict) -> tuple[tuple[str, str], ...]:
    """The candidate's files as (name, YAML text): pid.yaml, fc.yaml and affc.yaml in one
    folder, each referencing the others by name and the rule tables by absolute path."""
    t1 = str(config_path("fuzzy", "table1_pid_gains.yaml"))
    t2 = str(config_path("fuzzy", "table2_factor.yaml"))
    fc = dict(cfgs["fc"], pid_config="pid.yaml", gain_table=t1)
    affc = dict(cfgs["affc"], fc_config="fc.yaml", factor_table=t2)
    return (("pid.yaml", dump(cfgs["pid"])), ("fc.yaml", dump(fc)), ("affc.yaml", dump(affc)))


# -- the objective ----------------------------------------------------------------------------
def run_score(row: dict) -> float:
    """One training run's score from its campaign row (truth metrics); see the module doc."""
    if row.get("status") != "ok":
        return J_FAILED
    pre = "truth.formation_change."
    keys = [k for k in row if k.startswith(pre)]
    j = 0.0
    for sysid in sorted({k[len(pre):].split(".")[0] for k in keys}):
        for ax in ("dx", "dy", "dh"):
            base = f"{pre}{sysid}.{ax}."
            if base + "steady_state_error_m" not in row:
                continue                                     # not measured in this run
            tr, ts = row.get(base + "rise_time_s"), row.get(base + "settling_time_s")
            os_, ess = row.get(base + "overshoot_pct"), row.get(base + "steady_state_error_m")
            ess = T_UNSETTLED / W_ESS if ess is None else ess   # window not flown: as unsettled
            if os_ is None:                                      # this axis holds
                j += W_ESS * ess
                continue
            j += (T_UNSETTLED if tr is None else tr) + (T_UNSETTLED if ts is None else ts) \
                + W_OS * os_ + W_ESS * ess
    return j + W_UNSAFE * float(row.get("truth.n_safety_violations") or 0)


def score(rows: list[dict]) -> float:
    """The objective: the mean of the runs' scores."""
    return sum(run_score(r) for r in rows) / len(rows)


# -- evaluation on the campaign engine ---------------------------------------------------------
def training_specs(training: TrainingSet, kind: str, cfgs: dict) -> list:
    """One :class:`tools.campaign.spec.RunSpec` per training run, flying candidate ``cfgs``."""
    import dataclasses

    from tools.campaign.spec import RunSpec, project_fingerprint

    files = controller_files(cfgs)
    fp = project_fingerprint()
    out = []
    for i, run in enumerate(training.runs):
        data = read_yaml(run.path)
        params = dataclasses.replace(run.params, controller=kind)
        key = hashlib.sha256(json.dumps([run.scenario, repr(params), files], sort_keys=True)
                             .encode()).hexdigest()[:16]
        out.append(RunSpec(key, i, f"tune-{training.name}", load_scenario(run.path).name, data,
                           params, None, training.duration_s, 900.0, training.apf, fp, files))
    return out


class Evaluator:
    """Flies candidates' training runs on a Dask client; one call = several candidates."""

    def __init__(self, client, training: TrainingSet, kind: str):
        self.client, self.training, self.kind = client, training, kind

    def __call__(self, candidates: list[dict]) -> list[tuple[float, list[dict]]]:
        from tools.campaign.worker import execute_run
        from tools.runtime.executor import Backend, Executor

        groups = [training_specs(self.training, self.kind, c) for c in candidates]
        serial = itertools.count()  # two candidates may fly the same run: unique task keys
        rows = Executor(Backend.DASK, client=self.client).map(
            execute_run, [s for group in groups for s in group],
            key=lambda s: f"tune-{s.key}-{next(serial)}-{time.time_ns()}")
        out, k = [], 0
        for group in groups:
            flown, k = rows[k:k + len(group)], k + len(group)
            out.append((score(flown), flown))
        return out


# -- the tuning -------------------------------------------------------------------------------
def commit() -> str:
    """The repository's commit (with ``+dirty`` if it has uncommitted changes), or unknown."""
    try:
        root = Path(__file__).resolve().parents[2]
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=root, capture_output=True, text=True).stdout.strip()
        return sha + ("+dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def start_configs(kind: str, start: str, training: TrainingSet,
                  installed: dict) -> tuple[dict, "neutral.NeutralDesign | None"]:
    """The configs a tuning of ``kind`` starts from and the neutral design (or None):
    ``installed`` as they are, or with ``kind``'s layer set to the neutral start
    (:mod:`tools.tuning.neutral`; the lower layers stay installed)."""
    if start not in STARTS:
        raise ValueError(f"start {start!r}: one of {STARTS}")
    cfgs = copy.deepcopy(installed)
    if start == "installed":
        return cfgs, None
    if kind == "affc":
        for p, v in neutral.AFFC_NEUTRAL.items():
            set_param(cfgs, p, v)
        return cfgs, None
    d = neutral.training_design(training, cfgs["pid"])
    if kind == "pid":
        for p, v in neutral.pid_gains(d).items():
            set_param(cfgs, p, v)
    else:
        for ch, vals in neutral.fc_channels(d).items():
            cfgs["fc"]["channels"][ch].update(vals)
    return cfgs, d


def _design_dict(d) -> dict | None:
    import dataclasses

    return None if d is None else dataclasses.asdict(d)


def _info(kind, budget, step, min_step, training, family_path, start, cfgs, design) -> dict:
    return {"controller": kind, "budget": budget, "search": {
                "method": "multi-start coordinate" if kind == "affc" else "coordinate",
                "step": step, "min_step": min_step, "params": list(PARAMS[kind]),
                "additive": sorted(ADDITIVE & set(PARAMS[kind]))},
            "objective": WEIGHTS, "training": training_dict(training),
            "family_checked": str(family_path), "commit": commit(),
            "started_at": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            "start_from": start, "start": params_of(kind, cfgs),
            "neutral_design": _design_dict(design)}


def _recorder(path: Path):
    f = path.open("w")

    def record(entry):
        f.write(json.dumps(entry, default=str) + "\n")
        f.flush()
    return f, record


def tune(kind: str, out_dir: Path, *, training_path=DEFAULT_TRAINING, family_path=DEFAULT_FAMILY,
         budget: int = 40, step: float = 1.5, min_step: float = 1.05, workers: int | None = None,
         scheduler: str | None = None, start: str = "neutral",
         controllers_dir: Path = CONTROLLER_DIR, log=print) -> dict:
    """Tune ``kind`` (see the module doc); writes the tuning folder, returns tune.json's dict.
    Raises :class:`TuningError` (after writing tune.json) if an AFFC ends worse than its FC
    point."""
    from tools.campaign.engine import dask_client

    training = load_training_set(training_path)
    check_disjoint(training, load_family(family_path))
    out_dir = Path(out_dir)
    (out_dir / "best").mkdir(parents=True, exist_ok=True)
    installed = load_configs(Path(controllers_dir))
    cfgs, design = start_configs(kind, start, training, installed)
    t0 = time.perf_counter()
    info = _info(kind, budget, step, min_step, training, family_path, start, cfgs, design)
    evals, record = _recorder(out_dir / "evaluations.jsonl")
    failure = None
    try:
        with dask_client(scheduler, workers) as client:
            evaluate = Evaluator(client, training, kind)
            if kind == "affc":
                extra = ({"installed": (get_param(installed, "affc:factor_center"),
                                        get_param(installed, "affc:factor_spread"))}
                         if start == "installed" else None)
                try:
                    res = affc_search(cfgs, evaluate, budget,
                                      factor_bound(cfgs["fc"], neutral.typical_steps(training)),
                                      step, min_step, log, record, extra_starts=extra)
                except TuningError as exc:
                    res, failure = exc.result, exc
                info["affc"] = affc_summary(res)
            else:
                res = coordinate_search(kind, cfgs, evaluate, budget, step, min_step, log, record)
    finally:
        evals.close()
    best = res["cfgs"]
    for name, text in controller_files(best):
        (out_dir / "best" / name).write_text(text)
    info.update(best=params_of(kind, best), start_score=res["start_score"],
                best_score=res["score"], evaluations=res["evaluations"],
                wall_time_s=round(time.perf_counter() - t0, 1),
                failed=str(failure) if failure else None)
    (out_dir / "tune.json").write_text(json.dumps(info, indent=2) + "\n")
    if failure:
        raise failure
    return info


def score_only(kind: str, out_dir: Path, *, training_path=DEFAULT_TRAINING,
               family_path=DEFAULT_FAMILY, start: str = "installed",
               controllers_dir: Path = CONTROLLER_DIR, workers: int | None = None,
               scheduler: str | None = None, evaluate: Callable | None = None) -> dict:
    """Fly the start's files (by default the files of ``controllers_dir`` as they are) once
    over the training set and record their J, with no search: tune.json (``score_only``
    true, ``score``, each run's score) and evaluations.jsonl. ``evaluate``: an evaluator
    instead of the campaign engine."""
    training = load_training_set(training_path)
    check_disjoint(training, load_family(family_path))
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    cfgs, design = start_configs(kind, start, training, load_configs(Path(controllers_dir)))
    t0 = time.perf_counter()
    if evaluate is None:
        from tools.campaign.engine import dask_client

        with dask_client(scheduler, workers) as client:
            (j, rows), = Evaluator(client, training, kind)([cfgs])
    else:
        (j, rows), = evaluate([cfgs])
    info = _info(kind, 1, None, None, training, family_path, start, cfgs, design)
    info["search"] = {"method": "score only", "params": list(PARAMS[kind])}
    info.update(score_only=True, controllers=str(controllers_dir), score=j,
                run_scores=[run_score(r) for r in rows], evaluations=1,
                wall_time_s=round(time.perf_counter() - t0, 1))
    evals, record = _recorder(out_dir / "evaluations.jsonl")
    with evals:
        record({"n": 1, "param": None, "value": None, "score": j, "accepted": True,
                "params": params_of(kind, cfgs), "runs": rows})
    (out_dir / "tune.json").write_text(json.dumps(info, indent=2) + "\n")
    return info


ROLES = {
    "pid": "Base PID formation controller (Eq. 12; gcs/controllers.py), the base gains of FC\n"
           "(fc.yaml) and so of the AFFC (affc.yaml -> fc.yaml). The trims the channels add\n"
           "to come from the aircraft each tick (docs/turns.md, \"Trims\"), not from this file.",
    "fc": "Fuzzy PID (FC): the pid.yaml base gains plus Table 1 corrections. Per channel\n"
          "e* = k_e e, ec* = k_ec ec, k_e = 3/e_max, k_ec = 3/ec_max; Table 1's (dKp, dKi, dKd)\n"
          "in [-3, 3] times k_u = (dkp_max, dki_max, dkd_max)/3 are added to the base gains\n"
          "(floored at 0). Units: e_max error units, ec_max error units/s, dk*_max gain units.",
    "affc": "AFFC: the FC of fc_config (its nominal scalings k_e0, k_ec0, k_u0) with Table 2's\n"
            "adaptive factor f: k_e = f k_e0, k_ec = f k_ec0, k_u = k_u0 / f, where\n"
            "f = factor_center + factor_spread (f_table - 1) (docs/tuning.md, \"AFFC\").",
}


def install(kind: str, tune_dir: Path, dest: Path = CONTROLLER_DIR) -> Path:
    """Write the tuned kind's file from a tuning folder into ``dest`` (config/controllers/)."""
    info = json.loads((Path(tune_dir) / "tune.json").read_text())
    cfgs = load_configs(dest)
    best = read_yaml(Path(tune_dir) / "best" / FILES[kind])
    # the whole layer as flown (a neutral start sets keys the search does not move), the
    # installed file's references to the other files kept
    cfgs[kind] = {k: (cfgs[kind][k] if k in FILE_REFERENCES and k in cfgs[kind] else v)
                  for k, v in best.items()}
    for p, v in info["best"].items():
        set_param(cfgs, p, v)
    cfgs[kind]["description"] = f"tuned by formation tune on the training set {info['training']['name']}"
    header = (ROLES[kind] + "\n\n"
              f"Tuned by `formation tune --controller {kind}` (docs/tuning.md, \"Protocol\"):\n"
              f"training set {info['training']['name']}, budget {info['budget']}, "
              f"{info['evaluations']} evaluations from the {info.get('start_from', 'installed')} "
              f"start, J {info['start_score']:.2f} -> {info['best_score']:.2f}, "
              f"commit {info['commit'][:12]}.\n"
              + _affc_header(info)
              + "Units of the channel keys: gcs/pid.py (PIDChannelConfig), gcs/controllers.py.")
    out = dest / FILES[kind]
    out.write_text(dump(cfgs[kind], header))
    return out


def _affc_header(info: dict) -> str:
    a = info.get("affc")
    if not a:
        return ""
    return (f"In sample: J(FC point) {a['fc_point']['score']:.2f}, J(Table 2 as written) "
            f"{a['table2_as_written']['score']:.2f}, J(best) {a['best']['score']:.2f}.\n")


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "tune", help="tune one controller's own parameters on the training set",
        description="Tune the parameters controller K owns (pid: the base gains; fc: the Table 1 "
                    "scalings over pid.yaml; affc: Table 2's output range over fc.yaml, from the "
                    "FC point, Table 2 as written and a third start) on the training set "
                    "(config/training/), never on an evaluation scenario or a near-copy of one, "
                    "with the same objective, search and budget for every controller, from "
                    "neutral starts derived from the aircraft and the slot geometry (or --start "
                    "installed). Writes a tuning folder; --write installs the result into "
                    "config/controllers/; --score-only scores files without a search.")
    add_flight_args(p, "controller", required=("controller",))
    p.add_argument("--budget", type=int, default=40, help="evaluations (candidates flown over "
                   "the whole training set; default 40; affc: at least its start points, 3, "
                   "4 with --start installed)")
    p.add_argument("--training", default=str(DEFAULT_TRAINING), metavar="FILE",
                   help="training set (default config/training/training.yaml)")
    p.add_argument("--family", default=str(DEFAULT_FAMILY), metavar="FILE",
                   help="the held-out family it must not share a scenario with (default "
                        "config/evaluation/heldout.yaml)")
    p.add_argument("--step", type=float, default=1.5, help="first multiplicative step (1.5)")
    p.add_argument("--start", choices=STARTS, default=None,
                   help="where the search starts: neutral (the default when tuning: the layer "
                        "derived from the aircraft and the training set, tools/tuning/neutral.py) "
                        "or installed (the --controllers files as they are; the default of "
                        "--score-only)")
    p.add_argument("--controllers", default=str(CONTROLLER_DIR), metavar="DIR",
                   help="the installed controller files (pid.yaml, fc.yaml, affc.yaml; default "
                        "config/controllers/)")
    p.add_argument("--score-only", action="store_true",
                   help="fly the start's files once over the training set and record their J; "
                        "no search")
    p.add_argument("--out", metavar="DIR", help="tuning folder (default runs/tune/<K>-<time>)")
    p.add_argument("--workers", type=int, metavar="N", help="LocalCluster worker processes "
                   "(default one per core)")
    p.add_argument("--scheduler", metavar="ADDR", help="a running Dask scheduler instead")
    p.add_argument("--write", action="store_true",
                   help="install the tuned file into config/controllers/")
    p.add_argument("--install", metavar="DIR",
                   help="install the result of an earlier tuning folder and exit")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    if args.controller not in CONTROLLERS:
        print(f"formation tune: --controller {args.controller} is a named variant of a kind "
              f"(mission/cliargs.py); tune one of {', '.join(CONTROLLERS)}", file=sys.stderr)
        return 2
    if args.install:
        print("wrote", install(args.controller, Path(args.install)))
        return 0
    out = Path(args.out or f"runs/tune/{args.controller}-{time.strftime('%Y%m%d-%H%M%S')}")
    try:
        if args.score_only:
            info = score_only(args.controller, out, training_path=args.training,
                              family_path=args.family, start=args.start or "installed",
                              controllers_dir=Path(args.controllers), workers=args.workers,
                              scheduler=args.scheduler)
            print(f"{args.controller} ({info['start_from']} files): J {info['score']:.2f} over "
                  f"{len(info['run_scores'])} runs; folder {out}")
            return 0
        need = affc_budget_needed(args.start or "neutral")
        if args.controller == "affc" and args.budget < need:
            print(f"formation tune: affc needs a budget of at least {need} (its start points)")
            return 2
        info = tune(args.controller, out, training_path=args.training, family_path=args.family,
                    budget=args.budget, step=args.step, workers=args.workers,
                    scheduler=args.scheduler, start=args.start or "neutral",
                    controllers_dir=Path(args.controllers), log=lambda s: print(s, flush=True))
    except (ProtocolError, neutral.DesignError) as exc:
        print(f"formation tune: {exc}")
        return 2
    except TuningError as exc:
        print(f"formation tune: FAILED: {exc} (folder {out})")
        return 3
    if "affc" in info:
        a = info["affc"]
        print(f"affc: J(FC point) {a['fc_point']['score']:.2f}, J(Table 2 as written) "
              f"{a['table2_as_written']['score']:.2f}, J(best) {a['best']['score']:.2f}")
    print(f"{args.controller}: J {info['start_score']:.2f} -> {info['best_score']:.2f} after "
          f"{info['evaluations']} evaluations in {info['wall_time_s']:.0f} s; folder {out}")
    for p, v in info["best"].items():
        print(f"  {p} = {v:.6g}")
    if args.write:
        print("wrote", install(args.controller, out))
    return 0
