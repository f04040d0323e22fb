"""`formation compare --family FILE`: PID, FC and AFFC over a held-out family, with statistics.

Every condition and scenario of the family (:mod:`tools.tuning.protocol`) is one campaign
(:mod:`tools.campaign.engine`, Dask) of ``controller x seed`` runs, written to
``DIR/<condition>/<scenario>/`` (resumable: a finished run is not flown again). Per seed every
controller meets the same random wind, turbulence, initial dispersion and model mismatch, so the
comparison is paired; every condition of a scenario keeps the campaign's name, so the conditions
share those wind, turbulence and dispersion draws too.

The statistics of the rows: :mod:`tools.compare.analysis`; the data set written from them, and
the tables and figures rendered from it: :mod:`tools.compare.evidence`.
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import yaml

from mission.configio import to_mapping
from mission.scenario import Scenario, load_scenario, resolve_scenario_path, sensors_of

from tools.tuning.protocol import Family, load_family


# -- flying -----------------------------------------------------------------------------------
def campaign_mapping(family: Family, scenario: str, condition: str | None = None) -> dict:
    """The campaign file of one scenario of the family in one condition (default: the first).

    The name is the family's and the scenario's only, and the condition's draws come after the
    family's in ``random.params`` (the campaign draws them in that order from one generator per
    seed: write the mapping with its order kept), so that every condition draws the same wind,
    turbulence and dispersion per seed."""
    cond = family.conditions[condition or next(iter(family.conditions))]
    fixed, drawn = cond.campaign_params()
    path = resolve_scenario_path(scenario).resolve()
    out = {"name": f"{family.name}-{load_scenario(path).name}", "scenario": str(path),
           "seeds": list(range(family.seeds)), "timeout_s": family.timeout_s,
           "description": f"held-out family {family.name}: {scenario}",
           "grid": {"controller": list(family.controllers)}}
    if fixed:
        out["fixed"] = fixed
    if family.apf:
        out["apf"] = family.apf
    if family.duration_s:
        out["duration_s"] = family.duration_s
    params = {k: {a: b for a, b in to_mapping(d).items() if b not in (None, [], ())}
              for k, d in family.random.params.items()}
    params.update(drawn)
    if params:
        out["random"] = {"draws": 1, "params": params}
    return out


def fly_family(family: Family, out_dir: Path, *, workers=None, scheduler=None,
               show_progress=True, log=print, kept: dict | None = None,
               limit: int | None = None, used: set | None = None
               ) -> dict[tuple[str, str], Path]:
    """Fly (or resume) every condition's and scenario's campaign; (condition, scenario name) ->
    its folder ``out_dir/<condition>/<scenario>/``. ``kept``: data-set rows by
    :func:`tools.compare.reuse.run_id` whose runs are not flown where their draws are the run's
    (:func:`tools.compare.reuse.same_draws`), their ids added to ``used``; ``limit``: fly at
    most that many runs in all, in the family's order (the rest another time)."""
    from tools.campaign.engine import run_campaign
    from tools.campaign.spec import expand, load_campaign
    from tools.compare.reuse import run_id, same_draws

    out_dir = Path(out_dir)
    kept = kept or {}
    folders = {}
    left = limit
    for cond in family.conditions:
        for scn in family.scenarios:
            m = campaign_mapping(family, scn, cond)
            name = load_scenario(resolve_scenario_path(scn)).name
            folder = out_dir / cond / name
            folder.mkdir(parents=True, exist_ok=True)
            (folder / "campaign.yaml").write_text(yaml.safe_dump(m, sort_keys=False))
            folders[(cond, name)] = folder
            keep = set()
            for spec in expand(load_campaign(folder / "campaign.yaml"), folder / "campaign.yaml"):
                rid = run_id(cond, name, spec.params.controller, spec.params.seed)
                if rid in kept and same_draws(kept[rid], spec):
                    keep.add(spec.key)
                    if used is not None:
                        used.add(rid)
            if left is not None and left <= 0:
                continue
            t0 = time.perf_counter()
            s = run_campaign(folder / "campaign.yaml", folder, scheduler=scheduler,
                             workers=workers, show_progress=show_progress,
                             skip=lambda spec, keep=keep: spec.key in keep, limit=left)
            if left is not None:
                left -= s.flown
            log(f"{cond}/{name}: {s.planned} runs, {s.flown} flown now ({s.failed} failed, "
                f"{s.timeout} timeout) in {time.perf_counter() - t0:.0f} s")
    return folders


def scenario_sensors(scenario: Scenario) -> str:
    """The sensor models a scenario's aircraft fly on their own: one choice, or ``mixed``."""
    kinds = {str(sensors_of(scenario, a.sysid)) for a in scenario.aircraft}
    return kinds.pop() if len(kinds) == 1 else "mixed"


def family_rows(family: Family, folders: dict[tuple[str, str], Path]) -> list[dict]:
    """Every campaign row of seeds 0..seeds-1, tagged with its family and condition, and its
    ``sensors`` resolved (the scenario's own where the condition keeps them)."""
    from tools.campaign.results import read_rows

    own = {}
    for scn in family.scenarios:
        sc = load_scenario(resolve_scenario_path(scn))
        own[sc.name] = scenario_sensors(sc)
    out = []
    for (cond, name), folder in folders.items():
        for r in read_rows(folder):
            if int(r.get("seed", 0)) < family.seeds:
                out.append({**r, "family": family.name, "condition": cond, "scenario": name,
                            "sensors": r.get("sensors") or own[name]})
    return out


def compare_family(family_path, out_dir, *, seeds=None, workers=None, scheduler=None,
                   show_progress=True, log=print, tune_dirs=(), data_dir=None,
                   limit: int | None = None) -> Path:
    """Fly the family (resuming, and keeping the runs of the data set ``data_dir`` that this
    checkout would fly the same, :mod:`tools.compare.reuse`), write its data set (``data_dir``,
    default ``out_dir/data``) and render compare.md, stats.json and the figures from it into
    ``out_dir``; with ``tune_dirs`` (tuning folders) their histories go into the data set too;
    ``limit``: fly at most that many runs now, the data set holding what is flown."""
    from tools.compare import evidence
    from tools.compare.reuse import kept_rows, run_id

    family = load_family(family_path)
    if seeds:
        family = dataclasses.replace(family, seeds=seeds)
    out_dir = Path(out_dir)
    data = Path(data_dir) if data_dir else out_dir / "data"
    kept = {}
    if (data / evidence.MANIFEST).exists():
        held = evidence.load_data_set(data)
        if evidence.kind_of(held.manifest) == evidence.FAMILY_KIND:
            kept = kept_rows(held.rows)
            log(f"{data}: {len(kept)} of its {len(held.rows)} runs kept (flown with this "
                f"checkout's flight code)")
    used: set = set()
    folders = fly_family(family, out_dir, workers=workers, scheduler=scheduler,
                         show_progress=show_progress, log=log, kept=kept, limit=limit, used=used)
    (out_dir / "family.yaml").write_text(Path(family_path).read_text())
    rows = family_rows(family, folders)
    flown = {run_id(r["condition"], r["scenario"], r["controller"], r["seed"]) for r in rows}
    rows += [kept[k] for k in sorted(used - flown)]
    evidence.write_data_set(data, family, family_path, rows, tune_dirs)
    return evidence.render_from(data, out_dir)
