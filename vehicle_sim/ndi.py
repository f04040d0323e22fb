"""The inner NDI loops: fast (body rates -> surfaces, INDI) and slow (attitude -> body rates).

Both run every plant step as numba kernels over scalars (:mod:`mission.jit`); their gains and
limits are float64 vectors built from the frozen configs (``S_*``, ``F_*`` indices), the fast
loop's filter state a float64 vector it owns (``Z_*``). :func:`cascade` runs the two in one
kernel call, as the autopilot does every step. Each takes ``dt_s`` and owns its limits; neither
reads a clock.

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

import numpy as np

from mission.angles import wrap_pi
from mission.clipping import clip
from mission.flightmech import turn_rate_of_tan_rad_s
from mission.jit import kernel

from .config import Configured, FastLoopConfig, SlowLoopConfig
from .onboard_model import (M_AIL_NEG, M_AIL_POS, M_ELE_NEG, M_ELE_POS, M_RUD_NEG, M_RUD_POS,
                            OnboardModel, effectiveness_of, norm_to_rad, rad_to_norm)
from .plant import PlantState

# the shared scalar laws, compiled for the kernels (the same source)
_wrap_pi = kernel()(wrap_pi)
_clip = kernel()(clip)
_turn_rate_of_tan = kernel()(turn_rate_of_tan_rad_s)

# SlowLoop.gains: bandwidths (1/s) and limits (rad/s, rad)
S_K_ROLL, S_K_PITCH, S_K_BETA, S_K_ALPHA_LIMIT = 0, 1, 2, 3
S_MAX_P, S_MAX_Q, S_MAX_R = 4, 5, 6
S_MAX_ROLL, S_MAX_PITCH, S_MAX_ALPHA = 7, 8, 9
S_SIZE = 10
# FastLoop.gains: rate-error bandwidths (1/s) and the sync filter's corner (Hz)
F_K_P, F_K_Q, F_K_R, F_SYNC_HZ = 0, 1, 2, 3
# FastLoop.state: previous (p, q, r) rad/s, filtered angular accelerations rad/s^2, filtered
# surface positions (norm), and whether the filters have been primed (0/1)
Z_P, Z_Q, Z_R, Z_PD, Z_QD, Z_RD, Z_UA, Z_UE, Z_UR, Z_PRIMED = range(10)
Z_SIZE = 10


def _slow_example() -> tuple:
    from .config import load_settings
    return (0.1, 0.05, 0.0, 0.0, 0.0, 0.05, 200.0, 0.05, 0.0,
            SlowLoop(load_settings().ndi.slow).gains)


@kernel(_slow_example)
def attitude_rates(roll_c, pitch_c, ff_p, ff_q, phi, theta, tas_m_s, alpha, beta, g):
    """Slow loop: roll/pitch commands (rad) and body-rate feed-forward (rad/s) at attitude
    ``phi``, ``theta``, airspeed ``tas_m_s`` (m/s), ``alpha``, ``beta`` (rad) with the gains
    ``g`` -> body-rate commands (p_c, q_c, r_c) rad/s."""
    roll_c = _clip(roll_c, g[S_MAX_ROLL])
    pitch_c = _clip(pitch_c, g[S_MAX_PITCH])
    phi_dot = _clip(g[S_K_ROLL] * _wrap_pi(roll_c - phi), g[S_MAX_P]) + ff_p
    theta_dot = _clip(g[S_K_PITCH] * (pitch_c - theta), g[S_MAX_Q]) + ff_q
    v = 50.0 if 50.0 > tas_m_s else tas_m_s  # max(tas, 50)
    psi_dot = _turn_rate_of_tan(v, math.tan(_clip(phi, 1.4)))  # coordinated turn
    sphi, cphi = math.sin(phi), math.cos(phi)
    sth, cth = math.sin(theta), math.cos(theta)
    p_c = phi_dot - psi_dot * sth
    q_c = theta_dot * cphi + psi_dot * sphi * cth
    r_c = -theta_dot * sphi + psi_dot * cphi * cth + g[S_K_BETA] * beta
    # alpha protection: no pitch-up demand that would take alpha past its limit
    q_alpha_max = g[S_K_ALPHA_LIMIT] * (g[S_MAX_ALPHA] - alpha) + psi_dot * sphi * cth
    if q_c > q_alpha_max:
        q_c = q_alpha_max
    return (_clip(p_c, g[S_MAX_P] * 1.2), _clip(q_c, g[S_MAX_Q] * 2.0),
            _clip(r_c, g[S_MAX_R]))


def _fast_example() -> tuple:
    from .config import load_settings
    fast = FastLoop(load_settings().ndi.fast, OnboardModel())
    return (0.01, 0.02, 0.0, 0.0, 0.01, 0.0, 0.05, 0.6, 30000.0, 0.0, 0.0, 0.0, 1.0 / 120.0,
            fast.gains, fast.model.vector, fast.state.copy())


@kernel(_fast_example)
def indi_surfaces(p_c, q_c, r_c, p, q, r, alpha, mach, qbar_pa, ail_pos, ele_pos, rud_pos,
                  dt_s, g, m, z):
    """Fast loop (INDI): body-rate commands and rates (rad/s), ``alpha`` (rad), ``mach``,
    ``qbar_pa`` (Pa), measured surface positions (norm) over a step of ``dt_s`` (s), gains ``g``, model
    vector ``m`` -> surface commands (aileron, elevator, rudder) normalised -1..1, clipped to
    the travel. Updates the filter state ``z`` in place."""
    w = dt_s / (dt_s + 1.0 / (2.0 * math.pi * g[F_SYNC_HZ]))
    if z[Z_PRIMED] == 0.0:
        z[Z_PRIMED] = 1.0
        z[Z_P], z[Z_Q], z[Z_R] = p, q, r
        z[Z_UA], z[Z_UE], z[Z_UR] = ail_pos, ele_pos, rud_pos
    pd = z[Z_PD] + w * ((p - z[Z_P]) / dt_s - z[Z_PD])
    qd = z[Z_QD] + w * ((q - z[Z_Q]) / dt_s - z[Z_QD])
    rd = z[Z_RD] + w * ((r - z[Z_R]) / dt_s - z[Z_RD])
    ua = z[Z_UA] + w * (ail_pos - z[Z_UA])
    ue = z[Z_UE] + w * (ele_pos - z[Z_UE])
    ur = z[Z_UR] + w * (rud_pos - z[Z_UR])
    z[Z_PD], z[Z_QD], z[Z_RD] = pd, qd, rd
    z[Z_P], z[Z_Q], z[Z_R] = p, q, r
    z[Z_UA], z[Z_UE], z[Z_UR] = ua, ue, ur

    # max(qbar, 1000), NaN as max
    p_a, p_r, q_e, r_a, r_r = effectiveness_of(alpha, mach, 1000.0 if 1000.0 > qbar_pa else qbar_pa,
                                              m)
    dv_p = g[F_K_P] * (p_c - p) - pd
    dv_q = g[F_K_Q] * (q_c - q) - qd
    dv_r = g[F_K_R] * (r_c - r) - rd
    det = p_a * r_r - p_r * r_a
    d_ail = (r_r * dv_p - p_r * dv_r) / det
    d_rud = (p_a * dv_r - r_a * dv_p) / det
    d_ele = dv_q / q_e
    ail = rad_to_norm(norm_to_rad(ua, m[M_AIL_POS], m[M_AIL_NEG]) + d_ail,
                      m[M_AIL_POS], m[M_AIL_NEG])
    ele = rad_to_norm(norm_to_rad(ue, m[M_ELE_POS], m[M_ELE_NEG]) + d_ele,
                      m[M_ELE_POS], m[M_ELE_NEG])
    rud = rad_to_norm(norm_to_rad(ur, m[M_RUD_POS], m[M_RUD_NEG]) + d_rud,
                      m[M_RUD_POS], m[M_RUD_NEG])
    return ail, ele, rud


def _cascade_example() -> tuple:
    s = _slow_example()
    f = _fast_example()
    return (*s[:4], *s[4:6], s[6], s[7], s[8], 0.6, 30000.0, 0.01, 0.0, 0.0, 0.0, 0.0, 0.0,
            1.0 / 120.0, s[9], f[13], f[14], f[15])


@kernel(_cascade_example)
def cascade(roll_c, pitch_c, ff_p, ff_q, phi, theta, tas_m_s, alpha, beta, mach, qbar_pa, p, q,
            r, ail_pos, ele_pos, rud_pos, dt_s, slow_g, fast_g, m, z):
    """Slow then fast loop in one call (units as :func:`attitude_rates` and
    :func:`indi_surfaces`) -> (aileron, elevator, rudder) normalised -1..1."""
    p_c, q_c, r_c = attitude_rates(roll_c, pitch_c, ff_p, ff_q, phi, theta, tas_m_s, alpha,
                                   beta, slow_g)
    return indi_surfaces(p_c, q_c, r_c, p, q, r, alpha, mach, qbar_pa, ail_pos, ele_pos,
                         rud_pos, dt_s, fast_g, m, z)


class FastLoop(Configured):
    """INDI rate loop: (p_c, q_c, r_c) rad/s -> (aileron, elevator, rudder) normalised -1..1."""

    def __init__(self, cfg: FastLoopConfig, model: OnboardModel):
        self.cfg = cfg
        self.model = model
        self.gains = self._gains(cfg)
        self.state = np.zeros(Z_SIZE, dtype=np.float64)

    @staticmethod
    def _gains(cfg: FastLoopConfig) -> np.ndarray:
        return np.array([cfg.k_p_1_s, cfg.k_q_1_s, cfg.k_r_1_s, cfg.sync_filter_hz],
                        dtype=np.float64)

    def configure(self, **changes) -> None:
        super().configure(**changes)
        self.gains = self._gains(self.cfg)

    def reset(self) -> None:
        self.state[:] = 0.0

    def update(self, s: PlantState, p_c: float, q_c: float, r_c: float,
               dt_s: float) -> tuple[float, float, float]:
        return indi_surfaces(p_c, q_c, r_c, s.p_rad_s, s.q_rad_s, s.r_rad_s, s.alpha_rad,
                             s.mach, s.qbar_pa, s.aileron_norm, s.elevator_norm, s.rudder_norm, dt_s,
                             self.gains, self.model.vector, self.state)


class SlowLoop(Configured):
    """Attitude loop: (roll_c, pitch_c) rad [+ body-rate feed-forward] -> (p_c, q_c, r_c)."""

    def __init__(self, cfg: SlowLoopConfig):
        self.cfg = cfg
        self.gains = self._gains(cfg)

    @staticmethod
    def _gains(cfg: SlowLoopConfig) -> np.ndarray:
        g = np.zeros(S_SIZE, dtype=np.float64)
        g[S_K_ROLL], g[S_K_PITCH], g[S_K_BETA] = cfg.k_roll_1_s, cfg.k_pitch_1_s, cfg.k_beta_1_s
        g[S_K_ALPHA_LIMIT] = cfg.k_alpha_limit_1_s
        g[S_MAX_P] = math.radians(cfg.max_roll_rate_deg_s)
        g[S_MAX_Q] = math.radians(cfg.max_pitch_rate_deg_s)
        g[S_MAX_R] = math.radians(cfg.max_yaw_rate_deg_s)
        g[S_MAX_ROLL] = math.radians(cfg.max_roll_deg)
        g[S_MAX_PITCH] = math.radians(cfg.max_pitch_deg)
        g[S_MAX_ALPHA] = math.radians(cfg.max_alpha_deg)
        return g

    def configure(self, **changes) -> None:
        super().configure(**changes)
        self.gains = self._gains(self.cfg)

    def update(self, s: PlantState, roll_c: float, pitch_c: float,
               ff_p: float = 0.0, ff_q: float = 0.0) -> tuple[float, float, float]:
        return attitude_rates(roll_c, pitch_c, ff_p, ff_q, s.roll_rad, s.pitch_rad, s.tas_m_s,
                              s.alpha_rad, s.beta_rad, self.gains)
