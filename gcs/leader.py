"""Leader guidance: follow the downloaded route (plus an APF course/altitude bias) by
(alpha_c, mu_c, thrust) commands, the same quantities the follower controllers produce.

    chi_c   = route course (line following with cross-track intercept) + APF course bias
    mu_c    = atan(V k_chi (chi_c - chi) / g)                    limited to max bank
    gamma_c = atan((h_c - h) / (V tau))                          limited
    alpha_c = alpha_1g / cos(mu) + k_gamma (gamma_c - gamma) + integral
    thrust  = trim + k_V (V_c - V) + integral
``alpha_1g`` is learned from the first sample (the trimmed alpha). Integrators freeze while
their output saturates. Plain floats: one aircraft, a handful of numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .config import LeaderGuidanceConfig
from .state import AircraftState

G0 = 9.80665


def wrap_pi(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def clip(x: float, lim: float) -> float:
    return lim if x > lim else (-lim if x < -lim else x)


@dataclass(frozen=True)
class RoutePoint:
    """A route waypoint in the local frame (m)."""

    x_m: float
    y_m: float
    h_m: float
    acceptance_radius_m: float


@dataclass(frozen=True)
class WindCommand:
    """What the GCS sends as an attitude setpoint: wind angles (rad) and thrust 0..1."""

    alpha_rad: float
    mu_rad: float
    thrust: float


class LeaderGuidance:
    def __init__(self, cfg: LeaderGuidanceConfig, route: tuple[RoutePoint, ...], speed_m_s: float):
        self.cfg = cfg
        self.route = route
        self.speed_m_s = speed_m_s
        self.index = 0
        self._leg_start: tuple[float, float] | None = None
        self._i_gamma = 0.0
        self._i_speed = 0.0
        self._alpha_1g: float | None = None
        self.course_cmd_rad = 0.0
        self.reached: list[int] = []

    @property
    def finished(self) -> bool:
        return self.index >= len(self.route)

    def handover(self, s: AircraftState, thrust: float) -> None:
        """Bumpless start from the aircraft's current alpha and thrust."""
        self._alpha_1g = s.alpha_rad * math.cos(s.mu_rad)
        self._i_gamma = 0.0
        self._i_speed = thrust - self.cfg.trim_thrust

    def route_course(self, s: AircraftState) -> tuple[float, float]:
        """(course rad, target altitude m) along the route from the current position."""
        if self._leg_start is None:
            self._leg_start = (s.x_m, s.y_m)
        while self.index < len(self.route):
            wp = self.route[self.index]
            x0, y0 = self._leg_start
            d = math.hypot(wp.x_m - s.x_m, wp.y_m - s.y_m)
            along = (s.x_m - x0) * (wp.x_m - x0) + (s.y_m - y0) * (wp.y_m - y0)
            leg2 = (wp.x_m - x0) ** 2 + (wp.y_m - y0) ** 2
            if d <= wp.acceptance_radius_m or (leg2 > 0 and along >= leg2):
                self.reached.append(self.index)
                self._leg_start = (wp.x_m, wp.y_m)
                self.index += 1
                continue
            track = math.atan2(wp.y_m - y0, wp.x_m - x0)
            e = -(s.x_m - x0) * math.sin(track) + (s.y_m - y0) * math.cos(track)
            course = track - math.radians(self.cfg.max_intercept_deg) * (2 / math.pi) * math.atan(
                self.cfg.cross_track_gain_1_m * e)
            return wrap_pi(course), wp.h_m
        last = self.route[-1] if self.route else None
        return s.chi_rad, (last.h_m if last else s.h_m)

    def update(self, s: AircraftState, dt_s: float, course_bias_rad: float = 0.0,
               h_bias_m: float = 0.0) -> WindCommand:
        cfg = self.cfg
        if self._alpha_1g is None:
            self.handover(s, cfg.trim_thrust)
        course, h_c = self.route_course(s)
        course = wrap_pi(course + course_bias_rad)
        self.course_cmd_rad = course
        v = max(s.speed_m_s, 50.0)
        mu_max = math.radians(cfg.max_bank_deg)
        mu_c = clip(math.atan(v * cfg.k_chi_1_s * wrap_pi(course - s.chi_rad) / G0), mu_max)
        gamma_c = clip(math.atan2(h_c + h_bias_m - s.h_m, v * cfg.altitude_time_constant_s),
                       math.radians(cfg.max_gamma_deg))
        e_g = gamma_c - s.gamma_rad
        alpha_raw = (self._alpha_1g / max(math.cos(s.mu_rad), 0.3) + cfg.k_gamma * e_g
                     + self._i_gamma)
        a_max = math.radians(cfg.max_alpha_deg)
        alpha_c = min(max(alpha_raw, -0.05), a_max)
        if alpha_c == alpha_raw:
            self._i_gamma = clip(self._i_gamma + cfg.ki_gamma_1_s * e_g * dt_s, 0.1)
        e_v = self.speed_m_s - s.speed_m_s
        raw = cfg.trim_thrust + cfg.k_speed_1_m_s * e_v + self._i_speed
        thrust = min(max(raw, 0.0), 1.0)
        if thrust == raw:
            self._i_speed = clip(self._i_speed + cfg.ki_speed * e_v * dt_s, 0.5)
        return WindCommand(alpha_c, mu_c, thrust)
