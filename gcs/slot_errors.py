"""The error matrix E of the formation controllers, with its rates and feed-forward
(docs/model.md for the columns; docs/turns.md, "Slot motion" and "Trims").

One row per follower, columns (e_x, e_y, e_z, e_V, e_gamma, e_chi, e_mu) in m, m, m, m/s, rad,
rad, rad; position errors are desired minus current in the formation's frame (x forward,
y right, z up: :mod:`gcs.formation_frame`, the leader's reference course; its track where it
has none). The reference of the speed, track and bank errors is the slot's own motion: the
frame turns at omega and the leader moves at V_L, off its x axis by the leader's track less
the frame's course (delta), so the slot (dx, dy) moves at
(V_L cos delta - omega dy, V_L sin delta + omega dx) in it, plus the avoidance's shift rate. The
feed-forward is the alpha trim (the leader's 1-g alpha scaled to the follower's speed and bank),
the thrust trim (the leader's, raised by the drag the shift's load factor adds) and the slot's
bank (the leader's trim bank plus the slot's coordinated bank plus the bank of the shift's
sideways acceleration).
"""

from __future__ import annotations

import math

import numpy as np

from mission.angles import G0_M_S2, wrap_pi
from mission.flightmech import coordinated_bank_rad
from mission.formation import relative_in_track_frame_1

from .formation_frame import FormationFrame
from .state import AircraftState, turn_rate_rad_s

N_ERRORS = 7


def error_rows(leader: AircraftState, fs: list, dx: list, dy: list, dh: list,
               alpha_1g_rad: float | None, thrust_trim: float,
               trim_factors: list[tuple[float, float]] | None = None,
               frame: FormationFrame | None = None, slot_rates_m_s: np.ndarray | None = None,
               slot_accel_m_s2: np.ndarray | None = None,
               drag_rises: list[float] | None = None
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(E, rates, ff): the error matrix (n, 7), the slot-error rates (n, 7; NaN: the
    controller differentiates itself) and the feed-forward (n, 3: alpha rad, thrust 0..1,
    bank rad) for followers ``fs`` (None: no state yet) and their slots (dx, dy, dh) m, given
    the formation's low-passed 1-g alpha (rad; None: not known yet) and thrust trim, each
    follower's moved by its ``trim_factors`` (alpha offset rad, thrust factor; None: 0 and 1,
    the leader's type; :mod:`gcs.type_trims`). ``frame``: the slots' frame
    (:mod:`gcs.formation_frame`; None: the leader's track and turn rate); the leader's velocity
    in it is off its x axis by the leader's track less the frame's course.
    ``slot_rates_m_s``, ``slot_accel_m_s2`` (n, 3; None: 0): how fast each slot moves in the
    frame (forward, right, up; m/s) and accelerates (m/s^2), the avoidance's shifts being
    flown (:mod:`gcs.shift_shaper`): the slot's velocity, and so the speed, track and climb
    references and the position-error rates, include the rate, and its bank the sideways
    acceleration's ``atan(a / g)``. Flying that acceleration takes the load factor
    ``n^2 = (1 + a_up / g)^2 + (a_right / g)^2``, whose drag the thrust trim does not hold
    (the leader's trim holds the leader's own turn): each follower's thrust feed-forward is
    multiplied by ``1 + drag_rise (n^2 - 1)`` with its type's ``drag_rises`` (the drag's rise
    with load factor at the flight condition, :meth:`gcs.formation_turns.Envelope.drag_rise`;
    None or NaN: 0).

    Plain floats per follower (a few numbers each: one array built at the end is ~5x cheaper
    than numpy on (n,) arrays at this size); the position error is the arithmetic of
    :func:`mission.formation.slot_error` (its one-aircraft form).
    """
    nan = math.nan
    fr = frame if frame is not None else FormationFrame.of_track(leader)
    lx, ly, lh, lchi, omega = leader.x_m, leader.y_m, leader.h_m, fr.course_rad, fr.rate_rad_s
    c, sn = math.cos(lchi), math.sin(lchi)  # for the rates below
    v_l = max(leader.speed_m_s, 50.0)
    off = wrap_pi(leader.chi_rad - lchi)
    ul, wl = v_l * math.cos(off), v_l * math.sin(off)  # the leader's velocity in the frame
    # the leader's bank beyond its turn's coordinated bank: its trim, which the slots share
    mu_trim = leader.mu_rad - coordinated_bank_rad(leader.speed_m_s, turn_rate_rad_s(leader))
    alpha_1g = alpha_1g_rad if alpha_1g_rad is not None else nan
    e_rows, r_rows, ff_rows = [], [], []
    factors = trim_factors or [(0.0, 1.0)] * len(fs)
    moving = ([(0.0, 0.0, 0.0)] * len(fs) if slot_rates_m_s is None
              else np.asarray(slot_rates_m_s, dtype=float).tolist())
    accel = ([(0.0, 0.0, 0.0)] * len(fs) if slot_accel_m_s2 is None
             else np.asarray(slot_accel_m_s2, dtype=float).tolist())
    rises = [r if r is not None and math.isfinite(r) else 0.0
             for r in (drag_rises or [0.0] * len(fs))]
    for f, sx, sy, sh, (d_alpha, k_thrust), (vx, vy, vz), (_a_x, a_y, a_z), rise in zip(
            fs, dx, dy, dh, factors, moving, accel, rises):
        if f is None:
            e_rows.append((0.0,) * N_ERRORS)
            r_rows.append((nan,) * N_ERRORS)
            ff_rows.append((nan, nan, nan))
            continue
        rx, ry, rh = relative_in_track_frame_1(lx, ly, lh, lchi, f.x_m, f.y_m, f.h_m)
        ex, ey, ez = sx - rx, sy - ry, sh - rh
        # the slot's velocity in the turning track frame: its speed, track and bank
        u, w = ul - omega * sy + vx, wl + omega * sx + vy
        k_speed = math.hypot(u, w) / v_l
        v_slot = k_speed * leader.speed_m_s
        mu_slot = (mu_trim + coordinated_bank_rad(v_slot, omega)
                   + math.atan2(a_y, G0_M_S2))
        e_chi = wrap_pi(lchi + math.atan2(w, u) - f.chi_rad)
        gamma_slot = leader.gamma_rad + math.atan2(vz, max(v_slot, 50.0))
        e_rows.append((ex, ey, ez, v_slot - f.speed_m_s,
                       gamma_slot - f.gamma_rad, e_chi, mu_slot - f.mu_rad))
        dvn, dve = f.vn_m_s - leader.vn_m_s, f.ve_m_s - leader.ve_m_s
        qx, qy = sx - ex, sy - ey  # (rx, ry) again, as the slot minus the error
        r_rows.append((vx - (c * dvn + sn * dve + omega * qy),
                       vy - (-sn * dvn + c * dve - omega * qx),
                       vz - (leader.vd_m_s - f.vd_m_s), nan, nan, nan, nan))
        # 1-g alpha scales with 1 / dynamic pressure (same air) and with the load factor
        v_f = max(f.speed_m_s, 50.0)
        ff_rows.append((alpha_1g * (v_l / v_f) ** 2 / max(math.cos(f.mu_rad), 0.5) + d_alpha,
                        thrust_trim * k_thrust * (1.0 + rise * _load_factor_sq_less_1(a_y, a_z)),
                        mu_slot))
    return np.array(e_rows), np.array(r_rows), np.array(ff_rows)


def _load_factor_sq_less_1(a_right_m_s2: float, a_up_m_s2: float) -> float:
    """``n^2 - 1`` of flying a slot's sideways and upward acceleration (m/s^2) level."""
    return (1.0 + a_up_m_s2 / G0_M_S2) ** 2 + (a_right_m_s2 / G0_M_S2) ** 2 - 1.0


class AlphaTrim:
    """The formation's alpha trim at its flight condition: the leader's 1-g alpha (its
    measured alpha times cos(bank), rad) low-passed with time constant ``filter_s`` (s)
    (docs/turns.md, "Trims"). ``alpha_1g_rad`` is None until the first update."""

    def __init__(self, filter_s: float):
        self.filter_s = filter_s
        self.alpha_1g_rad: float | None = None

    def update(self, leader: AircraftState, step_s: float) -> float:
        """Filter in the leader's state over the time step ``step_s`` (s); the trim (rad)."""
        a1g = leader.alpha_rad * math.cos(leader.mu_rad)
        if self.alpha_1g_rad is None:
            self.alpha_1g_rad = a1g
        else:
            self.alpha_1g_rad += (a1g - self.alpha_1g_rad) * min(1.0, step_s / self.filter_s)
        return self.alpha_1g_rad
