"""The UDP launcher behind `formation run`: vehicle processes, the mission upload, linkem
proxies and the GCS process, started, watched and stopped (docs/architecture.md, "Time":
the held clocks and their common start).

1. one `formation vehicle` process per aircraft (:class:`tools.runtime.fleet.Fleet`; logs in
   the run folder), each with its simulation clock held at 0 (``--hold-clock``: the aircraft
   frozen at its initial state); the vehicles also broadcast the scenario's moving obstacles
   as ADS-B traffic;
2. the scenario's mission and fence are uploaded to the leader over MAVLink (mission protocol);
3. `formation gcs` is started as its own process on the same links and downloads the mission;
   once it says it is ready (:data:`gcs.cli.READY_PREFIX`), every vehicle's clock is started at
   one wall instant, so the flight starts as `formation sim`'s does: all clocks at t = 0
   together, the GCS guiding from the first samples. With a link profile the clocks are started
   together before the upload instead (the proxies need the epoch of simulation time when they
   start), so the mission transfer and the GCS's start are flown, as the mission transfer
   through impaired links is in `formation sim`. The GCS then flies the scenario (its progress
   lines are passed on);
4. when the GCS ends (target reached / time limit) every process is stopped; on SIGINT/SIGTERM,
   or when the GCS dies, too. A vehicle that dies is reported and the run goes on without it
   (the GCS treats its link as lost);
5. the run folder (:mod:`gcs.runfolder`) holds metrics.json, series.npz, gcs.tlog,
   vehicle<N>.log and each vehicle's stats file vehicle<N>_stats.json; metrics.json's
   ``host_stalls`` gets the vehicles' clock slips beside the GCS's.
"""

from __future__ import annotations

import json
import os
import select
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from gcs.cli import READY_PREFIX
from gcs.link import LINK_ID_UPLOADER, Link
from gcs.runfolder import METRICS_JSON, read_metrics, write_metrics
from gcs.runner import GcsError, upload_scenario, wait_for_heartbeats
from mission.endpoints import BASE_PORT, vehicle_listen, vehicle_target
from mission.protocol import MissionProtocolError
from mission.scenario import Scenario
from mission.signing import SigningKey, child_env
from mission.stopsignal import StopSignal

from tools.runtime.fleet import ROOT, Fleet, stop_process
from tools.runtime.impairment import LinkProfile, load_link_profiles

LINKEM_BASE_PORT = 15560  # linkem for sysid N listens on 15560 + N
# wall seconds from the release to the instant the vehicles' clocks start: time for each
# vehicle (polling its start line every vehicle_sim.udp.HOLD_POLL_S) to read it beforehand;
# one that reads it late (descheduled) catches up to the common instant
START_LEAD_S = 0.25



@dataclass(frozen=True)
class LaunchOptions:
    """One `formation run`: the scenario file the processes read, the controller flown, the
    APF mode (None: the scenario's), simulation time per wall time, base seed, the flight's
    duration (s; None: the scenario's end), a MAVLink forward for a watching GCS, the link
    profile (file or name), the vehicles' base port and the signing key."""

    scenario_path: str
    controller: str
    apf: str | None = None
    speedup: float = 1.0
    seed: int = 0
    duration_s: float | None = None
    forward: str | None = None
    link_profile: str | None = None
    base_port: int = BASE_PORT
    signing_key: SigningKey | None = None
    sensors: str | None = None  # every vehicle's sensor models (None: the scenario's)


def gcs_command(opts: LaunchOptions, out: Path, links: dict[int, str] | None = None) -> list[str]:
    cmd = [sys.executable, "-m", "tools.cli", "gcs", "--scenario", opts.scenario_path,
           "--controller", opts.controller, "--speedup", str(opts.speedup), "--log", str(out),
           "--seed", str(opts.seed)]
    for sysid, conn in sorted((links or {}).items()):
        cmd += ["--vehicle", f"{sysid}={conn}"]
    if opts.apf:
        cmd += ["--apf", opts.apf]
    if opts.duration_s:
        cmd += ["--duration", str(opts.duration_s)]
    if opts.forward:
        cmd += ["--forward", opts.forward]
    return cmd


def launch(opts: LaunchOptions, scenario: Scenario, out: Path) -> int:
    """Fly ``scenario`` (read from ``opts.scenario_path`` by every process) into run folder
    ``out``; progress lines go to standard output, problems to standard error. Returns the
    exit code (0: the GCS ended the flight normally)."""
    out.mkdir(parents=True, exist_ok=True)
    stop = StopSignal.install()
    base, key = opts.base_port, opts.signing_key
    fleet = Fleet(opts.scenario_path, opts.speedup, opts.seed, log_dir=out, signing_key=key,
                  sensors=opts.sensors,
                  links={ac.sysid: vehicle_listen(ac.sysid, base) for ac in scenario.aircraft},
                  hold_clock=True)
    gcs = None
    proxies: list[subprocess.Popen] = []
    code = 0
    epoch = None  # Unix time of simulation time 0, once the clocks are started
    try:
        fleet.start()
        print(f"run: {len(fleet.members)} vehicles up, clocks held at t=0: "
              + ", ".join(f"{m.sysid}@{m.link.split(':', 1)[1]}" for m in fleet.members), flush=True)
        if opts.link_profile:
            epoch = release_clocks(fleet, "before the upload, for the link proxies")
        leader = scenario.leader().sysid
        link = Link.udp(leader, vehicle_target(leader, base), signing_key=key,
                       link_id=LINK_ID_UPLOADER)
        link.start()
        try:
            wait_for_heartbeats({leader: link}, 20.0)
            upload_scenario(link, scenario)
        finally:
            link.close()
        print(f"run: mission and fence uploaded to the leader (sysid {leader})", flush=True)
        env = {**child_env(key),  # the key rides in the environment, never in argv (ps)
               "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
        proxies, gcs_links = start_linkems(opts, scenario, env, out, epoch)
        gcs_links = {ac.sysid: vehicle_target(ac.sysid, base) for ac in scenario.aircraft
                     } | gcs_links
        gcs = subprocess.Popen(gcs_command(opts, out, gcs_links), cwd=ROOT, env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               bufsize=1, start_new_session=True)
        os.set_blocking(gcs.stdout.fileno(), False)
        reported_dead: set[int] = set()
        while gcs.poll() is None:
            if stop():
                gcs.send_signal(signal.SIGTERM)
                stop.clear()
            for line in _lines(gcs):
                print(line, flush=True)
                if epoch is None and line.startswith(READY_PREFIX):
                    epoch = release_clocks(fleet, "the GCS is ready")
            for m in fleet.dead():
                if m.sysid not in reported_dead:
                    reported_dead.add(m.sysid)
                    print(f"run: vehicle {m.sysid} exited (code {m.proc.returncode}); the GCS "
                          "flies on without it", file=sys.stderr, flush=True)
            select.select([gcs.stdout], [], [], 0.1)  # a line (the GCS ready) is seen at once
        for line in _lines(gcs, final=True):
            print(line, flush=True)
        if gcs.returncode != 0:
            print(f"run: the GCS exited with code {gcs.returncode}", file=sys.stderr)
            code = 1
    except (GcsError, MissionProtocolError, RuntimeError) as exc:
        print(f"formation run: {exc}", file=sys.stderr)
        code = 1
    finally:
        if gcs is not None:
            stop_process(gcs, 10.0)  # lets it write its run folder
        for p in proxies:
            stop_process(p)
        fleet.stop()
    if (out / METRICS_JSON).exists():
        print("run: " + stalls_and_failsafes(add_vehicle_stalls(out, fleet)), flush=True)
    return code


def add_vehicle_stalls(run_dir: Path, fleet: Fleet) -> dict:
    """Add each vehicle's host stalls (from its stats file) to metrics.json's ``host_stalls``;
    returns the record. A vehicle without a stats file (it died early) is left out."""
    record = read_metrics(run_dir)
    vehicles = {}
    for m in fleet.members:
        path = fleet.stats_path(m.sysid)
        try:
            stats = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        vehicles[str(m.sysid)] = {"count": stats.get("slips", 0),
                                  "wall_s": round(stats.get("slipped_wall_s", 0.0), 4),
                                  "sim_s": round(stats.get("slipped_sim_s", 0.0), 4),
                                  # its own stalls while the GCS ran on: caught up, not slipped
                                  "alone_caught_up": stats.get("lone_stalls", 0),
                                  "alone_wall_s": round(stats.get("lone_stalled_wall_s", 0.0), 4)}
    record.setdefault("host_stalls", {})["vehicles"] = vehicles
    write_metrics(run_dir, record)
    return record


def stalls_and_failsafes(record: dict) -> str:
    """One line for the user: failsafes beside host stalls, so the two are told apart."""
    fs = record.get("failsafe_events") or []
    stalls = record.get("host_stalls") or {}
    parts = []
    if "gcs" in stalls:
        g = stalls["gcs"]
        parts.append(f"GCS {g['count']} ({g['wall_s']:.1f} s)")
    parts += [f"vehicle {s} {v['count']} ({v['wall_s']:.1f} s)"
              + (f" + {v['alone_caught_up']} alone, caught up ({v['alone_wall_s']:.1f} s)"
                 if v.get("alone_caught_up") else "")
              for s, v in sorted((stalls.get("vehicles") or {}).items(), key=lambda kv: int(kv[0]))]
    return (f"{len(fs)} failsafe events; host stalls slipped over (simulation paused with the "
            f"host): " + (", ".join(parts) if parts else "none recorded"))


def release_clocks(fleet: Fleet, why: str) -> float:
    """Start every vehicle's held clock at one instant, :data:`START_LEAD_S` from now; returns
    that instant as Unix time (the epoch of simulation time, for the link proxies)."""
    start = time.monotonic() + START_LEAD_S
    fleet.release(start)
    epoch = time.time() + (start - time.monotonic())
    print(f"run: vehicle clocks started together: {why}", flush=True)
    return epoch


def start_linkems(opts: LaunchOptions, scenario, env: dict, out: Path,
                  sim_epoch: float | None) -> tuple[list, dict[int, str]]:
    """One linkem proxy per aircraft whose profile is not clean; -> (processes, GCS links).
    With the leader's ``sim_epoch`` each proxy's clock reads simulation time, so the profile's
    outages fall where `formation sim` puts them."""
    if not opts.link_profile:
        return [], {}
    profiles = load_link_profiles(opts.link_profile)
    procs, links = [], {}
    for ac in scenario.aircraft:
        if profiles.for_sysid(ac.sysid) == LinkProfile():
            continue
        port = LINKEM_BASE_PORT + ac.sysid
        cmd = [sys.executable, "-m", "tools.cli", "linkem", "--listen", f"udpin:127.0.0.1:{port}",
               "--to", vehicle_target(ac.sysid, opts.base_port), "--profile",
               str(opts.link_profile), "--sysid", str(ac.sysid), "--seed", str(opts.seed),
               "--speedup", str(opts.speedup)]
        if sim_epoch is not None:
            cmd += ["--sim-epoch", f"{sim_epoch:.3f}"]
        log = open(out / f"linkem{ac.sysid}.log", "w")  # noqa: SIM115 - the child owns it
        procs.append(subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=log, stderr=log,
                                      start_new_session=True))
        links[ac.sysid] = f"udpout:127.0.0.1:{port}"
    if procs:
        print(f"run: link impairment ({opts.link_profile}) on sysids "
              + ", ".join(str(s) for s in links), flush=True)
    return procs, links


def _lines(proc: subprocess.Popen, final: bool = False) -> list[str]:
    """The complete lines the process has written since the last call (a line it is still
    writing waits for the next call); ``final``: everything up to its end."""
    if final:
        os.set_blocking(proc.stdout.fileno(), True)
        text = getattr(proc, "_partial_line", "") + proc.stdout.read()
        return [ln.rstrip() for ln in text.splitlines()]
    out = []
    while True:
        ln = proc.stdout.readline()
        if not ln:
            return out
        partial = getattr(proc, "_partial_line", "") + ln
        if not partial.endswith("\n"):
            proc._partial_line = partial
            return out
        proc._partial_line = ""
        out.append(partial.rstrip())
