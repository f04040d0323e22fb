"""Neutral starting gains of `formation tune`: derived from the aircraft and the slot geometry.

docs/tuning.md, "Neutral starts", has the derivation and the values at the training set's
condition. In short, each position channel (x: along-track error m -> thrust 0..1; y: lateral
m -> bank rad; z: vertical m -> alpha rad) is a double integrator ``e'' = -b u`` with ``b``
the aircraft's acceleration per unit of command at the training condition:

- x: ``b = a / u`` on the side of the thrust trim with the smaller acceleration ``a`` (the
  envelope's full-power acceleration above the trim, its idle deceleration below), ``u`` the
  thrust between the trim and that side's command limit;
- y: ``b = g``: the lateral acceleration g tan(mu) per rad of bank at wings level (the turn
  rate g tan(mu) / V times V);
- z: ``b = qbar S CL_alpha / m``: the onboard lift table's slope at the 1-g alpha (ISA air).

The closed-loop bandwidth is the one at which the proportional action of the typical step
``s`` (the training set's median step on that axis) reaches the command's headroom ``u``:
``omega^2 = b u / s`` (``kp s = u``, never saturated), capped at the vehicle's attitude-loop
bandwidth over :data:`SEPARATION` (roll for y, pitch for z). Then ``kp = omega^2 / b``, the
damping ``2 zeta omega / b`` (``zeta`` = :data:`DAMPING_RATIO`) shared between the channel's
``kd`` and its damping channel (v, chi, gamma: the same rate as V e_chi = de_y/dt), and
``ki = kp omega / PI_RATIO`` (a PI corner PI_RATIO below the bandwidth). FC's Table 1
scalings: ``e_max`` and ``ec_max`` the error and error-rate scales of the same design (the
step and the design's peak rate), ``dk*_max`` :data:`FUZZY_SHARE` of the design's gains.
AFFC's neutral point is the FC (factor_center 1, factor_spread 0: f = 1).

Every constant below is a dimensionless design choice; nothing is fitted to a flight.

    python -m tools.tuning.neutral [--training FILE]     # the design at the training condition
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import statistics
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mission.angles import G0_M_S2
from mission.configio import config_path, load_yaml, read_yaml
from mission.scenario import FlightCondition, load_scenario

DAMPING_RATIO = 1.0    # zeta of every position loop: critical damping
PI_RATIO = 5.0         # bandwidth / PI corner: ki = kp omega / PI_RATIO
SEPARATION = 5.0       # attitude-loop bandwidth / formation-loop bandwidth, at least
DAMPING_SHARE = 0.5    # share of the damping in the position channel's kd (the rest: v, chi, gamma)
BANK_FEEDBACK = 0.2    # kp of the bank-error channel mu (rad bank per rad of bank error)
FUZZY_SHARE = 0.5      # Table 1's correction range dk*_max / the design's gain
EULER = math.e         # the peak rate of a critically damped step s is s omega / e

ISA_T0_K = 288.15          # sea-level temperature
ISA_P0_PA = 101_325.0      # sea-level pressure
ISA_LAPSE_K_M = 0.0065     # troposphere lapse rate
ISA_R_J_KG_K = 287.053     # gas constant of air
ISA_GAMMA = 1.4            # ratio of specific heats
ISA_TROPOPAUSE_M = 11_000.0


class DesignError(ValueError):
    """A training set the neutral design cannot be derived from."""


# -- the flight condition and the slot geometry of a training set ------------------------------
@dataclass(frozen=True)
class TypicalSteps:
    """The typical slot step (m) of each axis: x along-track, y lateral, z vertical."""

    x_m: float
    y_m: float
    z_m: float


def _scenarios(training) -> list:
    return [load_scenario(run.path) for run in training.runs]


def training_condition(training) -> FlightCondition:
    """The median over the training runs of the leader's start altitude (MSL) and speed."""
    conds = [sc.leader_condition() for sc in _scenarios(training)]
    return FlightCondition(statistics.median(c.alt_m for c in conds),
                           statistics.median(c.speed_m_s for c in conds))


def _axis_steps(sc) -> tuple[list[float], list[float], list[float]]:
    seq = [sc.initial_formation, *(c.formation for c in sorted(sc.formation_changes,
                                                              key=lambda c: c.t_s))]
    out = ([], [], [])
    for a, b in zip(seq, seq[1:]):
        for k, s0 in sc.formations[a].slots.items():
            s1 = sc.formations[b].slots[k]
            for lst, d in zip(out, (s1.dx_m - s0.dx_m, s1.dy_m - s0.dy_m, s1.dh_m - s0.dh_m)):
                if d != 0.0:
                    lst.append(abs(float(d)))
    return out


def typical_steps(training) -> TypicalSteps:
    """Per axis the median of the nonzero slot steps (|d dx|, |d dy|, |d dh| of every
    follower at every change) over the training runs; an axis without a step takes the
    largest initial dispersion of the runs (position for x and y, altitude for z)."""
    steps = ([], [], [])
    for sc in _scenarios(training):
        for lst, new in zip(steps, _axis_steps(sc)):
            lst += new
    spread = (max(r.params.dispersion_pos_m for r in training.runs),) * 2 \
        + (max(r.params.dispersion_alt_m for r in training.runs),)
    out = []
    for axis, lst, fallback in zip("xyz", steps, spread):
        value = statistics.median(lst) if lst else fallback
        if value <= 0.0:
            raise DesignError(f"training set {training.name!r}: no step and no dispersion on "
                             f"axis {axis}: no error scale to design for")
        out.append(value)
    return TypicalSteps(*out)


# -- the aircraft at a condition --------------------------------------------------------------
def isa(alt_m: float) -> tuple[float, float]:
    """ISA air density (kg/m^3) and speed of sound (m/s) at ``alt_m`` (m), up to 20 km."""
    t = ISA_T0_K - ISA_LAPSE_K_M * min(alt_m, ISA_TROPOPAUSE_M)
    p = ISA_P0_PA * (t / ISA_T0_K) ** (G0_M_S2 / (ISA_LAPSE_K_M * ISA_R_J_KG_K))
    if alt_m > ISA_TROPOPAUSE_M:
        p *= math.exp(-G0_M_S2 * (alt_m - ISA_TROPOPAUSE_M) / (ISA_R_J_KG_K * t))
    return p / (ISA_R_J_KG_K * t), math.sqrt(ISA_GAMMA * ISA_R_J_KG_K * t)


@dataclass(frozen=True)
class Aircraft:
    """What the design needs of the aircraft at one condition (SI units; thrust 0..1)."""

    speed_m_s: float
    thrust_trim: float              # level 1-g trim thrust, 0..1
    accel_full_m_s2: float          # along-track acceleration at full power (> 0)
    decel_idle_m_s2: float          # along-track deceleration at idle (> 0, a magnitude)
    lift_accel_per_rad_m_s2: float  # vertical acceleration per rad of alpha, qbar S CL_alpha / m
    alpha_trim_rad: float           # level 1-g alpha
    roll_bandwidth_rad_s: float     # the vehicle's attitude loops (config/ndi.yaml, slow)
    pitch_bandwidth_rad_s: float


@dataclass(frozen=True)
class CommandRanges:
    """The controllers' command limits (pid.yaml ``commands``): thrust 0..1, bank and alpha rad."""

    thrust_min: float
    thrust_max: float
    bank_max_rad: float
    alpha_min_rad: float
    alpha_max_rad: float


def command_ranges(pid_cfg: dict) -> CommandRanges:
    """The command limits of a pid.yaml mapping."""
    c = pid_cfg["commands"]
    return CommandRanges(float(c["thrust"]["min"]), float(c["thrust"]["max"]),
                         min(abs(float(c["bank_rad"]["min"])), float(c["bank_rad"]["max"])),
                         float(c["alpha_rad"]["min"]), float(c["alpha_rad"]["max"]))


def _trim_thrust(table, alt_m: float, speed_m_s: float) -> float:
    """The envelope's trim thrust (0..1), linear in speed then in altitude."""
    alts = [a.alt_m for a in table.altitudes]
    i = int(np.clip(np.searchsorted(alts, alt_m), 1, len(alts) - 1))
    vals = []
    for a in (table.altitudes[i - 1], table.altitudes[i]):
        pts = [(p.speed_m_s, p.trim_throttle) for p in a.points if p.trim_throttle is not None]
        vals.append(float(np.interp(speed_m_s, *zip(*pts))))
    w = float(np.clip((alt_m - alts[i - 1]) / (alts[i] - alts[i - 1]), 0.0, 1.0))
    return (1.0 - w) * vals[0] + w * vals[1]


def _lift(alt_m: float, speed_m_s: float) -> tuple[float, float]:
    """(vertical acceleration per rad of alpha m/s^2, 1-g alpha rad) of the onboard model
    (f15 lift table, geometry, empty mass plus full tanks) in ISA air."""
    from vehicle_sim.aircraft_types import aircraft_type
    from vehicle_sim.onboard_model import OnboardModel

    model = OnboardModel()
    ac = aircraft_type()
    mass_kg = model.data.empty_mass_kg + ac.tanks * ac.fuel_kg_per_tank
    rho, a = isa(alt_m)
    qbar_s = 0.5 * rho * speed_m_s ** 2 * model.data.wing_area_m2
    cl, mach, dcl = mass_kg * G0_M_S2 / qbar_s, speed_m_s / a, 0.01
    alpha = model.alpha_for_lift(cl, mach)
    d_alpha = model.alpha_for_lift(cl + dcl, mach) - model.alpha_for_lift(cl - dcl, mach)
    cl_alpha = 2 * dcl / d_alpha
    return qbar_s * cl_alpha / mass_kg, alpha


def aircraft_at(cond: FlightCondition, envelope_path: Path | None = None,
                ndi_path: Path | None = None) -> Aircraft:
    """The f15 at ``cond``: the measured envelope (config/aircraft/f15_envelope.yaml, read as
    gcs.formation_turns reads it), the onboard lift model and the attitude-loop gains."""
    from gcs.formation_turns import Envelope, EnvelopeTable
    from vehicle_sim.config import NdiConfig

    table = load_yaml(EnvelopeTable, envelope_path or config_path("aircraft") / "f15_envelope.yaml")
    acc, dec = Envelope(table).accelerations(cond.alt_m, cond.speed_m_s)
    b_z, alpha = _lift(cond.alt_m, cond.speed_m_s)
    slow = load_yaml(NdiConfig, ndi_path or config_path("ndi.yaml")).slow
    return Aircraft(cond.speed_m_s, _trim_thrust(table, cond.alt_m, cond.speed_m_s), acc, -dec,
                    b_z, alpha, slow.k_roll_1_s, slow.k_pitch_1_s)


# -- the design -------------------------------------------------------------------------------
@dataclass(frozen=True)
class AxisDesign:
    """One position channel as ``inertia e'' = -b u`` (u the command, e the error m).

    ``plant_gain`` b (m/s^2 per command unit), ``headroom`` u (command units), ``inertia``
    (1 + the bank feedback for y, else 1), ``step_m`` s; ``bandwidth_rad_s`` omega; gains kp
    (command per m), ki (per m s), kd_total (per m/s: the whole damping)."""

    step_m: float
    plant_gain: float
    headroom: float
    inertia: float
    bandwidth_rad_s: float
    kp: float
    ki: float
    kd_total: float

    @property
    def peak_rate(self) -> float:
        """The design's peak error rate on its typical step (m/s): s omega / e."""
        return self.step_m * self.bandwidth_rad_s / EULER

    @property
    def peak_accel(self) -> float:
        """The design's peak error acceleration on its typical step (m/s^2): s omega^2."""
        return self.step_m * self.bandwidth_rad_s ** 2


def axis_design(step_m: float, plant_gain: float, headroom: float, inertia: float = 1.0,
                max_bandwidth_rad_s: float = math.inf) -> AxisDesign:
    """The module doc's design of one axis."""
    if min(step_m, plant_gain, headroom, inertia) <= 0.0:
        raise ValueError("step, plant gain, headroom and inertia must be > 0")
    omega = min(math.sqrt(plant_gain * headroom / (inertia * step_m)), max_bandwidth_rad_s)
    kp = inertia * omega ** 2 / plant_gain
    return AxisDesign(step_m, plant_gain, headroom, inertia, omega, kp, kp * omega / PI_RATIO,
                      inertia * 2.0 * DAMPING_RATIO * omega / plant_gain)


@dataclass(frozen=True)
class NeutralDesign:
    """The three axes' designs at one condition."""

    condition: FlightCondition
    steps: TypicalSteps
    aircraft: Aircraft
    commands: CommandRanges
    x: AxisDesign
    y: AxisDesign
    z: AxisDesign


def _thrust_side(ac: Aircraft, cmd: CommandRanges) -> tuple[float, float]:
    """(plant gain m/s^2 per unit thrust, headroom) on the side of the trim with the smaller
    acceleration."""
    up, down = (ac.accel_full_m_s2, cmd.thrust_max - ac.thrust_trim), \
        (ac.decel_idle_m_s2, ac.thrust_trim - cmd.thrust_min)
    a, u = min(up, down)
    return a / u, u


def design(ac: Aircraft, cmd: CommandRanges, steps: TypicalSteps,
           cond: FlightCondition) -> NeutralDesign:
    """The neutral design of x, y and z (module doc)."""
    b_x, u_x = _thrust_side(ac, cmd)
    u_z = min(cmd.alpha_max_rad - ac.alpha_trim_rad, ac.alpha_trim_rad - cmd.alpha_min_rad)
    return NeutralDesign(
        cond, steps, ac, cmd,
        axis_design(steps.x_m, b_x, u_x),
        axis_design(steps.y_m, G0_M_S2, cmd.bank_max_rad, 1.0 + BANK_FEEDBACK,
                    ac.roll_bandwidth_rad_s / SEPARATION),
        axis_design(steps.z_m, ac.lift_accel_per_rad_m_s2, u_z, 1.0,
                    ac.pitch_bandwidth_rad_s / SEPARATION))


def training_design(training, pid_cfg: dict) -> NeutralDesign:
    """The neutral design at ``training``'s condition and typical steps, with the command
    limits of the mapping ``pid_cfg`` (pid.yaml)."""
    cond = training_condition(training)
    return design(aircraft_at(cond), command_ranges(pid_cfg), typical_steps(training), cond)


# -- the controllers' parameters --------------------------------------------------------------
def pid_gains(d: NeutralDesign) -> dict[str, float]:
    """pid.yaml's searched parameters (tools.tuning.tune PARAMS names) of the design."""
    v = d.condition.speed_m_s
    damp = 1.0 - DAMPING_SHARE
    return {
        "pid:x.kp": d.x.kp, "pid:x.ki": d.x.ki, "pid:x.kd": DAMPING_SHARE * d.x.kd_total,
        "pid:x.lim": d.commands.thrust_max - d.commands.thrust_min,
        "pid:v.kp": damp * d.x.kd_total,
        "pid:y.kp": d.y.kp, "pid:y.ki": d.y.ki, "pid:y.kd": DAMPING_SHARE * d.y.kd_total,
        "pid:y.lim": 2.0 * d.commands.bank_max_rad,
        "pid:chi.kp": damp * d.y.kd_total * v, "pid:mu.kp": BANK_FEEDBACK,
        "pid:z.kp": d.z.kp, "pid:z.ki": d.z.ki, "pid:z.kd": DAMPING_SHARE * d.z.kd_total,
        "pid:gamma.kp": damp * d.z.kd_total * v,
    }


def _fuzzy(e_max: float, ec_max: float, kp: float, ki: float = 0.0, kd: float = 0.0) -> dict:
    return {"e_max": e_max, "ec_max": ec_max, "dkp_max": FUZZY_SHARE * kp,
            "dki_max": FUZZY_SHARE * ki, "dkd_max": FUZZY_SHARE * kd}


def fc_channels(d: NeutralDesign) -> dict[str, dict[str, float]]:
    """fc.yaml's ``channels`` of the design: every channel's e_max, ec_max (the error and rate
    scales of the design's response to its typical step) and dk*_max (FUZZY_SHARE of the
    design's gains)."""
    g, v = pid_gains(d), d.condition.speed_m_s
    mu_bank = d.y.kp * d.y.step_m     # the bank the y design commands at the step's onset
    return {
        "x": _fuzzy(d.x.step_m, d.x.peak_rate, g["pid:x.kp"], g["pid:x.ki"], g["pid:x.kd"]),
        "v": _fuzzy(d.x.peak_rate, d.x.peak_accel, g["pid:v.kp"]),
        "y": _fuzzy(d.y.step_m, d.y.peak_rate, g["pid:y.kp"], g["pid:y.ki"], g["pid:y.kd"]),
        "chi": _fuzzy(d.y.peak_rate / v, d.y.peak_accel / v, g["pid:chi.kp"]),
        "mu": _fuzzy(mu_bank, 2.0 * d.y.bandwidth_rad_s * mu_bank, g["pid:mu.kp"]),
        "z": _fuzzy(d.z.step_m, d.z.peak_rate, g["pid:z.kp"], g["pid:z.ki"], g["pid:z.kd"]),
        "gamma": _fuzzy(d.z.peak_rate / v, d.z.peak_accel / v, g["pid:gamma.kp"]),
    }


AFFC_NEUTRAL = {"affc:factor_center": 1.0, "affc:factor_spread": 0.0}   # f = 1: the FC


def summary(d: NeutralDesign) -> str:
    """The design as text (docs/tuning.md, "Neutral starts", quotes it)."""
    ac = d.aircraft
    lines = [f"condition {d.condition.alt_m:g} m, {d.condition.speed_m_s:g} m/s; typical steps "
             f"x {d.steps.x_m:g} m, y {d.steps.y_m:g} m, z {d.steps.z_m:g} m",
             f"aircraft: thrust trim {ac.thrust_trim:.4g}, full-power {ac.accel_full_m_s2:.4g} "
             f"m/s^2, idle {-ac.decel_idle_m_s2:.4g} m/s^2, alpha trim "
             f"{ac.alpha_trim_rad:.4g} rad, lift {ac.lift_accel_per_rad_m_s2:.4g} m/s^2/rad"]
    for n in "xyz":
        a = getattr(d, n)
        lines.append(f"{n}: b {a.plant_gain:.4g}, headroom {a.headroom:.4g}, omega "
                     f"{a.bandwidth_rad_s:.4g} rad/s, kp {a.kp:.4g}, ki {a.ki:.4g}, "
                     f"kd_total {a.kd_total:.4g}, peak rate {a.peak_rate:.4g}")
    lines += [f"{k} = {v:.4g}" for k, v in pid_gains(d).items()]
    lines += [f"fc:{c}: " + ", ".join(f"{k} {v:.4g}" for k, v in ch.items())
              for c, ch in fc_channels(d).items()]
    return "\n".join(lines)


def main(argv=None) -> int:
    from gcs.controllers import CONTROLLER_DIR
    from tools.tuning.protocol import DEFAULT_TRAINING, load_training_set

    p = argparse.ArgumentParser(description="the neutral design at a training set's condition")
    p.add_argument("--training", default=str(DEFAULT_TRAINING))
    p.add_argument("--controllers", default=str(CONTROLLER_DIR),
                   help="the folder whose pid.yaml gives the command limits")
    args = p.parse_args(argv)
    pid = read_yaml(Path(args.controllers) / "pid.yaml")
    print(summary(training_design(load_training_set(args.training), pid)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())


__all__ = ["AFFC_NEUTRAL", "Aircraft", "AxisDesign", "CommandRanges", "DesignError",
           "FlightCondition",
           "NeutralDesign", "TypicalSteps", "aircraft_at", "axis_design", "command_ranges",
           "design", "fc_channels", "isa", "pid_gains", "summary", "training_condition",
           "training_design", "typical_steps"]
