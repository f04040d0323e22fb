"""The ground station's core: links in, guidance at 50 Hz of simulation time, setpoints out.

Transport- and clock-agnostic: ``tick(now_s)`` is called with the current simulation-time
estimate by the UDP runner (:mod:`gcs.runner`) or by the lockstep runner (``formation sim``).

Each guidance tick (once a second also a heartbeat, TIMESYNC and the link-health policy of
:mod:`gcs.link_policy`: lost links, the leader-loss safe hold, vehicles held in GUIDED):
1. every tracked state is predicted forward to ``now_s`` (:mod:`gcs.state`);
2. the leader's route guidance (:mod:`gcs.leader`, + the avoidance's course bias) gives its
   (alpha_c, mu_c, T_c);
3. each follower's slot error (desired - current, in the leader's track frame) and the
   speed / flight-path / track / bank differences form the error matrix E, one row per
   follower, with its rates and feed-forward (:mod:`gcs.slot_errors`), fed to the formation
   controller in one vectorised call;
4. every (alpha_c, mu_c, T_c) is sent as SET_ATTITUDE_TARGET (:mod:`gcs.setpoints`).
"""

from __future__ import annotations

import logging
import math
from collections import Counter

import numpy as np

from mission.framing import mavlink2
from mission.geodesy import GeoOrigin

from .config import GcsConfig
from .formation_turns import load_envelope, turn_limits
from .leader import LeaderGuidance, WindCommand
from .link_policy import LinkSupervisor
from .mission_knowledge import MissionKnowledge
from .setpoints import attitude_target
from .slot_errors import N_ERRORS, error_rows
from .snapshot import FormationSnapshot, LeaderReference, SlotArrays, Traffic
from .state import AircraftState, StateTracker

log = logging.getLogger("gcs")
MAX_TRAFFIC = 256  # ADS-B targets tracked
MAX_EVENTS = 2000  # events kept (the oldest half dropped beyond)
# seconds a tick may fall before a grid instant of simulation time and still count as on it
# (rounding of the summed plant steps; far below one 1/120 s step)
GRID_SLACK_S = 1e-6
# a guidance step stands for at most this many periods (the GCS runner's stall bound,
# gcs.runner.STALL_TICKS: a longer gap is a host stall, handled there)
MAX_STEP_PERIODS = 25


class GroundStation:
    def __init__(self, cfg: GcsConfig, origin: GeoOrigin, leader_sysid: int,
                 knowledge: MissionKnowledge, links: dict, controller, avoidance=None,
                 recorder=None):
        self.cfg = cfg
        self.origin = origin
        self.leader_sysid = leader_sysid
        self.knowledge = knowledge
        self.links = links
        self.follower_ids = tuple(s for s in knowledge.followers if s in links)
        self.controller = controller
        self.avoidance = avoidance
        self.recorder = recorder
        self.trackers = {sysid: StateTracker(sysid, origin) for sysid in links}
        self.leader = LeaderGuidance(cfg.leader, knowledge.route, knowledge.speed_m_s)
        self.period_s = 1.0 / cfg.guidance_rate_hz
        self.next_tick_s: float | None = None
        self.ticks = 0
        self.traffic: dict[int, Traffic] = {}  # by ICAO address
        self.last_errors = np.zeros((len(self.follower_ids), N_ERRORS))
        self.last_commands: dict[int, WindCommand] = {}
        self.events: list[tuple[float, str]] = []
        self._engaged: set[int] = set()
        self.tap = None  # callable(msg, sysid, incoming: bool): tlog, forwarding
        self.counters: Counter[str] = Counter()  # inputs ignored, by reason
        self._bias = None  # the avoidance's last output, held between its evaluations
        # the avoidance runs on a fixed grid of simulation time from its first evaluation
        # (docs/architecture.md, "Time"): (grid origin, index of the next evaluation)
        self._avoidance_grid: tuple[float, int] | None = None
        self._last_step_s: float | None = None  # time of the last guidance step that commanded
        self.envelope = load_envelope()
        self._limits = None  # (key, TurnLimits) of the formation in force
        self.reported_thrust: dict[int, float] = {}  # VFR_HUD throttle of each vehicle, 0..1
        self.alpha_1g_rad: float | None = None  # the leader's 1-g alpha, low-passed
        self._fid: int | None = None  # the formation the followers were last guided to
        self.links_policy = LinkSupervisor(cfg, links, leader_sysid, self.follower_ids,
                                           self._event, self._engaged.discard)

    @property
    def status(self) -> dict:
        """Each vehicle's :class:`gcs.link_policy.VehicleStatus`, by sysid."""
        return self.links_policy.status

    @property
    def failsafes(self) -> list[dict]:
        """Vehicle failsafes seen (mode changes the station did not ask for)."""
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
                    self.tap(msg, sysid, True)
                self._on_message(sysid, msg, now_s)

    def _on_message(self, sysid: int, msg, now_s: float) -> None:
        kind = msg.get_type()
        if kind in ("GLOBAL_POSITION_INT", "ATTITUDE"):
            self.trackers[sysid].on_message(msg)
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
                                                 v * math.sin(hdg))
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
        self._guidance(now_s)
        return True

    def _snapshot(self, t: float) -> FormationSnapshot | None:
        """Every state predicted to ``t`` (s), the formation in force, the leader's reference
        and the traffic; None until the leader has been heard."""
        lt = self.trackers[self.leader_sysid]
        lt.clock_offset_s = self.links[self.leader_sysid].health.clock_offset_s
        leader = lt.predict(t)
        if leader is None:
            return None
        for sid, link in self.links.items():  # each vehicle's clock, mapped onto ours
            self.trackers[sid].clock_offset_s = link.health.clock_offset_s
        states = {sid: (leader if sid == self.leader_sysid else self.trackers[sid].predict(t))
                  for sid in self.links}
        fid = self.knowledge.formation_at(t)
        ids = self.follower_ids
        fs = tuple(states[s] for s in ids)
        guided = tuple(f is not None and not self.status[s].lost for s, f in zip(ids, fs))
        lg = self.leader
        return FormationSnapshot(
            t, leader, states, ids, fs, guided, fid,
            SlotArrays.of(self.knowledge.formations[fid], ids),
            LeaderReference(lg.reference_course_rad, lg.cross_track_m, lg.reference_h_m),
            tuple(self.traffic.values()))

    def _guidance(self, t: float) -> None:
        snap = self._snapshot(t)
        if snap is None:
            return
        leader, states, ids, fs, ok, fid = (snap.leader, snap.states, snap.follower_ids,
                                            snap.followers, snap.guided, snap.formation_id)
        n = len(ids)
        dx, dy, dh = snap.slots.dx_m, snap.slots.dy_m, snap.slots.dh_m
        course_bias = h_bias = 0.0
        if self.avoidance is not None:
            if self._avoidance_due(t):
                self._bias = self.avoidance.update(snap)
            b = self._bias
            course_bias, h_bias = b.leader_course_rad, b.leader_h_m
            dx, dy, dh = dx + b.ddx_m, dy + b.ddy_m, dh + b.ddh_m
        if not self.leader.engaged:
            if self.leader_sysid not in self.reported_thrust:
                return  # its throttle not heard yet: it holds its course until then
            self.leader.handover(leader, self.reported_thrust[self.leader_sysid])
        step_s = self._step_s(t)
        self._trim_update(leader, step_s)
        lead_cmd = self.leader.update(leader, step_s, self._turn_limits(fid, leader),
                                      course_bias, h_bias)
        self._send(self.leader_sysid, leader, lead_cmd, t)
        if n == 0 or self.holding:
            return
        E, rates, ff = error_rows(leader, fs, dx, dy, dh, self.alpha_1g_rad,
                                  self.leader.thrust_trim)
        lost = [i for i, good in enumerate(ok) if not good]
        if lost:
            E[lost] = np.nan  # lost followers: the controller leaves their rows alone
        for i, s in enumerate(ids):
            if ok[i] and s not in self._engaged:
                self._engage(i, s, fs[i], E, rates, ff)
        self._note_formation(fid)
        out = self.controller.update(E, step_s, error_rates=rates,
                                     feedforward=ff).tolist()
        self.last_errors = E
        for i, s in enumerate(ids):
            if not ok[i]:
                continue
            alpha, thrust, bank = out[i]
            self._send(s, fs[i], WindCommand(alpha, bank, thrust), t)
        if self.recorder is not None:
            self.recorder.record(t, states, E, ids, self.last_commands, fid)

    def _note_formation(self, fid: int) -> None:
        """At a formation change, tell the controller which followers' slot set-points stepped
        (x, y, z channels of the error matrix) so that their integrators wait out the approach
        (gcs/pid.py, "Set-point steps")."""
        if fid == self._fid:
            return
        old, self._fid = self._fid, fid
        if old is None:
            return
        a, b = self.knowledge.formations[old], self.knowledge.formations[fid]
        stepped = np.zeros((len(self.follower_ids), N_ERRORS), dtype=bool)
        for i, s in enumerate(self.follower_ids):
            if s in a and s in b:
                stepped[i, :3] = (a[s].dx_m != b[s].dx_m, a[s].dy_m != b[s].dy_m,
                                  a[s].dh_m != b[s].dh_m)
        if stepped.any():
            self.controller.begin_approach(stepped)

    def _avoidance_due(self, t: float) -> bool:
        """Whether the avoidance is evaluated at guidance time ``t`` (s): at the first tick on
        or after each instant origin + k / avoidance_rate_hz, the origin being its first
        evaluation. The grid is fixed, not re-anchored on the tick that ran: over UDP the ticks
        come a few ms late, and an interval counted from each late tick drifts the
        evaluations off lockstep's (to 17-59 ms after 200 s of flight), where the held output
        (and a jump of a slot shift, at a side change of the field) then falls ticks apart
        from ``formation sim``'s. In lockstep the ticks land on the grid: the same instants as
        an interval counted from each tick."""
        period = 1.0 / self.cfg.avoidance_rate_hz
        if self._avoidance_grid is None:
            self._avoidance_grid = (t, 1)
            return True
        origin, k = self._avoidance_grid
        if t < origin + k * period - GRID_SLACK_S:
            return False
        # the next grid instant after t (after a stall of ours: no burst of evaluations)
        k = max(k + 1, int(math.floor((t - origin + GRID_SLACK_S) / period)) + 1)
        self._avoidance_grid = (origin, k)
        return True

    def _step_s(self, t: float) -> float:
        """The time step (s) of the guidance step at ``t``: the whole number of guidance periods
        since the previous one (at least 1, at most :data:`MAX_STEP_PERIODS`). In lockstep the
        ticks fall on plant steps 1/60 or 1/40 s apart, one period each; over UDP a GCS
        descheduled for 80 ms (a loaded host) ticks once for 5 periods, and the controllers'
        derivatives, filters and integrators must see the 0.1 s that passed, not 0.02 s: a
        difference over 0.1 s divided by 0.02 s saturated a bank command (docs/realtime.md)."""
        periods = 1
        if self._last_step_s is not None:
            periods = int(round((t - self._last_step_s) / self.period_s))
            periods = min(max(periods, 1), MAX_STEP_PERIODS)
        self._last_step_s = t
        return periods * self.period_s

    def _trim_update(self, leader: AircraftState, step_s: float) -> None:
        """Low-pass the leader's 1-g alpha (its measured alpha times cos(bank)): the formation's
        alpha trim at its flight condition (docs/turns.md, "Trims"); ``step_s``: the time step."""
        a1g = leader.alpha_rad * math.cos(leader.mu_rad)
        if self.alpha_1g_rad is None:
            self.alpha_1g_rad = a1g
        else:
            self.alpha_1g_rad += (a1g - self.alpha_1g_rad) * min(
                1.0, step_s / self.cfg.trim_filter_s)

    def _turn_limits(self, fid: int, leader: AircraftState):
        """Bank and turn-rate acceleration the formation ``fid`` allows the leader, at its
        altitude (re-derived per formation and 100 m of altitude)."""
        key = (fid, round(leader.h_m / 100.0), round(self.leader.speed_m_s))
        if self._limits is None or self._limits[0] != key:
            slots = self.knowledge.formations[fid]
            self._limits = key, turn_limits(
                self.cfg.formation_turns, self.envelope, math.radians(self.cfg.leader.max_bank_deg),
                [(slots[s].dx_m, slots[s].dy_m) for s in self.follower_ids], self.leader.speed_m_s,
                leader.h_m)
        return self._limits[1]

    def _engage(self, i: int, sysid: int, f: AircraftState, errors: np.ndarray,
                rates: np.ndarray, ff: np.ndarray) -> None:
        """Take over follower ``i`` (at start, or when it rejoins after a link loss).

        Near its slot the take-over is bumpless (integrators set so the first command equals
        the alpha/thrust/bank it flies now). Far from it (a rejoin), bumpless would park the
        whole proportional action in integrators that, outside their zone, never unwind: the
        controller restarts from zero integrators instead and the vehicle's attitude loop
        smooths the step.
        """
        mask = np.zeros(len(self.follower_ids), dtype=bool)
        mask[i] = True
        if np.nanmax(np.abs(errors[i, :3])) > self.cfg.bumpless_max_error_m:
            self.controller.reset(mask)
            self._engaged.add(sysid)
            return
        last = self.last_commands.get(sysid)
        thrust = last.thrust if last else self.reported_thrust.get(sysid, self.leader.thrust_trim)
        current = np.array([f.alpha_rad, thrust, f.mu_rad])
        mask = np.zeros(len(self.follower_ids), dtype=bool)
        mask[i] = True
        self.controller.handover(current, mask, errors=errors, error_rates=rates, feedforward=ff)
        self._engaged.add(sysid)

    def _send(self, sysid: int, s: AircraftState, cmd: WindCommand, t: float) -> None:
        if self.status[sysid].lost:
            return
        msg = attitude_target(sysid, s, cmd, t)
        self.links[sysid].send(msg)
        if self.tap is not None:
            self.tap(msg, sysid, False)
        self.last_commands[sysid] = cmd
        self.status[sysid].last_setpoint_s = t
