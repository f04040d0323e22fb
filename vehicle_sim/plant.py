"""The plant: a JSBSim aircraft (the ``f15`` by default; its type in
``config/aircraft/types.yaml``, :mod:`vehicle_sim.aircraft_types`), airborne, trimmed, stepped
at 120 Hz.

JSBSim is the truth model only; the autopilot never reads its tables (it has its own onboard
model, :mod:`vehicle_sim.onboard_model`). Every JSBSim property the project touches is declared
once below with its unit, and the wrapper converts to SI at the boundary.

Thrust convention: the MAVLink thrust setpoint 0..1 maps linearly onto the type's
``fcs/throttle-cmd-norm`` 0..``full_throttle_norm``
(:meth:`vehicle_sim.aircraft_types.AircraftType.thrust_to_throttle`). The f15's F100 engines use
JSBSim augmentation method 2, where 0..1 spans idle..military power and 1..2 the afterburner: its
thrust 0.5 is military power and 1.0 full afterburner; trim at 3000 m / 200 m/s is thrust ~0.30.
The f15's
speed brake actuator exists (``fcs/speedbrake-cmd-norm``) but ``f15.xml`` has no drag term for
it (measured: identical speed after 5 s with it fully out), so a thrust of 0 means idle, whose
net thrust is slightly negative at 200 m/s.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass
from typing import Literal

import jsbsim

from vehicle_sim.aircraft_types import AircraftType, aircraft_type

FT = 0.3048  # m per ft
KTS = 0.514444  # m/s per knot

# --- JSBSim properties used (name, unit) --------------------------------------------------
P_LAT = "position/lat-geod-deg"  # deg
P_LON = "position/long-gc-deg"  # deg
P_ALT = "position/h-sl-ft"  # ft
P_PHI = "attitude/phi-rad"  # rad
P_THETA = "attitude/theta-rad"  # rad
P_PSI = "attitude/psi-rad"  # rad
P_P = "velocities/p-rad_sec"  # rad/s
P_Q = "velocities/q-rad_sec"  # rad/s
P_R = "velocities/r-rad_sec"  # rad/s
P_VN = "velocities/v-north-fps"  # ft/s
P_VE = "velocities/v-east-fps"  # ft/s
P_VD = "velocities/v-down-fps"  # ft/s
P_VT = "velocities/vt-fps"  # ft/s, true airspeed
P_VC = "velocities/vc-kts"  # kt, calibrated airspeed
P_MACH = "velocities/mach"  # -
P_ALPHA = "aero/alpha-rad"  # rad
P_BETA = "aero/beta-rad"  # rad
P_QBAR = "aero/qbar-psf"  # lbf/ft^2
P_NZ = "accelerations/Nz"  # g (positive up in body)
P_FWX_AERO = "forces/fwx-aero-lbs"  # lbf, the aerodynamic drag (positive, wind axes)
P_FWZ_AERO = "forces/fwz-aero-lbs"  # lbf, the aerodynamic lift (positive up, wind axes)
P_TIME = "simulation/sim-time-sec"  # s
P_CMD_AIL = "fcs/aileron-cmd-norm"  # -1..1
P_CMD_ELE = "fcs/elevator-cmd-norm"  # -1..1 (positive: trailing edge down, nose down)
P_CMD_RUD = "fcs/rudder-cmd-norm"  # -1..1
P_CMD_THR = "fcs/throttle-cmd-norm[{}]"  # per engine; 0..full_throttle_norm of the type
P_CMD_SPDBRK = "fcs/speedbrake-cmd-norm"  # 0..1
# the measured surface positions: the type's surface_positions (norm, or rad normalised by the
# XML's travel)
P_PITCH_TRIM = "fcs/pitch-trim-cmd-norm"  # -1..1
P_ROLL_TRIM = "fcs/roll-trim-cmd-norm"
P_YAW_TRIM = "fcs/yaw-trim-cmd-norm"
P_FUEL = "propulsion/tank[{}]/contents-lbs"  # per tank
P_WIND_N = "atmosphere/wind-north-fps"
P_WIND_E = "atmosphere/wind-east-fps"
P_WIND_D = "atmosphere/wind-down-fps"
P_TURB_TYPE = "atmosphere/turb-type"  # 0 none, 3 MIL-F-8785C (Dryden)
P_TURB_SEVERITY = "atmosphere/turbulence/milspec/severity"  # probability-of-exceedance index
P_TURB_W20 = "atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps"
P_SEED = "simulation/randomseed"

TURBULENCE_SEVERITY = {"none": 0, "light": 1, "moderate": 3, "severe": 6}
Turbulence = Literal["none", "light", "moderate", "severe"]


class PlantError(RuntimeError):
    """JSBSim failed to load, initialise, trim or run."""


@dataclass(frozen=True)
class PlantInit:
    """Initial condition: geodetic position, airspeed, heading; trimmed level at start."""

    lat_deg: float
    lon_deg: float
    alt_m: float
    speed_m_s: float = 200.0
    heading_rad: float = 0.0


@dataclass(frozen=True)
class Atmosphere:
    """Steady wind (m/s, NED, the direction the air moves towards) and Dryden turbulence."""

    wind_north_m_s: float = 0.0
    wind_east_m_s: float = 0.0
    wind_down_m_s: float = 0.0
    turbulence: Turbulence = "none"


@dataclass(frozen=True)
class TrimResult:
    alpha_rad: float
    throttle_norm: float  # JSBSim fcs/throttle-cmd-norm
    elevator_norm: float
    thrust: float  # the trim as a MAVLink 0..1 setpoint


@dataclass
class PlantState:
    """One sample of the truth state (SI units, NED velocities, body rates)."""

    t_s: float = 0.0
    lat_deg: float = 0.0
    lon_deg: float = 0.0
    alt_m: float = 0.0
    vn_m_s: float = 0.0
    ve_m_s: float = 0.0
    vd_m_s: float = 0.0
    roll_rad: float = 0.0
    pitch_rad: float = 0.0
    yaw_rad: float = 0.0
    p_rad_s: float = 0.0
    q_rad_s: float = 0.0
    r_rad_s: float = 0.0
    tas_m_s: float = 0.0
    cas_m_s: float = 0.0
    mach: float = 0.0
    alpha_rad: float = 0.0
    beta_rad: float = 0.0
    qbar_pa: float = 0.0
    nz_g: float = 1.0
    aileron_norm: float = 0.0
    elevator_norm: float = 0.0
    rudder_norm: float = 0.0
    throttle_norm: float = 0.0
    fuel_kg: float = 0.0

    @property
    def ground_speed_m_s(self) -> float:
        return math.hypot(self.vn_m_s, self.ve_m_s)

    @property
    def course_rad(self) -> float:
        """Ground track angle chi, 0 = north, clockwise positive, in (-pi, pi]."""
        return math.atan2(self.ve_m_s, self.vn_m_s)

    @property
    def gamma_rad(self) -> float:
        """Flight-path angle (inertial), positive climbing."""
        return math.atan2(-self.vd_m_s, max(self.ground_speed_m_s, 1e-3))


class Plant:
    """A JSBSim aircraft of type ``aircraft`` (default the f15) at a fixed step. Nothing is
    loaded until :meth:`start`."""

    RATE_HZ = 120.0

    def __init__(self, init: PlantInit, atmosphere: Atmosphere = Atmosphere(), seed: int = 0,
                 aircraft: AircraftType | None = None):
        self.aircraft = aircraft or aircraft_type()
        self.init = init
        self.atmosphere = atmosphere
        self.seed = seed
        self.dt_s = 1.0 / self.RATE_HZ
        self._fdm = None
        self._get = None
        self.trim: TrimResult | None = None
        self.state = PlantState()

    # -- life cycle ------------------------------------------------------------------------
    def start(self) -> TrimResult:
        jsbsim.FGJSBBase().debug_lvl = 0
        fdm = jsbsim.FGFDMExec(None)
        fdm.set_debug_level(0)
        ac = self.aircraft
        if not fdm.load_model(ac.model):
            raise PlantError(f"JSBSim could not load model {ac.model!r} from the jsbsim package")
        fdm.set_dt(self.dt_s)
        i = self.init
        fdm["ic/lat-geod-deg"] = i.lat_deg
        fdm["ic/long-gc-deg"] = i.lon_deg
        fdm["ic/h-sl-ft"] = i.alt_m / FT
        fdm["ic/vt-fps"] = i.speed_m_s / FT
        fdm["ic/psi-true-deg"] = math.degrees(i.heading_rad)
        fdm["ic/gamma-deg"] = 0.0
        if ac.fuel_kg_per_tank is not None:
            for k in range(ac.tanks):
                fdm[P_FUEL.format(k)] = ac.fuel_kg_per_tank / 0.45359237
        fdm["gear/gear-cmd-norm"] = 0.0
        for k in range(ac.engines):
            fdm[f"propulsion/engine[{k}]/set-running"] = 1
        fdm[P_SEED] = float(self.seed)
        if not fdm.run_ic():
            raise PlantError(f"JSBSim run_ic() failed for {ac.model} at the initial condition")
        try:
            fdm["simulation/do_simple_trim"] = 1
        except RuntimeError as exc:  # JSBSim raises TrimFailureException as RuntimeError
            raise PlantError(f"JSBSim trim failed at {i}: {exc}") from exc
        # Fold the trim's pitch-trim into the elevator command so the autopilot owns it all.
        elevator = fdm[P_PITCH_TRIM] + fdm[P_CMD_ELE]
        fdm[P_PITCH_TRIM] = 0.0
        fdm[P_CMD_ELE] = elevator
        throttle = fdm[P_CMD_THR.format(0)]
        self.trim = TrimResult(alpha_rad=fdm[P_ALPHA], throttle_norm=throttle,
                               elevator_norm=elevator, thrust=ac.throttle_to_thrust(throttle))
        a = self.atmosphere
        fdm[P_WIND_N] = a.wind_north_m_s / FT
        fdm[P_WIND_E] = a.wind_east_m_s / FT
        fdm[P_WIND_D] = a.wind_down_m_s / FT
        if a.turbulence != "none":
            fdm[P_TURB_TYPE] = 3
            fdm[P_TURB_SEVERITY] = TURBULENCE_SEVERITY[a.turbulence]
            fdm[P_TURB_W20] = 15.0 * KTS / FT
        self._fdm = fdm
        self._bind(fdm)
        self._read()
        return self.trim

    def lift_drag_at_alpha(self, alpha_rad: float) -> tuple[float, float]:
        """(lift, drag) in lbf at the trimmed flight condition (altitude, airspeed, surfaces)
        with the angle of attack set to ``alpha_rad`` (rad): JSBSim's aerodynamics evaluated at
        a re-run initial condition, not flown. This re-initialises the plant: measure on a
        started plant that is not flown afterwards (tools/dev/envelope.py)."""
        if self._fdm is None:
            raise PlantError("the plant is not started")
        fdm = self._fdm
        fdm["ic/alpha-rad"] = float(alpha_rad)
        fdm["ic/gamma-deg"] = 0.0
        if not fdm.run_ic():
            raise PlantError("JSBSim run_ic() failed re-initialising at another alpha")
        return fdm[P_FWZ_AERO], fdm[P_FWX_AERO]

    def _bind(self, fdm) -> None:
        """Property nodes for the per-step reads and writes (a node access costs ~0.1 us; the
        FGFDMExec dict interface costs ~0.15 us to read and ~1.1 us to write)."""
        pm = fdm.get_property_manager()
        ac = self.aircraft

        def node(name: str):
            n = pm.get_node(name, False)
            if n is None:
                raise PlantError(f"JSBSim {ac.model} has no property {name!r}")
            return n

        self._in = tuple(node(n).get_double_value
                         for n in (*_READ, *ac.surface_positions, P_CMD_THR.format(0),
                                   *(P_FUEL.format(k) for k in range(ac.tanks))))
        self._travel = None
        if ac.surface_unit == "rad":
            from vehicle_sim.onboard_model import load_aircraft_data
            d = load_aircraft_data(ac.model)
            self._travel = (d.aileron, d.elevator, d.rudder)
        self._out_ail, self._out_ele, self._out_rud = (node(P_CMD_AIL).set_double_value,
                                                       node(P_CMD_ELE).set_double_value,
                                                       node(P_CMD_RUD).set_double_value)
        self._out_thr = tuple(node(P_CMD_THR.format(k)).set_double_value
                              for k in range(ac.engines))
        self._out_spdbrk = node(P_CMD_SPDBRK).set_double_value

    def stop(self) -> None:
        self._fdm = None

    # -- stepping --------------------------------------------------------------------------
    def set_controls(self, aileron_norm: float, elevator_norm: float, rudder_norm: float,
                     throttle_norm: float, speedbrake_norm: float = 0.0) -> None:
        """Actuator commands; clipped to the surfaces' travel and the throttle's
        0..full_throttle_norm.
        (Conditional expressions, not min(max()): the same values, NaN passes either way, at a
        third of the cost; this runs every plant step.)"""
        self._out_ail(-1.0 if aileron_norm < -1.0 else (1.0 if aileron_norm > 1.0 else aileron_norm))
        self._out_ele(-1.0 if elevator_norm < -1.0 else (
            1.0 if elevator_norm > 1.0 else elevator_norm))
        self._out_rud(-1.0 if rudder_norm < -1.0 else (1.0 if rudder_norm > 1.0 else rudder_norm))
        full = self.aircraft.full_throttle_norm
        thr = 0.0 if throttle_norm < 0.0 else (full if throttle_norm > full else throttle_norm)
        for out in self._out_thr:
            out(thr)
        self._out_spdbrk(0.0 if speedbrake_norm < 0.0 else (
            1.0 if speedbrake_norm > 1.0 else speedbrake_norm))

    def step(self) -> PlantState:
        """Advance one 1/120 s step and return the (reused, mutable) state sample."""
        if not self._fdm.run():
            raise PlantError(f"JSBSim run() failed at t={self.state.t_s:.3f} s")
        self._read()
        return self.state

    def _read(self) -> None:
        (t, lat, lon, alt_ft, vn, ve, vd, phi, theta, psi, p, q, r, vt, vc, mach, alpha, beta,
         qbar, nz, ail, ele, rud, thr, *fuel) = map(operator.call, self._in)
        if self._travel is not None:
            ta, te, tr = self._travel
            ail, ele, rud = ta.to_norm(ail), te.to_norm(ele), tr.to_norm(rud)
        s = self.state
        s.t_s = t
        s.lat_deg = lat
        s.lon_deg = lon
        s.alt_m = alt_ft * FT
        s.vn_m_s = vn * FT
        s.ve_m_s = ve * FT
        s.vd_m_s = vd * FT
        s.roll_rad = phi
        s.pitch_rad = theta
        s.yaw_rad = psi
        s.p_rad_s = p
        s.q_rad_s = q
        s.r_rad_s = r
        s.tas_m_s = vt * FT
        s.cas_m_s = vc * KTS
        s.mach = mach
        s.alpha_rad = alpha
        s.beta_rad = beta
        s.qbar_pa = qbar * 47.880258
        s.nz_g = nz
        s.aileron_norm = ail
        s.elevator_norm = ele
        s.rudder_norm = rud
        s.throttle_norm = thr
        s.fuel_kg = sum(fuel) * 0.45359237


# Read every step, in the order _read unpacks them; then the type's surface positions, the
# first engine's throttle command and each tank's fuel.
_READ = (P_TIME, P_LAT, P_LON, P_ALT, P_VN, P_VE, P_VD, P_PHI, P_THETA, P_PSI, P_P, P_Q, P_R,
         P_VT, P_VC, P_MACH, P_ALPHA, P_BETA, P_QBAR, P_NZ)
