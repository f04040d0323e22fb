"""Host stalls (docs/architecture.md, "Time"): the vehicle's pacing slips its clock over a stall
of its own process instead of fast-forwarding, while a GCS that stops while the vehicle runs
still trips the failsafe; the GCS's clock and TIMESYNC offsets follow. No wall clock: the pacing
loop runs on an injected clock whose sleeps jump it forward."""

from __future__ import annotations

import pytest

from gcs.link import CLOCK_STEP_S, LinkHealth
from gcs.runner import SimClock
from mission.flightmech import euler_to_quaternion
from mission.hoststall import MIN_STALL_WALL_S, StallDetector, stall_bound_s
from tests.lockstep import Client, mavlink2
from mission.modes import Mode
from vehicle_sim.config import load_settings
from vehicle_sim.udp import STALL_FRACTION_OF_FS, hold_clock, parse_start_line, run_realtime
from vehicle_sim.vehicle import Vehicle, VehicleSpec

SETPOINT_PERIOD_S = 0.1  # the test GCS's setpoint interval (wall = simulation at speedup 1)


class FakeHost:
    """The wall clock, one vehicle's socket and a GCS sending a setpoint every 0.1 s of its own
    running time. ``stalls``: (wall start, seconds, who) with who = "all" (every process paused:
    the wall clock jumps under the vehicle's loop and the GCS sends nothing meanwhile) or "gcs"
    (only the GCS stopped: the vehicle's clock runs on)."""

    def __init__(self, stalls=(), lag=()):
        self.now_s = 100.0
        self.stalls = list(stalls)
        self.lag = list(lag)  # (wall start, seconds): the vehicle wakes up late by that much
        self.client = Client()
        self.vehicle = Vehicle(VehicleSpec(sysid=1), load_settings(), self.client.feed)
        self.vehicle.start()
        self.sock = object()
        self.sent = 0
        self.next_setpoint_s = self.now_s
        self.inbox: list[bytes] = []
        self.setpoints_sent_at: list[float] = []  # vehicle simulation time of each

    def clock(self) -> float:
        return self.now_s

    def wait(self, sock, timeout_s: float) -> bool:
        end = self.now_s + timeout_s + 1e-7
        for start, seconds, who in list(self.stalls):
            if start <= end and who == "all":
                self.stalls.remove((start, seconds, who))
                end += seconds
                self.next_setpoint_s = max(self.next_setpoint_s, end)
                # a TIMESYNC request that reached the socket as the host paused
                self.inbox.append(self.client.pack(mavlink2.MAVLink_timesync_message(0, 12345)))
                self.timesync_at_resume_s = self.vehicle.t_s
        for start, seconds in list(self.lag):
            if start <= end:
                self.lag.remove((start, seconds))
                end += seconds
        self.now_s = end
        if self.now_s >= self.next_setpoint_s:
            if not any(s <= self.now_s < s + d for s, d, who in self.stalls if who == "gcs"):
                self.inbox.append(self._setpoint())
                self.setpoints_sent_at.append(self.vehicle.t_s)
            self.next_setpoint_s = self.now_s + SETPOINT_PERIOD_S
        return bool(self.inbox)

    def _setpoint(self) -> bytes:
        trim = self.vehicle.trim
        q = euler_to_quaternion(0.0, trim.alpha_rad, 0.0)
        return self.client.pack(mavlink2.MAVLink_set_attitude_target_message(
            0, 1, 1, 0b111, list(q), 0.0, 0.0, 0.0, trim.thrust))

    # the transport's side of the interface run_realtime uses
    def receive(self):
        out = [(frame, ("127.0.0.1", 14550)) for frame in self.inbox]
        self.inbox.clear()
        for start, seconds, who in list(self.stalls):
            if start <= self.now_s and who == "handling":  # paused while handling them
                self.stalls.remove((start, seconds, who))
                self.now_s += seconds
                self.next_setpoint_s = max(self.next_setpoint_s, self.now_s)
        return out

    def add_peer(self, addr) -> None:
        pass

    def run(self, wall_s: float, speedup: float = 1.0):
        end = self.now_s + wall_s
        return run_realtime(self.vehicle, self, speedup, lambda: self.now_s >= end,
                            clock=self.clock, wait=self.wait)


def _failsafes(vehicle) -> list[tuple[float, str]]:
    return [(t, text) for t, text in vehicle.events if "ailsafe" in text]


def test_stall_detector_counts_only_lateness_beyond_its_bound():
    d = StallDetector(bound_s=0.1)
    assert d.check(5.0) == 0.0  # nothing expected yet
    d.expect(1.0)
    assert d.check(1.09) == 0.0
    d.expect(2.0)
    assert d.check(3.5) == pytest.approx(1.5)
    d.expect(4.0)
    assert d.check(4.2) == pytest.approx(0.2)
    assert (d.count, d.stalled_s, d.max_s) == (2, pytest.approx(1.7), pytest.approx(1.5))
    assert stall_bound_s(0.1, 1.0) == pytest.approx(0.1)
    assert stall_bound_s(0.1, 20.0) == MIN_STALL_WALL_S  # never scheduler jitter


@pytest.mark.parametrize("speedup", [1.0, 5.0])
def test_whole_host_stall_slips_the_clock_without_failsafe(speedup):
    host = FakeHost(stalls=[(102.0, 3.0, "all")])
    stats = host.run(6.0, speedup)
    assert _failsafes(host.vehicle) == []
    assert host.vehicle.mode == Mode.GUIDED
    assert stats.slips == 1
    assert stats.slipped_wall_s == pytest.approx(3.0, abs=0.02)
    assert stats.slipped_sim_s == pytest.approx(3.0 * speedup, abs=0.02 * speedup)
    assert stats.sim_s == pytest.approx((stats.wall_s - stats.slipped_wall_s) * speedup,
                                        abs=2 * host.vehicle.plant.dt_s)
    assert any("Host stall 3.00s" in text for _, text in host.vehicle.events)
    # answered on the slipped clock: no stall's worth of offset for the GCS
    reply = [m for m in host.client.of_type("TIMESYNC") if m.ts1 == 12345]
    assert len(reply) == 1
    assert reply[0].tc1 * 1e-9 == pytest.approx(host.timesync_at_resume_s,
                                                abs=2 * host.vehicle.plant.dt_s)
    debug = [m for m in host.client.of_type("STATUSTEXT") if "Host stall" in m.text]
    assert len(debug) == 1 and debug[0].severity == 7  # MAV_SEVERITY_DEBUG


def test_a_stall_while_handling_datagrams_is_slipped_too():
    host = FakeHost(stalls=[(102.0, 3.0, "handling")])
    stats = host.run(6.0)
    assert _failsafes(host.vehicle) == []
    assert stats.slips == 1 and stats.slipped_wall_s == pytest.approx(3.0, abs=0.02)


def test_small_lateness_is_caught_up_not_slipped():
    dt = 1.0 / 120.0
    bound_s = STALL_FRACTION_OF_FS * load_settings().failsafe.short_timeout_s
    host = FakeHost(lag=[(101.0, 0.9 * bound_s), (102.0, 0.03)])  # e.g. descheduled: 0.45 s
    stats = host.run(3.0)
    assert stats.slips == 0 and stats.slipped_wall_s == 0.0
    assert _failsafes(host.vehicle) == []
    assert stats.sim_s == pytest.approx(stats.wall_s, abs=2 * dt)
    assert stats.lagging_steps > 0


def test_a_gcs_stopped_alone_still_trips_the_failsafe_on_time():
    host = FakeHost(stalls=[(102.0, 3.0, "gcs")])
    stats = host.run(6.0)
    assert stats.slips == 0
    events = _failsafes(host.vehicle)
    assert len(events) == 1 and "hold_course" in events[0][1]
    last = max(t for t in host.setpoints_sent_at if t < events[0][0])
    short = host.vehicle.settings.failsafe.short_timeout_s
    assert short <= events[0][0] - last <= short + 2 * host.vehicle.plant.dt_s


def test_sim_clock_does_not_extrapolate_across_its_own_stall():
    clock = SimClock(speedup=2.0)
    clock.observe(10.0, wall_s=1000.0)
    assert clock.now(1000.5) == pytest.approx(11.0)
    # every process paused for 3 s: the leader's next sample is just after its last one
    clock.slip(3.0, floor_s=10.98)
    assert clock.now(1003.6) == pytest.approx(11.2)
    clock.observe(11.25, wall_s=1003.6)
    assert clock.now(1003.6) == pytest.approx(11.25)
    # only we stalled: the leader flew on; its sample takes the estimate forward
    clock.slip(3.0, floor_s=11.24)
    clock.observe(17.5, wall_s=1006.7)
    assert clock.now(1006.7) == pytest.approx(17.5)
    # the stall was noticed late (we extrapolated 1 s across it before): taken back to the
    # last guidance time, never below it
    clock.observe(20.0, wall_s=1010.0)
    assert clock.now(1011.0) == pytest.approx(22.0)
    clock.slip(0.4, floor_s=21.5)
    assert clock.now(1011.0) == pytest.approx(21.5)
    clock.observe(21.0, wall_s=1011.0)  # an older sample moves nothing
    assert clock.now(1011.0) == pytest.approx(21.5)


def _reply(h: LinkHealth, sent_s: float, rtt_s: float, offset_s: float) -> bool:
    ts1 = h.timesync_request(sent_s)
    tc1 = int((sent_s + 0.5 * rtt_s + offset_s) * 1e9)
    return h.timesync_reply(ts1, tc1, sent_s + rtt_s)


def test_timesync_offsets_restart_after_a_stall_or_a_clock_step():
    h = LinkHealth()
    for k in range(10):
        assert _reply(h, 10.0 + k, 0.001, 0.2)
    assert h.clock_offset_s == pytest.approx(0.2, abs=1e-6)
    # a request open across our stall is not a measurement
    ts1 = h.timesync_request(20.0)
    h.host_stalled()
    assert not h.timesync_reply(ts1, int(23e9), 23.0)
    # after it, the first reply over a short round trip starts the offsets afresh: the
    # vehicle slipped by its own measure of the stall, a few ms from ours
    assert _reply(h, 24.0, 0.2, 0.3)  # too slow to trust
    assert h.clock_steps == 0
    assert _reply(h, 24.5, 0.001, 0.204)
    assert h.clock_offset_s == pytest.approx(0.204, abs=1e-6) and h.clock_steps == 1
    # without a stall a few ms is measurement noise, kept in the median
    for k in range(4):
        assert _reply(h, 25.0 + k, 0.001, 0.2 + 0.001 * k)
    assert h.clock_steps == 1 and len(h.clock_offsets_s) == 5
    # a clock that slipped by more than CLOCK_STEP_S (a vehicle alone): restarted at once ...
    assert _reply(h, 30.0, 0.001, 0.2 - 3 * CLOCK_STEP_S)
    assert h.clock_offset_s == pytest.approx(0.2 - 3 * CLOCK_STEP_S, abs=1e-6)
    # ... but not by a slow round trip, whose offset is uncertain by half of it: nor does it
    # count in the median (a vehicle that answered 150 ms late moved the leader's track 30 m)
    assert _reply(h, 31.0, 0.4, 0.5)
    assert h.clock_steps == 2 and len(h.clock_offsets_s) == 1
    assert h.clock_offset_s == pytest.approx(0.2 - 3 * CLOCK_STEP_S, abs=1e-6)
    # on a link whose usual round trip is long (100 ms each way), its replies are offsets
    slow = LinkHealth()
    for k in range(5):
        assert _reply(slow, 10.0 + k, 0.2 + 0.01 * k, 0.1)
    assert len(slow.clock_offsets_s) == 5


class HeldHost:
    """An injected wall clock and socket for a held start: what a client sends is queued and
    handed over at the next wait; the launcher's start line arrives at ``release_at_s`` and
    names the instant ``start_at_s``."""

    def __init__(self, release_at_s: float, start_at_s: float):
        self.now_s = 100.0
        self.release_at_s, self.start_at_s = release_at_s, start_at_s
        self.client = Client()
        self.vehicle = Vehicle(VehicleSpec(sysid=1), load_settings(), self.client.feed)
        self.vehicle.start()
        self.sock = object()
        self.sent = 0
        self.inbox: list[bytes] = []

    def clock(self) -> float:
        return self.now_s

    def wait(self, sock, timeout_s: float) -> bool:
        self.now_s += timeout_s + 1e-7
        return bool(self.inbox)

    def receive(self):
        out = [(frame, ("127.0.0.1", 14550)) for frame in self.inbox]
        self.inbox.clear()
        return out

    def add_peer(self, addr) -> None:
        pass

    def release(self):
        return self.start_at_s if self.now_s >= self.release_at_s else None


def test_held_clock_answers_but_does_not_fly_until_the_common_start_instant():
    """--hold-clock: the plant stays at t = 0 while the vehicle answers (TIMESYNC at t = 0, the
    mission protocol) and heartbeats on wall time, with no position telemetry; the clock then
    starts at the instant the start line names (in the future here), not when it was read."""
    host = HeldHost(release_at_s=103.0, start_at_s=103.25)
    host.inbox.append(host.client.pack(mavlink2.MAVLink_timesync_message(0, 777)))
    host.inbox.append(host.client.pack(mavlink2.MAVLink_mission_request_list_message(1, 1, 0)))
    start = hold_clock(host.vehicle, host, host.release, lambda: False, clock=host.clock,
                       wait=host.wait)
    assert start == 103.25
    assert host.vehicle.t_s == 0.0
    assert len(host.client.of_type("HEARTBEAT")) == 3  # at 100, 101, 102 s of wall time
    assert host.client.of_type("GLOBAL_POSITION_INT") == []
    (ts,) = [m for m in host.client.of_type("TIMESYNC") if m.ts1 == 777]
    assert ts.tc1 == 1  # t = 0 (1 ns: a zero tc1 would read as a request)
    assert host.client.of_type("MISSION_COUNT")
    stats = run_realtime(host.vehicle, host, 1.0, lambda: host.now_s >= 105.25,
                         clock=host.clock, wait=host.wait, start_wall_s=start)
    assert host.vehicle.t_s == pytest.approx(2.0, abs=2 * host.vehicle.plant.dt_s)
    assert stats.slips == 0
    first = min(m.time_boot_ms for m in host.client.of_type("GLOBAL_POSITION_INT"))
    assert first <= 1000 * 2 * host.vehicle.plant.dt_s


def test_start_line_parsing():
    assert parse_start_line("start 123.5") == 123.5
    assert parse_start_line("start", clock=lambda: 7.0) == 7.0
    assert parse_start_line("go") is None
    assert parse_start_line("start soon") is None
    assert parse_start_line("start nan") is None


def test_a_late_guidance_tick_steps_the_controllers_by_the_periods_that_passed():
    """A GCS descheduled for 80 ms ticks once for 5 periods: its controllers step 0.1 s, not
    0.02 s; lockstep's ticks (plant steps 1/60 or 1/40 s apart) are one period each; a gap
    past the runner's stall bound counts as that bound."""
    from gcs.timing import MAX_STEP_PERIODS, StepTimer

    step = StepTimer(0.02).step_s
    assert step(10.0) == pytest.approx(0.02)
    assert step(10.0 + 1 / 60) == pytest.approx(0.02)
    assert step(10.0 + 1 / 60 + 1 / 40) == pytest.approx(0.02)
    t = 10.0 + 1 / 60 + 1 / 40
    assert step(t + 0.097) == pytest.approx(0.1)
    assert step(t + 0.097 + 3.0) == pytest.approx(MAX_STEP_PERIODS * 0.02)


class LoneHost(FakeHost):
    """The vehicle's process is descheduled for ``seconds`` at wall time ``start``. With
    ``gcs_ran`` the GCS runs on meanwhile: its setpoints (every 0.1 s) arrive during the gap,
    stamped by the kernel (``stamped``); without, the whole host was paused and the GCS's first
    setpoint arrives as it resumes, at the gap's end."""

    def __init__(self, start: float, seconds: float, gcs_ran: bool = True, stamped: bool = True):
        super().__init__()
        self.lone = [(start, seconds)]
        self.gcs_ran, self.stamped = gcs_ran, stamped
        self.arrivals_s: list = []
        self.pending: list = []  # (arrival wall time, frame)

    def wait(self, sock, timeout_s: float) -> bool:
        end = self.now_s + timeout_s + 1e-7
        for start, seconds in list(self.lone):
            if start <= end:
                self.lone.remove((start, seconds))
                t = end
                while self.gcs_ran and t < end + seconds:
                    self.pending.append((t, self._setpoint()))
                    t += SETPOINT_PERIOD_S
                end += seconds
                self.next_setpoint_s = end
        self.now_s = end
        if self.now_s >= self.next_setpoint_s:
            self.pending.append((self.now_s, self._setpoint()))
            self.setpoints_sent_at.append(self.vehicle.t_s)
            self.next_setpoint_s = self.now_s + SETPOINT_PERIOD_S
        return bool(self.pending)

    def receive(self):
        out = [(frame, ("127.0.0.1", 14550)) for _, frame in self.pending]
        self.arrivals_s = [a if self.stamped else None for a, _ in self.pending]
        self.pending.clear()
        return out


def test_a_stall_of_the_vehicle_alone_is_caught_up_while_the_host_s_is_slipped():
    """0.8 s descheduled while the GCS's setpoints kept arriving: the others' clocks ran on, so
    the vehicle catches up (no slip, its clock stays on wall time, no failsafe); the same gap
    with nothing arriving meanwhile (the host paused), or without arrival stamps, is slipped."""
    dt = 1.0 / 120.0
    alone = LoneHost(102.0, 0.8)
    stats = alone.run(5.0)
    assert (stats.slips, stats.lone_stalls) == (0, 1)
    assert stats.lone_stalled_wall_s == pytest.approx(0.8, abs=0.02)
    assert stats.sim_s == pytest.approx(stats.wall_s, abs=2 * dt)
    assert _failsafes(alone.vehicle) == []
    assert any("the GCS ran on" in text for _, text in alone.vehicle.events)
    for host in (LoneHost(102.0, 0.8, gcs_ran=False), LoneHost(102.0, 0.8, stamped=False)):
        stats = host.run(5.0)
        assert (stats.slips, stats.lone_stalls) == (1, 0)
        assert stats.sim_s == pytest.approx(stats.wall_s - 0.8, abs=0.02)
    # longer than FS_SHORT_TIMEOUT: what arrived meanwhile is handled as the catch-up reaches
    # the time it arrived at, so the setpoints keep the failsafe quiet through the burst
    long = LoneHost(102.0, 2.0)
    stats = long.run(5.0)
    assert (stats.slips, stats.lone_stalls) == (0, 1)
    assert stats.sim_s == pytest.approx(stats.wall_s, abs=2 * dt)
    assert _failsafes(long.vehicle) == []
