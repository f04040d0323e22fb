"""The GCS over real links: connect, learn the mission, fly it, write the run folder.

Simulation time is estimated from the vehicles' ``time_boot_ms`` (the latest sample plus the
wall time since, times the speed-up; never going backwards), so guidance runs at 50 Hz of
*simulation* time whatever ``--speedup`` the vehicles run at.
"""

from __future__ import annotations

import json
import logging
import os
import select
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from mission.encoding import encode_scenario
from mission.items import MISSION_TYPE_FENCE, MISSION_TYPE_MISSION
from mission.protocol import PATIENT_RETRIES, MissionClient

from .link import UdpLink
from .metrics import compute_metrics

log = logging.getLogger("gcs")


class GcsError(RuntimeError):
    """Something the user must fix (no vehicle answering, no mission stored...)."""


@dataclass
class SimClock:
    """Simulation time estimated from telemetry timestamps (s)."""

    speedup: float = 1.0
    latency_s: float = 0.0  # estimated one-way delay of the samples (simulation seconds)
    _t_boot_s: float | None = None
    _wall_s: float = 0.0
    _last_s: float = 0.0

    def observe(self, t_boot_s: float, wall_s: float) -> None:
        if self._t_boot_s is None or t_boot_s >= self._t_boot_s:
            self._t_boot_s, self._wall_s = t_boot_s, wall_s

    @property
    def started(self) -> bool:
        return self._t_boot_s is not None

    def now(self, wall_s: float) -> float:
        if self._t_boot_s is None:
            return 0.0
        t = self._t_boot_s + self.latency_s + (wall_s - self._wall_s) * self.speedup
        self._last_s = max(self._last_s, t)
        return self._last_s


def wait_for_heartbeats(links: dict[int, UdpLink], timeout_s: float) -> None:
    """Send GCS heartbeats until every vehicle has answered; GcsError naming the silent ones."""
    from mission.framing import mavlink2

    end = time.monotonic() + timeout_s
    seen: set[int] = set()
    while time.monotonic() < end and len(seen) < len(links):
        for sysid, link in links.items():
            link.send(mavlink2.MAVLink_heartbeat_message(
                mavlink2.MAV_TYPE_GCS, mavlink2.MAV_AUTOPILOT_INVALID, 0, 0, 0, 3))
        deadline = time.monotonic() + 0.3
        while time.monotonic() < deadline:
            for sysid, link in links.items():
                for m in link.poll(0.0):
                    if m.get_type() == "HEARTBEAT":
                        seen.add(sysid)
            time.sleep(0.02)
    missing = sorted(set(links) - seen)
    if missing:
        raise GcsError("no heartbeat within %.0f s from %s" % (timeout_s, ", ".join(
            f"sysid {s} on {links[s].conn_str}" for s in missing)))


def udp_mission_client(link: UdpLink) -> MissionClient:
    inbox: list = []

    def recv(timeout_s: float):
        end = time.monotonic() + timeout_s
        while True:
            if inbox:
                return inbox.pop(0)
            inbox.extend(m for m in link.poll(0.0) if m.get_type().startswith("MISSION"))
            if inbox:
                continue
            left = end - time.monotonic()
            if left <= 0:
                return None
            select.select([link.fileno()], [], [], min(left, 0.05))

    return MissionClient(link.send, recv, time.monotonic, target_system=link.sysid, own_sysid=255,
                         retries=PATIENT_RETRIES)


def upload_scenario(link: UdpLink, scenario) -> None:
    ms = encode_scenario(scenario)
    client = udp_mission_client(link)
    client.upload(ms.mission, MISSION_TYPE_MISSION)
    client.upload(ms.fence, MISSION_TYPE_FENCE)


def download_mission(link: UdpLink):
    client = udp_mission_client(link)
    mission = client.download(MISSION_TYPE_MISSION)
    fence = client.download(MISSION_TYPE_FENCE)
    if not mission:
        raise GcsError(f"vehicle {link.sysid} stores no mission: upload one "
                       "(`formation mission upload` or `formation gcs --upload`)")
    return mission, fence


@dataclass
class RunResult:
    end_reason: str
    sim_time_s: float
    wall_time_s: float
    extra: dict = field(default_factory=dict)


def fly_realtime(station, links: dict[int, UdpLink], clock: SimClock, leader_sysid: int,
                 end_condition: Callable[[], str | None], time_limit_s: float,
                 should_stop: Callable[[], bool],
                 progress: Callable[[float], None] | None = None) -> RunResult:
    """Tick the station at its guidance rate (simulation time) until an end condition."""
    wall0 = time.monotonic()
    fds = {link.fileno(): link for link in links.values()}
    leader_tracker = station.trackers[leader_sysid]
    next_progress = wall0
    reason = "stopped"
    started = False
    while not should_stop():
        wall = time.monotonic()
        station.ingest(clock.now(wall))
        st = leader_tracker.state
        if st is not None:
            clock.observe(st.t_s, wall)
        # the latest sample is a one-way latency old: lead the estimate by RTT/2 (TIMESYNC)
        rtt_ms = station.links[leader_sysid].health.rtt_ms_median()
        clock.latency_s = 0.5e-3 * rtt_ms if rtt_ms is not None else 0.0
        now = clock.now(wall)
        if clock.started and not started:
            started = True  # messages so far were stamped before the clock ran
            station.restart_link_clocks(now)
        station.tick(now)
        if clock.started:
            r = end_condition()
            if r:
                reason = r
                break
            if now >= time_limit_s:
                reason = "time_limit"
                break
        if progress is not None and wall >= next_progress:
            next_progress = wall + 1.0
            progress(now)
        wait = station.period_s / max(clock.speedup, 1e-3)
        if station.next_tick_s is not None and clock.started:
            wait = max(0.0, (station.next_tick_s - clock.now(time.monotonic())) / clock.speedup)
        select.select(list(fds), [], [], min(wait, 0.05))
    return RunResult(reason, clock.now(time.monotonic()), time.monotonic() - wall0)


def write_json_atomic(path: Path, data: dict) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".json.tmp")
    with os.fdopen(fd, "w") as f:
        json.dump(data, f, indent=2, sort_keys=False)
        f.write("\n")
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)


def _rounded(obj, digits: int = 4):
    if isinstance(obj, float):
        return round(obj, digits)
    if isinstance(obj, dict):
        return {k: _rounded(v, digits) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_rounded(v, digits) for v in obj]
    return obj


def metrics_record(scenario, controller: str, mode: str, seed: int, result: RunResult,
                   series: dict, station, failsafes: list[dict] | None = None) -> dict:
    """metrics.json's content. ``failsafes``: the vehicles' own record where known (sim);
    by default the failsafes the GCS saw (mode changes to CRUISE/RTL it did not command)."""
    m = compute_metrics(series, scenario)
    links = {}
    for sysid, link in station.links.items():
        h = link.health
        links[str(sysid)] = {"sent": h.sent, "received": h.received,
                             "loss_pct": round(h.loss_pct, 3), "rtt_ms_median": h.rtt_ms_median()}
    failsafes = station.failsafes if failsafes is None else failsafes
    return _rounded({"scenario": scenario.name, "controller": controller, "mode": mode,
                     "seed": seed, "sim_time_s": result.sim_time_s,
                     "wall_time_s": result.wall_time_s, "end_reason": result.end_reason, **m,
                     "failsafe_events": failsafes, "links": links})
