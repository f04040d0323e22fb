"""Onboard modes: which loops fly the aircraft, and what they are asked to do.

GUIDED attitude setpoints enter at the slow loop (fast + slow loops fly them); every other mode
(AUTO, LOITER, CIRCLE, RTL, CRUISE = hold course, FBWA/MANUAL = wings level) runs all four
loops. Mode numbers are ArduPlane's (mission/modes.py), so MAVProxy, pymavlink and
QGroundControl name them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from mission.encoding import RouteWaypoint
from mission.modes import Mode
from mission.pathlaw import Leg

from .config import NdiConfig
from .flight_path import FlightPathCommand, FlightPathLoop, Navigator
from .home import Home
from .ndi import FastLoop, SlowLoop, cascade
from .aircraft_types import AircraftType, aircraft_type
from .onboard_model import OnboardModel, load_aircraft_data
from .plant import PlantState

_GUIDED = Mode.GUIDED  # a module global: cheaper than the enum class attribute every step


class AttitudeTarget(NamedTuple):
    """A validated GUIDED setpoint: roll/pitch (rad), thrust 0..1, optional rate feed-forward.
    (Immutable; a named tuple because one is built per setpoint, 50 a second.)"""

    roll_rad: float
    pitch_rad: float
    thrust: float
    roll_rate_rad_s: float = 0.0
    pitch_rate_rad_s: float = 0.0


@dataclass
class _Hold:
    """What a hold-course / loiter / fly-to mode captured on entry."""

    course_rad: float = 0.0
    h_m: float = 0.0
    speed_m_s: float = 200.0
    xc_m: float = 0.0
    yc_m: float = 0.0
    level_first: bool = False  # RTL: still on the entry course, climbing to the RTL altitude


class Autopilot:
    """Runs the mode logic and the NDI cascade, one plant step at a time."""

    def __init__(self, ndi: NdiConfig, trim_thrust: float, cruise_speed_m_s: float, home: Home,
                 aircraft: AircraftType | None = None):
        self.aircraft = aircraft or aircraft_type()
        model = OnboardModel(ndi.fast.effectiveness_scale, ndi.very_slow.lift_scale,
                             load_aircraft_data(self.aircraft.model))
        self.fast = FastLoop(ndi.fast, model)
        self.slow = SlowLoop(ndi.slow)
        self.path = FlightPathLoop(ndi.very_slow, model, trim_thrust)
        self.nav = Navigator(ndi.slowest, self.path.max_gamma_rad)
        self.loiter_radius_m = ndi.slowest.loiter_radius_m
        self.cruise_speed_m_s = cruise_speed_m_s
        self.trim_thrust = trim_thrust
        self.mode = Mode.GUIDED
        self.attitude_target: AttitudeTarget | None = None
        self.guided_point: tuple[float, float, float] | None = None  # (x, y, h)
        self.waypoints: tuple[RouteWaypoint, ...] = ()
        self.wp_index = 0
        self.home = home  # RTL flies to where it is when RTL is entered
        self.rtl_alt_m = 3000.0
        # RTL climbs (or descends) to its altitude on the entry course, wings level, before it
        # turns home, when it starts further than this from it (ArduPlane's RTL_CLIMB_MIN taken
        # to the whole climb). With altitudes stacked per sysid, the aircraft of a formation
        # that lost its GCS together are stacked before they turn: turning at once, the two
        # sides of a wedge turn towards each other to reach a home point behind them.
        # None: turn at once.
        self.rtl_level_until_m: float | None = 30.0
        self.hold = _Hold()
        self.last_thrust = trim_thrust
        self._leg_start = (0.0, 0.0)
        self.reached: list[int] = []  # mission seqs reached since last poll
        self.wp_min_distance_m: dict[int, float] = {}
        # what the outer loops asked for on the last step (NAV_CONTROLLER_OUTPUT): roll and
        # pitch commands (rad) and the flight-path command (None while attitude setpoints fly)
        self.nav_roll_rad = 0.0
        self.nav_pitch_rad = 0.0
        self.last_command: FlightPathCommand | None = None

    # -- mode changes -------------------------------------------------------------------------
    def set_mode(self, mode: Mode, s: PlantState, xyh: tuple[float, float, float]) -> None:
        """Enter ``mode`` from the current state; bumpless for the outer-loop integrators."""
        x, y, h = xyh
        self.mode = mode
        self.hold = _Hold(course_rad=s.course_rad, h_m=h, speed_m_s=max(s.tas_m_s, 80.0),
                          xc_m=x, yc_m=y)
        self.path.reset(self.last_thrust)
        if mode == Mode.GUIDED:
            self.attitude_target = None
            self.guided_point = None
        elif mode == Mode.AUTO:
            self._leg_start = (x, y)
        elif mode == Mode.RTL:
            self.hold.xc_m, self.hold.yc_m, _ = self.home.xyh()
            self.hold.h_m = self.rtl_alt_m
            self.hold.speed_m_s = self.cruise_speed_m_s
            self.hold.level_first = (self.rtl_level_until_m is not None
                                     and abs(h - self.rtl_alt_m) > self.rtl_level_until_m)

    def set_cruise_speed(self, speed_m_s: float) -> None:
        """Fly ``speed_m_s`` (m/s TAS) in the modes that hold a speed, from now on."""
        self.cruise_speed_m_s = speed_m_s
        self.hold.speed_m_s = speed_m_s

    def fly_to(self, xyh: tuple[float, float, float]) -> None:
        """GUIDED: fly to the local point (m) and loiter there, at the cruise speed."""
        self.attitude_target = None
        self.guided_point = xyh
        self.hold.speed_m_s = self.cruise_speed_m_s

    def set_waypoints(self, wps: tuple[RouteWaypoint, ...], s: PlantState,
                      xyh: tuple[float, float, float]) -> None:
        self.waypoints = wps
        self.wp_index = 0 if self.wp_index >= len(wps) else self.wp_index
        self._leg_start = (xyh[0], xyh[1])

    def set_current_waypoint(self, index: int, xyh: tuple[float, float, float]) -> None:
        self.wp_index = max(0, min(index, len(self.waypoints)))
        self._leg_start = (xyh[0], xyh[1])

    # -- one step ---------------------------------------------------------------------------
    def step(self, s: PlantState, xyh: tuple[float, float, float], dt_s: float
             ) -> tuple[float, float, float, float]:
        """-> (aileron, elevator, rudder normalised, throttle 0..2)."""
        if self.mode == _GUIDED and self.attitude_target is not None:
            t = self.attitude_target
            roll_c, pitch_c, thrust = t.roll_rad, t.pitch_rad, t.thrust
            ff_p, ff_q = t.roll_rate_rad_s, t.pitch_rate_rad_s
            self.path.reset(thrust)
            self.last_command = None
        else:
            cmd = self._flight_path_command(s, xyh)
            roll_c, pitch_c, thrust = self.path.update(s, cmd, dt_s)
            ff_p = ff_q = 0.0
            self.last_command = cmd
        self.nav_roll_rad, self.nav_pitch_rad = roll_c, pitch_c
        self.last_thrust = thrust
        fast = self.fast
        ail, ele, rud = cascade(roll_c, pitch_c, ff_p, ff_q, s.roll_rad, s.pitch_rad, s.tas_m_s,
                                s.alpha_rad, s.beta_rad, s.mach, s.qbar_pa, s.p_rad_s, s.q_rad_s,
                                s.r_rad_s, s.aileron_norm, s.elevator_norm, s.rudder_norm, dt_s,
                                self.slow.gains, fast.gains, fast.model.vector, fast.state)
        return ail, ele, rud, self.aircraft.thrust_to_throttle(thrust)

    def target_xyh(self) -> tuple[float, float, float] | None:
        """The point the current mode flies to or around (local m), or None (hold course,
        wings level, attitude setpoints)."""
        mode, hold = self.mode, self.hold
        if mode == Mode.AUTO and self.wp_index < len(self.waypoints):
            wp = self.waypoints[self.wp_index]
            return wp.x_m, wp.y_m, wp.h_m
        if mode == Mode.GUIDED:
            return None if self.attitude_target is not None else self.guided_point
        if mode in (Mode.AUTO, Mode.LOITER, Mode.CIRCLE, Mode.RTL):
            return hold.xc_m, hold.yc_m, hold.h_m
        return None

    @property
    def leg_start_xy(self) -> tuple[float, float]:
        """Where the AUTO leg being flown starts (local m)."""
        return self._leg_start

    def _flight_path_command(self, s: PlantState, xyh: tuple[float, float, float]
                             ) -> FlightPathCommand:
        x, y, h = xyh
        hold, nav = self.hold, self.nav
        mode = self.mode
        v = s.tas_m_s
        if mode == Mode.AUTO and self.wp_index < len(self.waypoints):
            wp = self.waypoints[self.wp_index]
            d = math.hypot(wp.x_m - x, wp.y_m - y)
            best = self.wp_min_distance_m.get(wp.seq)
            self.wp_min_distance_m[wp.seq] = d if best is None else min(best, d)
            x0, y0 = self._leg_start
            if Leg(x0, y0, wp.x_m, wp.y_m).reached(x, y, wp.acceptance_radius_m):
                self.reached.append(wp.seq)
                self._leg_start = (wp.x_m, wp.y_m)
                self.wp_index += 1
                if self.wp_index >= len(self.waypoints):
                    hold.xc_m, hold.yc_m, hold.h_m = wp.x_m, wp.y_m, wp.h_m
                return self._flight_path_command(s, xyh)
            course = nav.course_on_line(x, y, x0, y0, wp.x_m, wp.y_m)
            return FlightPathCommand(self.cruise_speed_m_s, nav.gamma_for_altitude(h, wp.h_m, v),
                                     course)
        if mode == Mode.AUTO:  # mission finished: loiter at the last waypoint
            return self._loiter(x, y, h, v)
        if mode in (Mode.LOITER, Mode.CIRCLE):
            return self._loiter(x, y, h, v)
        if mode == Mode.RTL:
            if hold.level_first:
                if abs(h - hold.h_m) > self.rtl_level_until_m:
                    return FlightPathCommand(hold.speed_m_s,
                                             nav.gamma_for_altitude(h, hold.h_m, v),
                                             hold.course_rad)
                hold.level_first = False
            d = math.hypot(hold.xc_m - x, hold.yc_m - y)
            if d > 1.5 * self.loiter_radius_m:
                course = nav.course_to_point(x, y, hold.xc_m, hold.yc_m)
                return FlightPathCommand(hold.speed_m_s, nav.gamma_for_altitude(h, hold.h_m, v),
                                         course)
            return self._loiter(x, y, h, v)
        if mode == Mode.GUIDED and self.guided_point is not None:
            gx, gy, gh = self.guided_point
            hold.xc_m, hold.yc_m, hold.h_m = gx, gy, gh
            if math.hypot(gx - x, gy - y) > 1.5 * self.loiter_radius_m:
                return FlightPathCommand(self.cruise_speed_m_s, nav.gamma_for_altitude(h, gh, v),
                                         nav.course_to_point(x, y, gx, gy))
            return self._loiter(x, y, h, v)
        # CRUISE (hold course), FBWA/MANUAL (wings level), GUIDED before its first setpoint
        return FlightPathCommand(hold.speed_m_s, nav.gamma_for_altitude(h, hold.h_m, v),
                                 hold.course_rad)

    def _loiter(self, x: float, y: float, h: float, v: float) -> FlightPathCommand:
        hold = self.hold
        course = self.nav.course_on_circle(x, y, hold.xc_m, hold.yc_m, self.loiter_radius_m)
        return FlightPathCommand(hold.speed_m_s, self.nav.gamma_for_altitude(h, hold.h_m, v), course)
