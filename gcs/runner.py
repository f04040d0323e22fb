"""The GCS over real links: connect, learn the mission, fly it, write the run folder.

Simulation time is estimated from the vehicles' ``time_boot_ms`` (the latest sample plus the
wall time since, times the speed-up; never going backwards), so guidance runs at 50 Hz of
*simulation* time whatever ``--speedup`` the vehicles run at. A stall of the GCS process
itself slips that estimate as the vehicles slip theirs (docs/architecture.md, "Time").
"""

from __future__ import annotations

import logging
import select
import time
from dataclasses import dataclass
from typing import Callable

from mission.encoding import encode_scenario
from mission.hoststall import StallDetector, stall_bound_s
from mission.items import MISSION_TYPE_FENCE, MISSION_TYPE_MISSION
from mission.protocol import PATIENT_RETRIES, MissionClient

from .link import Link
from .runfolder import ExitStatus, RunResult

log = logging.getLogger("gcs")
# back this many guidance periods later than expected: a host stall (0.5 s of simulation time
# at 50 Hz, as the vehicles' bound for the default FS_SHORT_TIMEOUT: below it, every process
# catches up on wall time and all clocks stay in step; docs/architecture.md, "Time")
STALL_TICKS = 25
MAX_DRAIN_POLLS = 32  # polls of every link to read the backlog after a stall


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

    def slip(self, wall_s: float, floor_s: float) -> None:
        """Our process was stalled for ``wall_s``: the simulation did not run on meanwhile
        (docs/architecture.md, "Time"), so the estimate does not extrapolate across the gap,
        and what it did extrapolate before the stall was noticed is taken back down to
        ``floor_s`` (the last guidance time: the estimate never goes below it); the next
        sample re-anchors it wherever the vehicles really are."""
        self._wall_s += wall_s
        self._last_s = min(self._last_s, floor_s)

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


def wait_for_heartbeats(links: dict[int, Link], timeout_s: float) -> None:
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
            f"sysid {s} on {links[s].description}" for s in missing)))


def udp_mission_client(link: Link) -> MissionClient:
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


def upload_scenario(link: Link, scenario) -> None:
    ms = encode_scenario(scenario)
    client = udp_mission_client(link)
    client.upload(ms.mission, MISSION_TYPE_MISSION)
    client.upload(ms.fence, MISSION_TYPE_FENCE)


def download_mission(link: Link):
    client = udp_mission_client(link)
    mission = client.download(MISSION_TYPE_MISSION)
    fence = client.download(MISSION_TYPE_FENCE)
    if len(mission) <= 1:  # nothing, or the vehicle's home alone at seq 0 (docs/vehicle.md)
        raise GcsError(f"vehicle {link.sysid} stores no mission: upload one "
                       "(`formation mission upload` or `formation gcs --upload`)")
    return mission, fence


def fly_realtime(station, links: dict[int, Link], clock: SimClock, leader_sysid: int,
                 end_condition: Callable[[], ExitStatus | None], time_limit_s: float,
                 should_stop: Callable[[], bool],
                 progress: Callable[[float], None] | None = None) -> RunResult:
    """Tick the station at its guidance rate (simulation time) until an end condition.

    A host stall of this process (back later than :data:`STALL_TICKS` guidance periods, at
    least :data:`~mission.hoststall.MIN_STALL_WALL_S`, after the end of its wait plus the CPU
    time its pass took) is handled by :func:`resume_after_stall`; the count is in
    ``RunResult.extra["host_stalls"]``.
    """
    wall0 = time.monotonic()
    fds = {link.fileno(): link for link in links.values()}
    leader_tracker = station.trackers[leader_sysid]
    stalls = StallDetector(stall_bound_s(STALL_TICKS * station.period_s, clock.speedup))
    next_progress = wall0
    reason = ExitStatus.STOPPED
    started = False
    while not should_stop():
        wall, cpu = time.monotonic(), time.process_time()
        gap_s = stalls.check(wall)
        if gap_s > 0.0 and started:
            resume_after_stall(station, clock, leader_sysid, gap_s, wall)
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
                reason = ExitStatus.TIME_LIMIT
                break
        if progress is not None and wall >= next_progress:
            next_progress = wall + 1.0
            progress(now)
        wait = station.period_s / max(clock.speedup, 1e-3)
        before_wait = time.monotonic()
        if station.next_tick_s is not None and clock.started:
            wait = max(0.0, (station.next_tick_s - clock.now(before_wait)) / clock.speedup)
        wait = min(wait, 0.05)
        # back by the end of the wait plus the CPU time this pass worked (up to the bound: a
        # stall charged to us as CPU time still shows), so a slow guidance step is no stall
        stalls.expect(wall + min(time.process_time() - cpu, stalls.bound_s) + wait)
        select.select(list(fds), [], [], wait)
    extra = {"host_stalls": {"count": stalls.count, "wall_s": stalls.stalled_s,
                             "max_s": stalls.max_s}}
    return RunResult(reason, clock.now(time.monotonic()), time.monotonic() - wall0, extra)


def resume_after_stall(station, clock: SimClock, leader_sysid: int, gap_s: float,
                       wall_s: float) -> None:
    """Pick up after this process was stalled for ``gap_s`` wall seconds.

    Every process of a run may have been paused with us (the vehicles' clocks slipped too), or
    only we were (the vehicles flew on, and may have failed safe): either way the clock must not
    extrapolate across the gap (:meth:`SimClock.slip`), the backlog of telemetry is read
    before the next guidance step so that it starts from where the aircraft are (no stale
    setpoints), a link heard in that backlog is not counted lost for our own silence, and the
    TIMESYNC round trips that spanned the stall are dropped and measured again at once.
    """
    clock.slip(gap_s, station.last_tick_s())
    backlog = station.read_backlog(clock.now(wall_s), MAX_DRAIN_POLLS)
    st = station.trackers[leader_sysid].state
    if st is not None:
        clock.observe(st.t_s, wall_s)
    now = clock.now(wall_s)
    station.resume(now, backlog)
    log.info("host stall of %.2f s: clock slipped, guidance resumes at t=%.2f s", gap_s, now)
