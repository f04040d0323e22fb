"""`formation bench`: performance figures measured side by side in one run, printed as ratios.

- vehicle_overhead: one vehicle step (plant + NDI + MAVLink I/O, in GUIDED with setpoints
  arriving at 50 Hz and its telemetry packed) over a bare JSBSim f15 step;
- fuzzy_speedup: the compiled fuzzy engine over scikit-fuzzy's ControlSystemSimulation;
- gcs_tick_ms: one GCS guidance tick (states, AFFC, look-ahead APF, setpoints packed) for
  1, 10, 100, 1000 followers, and the fitted growth exponent (slope of log t vs log N);
- sim_realtime_factor: `formation sim` of the paper scenario, simulated over wall seconds of
  its flight loop, with where each simulated second went (vehicles, GCS) and the ceiling
  (the five JSBSim f15s alone, in lockstep);
- sim_command_realtime_factor: the whole `formation sim` command of the paper scenario (a new
  process: start-up, flight, run folder, report and plots), measured in the same run, its
  kernels cached; beside it the cold first run, which compiles them;
- lockstep_scaling: wedges of 5, 10, 20 and 50 aircraft in lockstep, the wall time per aircraft
  per simulated second against JSBSim's own;
- mavlink_msgs_per_s: SET_ATTITUDE_TARGET + ATTITUDE packed and parsed per second on one core
  by the project's framing (pymavlink's own packer and parser alongside);
- udp_realtime_max_aircraft: vehicle processes over UDP, ramped until one lags real time by
  more than 10 % (skipped with --quick).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import time

import numpy as np

from mission.flightmech import euler_to_quaternion
from mission.framing import mavlink2


def _timeit(fn, min_time_s: float = 0.3) -> float:
    """Seconds per call (best of 3 batches)."""
    n = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        dt = time.perf_counter() - t0
        if dt >= min_time_s / 3:
            break
        n *= 2
    best = dt / n
    for _ in range(2):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        best = min(best, (time.perf_counter() - t0) / n)
    return best


def bench_vehicle(steps: int = 2400, batches: int = 3) -> dict:
    """Each figure is the best of ``batches`` batches of ``steps`` steps (the first steps
    after a start run slower: caches, the interpreter's specialisation)."""
    from vehicle_sim.config import load_settings
    from vehicle_sim.plant import Plant, PlantInit
    from vehicle_sim.vehicle import Vehicle, VehicleSpec

    bare = Plant(PlantInit(31.2, 121.5, 3000.0))
    bare.start()
    fdm = bare._fdm

    def bare_batch() -> float:
        t0 = time.perf_counter()
        for _ in range(steps):
            fdm.run()
        return (time.perf_counter() - t0) / steps * 1e6

    bare_us = min(bare_batch() for _ in range(batches))
    sink = []
    v = Vehicle(VehicleSpec(sysid=1), load_settings(), sink.append)
    v.start()
    packer = mavlink2.MAVLink(None, 255, 190)
    q = list(euler_to_quaternion(0.0, v.trim.alpha_rad, 0.0))
    frame = bytes(mavlink2.MAVLink_set_attitude_target_message(
        0, 1, 1, 7, q, 0.0, 0.0, 0.0, v.trim.thrust).pack(packer))
    frames = [frame] * steps

    def fly() -> float:
        t0 = time.perf_counter()
        for k in range(steps):
            if k % 12 in (0, 2, 5, 7, 10):  # 50 setpoints per 120 steps: 50 Hz
                v.receive(frames[k], "gcs")
            v.step()
        return (time.perf_counter() - t0) / steps * 1e6

    step_us = fly()
    frames_out = len(sink)  # of one batch
    step_us = min([step_us] + [fly() for _ in range(batches - 1)])

    class TimedFdm:
        """The vehicle's own FGFDMExec with its run() timed (separate batches: the timer costs)."""

        def __init__(self, fdm):
            self.fdm, self.run_s = fdm, 0.0

        def run(self) -> bool:
            t = time.perf_counter()
            ok = self.fdm.run()
            self.run_s += time.perf_counter() - t
            return ok

    in_loop_us = math.inf
    for _ in range(batches):
        timed = v.plant._fdm = TimedFdm(v.plant._fdm)
        fly()
        in_loop_us = min(in_loop_us, timed.run_s / steps * 1e6)
        v.plant._fdm = timed.fdm
    return {"bare_jsbsim_step_us": round(bare_us, 2), "vehicle_step_us": round(step_us, 2),
            "vehicle_overhead": round(step_us / bare_us, 2), "frames_out": frames_out,
            # JSBSim's own step inside the vehicle loop: slower than bare (its data leaves the
            # caches while the Python runs), which is part of what the overhead measures
            "jsbsim_step_in_vehicle_us": round(in_loop_us, 2),
            "vehicle_python_us": round(step_us - in_loop_us, 2)}


def _synthetic_station(n_followers: int):
    from gcs.avoidance import make_avoider
    from gcs.config import load_gcs_config
    from gcs.controllers import make_controller
    from gcs.link import Link, MemoryPipe
    from gcs.mission_knowledge import MissionKnowledge
    from gcs.station import GroundStation
    from mission.geodesy import GeoOrigin
    from mission.scenario import Slot, StaticObstacle, Waypoint

    origin = GeoOrigin()
    ids = list(range(2, 2 + n_followers))
    cols = max(1, int(math.ceil(math.sqrt(n_followers))))
    slots = {s: Slot(-500.0 * (1 + k // cols), 500.0 * (k % cols - cols // 2), 0.0)
             for k, s in enumerate(ids)}
    knowledge = MissionKnowledge((Waypoint(70000.0, 0.0, 3000.0, 1000.0),), 200.0, {1: slots},
                                 ((0.0, 1),), (StaticObstacle(35000.0, 250.0, 4000.0, 200.0,
                                                              30.0),))
    class SinkLink(Link):
        """Packs every setpoint like a real link (MAVLink sysids are 8 bit: beyond 255
        followers the target is folded into 1..255, which costs the same to pack)."""

        def send(self, msg) -> None:
            if getattr(msg, "target_system", 0) > 255:
                msg.target_system = 1 + msg.target_system % 255
            super().send(msg)

    links = {s: SinkLink(s, MemoryPipe(lambda b: None)) for s in [1] + ids}
    # the avoidance evaluated at every guidance tick (the worst case)
    cfg = load_gcs_config()
    cfg = dataclasses.replace(cfg, avoidance_rate_hz=cfg.guidance_rate_hz)
    st = GroundStation(cfg, origin, 1, knowledge, links, make_controller("affc", n_followers),
                       make_avoider("lookahead", knowledge, cfg))
    for s in [1] + ids:  # telemetry straight into the trackers (sysids beyond MAVLink's 255)
        x, y = (0.0, 0.0) if s == 1 else (slots[s].dx_m + 20.0, slots[s].dy_m - 10.0)
        lat, lon, alt = origin.to_geodetic(x, y, 3000.0)
        for m in (mavlink2.MAVLink_global_position_int_message(
                      1000, int(lat * 1e7), int(lon * 1e7), int(alt * 1000), 0, 20000, 0, 0, 0),
                  mavlink2.MAVLink_attitude_message(1000, 0.0, 0.03, 0.0, 0.0, 0.0, 0.0)):
            st.trackers[s].on_message(m)
        links[s].health.last_heartbeat_s = 1.0
    # the leader's throttle heard (VFR_HUD): its guidance engages, so a tick runs every stage
    st._on_message(1, mavlink2.MAVLink_vfr_hud_message(200.0, 200.0, 0, 60, 3000.0, 0.0), 1.0)
    return st


def bench_gcs(ns=(1, 10, 100, 1000)) -> dict:
    out = {}
    for n in ns:
        st = _synthetic_station(n)
        t = [1.0]

        def tick():
            t[0] += 0.02
            st.status[1].lost = False
            st._guidance(t[0])

        out[str(n)] = round(_timeit(tick, 0.5 if n < 1000 else 1.0) * 1e3, 4)
    x = np.log([float(k) for k in out])
    y = np.log(list(out.values()))
    # growth where per-follower work dominates (N >= 10)
    sel = x >= math.log(10)
    slope = float(np.polyfit(x[sel], y[sel], 1)[0]) if sel.sum() >= 2 else float("nan")
    return {"gcs_tick_ms": out, "gcs_growth_exponent": round(slope, 3)}


def bench_mavlink() -> dict:
    """SET_ATTITUDE_TARGET + ATTITUDE packed and parsed per second on one core: with the
    project's framing (mission.fastencode / fastdecode, what every link uses) and, for
    reference, with pymavlink's own packer and parser."""
    from mission.framing import Framing

    sat = mavlink2.MAVLink_set_attitude_target_message(0, 1, 1, 7, [1, 0, 0, 0], 0, 0, 0, 0.3)
    att = mavlink2.MAVLink_attitude_message(0, 0.1, 0.2, 0.3, 0.0, 0.0, 0.0)
    ours_tx, ours_rx = Framing(255, 190, lambda b: None), Framing(1, 1, lambda b: None)
    packer = mavlink2.MAVLink(None, 255, 190)
    parser = mavlink2.MAVLink(None, 0, 0)

    def ours():
        for m in (sat, att):
            ours_rx.parse(ours_tx.pack(m), "peer")

    def reference():
        for m in (sat, att):
            parser.parse_buffer(m.pack(packer))

    return {"mavlink_msgs_per_s": round(2.0 / _timeit(ours)),
            "mavlink_msgs_per_s_pymavlink": round(2.0 / _timeit(reference))}


def _jsbsim_alone_s(plants, sim_s: float) -> float:
    """Wall seconds per simulated second of the JSBSim f15s ``plants`` ((init, atmosphere,
    seed) each) stepped alone in lockstep at 120 Hz for ``sim_s``: the ceiling."""
    from vehicle_sim.plant import Plant

    fdms = []
    for init, atmosphere, seed in plants:
        p = Plant(init, atmosphere, seed)
        p.start()
        fdms.append(p._fdm)
    steps = int(round(sim_s * Plant.RATE_HZ))
    t0 = time.perf_counter()
    for _ in range(steps):
        for fdm in fdms:
            fdm.run()
    return (time.perf_counter() - t0) / (steps / Plant.RATE_HZ)


def bench_sim(duration_s: float, runs: int = 2) -> dict:
    """The paper scenario in lockstep (AFFC, look-ahead APF, as `formation sim` flies it): the
    flight loop's simulated seconds per wall second (best of ``runs``; the start-up -- loading,
    trim, mission upload and download -- is reported apart), where each simulated second went
    (vehicles: plant, NDI, telemetry, setpoint parsing; GCS: telemetry parsing, guidance,
    controllers, APF, setpoints), and the ceiling: the five JSBSim f15s alone, stepped in
    lockstep at 120 Hz with nothing else running."""
    from tools.runtime.world import fly
    from tools.runtime.lockstep import make_world

    best = None
    for _ in range(runs):
        t0 = time.perf_counter()
        w, _recorder = make_world("config/missions/paper_wedge.yaml", "affc")
        startup_s = time.perf_counter() - t0
        # the start-up steps the world too (mission upload): count only the flight loop's share
        veh0, gcs0 = w.vehicles_wall_s, w.gcs_wall_s
        sim0, t1 = w.t_s, time.perf_counter()
        fly(w, sim0 + duration_s)  # duration_s of flight after the start-up's own steps
        wall, sim = time.perf_counter() - t1, w.t_s - sim0
        if best is None or sim / wall > best[0]:
            best = (sim / wall, sim, wall, w.vehicles_wall_s - veh0, w.gcs_wall_s - gcs0,
                    startup_s)
            plants = [(v.plant.init, v.plant.atmosphere, v.plant.seed) for v in w.vehicles.values()]
    factor, sim, wall, veh_s, gcs_s, startup_s = best
    jsbsim_ms = _jsbsim_alone_s(plants, min(sim, 20.0)) * 1e3
    per = 1e3 / sim  # wall seconds -> wall ms per simulated second
    return {"sim_realtime_factor": round(factor, 2), "sim_seconds": round(sim, 2),
            "sim_startup_s": round(startup_s, 2),
            "sim_ms_per_sim_s": {"total": round(wall * per, 2), "vehicles": round(veh_s * per, 2),
                                 "gcs": round(gcs_s * per, 2),
                                 "jsbsim_alone": round(jsbsim_ms, 2)},
            "sim_jsbsim_alone_factor": round(1e3 / jsbsim_ms, 1)}


def bench_sim_command(duration_s: float | None = None) -> dict:
    """The whole `formation sim config/missions/paper_wedge.yaml --out DIR` command as a user
    runs it (a new Python process: imports, JSBSim loading and trim, the flight, the run folder,
    report.md and its plots), simulated seconds over its wall seconds; ``duration_s`` limits the
    flight (the full scenario when None). ``where``: the command's wall time split into the
    flight (metrics.json's ``wall_time_s``: the world built, the mission uploaded, the flight)
    and the rest (the process's start-up, the metrics, the run folder, the report).
    ``cold_total``: the same command with an empty kernel cache of its own, as a fresh clone's
    first run compiles every kernel."""
    import os
    import subprocess
    import sys
    import tempfile
    from pathlib import Path

    from gcs.runfolder import read_metrics

    def fly(out: str, env: dict) -> tuple[float, dict]:
        cmd = [sys.executable, "-m", "tools", "sim", "config/missions/paper_wedge.yaml", "--out",
               out, "--quiet"] + ([] if duration_s is None else ["--duration", f"{duration_s:g}"])
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       env=env)
        return time.perf_counter() - t0, read_metrics(Path(out))

    with tempfile.TemporaryDirectory(prefix="bench-sim-") as tmp:
        # the cold first run: an empty kernel cache of its own (a fresh clone's first run)
        cold_env = {**os.environ, "NUMBA_CACHE_DIR": str(Path(tmp) / "numba-cache")}
        cold, _ = fly(str(Path(tmp) / "cold"), cold_env)
        wall, m = fly(str(Path(tmp) / "warm"), dict(os.environ))
    return {"sim_command_realtime_factor": round(m["sim_time_s"] / wall, 2),
            "sim_command_s": {"total": round(wall, 2), "flight": round(m["wall_time_s"], 2),
                              "startup_and_report": round(wall - m["wall_time_s"], 2),
                              "cold_total": round(cold, 2)}}


def wedge_scenario(n_aircraft: int, spacing_m: float = 400.0, h_m: float = 3000.0,
                   speed_m_s: float = 200.0) -> dict:
    """A scenario (YAML data) of ``n_aircraft`` in a wedge, ``spacing_m`` between ranks along
    and across the track, flying north in a straight line for the scaling figure: AFFC and
    the predictive field, no obstacles (the pair terms between aircraft still run); ideal
    sensors, as the paper scenario (the sensor models and the navigation filter add their own
    cost per plant step, docs/vehicle.md)."""
    aircraft, slots = [], {}
    for k in range(n_aircraft):
        rank, side = (k + 1) // 2, (1 if k % 2 else -1)
        dx, dy = -spacing_m * rank, side * spacing_m * rank
        role = "leader" if k == 0 else "follower"
        aircraft.append({"sysid": k + 1, "role": role, "initial": {
            "x_m": dx, "y_m": dy, "h_m": h_m, "speed_m_s": speed_m_s, "heading_deg": 0}})
        if k:
            slots[k + 1] = {"dx_m": dx, "dy_m": dy}
    return {"name": f"wedge_{n_aircraft}", "origin": {"lat_deg": 31.2, "lon_deg": 121.5},
            "aircraft": aircraft, "formations": {"wedge": {"slots": slots}},
            "initial_formation": "wedge",
            "route": {"waypoints": [{"x_m": 200000.0, "y_m": 0.0, "h_m": h_m}],
                      "speed_m_s": speed_m_s, "time_limit_s": 3600.0},
            "guidance": {"controller": "affc", "apf_mode": "predictive"}, "sensors": "ideal"}


def bench_scaling(ns=(5, 10, 20, 50), duration_s: float = 20.0) -> dict:
    """Lockstep wall time per aircraft per simulated second for wedges of ``ns`` aircraft
    (:func:`wedge_scenario`), beside the same JSBSim f15s stepped alone at 120 Hz: what the
    vehicles, their links and the GCS add per aircraft as the formation grows. Each flight
    flies ``duration_s`` after its start-up (trim, mission upload)."""
    from mission.scenario import scenario_from_mapping
    from tools.runtime.lockstep import make_world
    from tools.runtime.world import fly

    rows = {}
    for n in ns:
        w, _rec = make_world(scenario_from_mapping(wedge_scenario(n), f"wedge_{n}"))
        sim0, t0 = w.t_s, time.perf_counter()
        veh0, gcs0 = w.vehicles_wall_s, w.gcs_wall_s
        fly(w, sim0 + duration_s)
        wall, sim = time.perf_counter() - t0, w.t_s - sim0
        jsb = _jsbsim_alone_s([(v.plant.init, v.plant.atmosphere, v.plant.seed)
                               for v in w.vehicles.values()], min(sim, 5.0))
        per = 1e3 / (sim * n)  # wall s -> wall ms per aircraft per simulated second
        rows[n] = {"realtime_factor": round(sim / wall, 2),
                   "ms_per_aircraft_sim_s": round(wall * per, 2),
                   "vehicles_ms": round((w.vehicles_wall_s - veh0) * per, 2),
                   "gcs_ms": round((w.gcs_wall_s - gcs0) * per, 2),
                   "jsbsim_alone_ms": round(jsb * 1e3 / n, 2)}
    return {"lockstep_scaling": rows}


def bench_fuzzy() -> dict:
    from gcs.fuzzy import benchmark_fuzzy

    b = benchmark_fuzzy(n=1000, n_reference=20)
    return {"fuzzy_speedup": round(b["speedup"]), "fuzzy_max_diff_pct": b["max_abs_diff_pct_of_range"]}


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("bench", help="measure performance figures and print their ratios",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--quick", action="store_true",
                   help="shorter sim, fewer GCS sizes, no UDP ramp (about a minute)")
    p.add_argument("--only", choices=("vehicle", "gcs", "sim", "command", "scaling"),
                   action="append", help="measure only these figures (repeatable)")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    from mission.jit import warm_up
    from tools.bench import udp as bench_udp

    only = set(args.only or ("vehicle", "gcs", "sim", "command", "scaling", "udp"))
    res: dict = {"kernels": warm_up()}
    if "vehicle" in only:
        res.update(bench_vehicle())
    if "gcs" in only:
        res.update(bench_fuzzy())
        res.update(bench_gcs((1, 10, 100) if args.quick else (1, 10, 100, 1000)))
        res.update(bench_mavlink())
    if "sim" in only:
        res.update(bench_sim(30.0 if args.quick else 120.0))
    if "command" in only:
        res.update(bench_sim_command(30.0 if args.quick else None))
    if "scaling" in only:
        res.update(bench_scaling((5, 10) if args.quick else (5, 10, 20, 50),
                                 10.0 if args.quick else 20.0))
    if "udp" in only:
        res["vehicle_realtime"] = bench_udp.vehicle_cost(1.0, 5.0 if args.quick else 10.0)
        res["vehicle_speedup_20"] = bench_udp.vehicle_cost(20.0, 5.0 if args.quick else 10.0)
        res["udp_realtime_max_aircraft"] = (None if args.quick
                                            else bench_udp.max_realtime_aircraft())
    if args.json:
        print(json.dumps(res))
        return 0
    _print(res, args.quick)
    return 0


def _print(res: dict, quick: bool) -> None:
    """The figures measured, one line each, with their targets."""
    k = res["kernels"]
    print(f"numeric kernels: {k['kernels']} ({k['compiled']} compiled now, {k['seconds']} s)")
    if "vehicle_step_us" in res:
        print(f"vehicle step {res['vehicle_step_us']} us vs bare JSBSim"
              f" {res['bare_jsbsim_step_us']} us: overhead x{res['vehicle_overhead']}"
              f" (target <= 3); in the step: JSBSim {res['jsbsim_step_in_vehicle_us']} us,"
              f" Python {res['vehicle_python_us']} us")
    if "fuzzy_speedup" in res:
        print(f"fuzzy engine vs ControlSystemSimulation: x{res['fuzzy_speedup']} (target >= 1000)")
        print("GCS tick (ms) by followers: "
              + ", ".join(f"{n}: {v}" for n, v in res["gcs_tick_ms"].items())
              + f"; growth exponent {res['gcs_growth_exponent']} (target <= 1.2)")
        print(f"MAVLink pack+parse: {res['mavlink_msgs_per_s']} msgs/s per core"
              f" (pymavlink's own: {res['mavlink_msgs_per_s_pymavlink']})")
    if "sim_realtime_factor" in res:
        ms = res["sim_ms_per_sim_s"]
        print(f"formation sim, paper scenario: x{res['sim_realtime_factor']} real time (target"
              f" >= 50; the JSBSim ceiling x{res['sim_jsbsim_alone_factor']}); per simulated"
              f" second {ms['total']} ms = vehicles {ms['vehicles']} + GCS {ms['gcs']}; the"
              f" five JSBSim f15s alone: {ms['jsbsim_alone']} ms; start-up"
              f" {res['sim_startup_s']} s")
    if "sim_command_realtime_factor" in res:
        cs = res["sim_command_s"]
        print(f"`formation sim` whole command: x{res['sim_command_realtime_factor']} real time"
              f" (target >= 25): {cs['total']} s = flight {cs['flight']} s + start-up, run"
              f" folder and report {cs['startup_and_report']} s; the cold first run (kernels"
              f" compiled) {cs['cold_total']} s" + (" (--quick: a 30 s flight)" if quick else ""))
    if "lockstep_scaling" in res:
        for n, r in res["lockstep_scaling"].items():
            print(f"lockstep, {n} aircraft: x{r['realtime_factor']} real time; per aircraft per"
                  f" simulated second {r['ms_per_aircraft_sim_s']} ms (vehicles"
                  f" {r['vehicles_ms']}, GCS {r['gcs_ms']}) against JSBSim alone"
                  f" {r['jsbsim_alone_ms']} ms" + (" (target >= 10x)" if n == 20 else ""))
    if "vehicle_realtime" in res:
        vr, vs = res["vehicle_realtime"], res["vehicle_speedup_20"]
        print(f"one vehicle process at real time: {vr['cpu_pct_of_core']} % of a core (target"
              f" <= 15); at --speedup 20: x{vs['sim_per_wall']} sim/wall,"
              f" {vs['cpu_pct_of_core']} % of a core")
        udp = res["udp_realtime_max_aircraft"]
        print(f"UDP: most aircraft in real time: {'skipped (--quick)' if udp is None else udp}"
              " (target >= 20)")
