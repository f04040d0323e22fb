"""The outer NDI loops for the onboard modes: very slow (V, gamma, chi -> roll, pitch, thrust)
and slowest (position -> V, gamma, chi). GUIDED attitude setpoints bypass both.

Very slow loop, NDI on the point-mass equations with the onboard lift model:
    chi_dot_d   = k_chi (chi_c - chi)          ->  roll_c = atan(V chi_dot_d / g)
    gamma_dot_d = k_gamma (gamma_c - gamma) + integral
    n_z = (V gamma_dot_d + g cos gamma) / (g cos roll)
    alpha_c = CL^-1(n_z m g / (qbar S), Mach)  (onboard CLalpha table)
    pitch_c = gamma + alpha_c cos(roll)
    thrust  = trim + k_V (V_c - V) + integral   (MAVLink thrust units 0..1)
Integrators are frozen while their output saturates (conditional integration, no wind-up).

Slowest loop: straight-line following with a cross-track intercept law, a loiter circle
(vector field), and an altitude law gamma_c = atan((h_c - h) / (V tau)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from mission.angles import G0_M_S2 as G0, wrap_pi
from mission.clipping import clip
from mission.flightmech import coordinated_bank_rad
from mission.pathlaw import altitude_gamma_rad, cross_track_m, intercept_offset_rad

from .config import Configured, SlowestLoopConfig, VerySlowLoopConfig
from .onboard_model import OnboardModel
from .plant import PlantState


@dataclass(frozen=True)
class FlightPathCommand:
    """Very-slow-loop input: airspeed (m/s), flight-path angle (rad), ground track (rad)."""

    speed_m_s: float
    gamma_rad: float
    course_rad: float


class FlightPathLoop(Configured):
    """(V_c, gamma_c, chi_c) -> (roll_c rad, pitch_c rad, thrust 0..1)."""

    def __init__(self, cfg: VerySlowLoopConfig, model: OnboardModel, trim_thrust: float):
        self.cfg = cfg
        self.model = model
        self.trim_thrust = trim_thrust
        self.max_bank_rad = math.radians(cfg.max_bank_deg)
        self.max_gamma_rad = math.radians(cfg.max_gamma_deg)
        self.reset()

    def reset(self, thrust: float | None = None) -> None:
        """Restart the integrators; ``thrust`` (the current one) makes the hand-over bumpless."""
        self._i_gamma = 0.0
        self._i_speed = 0.0 if thrust is None else thrust - self.trim_thrust
        self._alpha_bias = None  # learned on the next update: measured minus modelled alpha

    def update(self, s: PlantState, cmd: FlightPathCommand, dt_s: float) -> tuple[float, float, float]:
        cfg = self.cfg
        v = max(s.tas_m_s, 50.0)
        chi = s.course_rad
        chi_dot = cfg.k_chi_1_s * wrap_pi(cmd.course_rad - chi)
        roll_c = clip(coordinated_bank_rad(v, chi_dot), self.max_bank_rad)

        gamma = s.gamma_rad
        gamma_c = clip(cmd.gamma_rad, self.max_gamma_rad)
        e_g = gamma_c - gamma
        gamma_dot = cfg.k_gamma_1_s * e_g + self._i_gamma
        croll = max(math.cos(s.roll_rad), 0.3)
        n_z = (v * gamma_dot + G0 * math.cos(gamma)) / (G0 * croll)
        n_z_lim = clip(n_z, 4.0)
        if n_z == n_z_lim:
            self._i_gamma += cfg.ki_gamma_1_s2 * e_g * dt_s
            self._i_gamma = clip(self._i_gamma, 0.2)
        mass_kg = self.model.data.empty_mass_kg + s.fuel_kg
        qbar = max(s.qbar_pa, 1000.0)
        cl = n_z_lim * mass_kg * G0 / (qbar * self.model.data.wing_area_m2)
        if self._alpha_bias is None:  # bumpless entry: start from the alpha actually flown
            cl_now = s.nz_g * mass_kg * G0 / (qbar * self.model.data.wing_area_m2)
            self._alpha_bias = clip(s.alpha_rad - self.model.alpha_for_lift(cl_now, s.mach), 0.05)
        alpha_c = self.model.alpha_for_lift(cl, s.mach) + self._alpha_bias
        pitch_c = gamma + alpha_c * math.cos(s.roll_rad)

        e_v = cmd.speed_m_s - s.tas_m_s
        raw = self.trim_thrust + cfg.k_speed_1_s * e_v + self._i_speed
        thrust = min(max(raw, 0.0), 1.0)
        if thrust == raw or (raw > 1.0 and e_v < 0) or (raw < 0.0 and e_v > 0):
            self._i_speed += cfg.ki_speed_1_s2 * e_v * dt_s
        return roll_c, pitch_c, thrust


class Navigator:
    """Position laws of the slowest loop (all positions local: x north, y east, h up, m)."""

    def __init__(self, cfg: SlowestLoopConfig, max_gamma_rad: float):
        self.cfg = cfg
        self.max_gamma_rad = max_gamma_rad
        self._max_intercept = math.radians(cfg.max_intercept_deg)

    def gamma_for_altitude(self, h_m: float, h_c_m: float, speed_m_s: float) -> float:
        return clip(altitude_gamma_rad(h_c_m - h_m, max(speed_m_s, 50.0),
                                        self.cfg.altitude_time_constant_s), self.max_gamma_rad)

    def course_on_line(self, x: float, y: float, x0: float, y0: float, x1: float,
                       y1: float) -> float:
        """Course to follow the line (x0, y0) -> (x1, y1), intercepting it if off track."""
        track = math.atan2(y1 - y0, x1 - x0)
        e = cross_track_m(x, y, x0, y0, track)
        return wrap_pi(track - intercept_offset_rad(e, self._max_intercept,
                                                    self.cfg.cross_track_gain_1_m))

    def course_to_point(self, x: float, y: float, xt: float, yt: float) -> float:
        return math.atan2(yt - y, xt - x)

    def course_on_circle(self, x: float, y: float, xc: float, yc: float, radius_m: float,
                         clockwise: bool = True) -> float:
        """Vector-field loiter: tangent course plus a radial correction toward the circle."""
        d = math.hypot(x - xc, y - yc)
        bearing_out = math.atan2(y - yc, x - xc)
        tangent = bearing_out + (math.pi / 2 if clockwise else -math.pi / 2)
        corr = (math.pi / 2) * (2.0 / math.pi) * math.atan(self.cfg.loiter_gain_1_m * (d - radius_m))
        return wrap_pi(tangent + (corr if clockwise else -corr))

