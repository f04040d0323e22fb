"""Leader guidance: follow the downloaded route (plus an APF course/altitude bias) by
(alpha_c, mu_c, thrust) commands, the same quantities the follower controllers produce.

Route geometry (docs/turns.md, "Leader turns"): straight legs between waypoints, joined by
planned turns. A corner's turn is planned as a turn-rate profile (ramped at the turn-rate
acceleration the formation allows, held at the turn rate of the bank it allows, ramped down:
:func:`plan_turn`), placed so that it starts on the old leg and ends on the new one; the
leader follows the planned track with its turn rate as bank feed-forward.

    straight: chi_c = leg course - chi_int(cross-track e),          mu_ff = 0
    turn:     chi_c = planned track - chi_int(cross-track e to it),  mu_ff = atan(V omega / g)
    chi_int(e) = max_intercept (2/pi) atan(k_xt e)          (mission/pathlaw.py)
    mu_c    = mu_ff + atan(V k_chi (chi_c - chi) / g)    limited to the formation's bank
    gamma_c = atan((h_c - h) / (V tau))                  limited
    alpha_c = alpha_1g / cos(mu) + k_gamma (gamma_c - gamma) + integral
    thrust  = thrust_0 + k_V (V_c - V) + integral
``alpha_1g`` and ``thrust_0`` are taken from the aircraft at the take-over (its measured alpha
and its reported throttle); the integrators trim the rest. Integrators freeze while their
output saturates. Plain floats: one aircraft, a handful of numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mission.angles import wrap_pi
from mission.clipping import clip
from mission.flightmech import coordinated_bank_rad, turn_rate_of_tan_rad_s
from mission.pathlaw import Leg, altitude_gamma_rad, cross_track_m, intercept_offset_rad
from mission.scenario import Waypoint

from .config import LeaderGuidanceConfig
from .formation_turns import TurnLimits
from .pid import PIDBank, PIDChannelConfig
from .snapshot import LeaderReference
from .state import AircraftState

MIN_TURN_DEG = 1.0  # smaller course changes are flown as a plain leg switch
PLAN_DT_S = 0.1     # spacing of a planned turn's points (s of flight)
MAX_PLAN_POINTS = 36_000  # an hour of turn: a formation that may barely bank plans no longer


@dataclass(frozen=True)
class WindCommand:
    """What the GCS sends as an attitude setpoint: wind angles (rad) and thrust 0..1."""

    alpha_rad: float
    mu_rad: float
    thrust: float


@dataclass(frozen=True)
class RouteCommand:
    """What the route asks of the leader now: course (rad), altitude (m) and the bank
    feed-forward of a planned turn (rad), and the ``reference`` line it flies."""

    course_rad: float
    h_m: float
    bank_ff_rad: float
    reference: LeaderReference


@dataclass(frozen=True)
class TurnPath:
    """A planned turn: points (m) every ``PLAN_DT_S`` of flight, the track (rad) and turn rate
    (rad/s) at each, and the new leg's course (rad)."""

    x_m: np.ndarray
    y_m: np.ndarray
    chi_rad: np.ndarray
    omega_rad_s: np.ndarray
    course_rad: float


def turn_profile(dchi_rad: float, omega_max_rad_s: float, omega_dot_rad_s2: float
                 ) -> np.ndarray:
    """Turn rate (rad/s) every ``PLAN_DT_S`` of a turn through ``dchi_rad`` (signed): ramped at
    ``omega_dot`` up to ``omega_max`` (or less, if the turn is too short), held, ramped down."""
    total = abs(dchi_rad)
    w_pk = min(omega_max_rad_s, math.sqrt(total * omega_dot_rad_s2))
    t_ramp = w_pk / omega_dot_rad_s2
    t_hold = max(0.0, (total - w_pk * t_ramp) / w_pk)
    n = min(MAX_PLAN_POINTS, max(2, int(math.ceil((2.0 * t_ramp + t_hold) / PLAN_DT_S)) + 1))
    t = np.arange(n) * PLAN_DT_S
    t_end = 2.0 * t_ramp + t_hold
    w = np.minimum.reduce([omega_dot_rad_s2 * t, np.full(n, w_pk),
                           omega_dot_rad_s2 * np.maximum(t_end - t, 0.0)])
    w *= total / max(np.trapezoid(w, dx=PLAN_DT_S), 1e-12)  # exact total heading change
    return math.copysign(1.0, dchi_rad) * w


def plan_turn(corner_x_m: float, corner_y_m: float, c0_rad: float, c1_rad: float,
              speed_m_s: float, omega_max_rad_s: float, omega_dot_rad_s2: float) -> TurnPath:
    """The turn from the leg of course ``c0`` onto the leg of course ``c1`` through the corner,
    flown at ``speed_m_s`` with :func:`turn_profile`, placed so that it starts on the first leg
    and ends on the second (it starts ``L`` before the corner, L solved from its end point)."""
    w = turn_profile(wrap_pi(c1_rad - c0_rad), omega_max_rad_s, omega_dot_rad_s2)
    chi = c0_rad + np.concatenate(([0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * PLAN_DT_S)))
    vx, vy = speed_m_s * np.cos(chi), speed_m_s * np.sin(chi)
    px = np.concatenate(([0.0], np.cumsum(0.5 * (vx[1:] + vx[:-1]) * PLAN_DT_S)))
    py = np.concatenate(([0.0], np.cumsum(0.5 * (vy[1:] + vy[:-1]) * PLAN_DT_S)))
    # end point = L0 u0 + L1 u1 (u = unit vectors of the legs): solve for L0
    u0, u1 = (math.cos(c0_rad), math.sin(c0_rad)), (math.cos(c1_rad), math.sin(c1_rad))
    det = u0[0] * u1[1] - u0[1] * u1[0]
    if abs(det) > 1e-9:
        lead = (px[-1] * u1[1] - py[-1] * u1[0]) / det
    else:  # a reversal: no corner to solve for; turn about it symmetrically
        lead = 0.5 * (px[-1] * u0[0] + py[-1] * u0[1])
    x0, y0 = corner_x_m - lead * u0[0], corner_y_m - lead * u0[1]
    return TurnPath(x0 + px, y0 + py, chi, w, c1_rad)


def planned_turn_rate_rad_s(speed_m_s: float, limits: TurnLimits, bank_reserve: float) -> float:
    """Turn rate (rad/s) of planned turns: the bank ``limits`` allow, less the share
    ``bank_reserve`` of its tan kept for path corrections."""
    tan_mu = math.tan(limits.max_bank_rad) * (1.0 - bank_reserve)
    return turn_rate_of_tan_rad_s(speed_m_s, max(tan_mu, 1e-3))


GAMMA, SPEED = 0, 1  # the loops' channels, and their outputs (alpha rad, thrust 0..1)


def leader_loops(cfg: LeaderGuidanceConfig) -> PIDBank:
    """The leader's flight-path-angle loop (gamma error rad -> alpha rad) and speed loop (m/s
    -> thrust 0..1): one row of PI channels, each output its own channel plus a bias (the 1-g
    alpha, the take-over thrust). No derivative action: the error rate only holds the
    integrators while the error moves (gcs/pid.py)."""
    a_min, a_max = math.radians(cfg.min_alpha_deg), math.radians(cfg.max_alpha_deg)
    channels = [
        PIDChannelConfig(kp=cfg.k_gamma, ki=cfg.ki_gamma_1_s, out_min=a_min - a_max,
                         out_max=a_max - a_min, i_limit=math.radians(cfg.alpha_i_limit_deg),
                         rate_limit=math.inf),
        PIDChannelConfig(kp=cfg.k_speed_1_m_s, ki=cfg.ki_speed, out_min=-1.0, out_max=1.0,
                         i_limit=cfg.thrust_i_limit, rate_limit=math.inf),
    ]
    return PIDBank(1, channels, (GAMMA, SPEED), (a_min, 0.0), (a_max, 1.0), ((GAMMA,), (SPEED,)))


class LeaderGuidance:
    def __init__(self, cfg: LeaderGuidanceConfig, route: tuple[Waypoint, ...],
                 speed_m_s: float | None):
        """``speed_m_s``: the route's speed (m/s); None keeps the aircraft's at the take-over."""
        self.cfg = cfg
        self.route = route
        self.speed_m_s = speed_m_s
        self.index = 0
        self._leg_start: tuple[float, float] | None = None
        self.turn: TurnPath | None = None       # the turn being flown
        self._turn_k = 0                         # its point nearest the aircraft
        self._plan: tuple[tuple, TurnPath] | None = None  # the next corner's plan and its key
        self.loops = leader_loops(cfg)
        self._cos_bank_min = math.cos(math.radians(cfg.max_bank_deg))
        self._alpha_1g: float | None = None
        self._thrust_0 = 0.0
        self.cross_track_m = 0.0  # right of the leg / planned turn being flown, m
        self.reached: list[int] = []

    @property
    def engaged(self) -> bool:
        return self._alpha_1g is not None

    @property
    def turning(self) -> bool:
        """True while a planned corner turn is being flown."""
        return self.turn is not None

    @property
    def finished(self) -> bool:
        return self.index >= len(self.route)

    @property
    def thrust_trim(self) -> float:
        """The leader's thrust trim estimate (0..1): take-over thrust plus the speed integral."""
        return self._thrust_0 + float(self.loops.integ[0, SPEED])

    def handover(self, s: AircraftState, thrust: float) -> None:
        """Bumpless start from the aircraft's current alpha, bank and ``thrust`` (0..1)."""
        if self.speed_m_s is None:
            self.speed_m_s = s.speed_m_s
        self._alpha_1g = s.alpha_rad * math.cos(s.mu_rad)
        self._thrust_0 = thrust
        self.loops.reset()

    def rejoin(self, s: AircraftState) -> None:
        """Resume the leg from where the aircraft is at state ``s``, as ArduPlane does on
        resuming a mission (its previous waypoint becomes the current location): after an
        avoidance has moved the leader off its leg, it flies straight to the leg's waypoint
        instead of back to the old line, and the next corner is planned again from the new
        leg (docs/avoidance.md, "Re-forming"). Ignored while a planned turn is flown."""
        if self.turn is not None or self.finished:
            return
        self._leg_start = (s.x_m, s.y_m)
        self._plan = None

    def _corner_plan(self, wp: Waypoint, nxt: Waypoint, c0: float, speed_m_s: float,
                     limits: TurnLimits) -> TurnPath:
        key = (self.index, limits, round(speed_m_s))
        if self._plan is None or self._plan[0] != key:
            c1 = math.atan2(nxt.y_m - wp.y_m, nxt.x_m - wp.x_m)
            self._plan = key, plan_turn(wp.x_m, wp.y_m, c0, c1, speed_m_s,
                                        planned_turn_rate_rad_s(speed_m_s, limits,
                                                                self.cfg.turn_bank_reserve),
                                        limits.max_turn_accel_rad_s2)
        return self._plan[1]

    def _follow_turn(self, s: AircraftState, max_intercept_rad: float) -> tuple[float, float] | None:
        """(course, bank feed-forward) rad on the turn being flown; None once it is done."""
        path = self.turn
        k0 = self._turn_k
        k1 = min(k0 + 60, path.x_m.size)
        d2 = (path.x_m[k0:k1] - s.x_m) ** 2 + (path.y_m[k0:k1] - s.y_m) ** 2
        k = k0 + int(np.argmin(d2))
        self._turn_k = k
        if k >= path.x_m.size - 1:
            return None
        chi = float(path.chi_rad[k])
        e = cross_track_m(s.x_m, s.y_m, path.x_m[k], path.y_m[k], chi)
        self.cross_track_m = e
        course = chi - intercept_offset_rad(e, max_intercept_rad, self.cfg.cross_track_gain_1_m)
        v = max(s.speed_m_s, 50.0)
        return course, coordinated_bank_rad(v, float(path.omega_rad_s[k]))

    def _reference_course(self, s: AircraftState) -> tuple[float, float]:
        """The track (rad) and turn rate (rad/s) of the path being flown: the planned turn's
        at the leader, from its nearest point advanced by the leader's offset along it (within
        half a point's spacing either way, so the course is continuous from point to point),
        else the leg's (rate 0)."""
        if self.turn is not None:
            path, k = self.turn, self._turn_k
            chi, w = float(path.chi_rad[k]), float(path.omega_rad_s[k])
            along_m = ((s.x_m - path.x_m[k]) * math.cos(chi)
                       + (s.y_m - path.y_m[k]) * math.sin(chi))
            dt = max(-0.5 * PLAN_DT_S, min(0.5 * PLAN_DT_S, along_m / max(s.speed_m_s, 50.0)))
            return chi + w * dt, w
        if self.finished or self._leg_start is None:
            return s.chi_rad, 0.0
        wp = self.route[self.index]
        return math.atan2(wp.y_m - self._leg_start[1], wp.x_m - self._leg_start[0]), 0.0

    def route_course(self, s: AircraftState, limits: TurnLimits) -> tuple[float, float, float]:
        """(course rad, target altitude m, bank feed-forward rad) from the current position."""
        cfg = self.cfg
        if self._leg_start is None:
            self._leg_start = (s.x_m, s.y_m)
        max_intercept_rad = math.radians(cfg.max_intercept_deg)
        v = max(s.speed_m_s, 50.0)
        while self.index < len(self.route):
            wp = self.route[self.index]
            if self.turn is not None:
                out = self._follow_turn(s, max_intercept_rad)
                if out is not None:
                    return wrap_pi(out[0]), wp.h_m, out[1]
                self.turn = None  # at the turn's end: on the next leg
            x0, y0 = self._leg_start
            leg = Leg(x0, y0, wp.x_m, wp.y_m)
            track = leg.track_rad
            nxt = self.route[self.index + 1] if self.index + 1 < len(self.route) else None
            if nxt is not None and leg.length2_m2 > 0 and abs(wrap_pi(
                    math.atan2(nxt.y_m - wp.y_m, nxt.x_m - wp.x_m) - track)) >= math.radians(MIN_TURN_DEG):
                plan = self._corner_plan(wp, nxt, track, v, limits)
                if leg.along_m2(s.x_m, s.y_m) >= leg.along_m2(plan.x_m[0], plan.y_m[0]):
                    self.turn, self._turn_k, self._plan = plan, 0, None
                    self.reached.append(self.index)
                    self._leg_start = (wp.x_m, wp.y_m)
                    self.index += 1
                    continue
            elif leg.reached(s.x_m, s.y_m, wp.acceptance_radius_m):
                self.reached.append(self.index)
                self._leg_start = (wp.x_m, wp.y_m)
                self.index += 1
                continue
            e = cross_track_m(s.x_m, s.y_m, x0, y0, track)
            self.cross_track_m = e
            return wrap_pi(track - intercept_offset_rad(e, max_intercept_rad,
                                                        cfg.cross_track_gain_1_m)), wp.h_m, 0.0
        last = self.route[-1] if self.route else None
        self.cross_track_m = 0.0
        return s.chi_rad, (last.h_m if last else s.h_m), 0.0

    def follow_route(self, s: AircraftState, limits: TurnLimits) -> RouteCommand:
        """What the route asks of the leader at state ``s`` (legs reached and turns begun or
        ended on the way), with the line it flies."""
        course, h_c, bank_ff = self.route_course(s, limits)
        ref_course, ref_rate = self._reference_course(s)
        return RouteCommand(course, h_c, bank_ff,
                            LeaderReference(ref_course, self.cross_track_m, h_c, ref_rate))

    def update(self, s: AircraftState, dt_s: float, limits: TurnLimits, route: RouteCommand,
               course_bias_rad: float = 0.0, h_bias_m: float = 0.0,
               speed_bias_m_s: float = 0.0) -> WindCommand:
        """Commands for the leader at state ``s`` flying ``route`` (:meth:`follow_route` of
        this step) plus the avoidance's biases; call :meth:`handover` first. The planned turns
        respect the formation's turn-rate acceleration; the path corrections on top of them
        are not rate-limited (they are small while the plan is flown)."""
        cfg = self.cfg
        h_c, bank_ff = route.h_m, route.bank_ff_rad
        course = wrap_pi(route.course_rad + course_bias_rad)
        v = max(s.speed_m_s, 50.0)
        mu_max = min(math.radians(cfg.max_bank_deg), limits.max_bank_rad)
        turn_rate_c = cfg.k_chi_1_s * wrap_pi(course - s.chi_rad)
        mu_c = clip(bank_ff + coordinated_bank_rad(v, turn_rate_c), mu_max)
        gamma_c = clip(altitude_gamma_rad(h_c + h_bias_m - s.h_m, v, cfg.altitude_time_constant_s),
                       math.radians(cfg.max_gamma_deg))
        e = np.array([[gamma_c - s.gamma_rad, self.speed_m_s + speed_bias_m_s - s.speed_m_s]])
        # the 1-g alpha at this bank (its load factor), and the take-over thrust
        bias = np.array([[self._alpha_1g / max(math.cos(s.mu_rad), self._cos_bank_min),
                          self._thrust_0]])
        ec = self.loops.update_rate(e, dt_s)
        alpha_c, thrust = self.loops.compute(e, ec, self.loops.kp0, self.loops.ki0,
                                             self.loops.kd0, bias, dt_s)[0].tolist()
        return WindCommand(alpha_c, mu_c, thrust)
