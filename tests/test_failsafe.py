"""GCS-link failsafe (docs/vehicle.md): hold course after FS_SHORT_TIMEOUT, RTL after FS_LONG_TIMEOUT."""

from tests.lockstep import Lockstep
from mission.modes import Mode


def _stream_then_stop(ls: Lockstep, seconds: float):
    k = {"n": 0}

    def each(ls):
        if k["n"] % 6 == 0:
            ls.send(ls.attitude_target(0.0, ls.vehicle.trim.alpha_rad, ls.vehicle.trim.thrust))
        k["n"] += 1

    ls.run(seconds, each)


def _mode_changes(ls: Lockstep):
    return [(t, text) for t, text in ls.vehicle.events if "ailsafe" in text]


def test_short_then_long_failsafe_and_explicit_guided_ends_it():
    ls = Lockstep()
    _stream_then_stop(ls, 5.0)
    t_stop = ls.vehicle.failsafe.last_setpoint_s
    seen = {}

    def watch(ls):
        m = ls.vehicle.mode
        if m not in seen:
            seen[m] = ls.t

    ls.run(25.0, watch)
    short = ls.vehicle.settings.failsafe.short_timeout_s
    long_ = ls.vehicle.settings.failsafe.long_timeout_s
    assert Mode.CRUISE in seen and seen[Mode.CRUISE] - t_stop <= short + 0.2
    assert seen[Mode.CRUISE] - t_stop >= short - 0.02
    assert Mode.RTL in seen and abs(seen[Mode.RTL] - t_stop - long_) <= 0.2
    events = _mode_changes(ls)
    assert len(events) == 2 and "hold_course" in events[0][1] and "rtl" in events[1][1]
    statustexts = [m.text for m in ls.client.of_type("STATUSTEXT")]
    assert any("hold_course" in t for t in statustexts) and any("rtl" in t for t in statustexts)
    # RTL altitude is stacked by sysid
    assert ls.vehicle.autopilot.hold.h_m == ls.vehicle.rtl_alt_m()
    # fresh setpoints alone do not end it ...
    _stream_then_stop(ls, 2.0)
    assert ls.vehicle.mode == Mode.RTL
    assert ls.vehicle.counters["setpoint_not_guided"] > 0
    # ... an explicit GUIDED does
    ls.set_mode(Mode.GUIDED)
    _stream_then_stop(ls, 2.0)
    assert ls.vehicle.mode == Mode.GUIDED
    acks = [a for a in ls.client.of_type("COMMAND_ACK") if a.command == 176]
    assert acks and acks[-1].result == 0


def test_no_failsafe_before_first_setpoint():
    ls = Lockstep()
    ls.run(5.0)
    assert ls.vehicle.mode == Mode.GUIDED
    assert not _mode_changes(ls)


def test_hold_course_keeps_heading_altitude_speed():
    ls = Lockstep()
    _stream_then_stop(ls, 3.0)
    s0 = ls.state()
    course0, alt0 = s0.course_rad, s0.alt_m
    ls.run(15.0)
    s = ls.state()
    assert ls.vehicle.mode == Mode.CRUISE
    assert abs(s.course_rad - course0) < 0.01
    assert abs(s.alt_m - alt0) < 20.0
    assert abs(s.tas_m_s - 200.0) < 5.0
