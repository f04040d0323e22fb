"""One simulated aircraft as a MAVLink system, independent of transport and wall clock.

``Vehicle.step()`` advances the plant one step (1/120 s) with the autopilot, runs the
failsafe, and emits whatever telemetry is due; ``Vehicle.receive(datagram, peer)`` parses and
handles incoming bytes. Time is the plant's simulation time: ``time_boot_ms`` and every timeout
(failsafe, mission protocol) use it, so the same object runs in real time behind a UDP socket
(:mod:`vehicle_sim.udp`) or in lockstep inside ``formation sim``.
"""

from __future__ import annotations

import logging
import struct
from collections import Counter
from dataclasses import dataclass, field
from typing import Callable

from mission.encoding import MissionDecodeError, route_from_items
from mission.failsafe_event import FailsafeEvent, keep_latest, severity, to_statustext
from mission.framing import Framing, mavlink2
from mission.geodesy import GeoOrigin
from mission.items import MISSION_TYPE_MISSION
from mission.modes import Mode
from mission.protocol import MissionServer
from mission.signing import VEHICLE_UNSIGNED_OK, SigningKey, SigningKeyError, SigningPolicy

from .adsb import AdsbReceiver, Traffic
from .aircraft_types import DEFAULT_MODEL, aircraft_type
from .autopilot import Autopilot
from .commands import CommandHandler
from .config import Configured, VehicleConfig, VehicleSettings
from .failsafe import Escalation, FailsafeState, LinkFailsafe
from .faults import FaultSchedule, FaultWindow
from .ftp import ftp_nak
from .guided import GUIDED_WAYPOINT, guided_waypoint
from .home import Home
from .msgfields import time_boot_ms
from .navigation import Navigation
from .params import ParamTable
from .plant import Atmosphere, Plant, PlantInit
from .sensors import IDEAL, SensorParams
from .setpoints import attitude_target, position_target
from .telemetry import StreamScheduler
from .telemetry_msgs import TelemetryBuilder
from .vehicle_params import build_params

log = logging.getLogger("vehicle")
_GUIDED = Mode.GUIDED  # a module global: cheaper than the enum class attribute every step


@dataclass(frozen=True)
class VehicleSpec:
    """Who the aircraft is and where it starts."""

    sysid: int
    x_m: float = 0.0
    y_m: float = 0.0
    h_m: float = 3000.0
    speed_m_s: float = 200.0
    heading_rad: float = 0.0
    mode: Mode = Mode.GUIDED
    origin: GeoOrigin = GeoOrigin()
    atmosphere: Atmosphere = Atmosphere()
    traffic: tuple[Traffic, ...] = ()
    seed: int = 0
    compid: int = 1
    extra: dict = field(default_factory=dict)
    sensors: SensorParams = IDEAL  # the SIM_* sensor parameters it starts with
    flight_seed: int | None = None  # the flight's base seed (the GNSS sky it shares)
    faults: tuple[FaultWindow, ...] = ()  # scheduled sensor faults (vehicle_sim/faults.py)
    model: str = DEFAULT_MODEL  # its JSBSim aircraft (config/aircraft/types.yaml)


class Vehicle(Configured):
    """One aircraft; it owns its :class:`VehicleConfig` (``cfg``: WP_RADIUS changes it through
    :meth:`configure`); the failsafe owns the FailsafeConfig, the autopilot's loops their NDI
    configs."""

    def __init__(self, spec: VehicleSpec, settings: VehicleSettings,
                 send_bytes: Callable[[bytes], None], signing_key: SigningKey | None = None,
                 allow_setup_signing: bool = False, signing_clock: Callable[[], float] | None = None):
        self.spec = spec
        self.cfg: VehicleConfig = settings.vehicle
        self._ndi = settings.ndi
        self.sysid = spec.sysid
        # the simulation clock between plant steps (s): set by a real-time runner
        # (vehicle_sim.udp.run_realtime); None in lockstep, where time is the last step's
        self.clock_s: Callable[[], float] | None = None
        # signing (docs/security.md): with a key, everything sent is signed and everything but
        # HEARTBEAT / ADSB_VEHICLE / RADIO_STATUS must be signed with it (Framing drops the rest)
        self._signing_clock = signing_clock
        self.allow_setup_signing = allow_setup_signing
        policy = (SigningPolicy(signing_key, VEHICLE_UNSIGNED_OK, clock=signing_clock)
                  if signing_key is not None else None)
        self.framing = Framing(spec.sysid, spec.compid, send_bytes, settings.vehicle.max_peers,
                               signing=policy)
        self.counters: Counter[str] = Counter()
        self.events: list[tuple[float, str]] = []  # (t_s, STATUSTEXT) for logs and tests
        self.origin = spec.origin
        lat, lon, _ = spec.origin.to_geodetic(spec.x_m, spec.y_m, 0.0)
        self.plant = Plant(PlantInit(lat, lon, spec.h_m + spec.origin.alt_m, spec.speed_m_s,
                                     spec.heading_rad), spec.atmosphere, spec.seed,
                           aircraft_type(spec.model))
        self.plant.dt_s = 1.0 / settings.vehicle.rate_hz
        # what the autopilot and the telemetry know: the truth, or the sensors' estimate
        self.nav = Navigation(self.plant, spec.sensors, spec.seed, spec.origin,
                              spec.flight_seed)
        self.faults = FaultSchedule(self.nav.settings, spec.faults)
        self.home = Home(spec.origin, lat, lon, spec.origin.alt_m)  # ground below the start
        self.armed = True
        self.failsafe = LinkFailsafe(settings.failsafe)
        # the failsafes that fired (the latest failsafe_event.MAX_EVENTS), and those of the
        # failsafe in force, sent again when it ends
        self.failsafe_events: list[FailsafeEvent] = []
        self._failsafe_in_force: list[FailsafeEvent] = []
        self.streams = StreamScheduler(settings.vehicle.streams)
        self.autopilot: Autopilot | None = None
        self.mission: MissionServer | None = None
        self.params: ParamTable | None = None
        self.commands: CommandHandler | None = None
        self.telemetry: TelemetryBuilder | None = None
        self.controls = (0.0, 0.0, 0.0, 0.0)  # last aileron, elevator, rudder (-1..1), throttle (0..2)
        self._xyh_cache_t = -1.0
        self._xyh = (spec.x_m, spec.y_m, spec.h_m)
        self._steps = 0

    # -- life cycle ---------------------------------------------------------------------------
    def start(self) -> None:
        trim = self.plant.start()
        self.trim = trim
        self.autopilot = Autopilot(self._ndi, trim.thrust, self.spec.speed_m_s, self.home,
                                   self.plant.aircraft)
        ap = self.autopilot
        ap.rtl_alt_m = self.rtl_alt_m()
        level = self.failsafe.cfg.rtl_level_until_m
        ap.rtl_level_until_m = level if level > 0.0 else None
        self.mission = MissionServer(self.framing.send, lambda: self.t_s, own_sysid=self.sysid,
                                     own_compid=self.spec.compid,
                                     max_items=self.cfg.max_mission_items,
                                     on_change=self._on_mission_change,
                                     home_item=self.home.item)
        self.telemetry = TelemetryBuilder(
            self.sysid, nav=self.nav, position=self.xyh, autopilot=ap, home=self.home,
            mission=self.mission, actuation=self, failsafe=self.failsafe,
            rx_counters=self.framing.counters,
            adsb=AdsbReceiver(self.spec.traffic, self.cfg.adsb_range_m, self.origin))
        self.commands = CommandHandler(
            self, send=self.framing.send, counters=self.counters, streams=self.streams,
            messages=self.telemetry, mission=self.mission, home=self.home, nav=self.nav,
            autopilot=ap)
        self.params = build_params(
            self.sysid, failsafe=self.failsafe, vehicle=self, autopilot=ap, streams=self.streams,
            trim_thrust=trim.thrust, rx_counters=self.rx_counters, send=self.framing.send,
            sensors=self.nav.settings)
        ap.set_mode(self.spec.mode, self.nav.state, self.xyh())
        self.statustext(mavlink2.MAV_SEVERITY_INFO,
                        f"{self.spec.model} SITL sysid {self.sysid} ready, trim thrust "
                        f"{trim.thrust:.3f}")

    @property
    def settings(self) -> VehicleSettings:
        """The settings in force: those the vehicle started with, as the parameters changed
        them (the vehicle's and the failsafe's config; the NDI gains live in the loops)."""
        return VehicleSettings(vehicle=self.cfg, ndi=self._ndi, failsafe=self.failsafe.cfg)

    @property
    def t_s(self) -> float:
        return self.plant.state.t_s

    @property
    def time_boot_ms(self) -> int:
        return time_boot_ms(self.plant.state.t_s)

    @property
    def mode(self) -> Mode:
        return self.autopilot.mode

    def rtl_alt_m(self) -> float:
        fs = self.failsafe.cfg
        return fs.rtl_alt_m + self.sysid * fs.rtl_alt_stack_m

    def xyh(self) -> tuple[float, float, float]:
        """Local position (m) as the aircraft knows it, computed at most once per step."""
        s = self.nav.state
        if s.t_s != self._xyh_cache_t:
            self._xyh = self.origin.to_local(s.lat_deg, s.lon_deg, s.alt_m)
            self._xyh_cache_t = s.t_s
        return self._xyh

    # -- stepping -----------------------------------------------------------------------------
    def step(self) -> None:
        plant, nav = self.plant, self.nav
        s = nav.state  # the truth (updated in place by plant.step()), or the estimate
        ap = self.autopilot
        guided = ap.mode == _GUIDED
        xyh = self._xyh if guided and ap.attitude_target is not None else self.xyh()
        ail, ele, rud, thr = ap.step(s, xyh, plant.dt_s)
        if not self.armed:
            thr = 0.0
        self.controls = (ail, ele, rud, thr)  # SERVO_OUTPUT_RAW
        plant.set_controls(*nav.controls(ail, ele, rud, thr))
        plant.step()
        nav.update()
        self._steps += 1
        t = s.t_s
        ev = self.failsafe.check(t, guided)  # Autopilot.step never changes the mode
        if ev is not None:
            self._apply_failsafe(ev)
        if ap.reached:
            for seq in ap.reached:
                self.mission.item_reached(seq)
                self.statustext(mavlink2.MAV_SEVERITY_INFO, f"Reached waypoint #{seq}")
            ap.reached.clear()
            self._sync_mission_current()
        if self._steps % 4 == 0:
            self.mission.tick()
            self.params.pump()
            for label in self.faults.step(t):
                self.events.append((t, f"fault: {label}"))
            for severity_, text in nav.news():
                self.statustext(severity_, text)
        for mid in self.streams.due(t):
            for cls, args in self.telemetry.stream(mid):
                self.framing.send_args(cls, *args)

    def _apply_failsafe(self, ev: Escalation) -> None:
        """Take the escalation's action, keep its record and send it (STATUSTEXT)."""
        ap = self.autopilot
        s, xyh = self.nav.state, self.xyh()
        if ev.state == FailsafeState.SHORT:
            if ev.action == "hold_course":
                ap.set_mode(Mode.CRUISE, s, xyh)
        elif ev.action == "rtl":
            ap.rtl_alt_m = self.rtl_alt_m()
            ap.set_mode(Mode.RTL, s, xyh)
        elif ev.action == "loiter":
            ap.set_mode(Mode.LOITER, s, xyh)
        record = FailsafeEvent(ev.t_s, self.sysid, ev.trigger, ev.action)
        keep_latest(self.failsafe_events, record)
        self._failsafe_in_force.append(record)
        self._send_failsafe(record)
        self.counters[f"failsafe_{ev.state.value}"] += 1

    def _send_failsafe(self, record: FailsafeEvent) -> None:
        self.statustext(severity(record), to_statustext(record))

    # -- incoming -----------------------------------------------------------------------------
    def receive(self, data: bytes, peer, on_peer: Callable[[object], None] | None = None) -> bool:
        """Parse and handle one datagram. True if it makes its sender a peer (telemetry is sent
        to it): it carried a message the framing accepted (with signing required: signed, or
        one of the unsigned-allowed kinds such as HEARTBEAT). Junk, bad CRCs and refused
        unsigned commands do not, so random datagrams cannot grow the peer set.

        ``on_peer(peer)`` (the transport's peer registration) is called *before* the messages
        are handled, so that the answers they cause (MISSION_COUNT, COMMAND_ACK, ...) already
        reach a sender that is new or was silent past the peer timeout."""
        msgs = self.framing.parse(data, peer)
        if msgs and on_peer is not None:
            on_peer(peer)
        for msg in msgs:
            try:
                self.handle(msg)
            except (ValueError, TypeError, OverflowError, AttributeError, KeyError,
                    struct.error) as exc:
                # a field the handler could not use: drop the message, never the vehicle
                self.counters["rx_handler_error"] += 1
                log.debug("dropped %s: %s", msg.get_type(), exc)
        return bool(msgs)

    def _for_us(self, msg) -> bool:
        target = getattr(msg, "target_system", 0)
        if target not in (0, self.sysid):
            self.counters["rx_wrong_target"] += 1
            return False
        return True

    def handle(self, msg) -> None:
        kind = msg.get_type()
        if kind == "HEARTBEAT":
            return
        if kind in ("SET_ATTITUDE_TARGET", "SET_POSITION_TARGET_GLOBAL_INT"):
            if self._for_us(msg):
                self._handle_setpoint(kind, msg)
            return
        if kind in ("COMMAND_LONG", "COMMAND_INT", "SET_MODE"):
            if self._for_us(msg):
                self.commands.handle(msg)
            return
        if kind.startswith("PARAM_"):
            if self._for_us(msg):
                self.params.handle(msg)
            return
        if kind in ("MISSION_ITEM", "MISSION_ITEM_INT") and msg.current == GUIDED_WAYPOINT:
            if self._for_us(msg):  # a fly-to, not part of an upload (docs/vehicle.md)
                self._guided_waypoint(msg)
            return
        if kind.startswith("MISSION_"):
            if self.mission.handle(msg) and kind == "MISSION_SET_CURRENT":
                self._sync_autopilot_to_current()
            return
        if kind == "REQUEST_DATA_STREAM":
            if self._for_us(msg):
                self.streams.set_group_rate(msg.req_stream_id, msg.req_message_rate,
                                            bool(msg.start_stop))
            return
        if kind == "FILE_TRANSFER_PROTOCOL":
            if self._for_us(msg):
                self.framing.send(ftp_nak(msg))
            return
        if kind == "SETUP_SIGNING":
            if self._for_us(msg):
                self._setup_signing(msg)
            return
        if kind == "TIMESYNC":
            if msg.tc1 == 0:
                now_s = self.t_s if self.clock_s is None else max(self.t_s, self.clock_s())
                self.framing.send(mavlink2.MAVLink_timesync_message(max(1, int(now_s * 1e9)),
                                                                    msg.ts1))
            return
        self.counters[f"rx_ignored:{kind}"] += 1

    def _setup_signing(self, msg) -> None:
        """SETUP_SIGNING: accepted only signed with the current key, or -- with signing off --
        when started with ``allow_setup_signing`` (our stand-in for ArduPilot's secure link).
        All-zero key and timestamp 0 turn signing off. The key is never logged."""
        if self.framing.signing is not None:
            allowed = msg.get_signed()  # Framing has already refused anything else
        else:
            allowed = self.allow_setup_signing
        if not allowed:
            self.counters["setup_signing_rejected"] += 1
            self.statustext(mavlink2.MAV_SEVERITY_WARNING, "SETUP_SIGNING refused")
            return
        secret = bytes(int(b) & 0xFF for b in msg.secret_key)
        if not any(secret) and msg.initial_timestamp == 0:
            self.framing.set_signing(None)
            self.counters["setup_signing_disabled"] += 1
            self.statustext(mavlink2.MAV_SEVERITY_WARNING, "Signing disabled")
            return
        try:
            key = SigningKey(secret, "SETUP_SIGNING")
        except SigningKeyError:
            self.counters["setup_signing_rejected"] += 1
            return
        policy = SigningPolicy(key, VEHICLE_UNSIGNED_OK, clock=self._signing_clock)
        policy.install_key(key, int(msg.initial_timestamp))
        old = self.framing.signing
        if old is not None:  # our timestamp never goes backwards
            policy.state.timestamp = max(policy.state.timestamp, old.state.timestamp)
        self.framing.set_signing(policy)
        self.counters["setup_signing_ok"] += 1
        self.statustext(mavlink2.MAV_SEVERITY_NOTICE, "Signing key set")

    def rx_counters(self) -> dict[str, int]:
        """What was dropped or refused, by reason (framing + handlers), for stats and tests."""
        f, c = self.framing.counters, self.counters
        out = {k: int(v) for k, v in f.items() if ":" not in k}
        out["rx_wrong_target"] = int(c["rx_wrong_target"])
        out["rx_handler_error"] = int(c["rx_handler_error"])
        out["setpoint_rejected"] = int(c["setpoint_rejected"])
        out["setpoint_ok"] = int(c["setpoint_ok"])
        out["setup_signing_rejected"] = int(c["setup_signing_rejected"])
        out["command_denied"] = int(c[f"command_result_{mavlink2.MAV_RESULT_DENIED}"])
        out["command_unsupported"] = int(c["command_unsupported"])
        if self.mission is not None:
            out["mission_rejected"] = int(sum(self.mission.rejected.values()))
        if self.params is not None:
            out["param_set_rejected"] = int(self.params.counters["param_set_rejected"])
            out["param_set_ok"] = int(self.params.counters["param_set_ok"])
        return out

    def _handle_setpoint(self, kind: str, msg) -> None:
        ap = self.autopilot
        if kind == "SET_ATTITUDE_TARGET":
            result = attitude_target(msg, ap.last_thrust)
        else:
            result = position_target(msg, self.home.alt_m)
        if isinstance(result, str):
            self.counters[f"setpoint_rejected:{result}"] += 1
            self.counters["setpoint_rejected"] += 1
            return
        if ap.mode != Mode.GUIDED:
            self.counters["setpoint_not_guided"] += 1
            self.failsafe.on_setpoint(self.t_s, False)
            return
        self.counters["setpoint_ok"] += 1
        if kind == "SET_ATTITUDE_TARGET":
            self.failsafe.on_setpoint(self.t_s, True)
            ap.attitude_target = result
        else:
            self.failsafe.on_standing_order(self.t_s)
            ap.attitude_target = None
            ap.guided_point = self.origin.to_local(*result)

    def _guided_waypoint(self, msg) -> None:
        """ArduPlane's guided waypoint: accepted in GUIDED only, answered with MISSION_ACK
        (DENIED while attitude setpoints have priority, ERROR for a bad one)."""
        result = guided_waypoint(msg, self.home.alt_m)
        if not isinstance(result, str) and self.mode != Mode.GUIDED:
            result = "not_guided"
        if isinstance(result, str):
            self.counters[f"fly_to_rejected:{result}"] += 1
            self.counters["fly_to_rejected"] += 1
            code = mavlink2.MAV_MISSION_ERROR
        else:
            code = (mavlink2.MAV_MISSION_ACCEPTED if self.fly_to(*result)
                    else mavlink2.MAV_MISSION_DENIED)
        self.framing.send(mavlink2.MAVLink_mission_ack_message(
            msg.get_srcSystem(), msg.get_srcComponent(), code, MISSION_TYPE_MISSION))

    def setpoints_have_priority(self) -> bool:
        """GUIDED attitude setpoints (formation guidance) are being flown and are fresh (the
        last one within the short failsafe timeout)."""
        ap = self.autopilot
        return (ap.mode == Mode.GUIDED and ap.attitude_target is not None
                and self.t_s - self.failsafe.last_setpoint_s < self.failsafe.cfg.short_timeout_s)

    def fly_to(self, lat_deg: float, lon_deg: float, alt_m: float) -> bool:
        """GUIDED: fly to the point (alt m AMSL) and loiter there at the cruise speed. False
        (refused, counted) while attitude setpoints have priority."""
        if self.setpoints_have_priority():
            self.counters["fly_to_behind_setpoints"] += 1
            return False
        self.autopilot.fly_to(self.origin.to_local(lat_deg, lon_deg, alt_m))
        self.failsafe.on_standing_order(self.t_s)
        self.counters["fly_to"] += 1
        return True

    # -- mode and mission ---------------------------------------------------------------------
    def set_mode(self, mode: Mode) -> None:
        """An explicit mode change (command or SET_MODE): ends any failsafe, whose records
        are sent again (for a GCS that was cut off when they were first sent)."""
        self.failsafe.on_mode_command(self.t_s)
        ended, self._failsafe_in_force = self._failsafe_in_force, []
        for record in ended:
            self._send_failsafe(record)
        ap = self.autopilot
        if mode == Mode.RTL:
            ap.rtl_alt_m = self.rtl_alt_m()
        ap.set_mode(mode, self.nav.state, self.xyh())
        if mode == Mode.AUTO:
            self._load_waypoints()
        self.statustext(mavlink2.MAV_SEVERITY_INFO, f"Mode {mode.name}")

    def _on_mission_change(self, mission_type: int) -> None:
        if mission_type == MISSION_TYPE_MISSION:
            self._load_waypoints()
            self.statustext(mavlink2.MAV_SEVERITY_INFO,
                            f"Mission stored: {len(self.mission.items(MISSION_TYPE_MISSION))} items")

    def _load_waypoints(self) -> None:
        items = self.mission.items(MISSION_TYPE_MISSION)
        try:
            wps = route_from_items(items, self.origin, self.cfg.wp_acceptance_radius_m)
        except MissionDecodeError as exc:
            self.statustext(mavlink2.MAV_SEVERITY_ERROR, f"Mission not flyable: {exc}"[:50])
            wps = ()
        self.autopilot.set_waypoints(wps, self.nav.state, self.xyh())
        self._sync_autopilot_to_current()

    def _sync_autopilot_to_current(self) -> None:
        """Point AUTO at the mission server's current item; in AUTO, announce the item flown to
        (MISSION_CURRENT names the waypoint being flown to, as on ArduPlane)."""
        ap = self.autopilot
        cur = self.mission.current_seq
        idx = next((i for i, w in enumerate(ap.waypoints) if w.seq >= cur), len(ap.waypoints))
        ap.set_current_waypoint(idx, self.xyh())
        if ap.mode == Mode.AUTO and idx < len(ap.waypoints) and ap.waypoints[idx].seq != cur:
            self.mission.set_current(ap.waypoints[idx].seq)  # name the item being flown to

    def _sync_mission_current(self) -> None:
        ap = self.autopilot
        if ap.wp_index < len(ap.waypoints):
            self.mission.set_current(ap.waypoints[ap.wp_index].seq)

    # -- output -------------------------------------------------------------------------------
    def statustext(self, severity: int, text: str) -> None:
        self.events.append((self.t_s, text))
        if len(self.events) > 1000:
            del self.events[:500]
        self.framing.send(mavlink2.MAVLink_statustext_message(severity, text[:50].encode()))
