"""The ground station's core: links in, guidance at 50 Hz of simulation time, setpoints out.

Transport- and clock-agnostic: ``tick(now_s)`` is called with the current simulation-time
estimate by the UDP runner (:mod:`gcs.runner`) or by the lockstep runner (``formation sim``).

Each guidance tick (once a second also a heartbeat, TIMESYNC and the link-health policy of
:mod:`gcs.link_policy`: lost links, the leader-loss safe hold, vehicles held in GUIDED):
1. ingest: every link's messages into the state trackers (:mod:`gcs.state`), the navigation
   health (:mod:`gcs.nav_health`: GPS_RAW_INT, EKF_STATUS_REPORT, the trackers' position
   jumps), the link policy and the traffic;
2. the leader's route (:meth:`gcs.leader.LeaderGuidance.follow_route`): legs and planned turns
   advanced to the leader's predicted state, the line it flies this step;
3. snapshot: every state predicted to the tick, the formation in force, that line, the slots'
   frame on it (:mod:`gcs.formation_frame`), the traffic (:class:`gcs.snapshot.FormationSnapshot`);
4. avoidance, on its grid of simulation time (:class:`gcs.timing.FixedGrid`): the leader's
   course and altitude bias and the slot shifts (:mod:`gcs.avoider`), the shifts flown
   towards the asked ones as trajectories the aircraft can fly (:mod:`gcs.shift_shaper`);
5. the leader's loops (:meth:`gcs.leader.LeaderGuidance.update`) give its (alpha_c, mu_c, T_c);
6. slots: each follower's slot error (desired - current, in the formation's frame: the
   leader's reference course, :mod:`gcs.formation_frame`) and the
   speed / flight-path / track / bank differences form the error matrix E, one row per
   follower, with its rates and feed-forward (:mod:`gcs.slot_errors`); followers (re)joining
   are taken over (:mod:`gcs.engagement`);
7. controller: one vectorised call for every follower (:mod:`gcs.controllers`);
8. setpoints: every (alpha_c, mu_c, T_c) as SET_ATTITUDE_TARGET (:mod:`gcs.setpoints`); a
   follower whose navigation is degraded is held on a safe course instead (wings level at the
   altitude and thrust it had, along its track: :func:`gcs.nav_health.safe_course_command`),
   a wider threat in the avoidance, and is taken over again (:mod:`gcs.engagement`) once its
   navigation has recovered;
9. record (:mod:`gcs.recorder`).
"""

from __future__ import annotations

import logging
import math
from collections import Counter
from dataclasses import dataclass, replace

import numpy as np

from mission.failsafe_event import FailsafeEvent
from mission.framing import mavlink2
from mission.geodesy import GeoOrigin

from .avoider import AvoidanceBias
from .config import GcsConfig
from .engagement import Engagement
from .formation_frame import FormationFrame, FrameTracker
from .formation_turns import FormationTurnLimits
from .type_trims import TypeTrims
from .leader import LeaderGuidance, WindCommand
from .leader_ride import leader_ride
from .link_policy import LinkSupervisor
from .mission_knowledge import MissionKnowledge
from .nav_health import NavMonitor, SafeHold, noise_of, safe_course_command
from .setpoints import attitude_target
from .shift_shaper import ShiftLimitSet, ShiftShaper
from .slot_errors import N_ERRORS, AlphaTrim, error_rows
from .snapshot import FormationSnapshot, LeaderReference, SlotArrays, Traffic
from .state import AircraftState, StateTracker
from .timing import FixedGrid, StepTimer

log = logging.getLogger("gcs")
MAX_TRAFFIC = 256  # ADS-B targets tracked
MAX_EVENTS = 2000  # events kept (the oldest half dropped beyond)


@dataclass(frozen=True)
class Backlog:
    """What a host stall's backlog held: the vehicles ``heard`` in it."""

    heard: frozenset[int]


class GroundStation:
    """The formation's ground station (module doc); built by :func:`gcs.build.build_station`.

    ``links``: sysid -> :class:`gcs.link.Link`; ``controller``: the formation controller
    (:mod:`gcs.controllers`); ``avoidance``: None or an :class:`gcs.avoider.Avoider`, whose
    ``update(snapshot)`` returns the leader's course and altitude bias and the slot shifts; ``recorder``: None or a :class:`gcs.recorder.Recorder`; ``tap``:
    None or callable(msg, sysid, incoming, t_s) given every message read or sent (the tlog,
    the forwarder to an external GCS).
    """

    def __init__(self, cfg: GcsConfig, origin: GeoOrigin, leader_sysid: int,
                 knowledge: MissionKnowledge, links: dict, controller, avoidance=None,
                 recorder=None, *, tap=None, models: dict[int, str] | None = None):
        self.cfg = cfg
        self.origin = origin
        self.leader_sysid = leader_sysid
        self.knowledge = knowledge
        self.links = links
        self.follower_ids = tuple(s for s in knowledge.followers if s in links)
        self.controller = controller
        self.avoidance = avoidance
        self.recorder = recorder
        self.tap = tap
        self.trackers = {sysid: StateTracker(sysid, origin, cfg.nav) for sysid in links}
        self.leader = LeaderGuidance(cfg.leader, knowledge.route, knowledge.speed_m_s)
        self.period_s = 1.0 / cfg.guidance_rate_hz
        self.next_tick_s: float | None = None
        self.ticks = 0
        self.traffic: dict[int, Traffic] = {}  # by ICAO address
        self.last_errors = np.zeros((len(self.follower_ids), N_ERRORS))
        self.last_commands: dict[int, WindCommand] = {}
        self.events: list[tuple[float, str]] = []
        self.counters: Counter[str] = Counter()  # inputs ignored, by reason
        self._asked = None  # the avoidance's last output, held between its evaluations
        self._bias = None  # ...with its slot shifts as flown (gcs/shift_shaper.py)
        self.shifts = ShiftShaper(len(self.follower_ids))
        self._shift_limits: ShiftLimitSet | None = None
        self.frame = FrameTracker(math.radians(cfg.leader.max_bank_deg))
        self.avoidance_grid = FixedGrid(1.0 / cfg.avoidance_rate_hz)
        self.steps = StepTimer(self.period_s)
        self.trim = AlphaTrim(cfg.trim_filter_s)
        # each aircraft's JSBSim type (default f15): the formation flies the most limited
        # member's envelope, and a follower of another type than the leader's its own trims
        self.trims = TypeTrims(models or {}, leader_sysid, self.follower_ids)
        self.turns = FormationTurnLimits(cfg.formation_turns, self.trims.envelope,
                                         math.radians(cfg.leader.max_bank_deg),
                                         knowledge.formations, self.follower_ids)
        self.engagement = Engagement(controller, self.follower_ids, knowledge.formations,
                                     cfg.bumpless_max_error_m)
        self.reported_thrust: dict[int, float] = {}  # VFR_HUD throttle of each vehicle, 0..1
        self.links_policy = LinkSupervisor(cfg, links, leader_sysid, self.follower_ids,
                                           self._event, self.engagement.release)
        self.nav = NavMonitor(links, cfg.nav, self._event, leader_sysid)
        self.nav_holds: dict[int, SafeHold] = {}  # followers held on a safe course, by sysid
        self._leader_nav_degraded = False

    @property
    def status(self) -> dict:
        """Each vehicle's :class:`gcs.link_policy.VehicleStatus`, by sysid."""
        return self.links_policy.status

    @property
    def failsafes(self) -> list[FailsafeEvent]:
        """The vehicles' failsafes, decoded from the STATUSTEXTs they sent."""
        return self.links_policy.failsafes

    @property
    def holding(self) -> bool:
        """Followers in safe hold because the leader is lost."""
        return self.links_policy.holding

    # -- input ------------------------------------------------------------------------------
    def ingest(self, now_s: float) -> None:
        for sysid, link in self.links.items():
            for msg in link.poll(now_s):
                if self.tap is not None:
                    self.tap(msg, sysid, True, now_s)
                self._on_message(sysid, msg, now_s)

    def _on_message(self, sysid: int, msg, now_s: float) -> None:
        kind = msg.get_type()
        if kind == "GLOBAL_POSITION_INT":
            tr = self.trackers[sysid]
            jumps = tr.jumps
            tr.on_message(msg)
            if tr.jumps != jumps:
                self.nav.vehicles[sysid].on_jump(tr.last_jump, now_s)
        elif kind == "ATTITUDE":
            self.trackers[sysid].on_message(msg)
        elif kind == "GPS_RAW_INT":
            self.nav.vehicles[sysid].on_gps_raw(msg, now_s)
            self.trackers[sysid].noise = noise_of(msg)
        elif kind == "EKF_STATUS_REPORT":
            self.nav.vehicles[sysid].on_ekf_status(msg, now_s)
        elif kind == "HEARTBEAT":
            self.links_policy.on_mode(sysid, msg.custom_mode, now_s)
        elif kind == "VFR_HUD":
            if 0 <= msg.throttle <= 100:
                self.reported_thrust[sysid] = msg.throttle / 100.0
            else:
                self.counters["vfr_hud_bad_throttle"] += 1
        elif kind == "ADSB_VEHICLE":
            self._on_adsb(msg, sysid)
        elif kind == "STATUSTEXT":
            self._event(now_s, f"{sysid}: {msg.text}")
            self.links_policy.on_statustext(sysid, msg.text)
        elif kind == "TIMESYNC" and msg.tc1 != 0:
            # only a reply to one of our own open requests counts (not another GCS's, nor one
            # sent before our clock started: its round trip would span the clock's jump)
            if not self.links[sysid].health.timesync_reply(msg.ts1, msg.tc1, now_s):
                self.counters["timesync_unmatched"] += 1

    def _on_adsb(self, msg, sysid: int) -> None:
        if not (msg.flags & mavlink2.ADSB_FLAGS_VALID_COORDS):
            return
        x, y, h = self.origin.to_local(msg.lat * 1e-7, msg.lon * 1e-7, msg.altitude * 1e-3)
        hdg = math.radians(msg.heading * 0.01)
        v = msg.hor_velocity * 0.01
        # stamped on the sender's own clock (its latest sample), not the leader's: each vehicle
        # process places the traffic at its own time, and their clocks differ by their start
        # (docs/architecture.md, "Time")
        sender = self.trackers[sysid].state
        t = sender.t_s if sender is not None else 0.0
        self.traffic[msg.ICAO_address] = Traffic(msg.ICAO_address, t, x, y, h, v * math.cos(hdg),
                                                 v * math.sin(hdg),
                                                 self.cfg.traffic_radius_m(msg.emitter_type))
        if len(self.traffic) > MAX_TRAFFIC:  # a flood of ICAO addresses: keep the freshest
            for icao, _ in sorted(self.traffic.items(), key=lambda kv: kv[1].t_s)[:-MAX_TRAFFIC]:
                del self.traffic[icao]

    def _event(self, t_s: float, text: str) -> None:
        self.events.append((t_s, text))
        if len(self.events) > MAX_EVENTS:  # bounded under a STATUSTEXT flood
            del self.events[: MAX_EVENTS // 2]

    # -- link management ----------------------------------------------------------------------
    def request_streams(self, now_s: float) -> None:
        interval_us = 1e6 / self.cfg.telemetry_rate_hz
        for sysid, link in self.links.items():
            for mid in (mavlink2.MAVLINK_MSG_ID_ATTITUDE, mavlink2.MAVLINK_MSG_ID_GLOBAL_POSITION_INT):
                link.send(mavlink2.MAVLink_command_long_message(
                    sysid, 1, mavlink2.MAV_CMD_SET_MESSAGE_INTERVAL, 0, mid, interval_us, 0, 0, 0,
                    0, 0))
            for mid in (mavlink2.MAVLINK_MSG_ID_GPS_RAW_INT,
                        mavlink2.MAVLINK_MSG_ID_EKF_STATUS_REPORT):  # the navigation health
                link.send(mavlink2.MAVLink_command_long_message(
                    sysid, 1, mavlink2.MAV_CMD_SET_MESSAGE_INTERVAL, 0, mid,
                    1e6 / self.cfg.nav_report_rate_hz, 0, 0, 0, 0, 0))
            for name in self.cfg.unused_streams:
                link.send(mavlink2.MAVLink_command_long_message(
                    sysid, 1, mavlink2.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                    getattr(mavlink2, f"MAVLINK_MSG_ID_{name}"), -1, 0, 0, 0, 0, 0))
            self.status[sysid].stream_request_s = now_s

    def heartbeat(self, now_s: float) -> None:
        """GCS heartbeat and a TIMESYNC request (RTT and clock offset) on every link, 1 Hz."""
        for link in self.links.values():
            link.send(mavlink2.MAVLink_heartbeat_message(
                mavlink2.MAV_TYPE_GCS, mavlink2.MAV_AUTOPILOT_INVALID, 0, 0,
                mavlink2.MAV_STATE_ACTIVE, 3))
            link.send(mavlink2.MAVLink_timesync_message(0, link.health.timesync_request(now_s)))

    def restart_link_clocks(self, now_s: float) -> None:
        """Count every link as heard at ``now_s`` (when the simulation clock starts)."""
        for link in self.links.values():
            link.health.restart_clock()
            if link.health.last_heartbeat_s is not None:
                link.health.last_heartbeat_s = now_s
            if link.health.last_message_s is not None:
                link.health.last_message_s = now_s

    # -- host stalls (gcs.runner.resume_after_stall) -----------------------------------------
    def last_tick_s(self) -> float:
        """The simulation time (s) of the last guidance tick (0 before the first)."""
        return self.next_tick_s - self.period_s if self.next_tick_s is not None else 0.0

    def read_backlog(self, now_s: float, max_polls: int) -> Backlog:
        """After a host stall of this process: drop the TIMESYNC round trips that spanned it
        and read the telemetry that queued meanwhile (at most ``max_polls`` polls of every
        link, stamped ``now_s``), before the next guidance step."""
        received = {sid: link.health.received for sid, link in self.links.items()}
        for link in self.links.values():
            link.health.host_stalled()
        for _ in range(max_polls):
            counts = {sid: link.health.received for sid, link in self.links.items()}
            self.ingest(now_s)
            if all(link.health.received == counts[sid] for sid, link in self.links.items()):
                break
        heard = frozenset(sid for sid, link in self.links.items()
                          if link.health.received != received[sid])
        return Backlog(heard)

    def resume(self, now_s: float, backlog: Backlog) -> None:
        """Guidance resumes at ``now_s`` (s) after the stall whose ``backlog`` was read: a link
        heard in it is not lost for our own silence (a failsafe reported in it carries the
        vehicle's own time), and TIMESYNC is measured again at once."""
        for sid in backlog.heard:
            self.links[sid].health.last_message_s = now_s
        self.heartbeat(now_s)  # with a TIMESYNC request on every link

    # -- guidance -----------------------------------------------------------------------------
    def tick(self, now_s: float) -> bool:
        """Ingest telemetry; run one guidance step if one is due. True if it ran."""
        self.ingest(now_s)
        if self.next_tick_s is None:
            self.next_tick_s = now_s
        if now_s + 1e-9 < self.next_tick_s:
            return False
        self.next_tick_s += self.period_s
        if self.next_tick_s < now_s:  # fell behind (e.g. paused): do not burst
            self.next_tick_s = now_s + self.period_s
        if self.ticks % int(max(1, round(self.cfg.guidance_rate_hz))) == 0:
            self.heartbeat(now_s)
            self.links_policy.check(now_s)
        self.ticks += 1
        self._nav_update(now_s)
        self._guidance(now_s)
        return True

    def _nav_update(self, now_s: float) -> None:
        """Every vehicle's navigation health at ``now_s``; followers held on a safe course
        while theirs is degraded (taken over afresh when it recovers)."""
        for sid, h in self.nav.vehicles.items():
            last = self.links[sid].health.last_message_s
            h.update(now_s, last is not None and now_s - last <= 1.0)
        for sid in self.follower_ids:
            degraded = self.nav.degraded(sid)
            if degraded and sid not in self.nav_holds:
                s = self.trackers[sid].predict(now_s)
                if s is None:
                    continue
                self.nav_holds[sid] = SafeHold(s.h_m, self._thrust_flown(sid))
                self.engagement.release(sid)
                self._event(now_s, f"{sid}: held on a safe course (navigation degraded)")
            elif not degraded and sid in self.nav_holds:
                del self.nav_holds[sid]
                self._event(now_s, f"{sid}: rejoins its slot (navigation recovered)")
        lh = self.nav.vehicles[self.leader_sysid]
        if lh.degraded != self._leader_nav_degraded:
            self._leader_nav_degraded = lh.degraded
            self._event(now_s, f"leader {self.leader_sysid}: navigation "
                        + ("degraded: followers keep formation on its estimate" if lh.degraded
                           else "recovered"))

    def _predict_leader(self, t: float) -> AircraftState | None:
        """The leader's state predicted to ``t`` (s); None until it has been heard."""
        lt = self.trackers[self.leader_sysid]
        lt.clock_offset_s = self.links[self.leader_sysid].health.clock_offset_s
        return lt.predict(t)

    def _snapshot(self, t: float, leader: AircraftState, fid: int,
                  reference: LeaderReference,
                  frame: FormationFrame | None = None) -> FormationSnapshot:
        """Every state predicted to ``t`` (s) beside the ``leader``'s, the formation ``fid``
        in force, the line the leader flies this step (``reference``), the slots' ``frame``
        (None: the leader's track) and the traffic."""
        for sid, link in self.links.items():  # each vehicle's clock, mapped onto ours
            self.trackers[sid].clock_offset_s = link.health.clock_offset_s
        states = {sid: (leader if sid == self.leader_sysid else self.trackers[sid].predict(t))
                  for sid in self.links}
        ids = self.follower_ids
        fs = tuple(states[s] for s in ids)
        held = self.nav_holds
        guided = tuple(f is not None and not self.status[s].lost and s not in held
                       for s, f in zip(ids, fs))
        margins = {}
        for sid in self.links:
            m = self.nav.margin_m(sid)
            if m > 0.0:
                margins[sid] = m
        return FormationSnapshot(
            t, leader, states, ids, fs, guided, fid,
            SlotArrays.of(self.knowledge.formations[fid], ids), reference,
            tuple(self.traffic.values()), margins, frozenset(held), frame)

    def _guidance(self, t: float) -> None:
        """One guidance step at ``t`` (s): the leader's route, the snapshot, avoidance, slots,
        controller, setpoints, record."""
        leader = self._predict_leader(t)
        if leader is None:
            return
        if not self.leader.engaged:
            if self.leader_sysid not in self.reported_thrust:
                return  # its throttle not heard yet: it holds its course until then
            self.leader.handover(leader, self.reported_thrust[self.leader_sysid])
        fid = self.knowledge.formation_at(t)
        limits = self.turns.at(fid, self.leader.speed_m_s, leader.h_m)
        route = self.leader.follow_route(leader, limits)
        step_s = self.steps.step_s(t)
        frame = self.frame.update(leader, route.reference, step_s)
        snap = self._snapshot(t, leader, fid, route.reference, frame)
        fs, ok = snap.followers, snap.guided
        dx, dy, dh = snap.slots.dx_m, snap.slots.dy_m, snap.slots.dh_m
        course_bias = h_bias = speed_bias = 0.0
        if self.avoidance is not None:
            if self.avoidance_grid.due(t):
                before = self._asked.leader_lateral_m if self._asked is not None else 0.0
                self._asked = self.avoidance.update(snap)
                limits_of = getattr(self.avoidance, "shift_limits", None)
                cmd = self.controller.config.commands
                self._shift_limits = None if limits_of is None else limits_of(
                    leader, min(abs(cmd.bank_rad.min), abs(cmd.bank_rad.max)),
                    cmd.alpha_rad.max, self.trim.alpha_1g_rad,
                    self.cfg.formation_turns.accel_share)
                if before != 0.0 and self._asked.leader_lateral_m == 0.0:
                    # the leader's shift released: it resumes its leg from where it is
                    self.leader.rejoin(leader)
                    route = self.leader.follow_route(leader, limits)
            b = self._bias = self._flown(self._asked, snap, step_s)
            course_bias, h_bias, speed_bias = b.leader_course_rad, b.leader_h_m, b.leader_speed_m_s
            dx, dy, dh = dx + b.ddx_m, dy + b.ddy_m, dh + b.ddh_m
        alpha_1g = self.trim.update(leader, step_s)
        lead_cmd = self.leader.update(leader, step_s, limits, route, course_bias, h_bias,
                                      speed_bias)
        self._send(self.leader_sysid, leader, lead_cmd, t)
        if not snap.follower_ids or self.holding:
            return
        shaped = self.avoidance is not None and self._shift_limits is not None
        E, rates, ff = error_rows(leader, fs, dx, dy, dh, alpha_1g, self.leader.thrust_trim,
                                  self.trims.factors(leader.h_m, leader.speed_m_s), frame,
                                  self.shifts.slot_rate_m_s if shaped else None,
                                  self.shifts.slot_accel_m_s2 if shaped else None,
                                  self.trims.drag_rises(leader.h_m, leader.speed_m_s)
                                  if shaped else None)
        lost = [i for i, good in enumerate(ok) if not good]
        if lost:
            E[lost] = np.nan  # lost followers: the controller leaves their rows alone
        for i, s in enumerate(snap.follower_ids):
            if ok[i] and s not in self.engagement.engaged:
                self.engagement.engage(i, s, fs[i], E, rates, ff, self._thrust_flown)
        self.engagement.note_formation(snap.formation_id)
        self.engagement.note_turn(self.leader.turning)
        if self.avoidance is not None:
            b = self._bias
            self.engagement.note_shifts(b.ddx_m, b.ddy_m, b.ddh_m, b.resolution_m)
        out = self.controller.update(
            E, step_s, error_rates=rates, feedforward=ff,
            gain_scales=self.trims.gain_scales(leader.h_m, leader.speed_m_s)).tolist()
        self.last_errors = E
        for i, s in enumerate(snap.follower_ids):
            if ok[i]:
                alpha, thrust, bank = out[i]
                self._send(s, fs[i], WindCommand(alpha, bank, thrust), t)
            elif s in self.nav_holds and fs[i] is not None:
                self._send(s, fs[i], safe_course_command(
                    fs[i], self.nav_holds[s], alpha_1g, leader.speed_m_s, self.cfg.leader), t)
        if self.recorder is not None:
            self.recorder.record(t, snap.states, E, snap.follower_ids, self.last_commands,
                                 snap.formation_id, self._bias if self.avoidance else None,
                                 frame.course_rad)

    def _flown(self, asked: AvoidanceBias, snap: FormationSnapshot, step_s: float
               ) -> AvoidanceBias:
        """``asked`` with its slot shifts as flown this guidance step of ``step_s`` (s): moved
        towards the asked ones within the avoider's ``shift_limits`` (:mod:`gcs.shift_shaper`)
        where it has them, as asked otherwise. The slots ride on the leader, so the part of the
        leader's planned shift it has flown moves them already: the shaper moves each shift off
        the leader's reference (the asked one plus that part) and the slot is sent that less
        the part (docs/avoidance.md, "Shifts flown as trajectories")."""
        if self._shift_limits is None or not len(asked.ddx_m):
            return asked
        flown = self.shifts.update(np.column_stack([asked.ddx_m, asked.ddy_m, asked.ddh_m]),
                                   self._shift_limits, step_s,
                                   leader_ride(snap, (asked.leader_lateral_m, asked.leader_h_m)))
        return replace(asked, ddx_m=flown[:, 0], ddy_m=flown[:, 1], ddh_m=flown[:, 2])

    def _thrust_flown(self, sysid: int) -> float:
        """The thrust (0..1) vehicle ``sysid`` flies now: our last command, else its VFR_HUD
        throttle, else the leader's trim."""
        last = self.last_commands.get(sysid)
        return last.thrust if last else self.reported_thrust.get(sysid, self.leader.thrust_trim)

    def _send(self, sysid: int, s: AircraftState, cmd: WindCommand, t: float) -> None:
        if self.status[sysid].lost:
            return
        msg = attitude_target(sysid, s, cmd, t)
        self.links[sysid].send(msg)
        if self.tap is not None:
            self.tap(msg, sysid, False, t)
        self.last_commands[sysid] = cmd
        self.status[sysid].last_setpoint_s = t
