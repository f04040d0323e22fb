"""The inner NDI loops: fast (body rates -> surfaces, INDI) and slow (attitude -> body rates).

Both run every plant step with plain floats (a handful of numbers per aircraft: numpy would be
10x slower here). Each takes ``dt_s`` and owns its limits; neither reads a clock.

Fast loop (incremental NDI, see :mod:`vehicle_sim.onboard_model` for why incremental):
    nu = K (omega_c - omega)                      desired angular acceleration, rad/s^2
    delta_c = delta_0 + B(alpha, qbar)^-1 (nu - omega_dot_0)
with ``omega_dot_0`` the measured angular acceleration (finite difference of the rate gyros) and
``delta_0`` the measured surface positions, both passed through the same first-order filter so
they stay synchronised. Aileron and rudder are solved together (2x2: roll-yaw coupling of the
surfaces and the Ixz cross inertia); elevator alone. The result is clipped to the travel; since
it is always built on the *measured* position there is nothing to wind up.

Slow loop (NDI of the attitude kinematics, exact, no model needed):
    phi_dot_d   = k_roll  * (phi_c - phi),   theta_dot_d = k_pitch * (theta_c - theta)
    psi_dot     = g tan(phi) / V                     (coordinated turn)
    p = phi_dot - psi_dot sin(theta)
    q = theta_dot cos(phi) + psi_dot sin(phi) cos(theta)
    r = -theta_dot sin(phi) + psi_dot cos(phi) cos(theta) + k_beta * beta
Euler-rate demands are rate-limited, q is reduced near the alpha limit (alpha protection).
"""

from __future__ import annotations

import math

from mission.angles import wrap_pi
from mission.clipping import clip
from mission.flightmech import coordinated_turn_rate_rad_s

from .config import Configured, FastLoopConfig, SlowLoopConfig
from .onboard_model import OnboardModel
from .plant import PlantState


class FastLoop(Configured):
    """INDI rate loop: (p_c, q_c, r_c) rad/s -> (aileron, elevator, rudder) normalised -1..1."""

    def __init__(self, cfg: FastLoopConfig, model: OnboardModel):
        self.cfg = cfg
        self.model = model
        self._dt_s = self._w = None  # the step the filter weight was computed for, and it
        self.reset()

    def reset(self) -> None:
        self._primed = False
        self._pp = self._pq = self._pr = 0.0  # (p, q, r) of the previous step
        self._pd = self._qd = self._rd = 0.0  # filtered angular accelerations
        self._ua = self._ue = self._ur = 0.0  # filtered surface positions (norm)

    def update(self, s: PlantState, p_c: float, q_c: float, r_c: float,
               dt_s: float) -> tuple[float, float, float]:
        cfg = self.cfg
        if dt_s != self._dt_s:
            self._dt_s = dt_s
            self._w = dt_s / (dt_s + 1.0 / (2.0 * math.pi * cfg.sync_filter_hz))
        w = self._w
        p, q, r = s.p_rad_s, s.q_rad_s, s.r_rad_s
        if not self._primed:
            self._primed = True
            self._pp, self._pq, self._pr = p, q, r
            self._ua, self._ue, self._ur = s.aileron_norm, s.elevator_norm, s.rudder_norm
        self._pd += w * ((p - self._pp) / dt_s - self._pd)
        self._qd += w * ((q - self._pq) / dt_s - self._qd)
        self._rd += w * ((r - self._pr) / dt_s - self._rd)
        self._pp, self._pq, self._pr = p, q, r
        self._ua += w * (s.aileron_norm - self._ua)
        self._ue += w * (s.elevator_norm - self._ue)
        self._ur += w * (s.rudder_norm - self._ur)

        qbar = s.qbar_pa
        p_a, p_r, q_e, r_a, r_r = self.model.effectiveness(  # max(qbar, 1000), NaN as max
            s.alpha_rad, 1000.0 if 1000.0 > qbar else qbar)
        dv_p = cfg.k_p_1_s * (p_c - p) - self._pd
        dv_q = cfg.k_q_1_s * (q_c - q) - self._qd
        dv_r = cfg.k_r_1_s * (r_c - r) - self._rd
        det = p_a * r_r - p_r * r_a
        d_ail = (r_r * dv_p - p_r * dv_r) / det
        d_rud = (p_a * dv_r - r_a * dv_p) / det
        d_ele = dv_q / q_e
        d = self.model.data
        ail = d.aileron.to_norm(d.aileron.to_rad(self._ua) + d_ail)
        ele = d.elevator.to_norm(d.elevator.to_rad(self._ue) + d_ele)
        rud = d.rudder.to_norm(d.rudder.to_rad(self._ur) + d_rud)
        return ail, ele, rud


class SlowLoop(Configured):
    """Attitude loop: (roll_c, pitch_c) rad [+ body-rate feed-forward] -> (p_c, q_c, r_c)."""

    def __init__(self, cfg: SlowLoopConfig):
        self.cfg = cfg
        self._max_p = math.radians(cfg.max_roll_rate_deg_s)
        self._max_q = math.radians(cfg.max_pitch_rate_deg_s)
        self._max_r = math.radians(cfg.max_yaw_rate_deg_s)
        self.max_roll_rad = math.radians(cfg.max_roll_deg)
        self.max_pitch_rad = math.radians(cfg.max_pitch_deg)
        self._max_alpha = math.radians(cfg.max_alpha_deg)

    def update(self, s: PlantState, roll_c: float, pitch_c: float,
               ff_p: float = 0.0, ff_q: float = 0.0) -> tuple[float, float, float]:
        cfg = self.cfg
        roll_c = clip(roll_c, self.max_roll_rad)
        pitch_c = clip(pitch_c, self.max_pitch_rad)
        phi, theta = s.roll_rad, s.pitch_rad
        phi_dot = clip(cfg.k_roll_1_s * wrap_pi(roll_c - phi), self._max_p) + ff_p
        theta_dot = clip(cfg.k_pitch_1_s * (pitch_c - theta), self._max_q) + ff_q
        v = max(s.tas_m_s, 50.0)
        psi_dot = coordinated_turn_rate_rad_s(v, clip(phi, 1.4))
        sphi, cphi = math.sin(phi), math.cos(phi)
        sth, cth = math.sin(theta), math.cos(theta)
        p_c = phi_dot - psi_dot * sth
        q_c = theta_dot * cphi + psi_dot * sphi * cth
        r_c = -theta_dot * sphi + psi_dot * cphi * cth + cfg.k_beta_1_s * s.beta_rad
        # alpha protection: no pitch-up demand that would take alpha past its limit
        q_alpha_max = cfg.k_alpha_limit_1_s * (self._max_alpha - s.alpha_rad) + psi_dot * sphi * cth
        if q_c > q_alpha_max:
            q_c = q_alpha_max
        return clip(p_c, self._max_p * 1.2), clip(q_c, self._max_q * 2.0), clip(r_c, self._max_r)
