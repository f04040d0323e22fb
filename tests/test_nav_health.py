"""The ground station on degraded navigation data (gcs/nav_health.py, the tracker's filter and
jump gate in gcs/state.py): a station fed synthetic MAVLink (no vehicles, no wall clock).

The fake fleet flies north at 200 m/s, the followers exactly in their column slots; each
vehicle sends GLOBAL_POSITION_INT and ATTITUDE at 50 Hz, GPS_RAW_INT and EKF_STATUS_REPORT at
5 Hz, whose content a test changes to inject a glitch, a fix loss or a position jump.
"""

import math

import numpy as np
import pytest

from gcs.build import build_station
from gcs.link import Link
from gcs.nav_health import NavHealth, noise_of, safe_course_command
from gcs.obstacles import aircraft_obstacles, min_surface_distance
from gcs.state import MeasurementNoise, StateTracker
from mission.encoding import encode_scenario
from mission.framing import mavlink2
from mission.geodesy import GeoOrigin
from mission.modes import Mode
from mission.scenario import as_scenario

QUICK = "config/missions/quick_trio.yaml"
GOOD_FLAGS = (mavlink2.EKF_ATTITUDE | mavlink2.EKF_VELOCITY_HORIZ | mavlink2.EKF_VELOCITY_VERT
              | mavlink2.EKF_POS_HORIZ_REL | mavlink2.EKF_POS_HORIZ_ABS
              | mavlink2.EKF_POS_VERT_ABS | mavlink2.EKF_PRED_POS_HORIZ_REL
              | mavlink2.EKF_PRED_POS_HORIZ_ABS)
SPEED = 200.0
ALPHA = 0.04  # the fake aircraft's alpha (= pitch: level flight)


def _euler_roll(q) -> float:
    w, x, y, z = q
    return math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))


class Fleet:
    """The station under test and the fake vehicles feeding it."""

    def __init__(self, feed_nav: bool = True):
        self.scenario = as_scenario(QUICK)
        self.origin = self.scenario.origin
        self.ids = [a.sysid for a in self.scenario.aircraft]
        self.sent = {s: [] for s in self.ids}
        self._rx = {s: mavlink2.MAVLink(None) for s in self.ids}
        self.links = {s: Link.in_memory(s, lambda f, s=s: self._sent(s, f)) for s in self.ids}
        self._tx = {s: mavlink2.MAVLink(None, s, 1) for s in self.ids}
        ms = encode_scenario(self.scenario)
        self.st = build_station(self.scenario, "affc", "off", links=self.links,
                                mission=ms.mission, fence=ms.fence)
        self.slots = self.scenario.formations[self.scenario.initial_formation].slots
        self.feed_nav = feed_nav
        # what each vehicle reports (tests change these)
        self.fix_type = {s: mavlink2.GPS_FIX_TYPE_3D_FIX for s in self.ids}
        self.h_acc_mm = {s: 0 for s in self.ids}
        self.ekf_flags = {s: GOOD_FLAGS for s in self.ids}
        self.pos_ratio = {s: 0.0 for s in self.ids}
        self.offset_m = {s: (0.0, 0.0) for s in self.ids}  # added to the reported position
        self.send_gps = {s: True for s in self.ids}
        self.t_s = 0.0
        self.st.request_streams(0.0)

    def _sent(self, sysid, frame):
        for m in self._rx[sysid].parse_buffer(frame) or []:
            self.sent[sysid].append(m)

    def _send(self, sysid, msg):
        self.links[sysid].transport.feed(bytes(msg.pack(self._tx[sysid])))

    def truth(self, sysid, t_s):
        """(x, y, h) of ``sysid`` at ``t_s``: the leader from (0, 0, 3000) north, followers at
        their initial column slots."""
        x, y, h = SPEED * t_s, 0.0, 3000.0
        if sysid in self.slots:
            x, y, h = x + self.slots[sysid].dx_m, y + self.slots[sysid].dy_m, \
                h + self.slots[sysid].dh_m
        return x, y, h

    def _telemetry(self, t_s):
        ms = int(round(t_s * 1000))
        every_200ms = ms % 200 == 0
        for s in self.ids:
            x, y, h = self.truth(s, t_s)
            ox, oy = self.offset_m[s]
            lat, lon, alt = self.origin.to_geodetic(x + ox, y + oy, h)
            if ms % 1000 == 0:
                self._send(s, mavlink2.MAVLink_heartbeat_message(1, 3, 0, Mode.GUIDED, 4, 3))
                self._send(s, mavlink2.MAVLink_vfr_hud_message(SPEED, SPEED, 0, 60, alt, 0.0))
            self._send(s, mavlink2.MAVLink_global_position_int_message(
                ms, round(lat * 1e7), round(lon * 1e7), round(alt * 1000), round(h * 1000),
                round(SPEED * 100), 0, 0, 0))
            self._send(s, mavlink2.MAVLink_attitude_message(ms, 0.0, ALPHA, 0.0, 0.0, 0.0, 0.0))
            if self.feed_nav and every_200ms:
                if self.send_gps[s]:
                    self._send(s, mavlink2.MAVLink_gps_raw_int_message(
                        ms * 1000, self.fix_type[s], round(lat * 1e7), round(lon * 1e7),
                        round(alt * 1000), 100, 100, round(SPEED * 100), 0, 16, round(alt * 1000),
                        self.h_acc_mm[s], self.h_acc_mm[s], 0, 0, 0))
                self._send(s, mavlink2.MAVLink_ekf_status_report_message(
                    self.ekf_flags[s], 0.0, self.pos_ratio[s], 0.0, 0.0, 0.0, 0.0))

    def fly_to(self, t_end_s):
        while self.t_s < t_end_s - 1e-9:
            self._telemetry(self.t_s)
            self.st.tick(self.t_s)
            self.t_s = round(self.t_s + 0.02, 6)

    def events(self, text):
        return [(t, e) for t, e in self.st.events if text in e]

    def setpoints(self, sysid):
        return [m for m in self.sent[sysid] if m.get_type() == "SET_ATTITUDE_TARGET"]


def test_the_station_asks_for_the_navigation_reports():
    fl = Fleet()
    for s in fl.ids:
        asks = {int(m.param1): m.param2 for m in fl.sent[s] if m.get_type() == "COMMAND_LONG"
                and m.command == mavlink2.MAV_CMD_SET_MESSAGE_INTERVAL}
        rate = fl.st.cfg.nav_report_rate_hz
        assert asks[mavlink2.MAVLINK_MSG_ID_GPS_RAW_INT] == pytest.approx(1e6 / rate)
        assert asks[mavlink2.MAVLINK_MSG_ID_EKF_STATUS_REPORT] == pytest.approx(1e6 / rate)


def test_a_glitch_holds_the_follower_on_a_safe_course_until_it_recovers():
    fl = Fleet()
    st = fl.st
    fl.fly_to(10.0)
    assert 2 in st.engagement.engaged and not st.nav_holds and not st.nav.records()
    fl.ekf_flags[2] = GOOD_FLAGS | mavlink2.EKF_GPS_GLITCHING
    fl.pos_ratio[2] = 1.6  # the position innovations rejected
    fl.fly_to(11.0)
    assert st.nav.degraded(2) and 2 in st.nav_holds and 2 not in st.engagement.engaged
    (t_deg, text), = fl.events("2: navigation degraded")
    assert 10.0 <= t_deg <= 11.0 and "gps_glitch" in text and "test_ratio" in text
    assert fl.events("2: held on a safe course")
    i = st.follower_ids.index(2)
    assert np.isnan(st.last_errors[i]).all()  # the controller leaves its row alone
    assert np.isfinite(st.last_errors[st.follower_ids.index(3)]).all()  # 3 flies on
    # the safe course: wings level, the thrust it had, the setpoint along its yaw (track)
    n_before = len(fl.setpoints(2))
    fl.fly_to(15.0)
    held = fl.setpoints(2)[n_before:]
    assert len(held) >= 150  # still commanded at 50 Hz
    cmd = st.last_commands[2]
    hold = st.nav_holds[2]
    assert cmd.mu_rad == 0.0 and cmd.thrust == hold.thrust
    f = st.trackers[2].predict(st.last_tick_s())
    assert cmd == safe_course_command(f, hold, st.trim.alpha_1g_rad, st.leader.speed_m_s,
                                      st.cfg.leader)
    assert all(abs(_euler_roll(m.q)) < 1e-6 for m in held)
    # cleared: healthy again only after recovery_s
    fl.ekf_flags[2], fl.pos_ratio[2] = GOOD_FLAGS, 0.0
    t_clear = 15.0
    fl.fly_to(t_clear + st.cfg.nav.recovery_s - 0.3)
    assert st.nav.degraded(2) and 2 in st.nav_holds
    fl.fly_to(t_clear + st.cfg.nav.recovery_s + 0.5)
    assert not st.nav.degraded(2) and 2 not in st.nav_holds
    assert 2 in st.engagement.engaged and np.isfinite(st.last_errors[i]).all()
    (t_rec, _), = fl.events("2: navigation recovered")
    assert t_clear + st.cfg.nav.recovery_s <= t_rec <= t_clear + st.cfg.nav.recovery_s + 0.3
    rec = st.nav.records()["2"]
    assert len(rec) == 1 and rec[0]["start_s"] == t_deg and rec[0]["end_s"] == t_rec
    assert set(rec[0]["reasons"]) == {"gps_glitch", "test_ratio"}


def test_the_rejoin_after_a_hold_is_bumpless_near_the_slot():
    """Taken over again near its slot (the fake follower never left it), the first command
    is the alpha / bank / thrust it flies (gcs/engagement.py)."""
    fl = Fleet()
    st = fl.st
    fl.fly_to(8.0)
    fl.fix_type[2] = mavlink2.GPS_FIX_TYPE_NO_FIX
    fl.fly_to(10.0)
    fl.fix_type[2] = mavlink2.GPS_FIX_TYPE_3D_FIX
    hold = st.nav_holds[2]
    while 2 in st.nav_holds:
        fl.fly_to(fl.t_s + 0.02)
    cmd = st.last_commands[2]
    f = st.trackers[2].predict(st.last_tick_s())
    assert cmd.alpha_rad == pytest.approx(f.alpha_rad, abs=2e-3)
    assert cmd.mu_rad == pytest.approx(f.mu_rad, abs=2e-3)
    assert cmd.thrust == pytest.approx(hold.thrust, abs=2e-3)


def test_a_fix_loss_is_marked_within_two_seconds():
    fl = Fleet()
    fl.fly_to(10.0)
    fl.fix_type[3] = mavlink2.GPS_FIX_TYPE_NO_FIX
    fl.fly_to(12.0)
    (t_deg, text), = fl.events("3: navigation degraded")
    assert 10.0 <= t_deg <= 12.0 and "no_fix" in text
    assert 3 in fl.st.nav_holds and 2 not in fl.st.nav_holds


def test_reports_that_stop_while_the_position_still_arrives_are_stale():
    fl = Fleet()
    fl.fly_to(10.0)
    fl.send_gps[3] = False
    timeout = fl.st.cfg.nav.report_timeout_s
    fl.fly_to(10.0 + timeout - 0.5)
    assert not fl.st.nav.degraded(3)
    fl.fly_to(10.0 + timeout + 0.5)
    assert fl.st.nav.degraded(3) and "reports_stale" in fl.events("3: navigation degraded")[0][1]


def test_a_50_m_position_jump_is_degraded_at_its_sample():
    fl = Fleet()
    st = fl.st
    fl.fly_to(10.0)
    fl.offset_m[3] = (0.0, 50.0)  # the estimate jumps 50 m east (an EKF reset to a glitch)
    fl.fly_to(10.04)
    assert st.trackers[3].jumps == 1 and st.nav.degraded(3)
    (t_deg, text), = fl.events("3: navigation degraded")
    assert t_deg == pytest.approx(10.0) and "position_jump" in text and "50.0 m" in text
    fl.fly_to(10.0 + st.cfg.nav.recovery_s + 0.5)  # steady at its new position: recovered
    assert not st.nav.degraded(3) and st.trackers[3].jumps == 1
    assert st.nav.records()["3"][0]["reasons"] == ["position_jump"]


def test_a_degraded_leader_is_logged_and_the_followers_keep_formation():
    fl = Fleet()
    st = fl.st
    fl.fly_to(10.0)
    fl.ekf_flags[1] = GOOD_FLAGS | mavlink2.EKF_GPS_GLITCHING
    fl.fly_to(12.0)
    assert st.nav.degraded(1) and fl.events("leader 1: navigation degraded")
    assert not st.nav_holds and np.isfinite(st.last_errors).all()
    assert st.nav.margin_m(1) == 0.0  # no wider threat: the formation flies on its estimate
    assert {2, 3} <= st.engagement.engaged
    assert st.nav.records()["1"][0]["end_s"] is None  # still degraded


def test_ideal_navigation_data_changes_nothing():
    """GPS_RAW_INT with h_acc = 0 and a sound EKF_STATUS_REPORT: the setpoints are the ones a
    station that never heard them sends, bit for bit, and nothing is logged."""
    a, b = Fleet(feed_nav=True), Fleet(feed_nav=False)
    a.fly_to(12.0)
    b.fly_to(12.0)
    for s in a.ids:
        sa = [(m.time_boot_ms, tuple(m.q), m.thrust) for m in a.setpoints(s)]
        sb = [(m.time_boot_ms, tuple(m.q), m.thrust) for m in b.setpoints(s)]
        assert sa and sa == sb, s
        assert a.st.trackers[s].noise is None and a.st.trackers[s]._kf is None
    assert a.st.nav.records() == {} and not a.events("navigation")
    assert all(a.st.nav.margin_m(s) == 0.0 for s in a.ids)


# -- the tracker ---------------------------------------------------------------------------
ORIGIN = GeoOrigin(31.2, 121.5, 0.0)


def _gpi(t_ms, x, y, h, vn, ve, vd):
    lat, lon, alt = ORIGIN.to_geodetic(x, y, h)
    return mavlink2.MAVLink_global_position_int_message(
        t_ms, round(lat * 1e7), round(lon * 1e7), round(alt * 1000), round(h * 1000),
        round(vn * 100), round(ve * 100), round(vd * 100), 0)


def _att(t_ms):
    return mavlink2.MAVLink_attitude_message(t_ms, 0.0, ALPHA, 0.0, 0.0, 0.0, 0.0)


def test_with_no_reported_accuracy_the_tracker_is_a_pass_through():
    tr = StateTracker(2, ORIGIN)
    msg = _gpi(1000, 1234.5, -321.0, 3000.0, 200.0, 3.0, -1.0)
    tr.on_message(msg)
    tr.on_message(_att(1000))
    s = tr.state
    x, y, h = ORIGIN.to_local(msg.lat * 1e-7, msg.lon * 1e-7, msg.alt * 1e-3)
    assert (s.x_m, s.y_m, s.h_m) == (x, y, h)
    off = ORIGIN.north_offset_rad(msg.lat * 1e-7, msg.lon * 1e-7)
    c, sn = math.cos(off), math.sin(off)
    assert (s.vn_m_s, s.ve_m_s, s.vd_m_s) == (c * 200.0 - sn * 3.0, sn * 200.0 + c * 3.0, -1.0)


def test_the_filter_reduces_the_noise_of_a_straight_track():
    rng = np.random.default_rng(7)
    sigma_h, sigma_v, sigma_vel = 1.5, 2.0, 0.1
    tr = StateTracker(2, ORIGIN)
    tr.noise = MeasurementNoise(sigma_h, sigma_v, sigma_vel, sigma_h * math.sqrt(2), sigma_v)
    raw_err, filt_err, raw_v, filt_v = [], [], [], []
    for k in range(1500):  # 30 s at 50 Hz, 200 m/s north, 3 m/s east, climbing 1 m/s
        t = k * 0.02
        truth = (200.0 * t, 3.0 * t, 3000.0 + t)
        e = rng.normal(0.0, [sigma_h, sigma_h, sigma_v])
        ev = rng.normal(0.0, sigma_vel, 3)
        meas = np.add(truth, e)
        tr.on_message(_gpi(k * 20, *meas, 200.0 + ev[0], 3.0 + ev[1], -1.0 + ev[2]))
        tr.on_message(_att(k * 20))
        s = tr.state
        if k >= 250:  # after the filter's start
            raw_err.append(e)
            filt_err.append((s.x_m - truth[0], s.y_m - truth[1], s.h_m - truth[2]))
            raw_v.append(ev[:2])
            filt_v.append((s.vn_m_s - 200.0, s.ve_m_s - 3.0))
    rms = lambda a: float(np.sqrt(np.mean(np.square(a))))  # noqa: E731
    assert tr.jumps == 0
    assert rms(filt_err) < 0.5 * rms(raw_err)
    assert rms(filt_v) < rms(raw_v)


def test_a_jump_restarts_the_filter_at_the_new_position():
    tr = StateTracker(2, ORIGIN)
    tr.noise = MeasurementNoise(1.0, 1.0, 0.1, 1.4, 1.0)
    for k in range(100):
        y = 0.0 if k < 50 else 50.0
        tr.on_message(_gpi(k * 20, 200.0 * k * 0.02, y, 3000.0, 200.0, 0.0, 0.0))
        tr.on_message(_att(k * 20))
    assert tr.jumps == 1 and tr.last_jump.t_s == pytest.approx(1.0)
    assert tr.last_jump.distance_m == pytest.approx(50.0, abs=0.5) and not tr.last_jump.vertical
    assert tr.state.y_m == pytest.approx(50.0, abs=0.1)


def test_the_jump_gate_grows_with_the_reported_accuracy_and_the_gap():
    tr = StateTracker(2, ORIGIN)
    tr.on_message(_gpi(0, 0.0, 0.0, 3000.0, 200.0, 0.0, 0.0))
    tr.on_message(_att(0))
    tr.on_message(_gpi(20, 4.0, 25.0, 3000.0, 200.0, 0.0, 0.0))  # 25 m off at 20 ms: a jump
    assert tr.jumps == 1
    tr2 = StateTracker(2, ORIGIN)
    tr2.noise = MeasurementNoise(3.5, 3.5, 0.1, 5.0, 5.0)  # 5 m accuracy: gate 20 + 25 m
    tr2.on_message(_gpi(0, 0.0, 0.0, 3000.0, 200.0, 0.0, 0.0))
    tr2.on_message(_att(0))
    tr2.on_message(_gpi(20, 4.0, 25.0, 3000.0, 200.0, 0.0, 0.0))
    assert tr2.jumps == 0
    tr3 = StateTracker(2, ORIGIN)  # 25 m after a 1 s gap: within a 10-g manoeuvre
    tr3.on_message(_gpi(0, 0.0, 0.0, 3000.0, 200.0, 0.0, 0.0))
    tr3.on_message(_att(0))
    tr3.on_message(_gpi(1000, 200.0, 25.0, 3000.0, 200.0, 0.0, 0.0))
    assert tr3.jumps == 0


def test_noise_from_gps_raw_int():
    def gps(fix, h_acc, v_acc, vel_acc):
        return mavlink2.MAVLink_gps_raw_int_message(0, fix, 0, 0, 0, 100, 100, 0, 0, 16, 0,
                                                    h_acc, v_acc, vel_acc, 0, 0)
    assert noise_of(gps(6, 0, 0, 0)) is None  # ideal sensors / no accuracy reported
    assert noise_of(gps(1, 2000, 3000, 100)) is None  # no fix: nothing to filter with
    n = noise_of(gps(3, 2000, 3000, 150))
    assert n.pos_h_m == pytest.approx(2.0 / math.sqrt(2)) and n.pos_v_m == 3.0
    assert n.vel_m_s == pytest.approx(0.15) and n.h_acc_m == 2.0


def test_health_hysteresis_and_intervals():
    events = []
    h = NavHealth(2, Fleet().st.cfg.nav, lambda t, e: events.append((t, e)))
    good = mavlink2.MAVLink_ekf_status_report_message(GOOD_FLAGS, 0.2, 0.3, 0.1, 0, 0, 0)
    bad = mavlink2.MAVLink_ekf_status_report_message(GOOD_FLAGS & ~mavlink2.EKF_POS_HORIZ_ABS,
                                                     0.2, 0.3, 0.1, 0, 0, 0)
    h.on_ekf_status(good, 1.0)
    assert not h.update(1.0)
    h.on_ekf_status(bad, 2.0)
    assert h.degraded and h.reasons == {"ekf_no_pos_abs"}
    h.on_ekf_status(good, 3.0)
    h.on_ekf_status(bad, 4.0)  # a relapse restarts the wait
    h.on_ekf_status(good, 5.0)
    assert h.update(7.9) and not h.update(8.0)
    assert [e for _, e in events] == ["2: navigation degraded (ekf_no_pos_abs)",
                                      "2: navigation recovered"]
    assert [i.record() for i in h.intervals] == [
        {"start_s": 2.0, "end_s": 8.0, "reasons": ["ekf_no_pos_abs"]}]


# -- the avoidance ------------------------------------------------------------------------
def test_a_degraded_follower_is_a_wider_threat_in_the_avoidance():
    fl = Fleet()
    st = fl.st
    fl.fly_to(5.0)
    fl.ekf_flags[2] = GOOD_FLAGS | mavlink2.EKF_GPS_GLITCHING
    fl.fly_to(6.0)
    t = st.last_tick_s()
    leader = st._predict_leader(t)
    snap = st._snapshot(t, leader, st.knowledge.formation_at(t), st.leader.follow_route(
        leader, st.turns.at(st.knowledge.formation_at(t), st.leader.speed_m_s, leader.h_m)
    ).reference)
    assert snap.nav_margin_m == {2: st.cfg.nav.degraded_margin_m} and snap.nav_held == {2}
    assert snap.guided == (False, True)
    from gcs.avoider import StationScene
    sc = StationScene(st.knowledge, 30.0, 60.0, 0.7, 0.002).scene(snap)
    radius = dict(zip(sc.sys_ids, sc.aircraft_radius_m))
    assert radius == {1: 0.0, 2: st.cfg.nav.degraded_margin_m, 3: 0.0}
    # as an obstacle its threat surface is that much nearer to the others
    pos = np.array([[0.0, 0.0, 3000.0], [0.0, 400.0, 3000.0]])
    point = aircraft_obstacles(pos, np.zeros((2, 3)))
    wide = aircraft_obstacles(pos, np.zeros((2, 3)), radius_m=np.array([0.0, 150.0]))
    d_point = min_surface_distance(pos[:1], point)[0, 1]
    d_wide = min_surface_distance(pos[:1], wide)[0, 1]
    assert d_point == pytest.approx(400.0) and d_wide == pytest.approx(250.0)


def test_the_filter_follows_a_steady_turn_without_lag():
    """In a 3 deg/s turn the filter's mean is carried along the turn (the measured yaw rate),
    so its error stays the noise's, not a lag behind the turn."""
    rng = np.random.default_rng(11)
    w, v, bank = math.radians(3.0), 200.0, math.atan(200.0 * math.radians(3.0) / 9.80665)
    tr = StateTracker(2, ORIGIN)
    tr.noise = MeasurementNoise(1.5, 2.0, 0.1, 1.5 * math.sqrt(2), 2.0)
    r = v / w
    raw_err, filt_err = [], []
    for k in range(1500):
        t = k * 0.02
        chi = w * t
        truth = np.array([r * math.sin(chi), r * (1.0 - math.cos(chi)), 3000.0])
        e = rng.normal(0.0, [1.5, 1.5, 2.0])
        ev = rng.normal(0.0, 0.1, 2)
        tr.on_message(_gpi(k * 20, *(truth + e), v * math.cos(chi) + ev[0],
                           v * math.sin(chi) + ev[1], 0.0))
        q, rr = math.sin(bank) * w, math.cos(bank) * w  # body rates of the level turn
        tr.on_message(mavlink2.MAVLink_attitude_message(k * 20, bank, ALPHA, chi, 0.0, q, rr))
        s = tr.state
        if k >= 250:
            raw_err.append(e[:2])
            filt_err.append((s.x_m - truth[0], s.y_m - truth[1]))
    filt_err = np.array(filt_err)
    assert tr.jumps == 0
    assert np.sqrt(np.mean(filt_err ** 2)) < 0.5 * np.sqrt(np.mean(np.square(raw_err)))
    assert np.all(np.abs(filt_err.mean(axis=0)) < 0.3)  # no lag towards the turn's outside


def test_the_filter_ignores_a_sample_older_than_its_own():
    tr = StateTracker(2, ORIGIN)
    tr.noise = MeasurementNoise(1.0, 1.0, 0.1, 1.4, 1.0)
    for k in range(50):
        tr.on_message(_gpi(k * 20, 4.0 * k, 0.0, 3000.0, 200.0, 0.0, 0.0))
        tr.on_message(_att(k * 20))
    s = tr.state
    tr.on_message(_gpi(960, 4.0 * 48, 0.0, 3000.0, 200.0, 0.0, 0.0))  # a reordered one
    assert tr.state.t_s == s.t_s and tr.state.x_m == s.x_m and tr.jumps == 0


def test_the_safe_course_closes_an_altitude_error_with_the_leaders_flight_path_law():
    """The held follower's flight-path command is the leader's altitude law: a climb angle
    atan2(dh, V tau), not a rate in m/s taken for an angle (1 m off would then ask ~5 degrees)."""
    from gcs.config import load_gcs_config
    from gcs.nav_health import SafeHold
    from gcs.state import AircraftState
    from mission.pathlaw import altitude_gamma_rad

    lcfg = load_gcs_config().leader
    f = AircraftState(5, 0.0, 0.0, 0.0, 3000.0, SPEED, 0.0, 0.0, 0.0, ALPHA, 0.0, SPEED, 0.0,
                      0.0, ALPHA, 0.0, 0.0)
    for dh_m in (1.0, -1.0, 30.0):
        cmd = safe_course_command(f, SafeHold(3000.0 + dh_m, 0.3), ALPHA, SPEED, lcfg)
        gamma_c = altitude_gamma_rad(dh_m, SPEED, lcfg.altitude_time_constant_s)
        assert cmd.alpha_rad == pytest.approx(ALPHA + lcfg.k_gamma * gamma_c)
        assert abs(cmd.alpha_rad - ALPHA) < math.radians(lcfg.max_gamma_deg) * lcfg.k_gamma
    small = safe_course_command(f, SafeHold(3001.0, 0.3), ALPHA, SPEED, lcfg)
    assert abs(small.alpha_rad - ALPHA) < math.radians(0.1)  # 1 m asks a few hundredths of a degree
