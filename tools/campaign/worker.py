"""What a Dask worker does for one campaign run: build its scenario, fly it, return one row.

:func:`execute_run` never raises for a run's own failure: an exception in the simulation, an
invalid per-run scenario, a missing link profile or a wall-clock time-out all come back as a row
with ``status`` ``failed`` / ``timeout`` and the error text, so the campaign goes on. Only the
death of the worker process itself escapes (Dask then reschedules the run on another worker).
"""

from __future__ import annotations

import dataclasses
import json
import math
import socket
import time
import traceback

import numpy as np

from gcs.runfolder import ExitStatus
from mission.configio import ConfigError, to_mapping
from mission.scenario import Scenario, scenario_from_mapping, with_sensors

from tools.campaign.obstacles import place_obstacles
from tools.campaign.spec import RunSpec, project_fingerprint, source_commit
from tools.runtime.impairment import (DirectionProfile, LinkProfile, LinkProfiles,
                                      load_link_profiles)
from tools.runtime.lockstep import simulate
from tools.runtime.outcome import flatten_metrics


def run_scenario(spec: RunSpec) -> Scenario:
    """This run's scenario, validated: :func:`per_run_scenario`'s mapping."""
    return scenario_from_mapping(per_run_scenario(spec), f"{spec.scenario_name} (run {spec.key})")


def per_run_scenario(spec: RunSpec) -> dict:
    """The scenario mapping for this run: formation and obstacles, sensors, world overrides and
    dispersed initial states (ConfigError if they do not make a valid scenario)."""
    p = spec.params
    scenario = scenario_from_mapping(spec.scenario_data, spec.scenario_name)
    base = with_sensors(place_obstacles(scenario, p), p.sensors)
    world = base.world
    changes = {k: getattr(p, k) for k in ("wind_north_m_s", "wind_east_m_s", "wind_down_m_s",
                                           "turbulence") if getattr(p, k) is not None}
    world = dataclasses.replace(world, **changes)
    aircraft = base.aircraft
    if p.dispersion_pos_m or p.dispersion_alt_m or p.dispersion_speed_m_s or p.dispersion_heading_deg:
        gen = np.random.default_rng([p.seed, 0xD15])
        for _attempt in range(100):  # redraw until the scenario's separation rule holds
            moved = []
            for ac in base.aircraft:
                i = ac.initial
                dx, dy, dh, dv, dpsi = (float(v) for v in gen.normal(size=5))
                moved.append(dataclasses.replace(ac, initial=dataclasses.replace(
                    i, x_m=i.x_m + dx * p.dispersion_pos_m, y_m=i.y_m + dy * p.dispersion_pos_m,
                    h_m=i.h_m + dh * p.dispersion_alt_m,
                    speed_m_s=i.speed_m_s + dv * p.dispersion_speed_m_s,
                    heading_deg=(i.heading_deg + dpsi * p.dispersion_heading_deg) % 360.0)))
            if all(math.dist((a.initial.x_m, a.initial.y_m, a.initial.h_m),
                             (b.initial.x_m, b.initial.y_m, b.initial.h_m)) >= base.min_separation_m
                   for k, a in enumerate(moved) for b in moved[:k]):
                aircraft = tuple(moved)
                break
        else:
            raise ValueError("initial dispersion: no draw kept the minimum separation")
    return to_mapping(dataclasses.replace(base, world=world, aircraft=aircraft))


def link_profiles(spec: RunSpec):
    """The run's link model: a profile name/file, a built profile, or None (scenario's links)."""
    p = spec.params
    if p.link_profile is not None:
        return load_link_profiles(p.link_profile)
    if spec.burst is None and not (p.latency_s or p.loss_prob or p.jitter_s):
        return None
    d = DirectionProfile(delay_s=p.latency_s, jitter_s=p.jitter_s, loss_prob=p.loss_prob,
                         burst=spec.burst)
    return LinkProfiles(default=LinkProfile(up=d, down=d))


def vehicle_settings(effectiveness_scale: float, lift_scale: float):
    """The vehicles' settings with these NDI model-mismatch scales (None: the defaults)."""
    if effectiveness_scale == 1.0 and lift_scale == 1.0:
        return None
    from vehicle_sim.config import load_settings

    s = load_settings()
    ndi = dataclasses.replace(
        s.ndi, fast=dataclasses.replace(s.ndi.fast, effectiveness_scale=effectiveness_scale),
        very_slow=dataclasses.replace(s.ndi.very_slow, lift_scale=lift_scale))
    return dataclasses.replace(s, ndi=ndi)


def _worker_name() -> str:
    try:
        from distributed import get_worker

        w = get_worker()
        return str(w.name if w.name is not None else w.address)
    except (ImportError, ValueError):
        return f"{socket.gethostname()}:local"


def execute_run(spec: RunSpec) -> dict:
    """Fly one run and return its row (inputs + status + metrics); see the module docstring."""
    t0 = time.time()
    wall0 = time.perf_counter()
    cpu0 = time.process_time()
    row = {**spec.inputs(), "burst_p_good_to_bad": spec.burst.p_good_to_bad if spec.burst else None,
           "burst_p_bad_to_good": spec.burst.p_bad_to_good if spec.burst else None,
           "status": "failed", "error": "", "worker": _worker_name(), "started_at": t0,
           "commit": source_commit(), **spec.fingerprint}
    fp = project_fingerprint()
    if fp != spec.fingerprint:
        row["worker_fingerprint"] = json.dumps(fp, sort_keys=True)

    try:
        metrics = simulate(run_scenario(spec), controller=spec.params.controller, apf=spec.apf,
                           controller_files=dict(spec.controller_files) or None,
                           seed=spec.params.seed, duration_s=spec.duration_s,
                           wall_budget_s=spec.timeout_s, link_profile=link_profiles(spec),
                           settings=vehicle_settings(spec.params.effectiveness_scale,
                                                     spec.params.lift_scale))
        row.update(flatten_metrics(metrics))
        if metrics["end_reason"] == ExitStatus.TIMEOUT:
            row.update(status="timeout", error=f"wall time over {spec.timeout_s:g} s at "
                                               f"t={metrics['sim_time_s']:.1f} s")
        else:
            row["status"] = "ok"
    except ConfigError as exc:
        row.update(status="failed", error=f"config error: {exc}")
    except Exception as exc:  # a run's failure is a row, never the end of the campaign
        tb = traceback.format_exception_only(type(exc), exc)
        row.update(status="failed", error="".join(tb).strip()[-2000:])
    row["wall_time_s"] = round(time.perf_counter() - wall0, 3)
    row["cpu_time_s"] = round(time.process_time() - cpu0, 3)
    row["finished_at"] = time.time()
    return row
