"""The autopilot's own model of the F-15: control effectiveness from the f15 data, not the plant.

The NDI fast loop is *incremental* NDI (INDI): it inverts only the control-effectiveness part of
the moment equations and takes the rest (aerodynamic damping, stability, gyroscopic terms,
turbulence) from the measured angular acceleration. We chose INDI over classical NDI because:

- classical NDI needs the full onboard moment model (about 15 of the f15's 25 coefficient
  functions, several of them alpha/Mach tables) evaluated every step, and its tracking error
  is proportional to every one of their mismatches; INDI depends only on the effectiveness
  terms and is robust to the rest, which is what a real F-15 autopilot with an imperfect model
  needs and what the model-mismatch knob exercises;
- it has no integrator to wind up: each command is the *measured* surface position plus an
  increment, so rate and position limits never accumulate error.

The model here is read once from ``aircraft/f15/f15.xml`` of the jsbsim package (geometry,
inertia, the control-derivative coefficients and tables, surface travel) and then lives apart
from the plant: scaling it with ``effectiveness_scale`` makes the mismatch real.
All outputs are SI: angular acceleration (rad/s^2) per radian of surface deflection.

The per-step laws (table lookup, surface travel, effectiveness) are numba kernels
(:mod:`mission.jit`) over one float64 vector, :attr:`OnboardModel.vector`, laid out by the
``M_*`` indices below; the dataclasses keep the model readable and build that vector once.
"""

from __future__ import annotations

import bisect
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import cached_property, lru_cache
from pathlib import Path
from typing import NamedTuple

import jsbsim
import numpy as np

from mission.jit import kernel

FT = 0.3048
SLUGFT2_TO_KGM2 = 1.3558179483
PSF_TO_PA = 47.880258


def _table_example() -> tuple:
    return (np.array([2.0, 0.0, 1.0, 0.0, 1.0]), 0.5)


@kernel(_table_example)
def table_lookup(t, x):
    """A packed piecewise-linear table ``[n, xs (n, increasing), ys (n)]`` at ``x``, clamped at
    its ends (the units are the table's)."""
    n = int(t[0])
    if x <= t[1]:
        return t[1 + n]
    if x >= t[n]:
        return t[2 * n]
    i = 1  # the last breakpoint at or below x (bisect_right - 1), xs[0] < x < xs[-1]
    while t[i + 1] <= x:
        i += 1
    w = (x - t[i]) / (t[i + 1] - t[i])
    return t[i + n] + w * (t[i + n + 1] - t[i + n])


@dataclass(frozen=True)
class Table1D:
    """Piecewise-linear table, clamped at its ends."""

    xs: tuple[float, ...]
    ys: tuple[float, ...]

    @cached_property
    def packed(self) -> np.ndarray:
        """``[n, xs, ys]`` as float64, what :func:`table_lookup` reads."""
        return np.array([float(len(self.xs)), *self.xs, *self.ys], dtype=np.float64)

    def __call__(self, x: float) -> float:
        return table_lookup(self.packed, x)


@dataclass(frozen=True)
class Table2D:
    """Row (x) by column (y) piecewise-linear table, clamped, as JSBSim's 2-D <table>."""

    xs: tuple[float, ...]
    ys: tuple[float, ...]
    rows: tuple[Table1D, ...]  # one Table1D over xs per column y

    def __call__(self, x: float, y: float) -> float:
        ys = self.ys
        if y <= ys[0]:
            return self.rows[0](x)
        if y >= ys[-1]:
            return self.rows[-1](x)
        j = bisect.bisect_right(ys, y) - 1
        w = (y - ys[j]) / (ys[j + 1] - ys[j])
        return (1.0 - w) * self.rows[j](x) + w * self.rows[j + 1](x)


@kernel(lambda: (0.5, 0.3, 0.4))
def norm_to_rad(norm, pos_rad, neg_rad):
    """Surface deflection (rad) of the normalised position ``norm`` (-1..1), with the travel
    ``pos_rad`` at +1 and ``neg_rad`` (a magnitude) at -1."""
    return norm * (pos_rad if norm >= 0.0 else neg_rad)


@kernel(lambda: (0.1, 0.3, 0.4))
def rad_to_norm(rad, pos_rad, neg_rad):
    """Normalised position (-1..1, clipped to the travel) of the deflection ``rad`` (rad)."""
    n = rad / (pos_rad if rad >= 0.0 else neg_rad)
    return -1.0 if n < -1.0 else (1.0 if n > 1.0 else n)  # NaN passes


@dataclass(frozen=True)
class SurfaceTravel:
    """Deflection (rad) at normalised +1 and -1 (JSBSim aerosurface_scale, zero-centred)."""

    pos_rad: float
    neg_rad: float  # magnitude of the deflection at -1

    def to_rad(self, norm: float) -> float:
        return norm_to_rad(norm, self.pos_rad, self.neg_rad)

    def to_norm(self, rad: float) -> float:
        return rad_to_norm(rad, self.pos_rad, self.neg_rad)


@dataclass(frozen=True)
class F15Data:
    """What the onboard model takes from f15.xml (SI units)."""

    wing_area_m2: float
    span_m: float
    chord_m: float
    ixx_kgm2: float
    iyy_kgm2: float
    izz_kgm2: float
    ixz_kgm2: float
    empty_mass_kg: float
    cl_alpha: Table2D  # lift coefficient vs (alpha rad, Mach)
    cl_de: float  # lift per rad elevator
    cl_da: Table1D  # roll moment per rad left aileron, vs alpha
    cl_dr: float  # roll per rad rudder
    cm_de: float  # pitch per rad elevator
    cn_da: float  # yaw per rad aileron
    cn_dr: Table1D  # yaw per rad rudder, vs alpha
    aileron: SurfaceTravel
    elevator: SurfaceTravel
    rudder: SurfaceTravel


def _f15_xml() -> Path:
    return Path(jsbsim.get_default_root_dir()) / "aircraft" / "f15" / "f15.xml"


def _table(fn: ET.Element) -> Table1D:
    rows = fn.find("product/table/tableData").text.split()
    vals = [float(v) for v in rows]
    return Table1D(tuple(vals[0::2]), tuple(vals[1::2]))


def _table2d(fn: ET.Element) -> Table2D:
    lines = [ln.split() for ln in fn.find("product/table/tableData").text.strip().splitlines()]
    cols = tuple(float(v) for v in lines[0])
    body = [[float(v) for v in ln] for ln in lines[1:]]
    xs = tuple(r[0] for r in body)
    return Table2D(xs, cols, tuple(Table1D(xs, tuple(r[j + 1] for r in body))
                                   for j in range(len(cols))))


def _value(fn: ET.Element) -> float:
    return float(fn.find("product/value").text)


@lru_cache(maxsize=1)
def load_f15_data() -> F15Data:
    root = ET.parse(_f15_xml()).getroot()
    m = root.find("metrics")
    mb = root.find("mass_balance")
    fns = {f.get("name").split("/")[-1]: f for f in root.iter("function")}
    travel = {}
    for scale in root.iter("aerosurface_scale"):
        out = scale.find("output").text.strip()
        lo = abs(float(scale.find("range/min").text))
        hi = abs(float(scale.find("range/max").text))
        gain = abs(float(scale.find("gain").text))
        travel[out] = SurfaceTravel(pos_rad=hi * gain, neg_rad=lo * gain)
    return F15Data(
        wing_area_m2=float(m.find("wingarea").text) * FT * FT,
        span_m=float(m.find("wingspan").text) * FT,
        chord_m=float(m.find("chord").text) * FT,
        ixx_kgm2=float(mb.find("ixx").text) * SLUGFT2_TO_KGM2,
        iyy_kgm2=float(mb.find("iyy").text) * SLUGFT2_TO_KGM2,
        izz_kgm2=float(mb.find("izz").text) * SLUGFT2_TO_KGM2,
        ixz_kgm2=float(mb.find("ixz").text) * SLUGFT2_TO_KGM2,
        empty_mass_kg=(float(mb.find("emptywt").text)
                       + sum(float(pm.find("weight").text) for pm in mb.findall("pointmass")))
        * 0.45359237,
        cl_alpha=_table2d(fns["CLalpha"]),
        cl_de=_value(fns["CLDe"]),
        cl_da=_table(fns["ClDa"]),
        cl_dr=_value(fns["ClDr"]),
        cm_de=_value(fns["Cmde"]),
        cn_da=_value(fns["Cnda"]),
        cn_dr=_table(fns["Cndr"]),
        aileron=travel["fcs/left-aileron-pos-rad"],
        elevator=travel["fcs/elevator-pos-rad"],
        rudder=travel["fcs/rudder-pos-rad"],
    )


class Effectiveness(NamedTuple):
    """Angular acceleration (rad/s^2) per rad of deflection: rows p, q, r; cols a, e, r.
    (A named tuple: built every plant step, 3x cheaper than a frozen dataclass.)"""

    p_a: float
    p_r: float
    q_e: float
    r_a: float
    r_r: float


# The model vector's layout: scalars, then the packed cl_da table, then the packed cn_dr table
# (each [n, xs, ys]; cn_dr starts at M_TABLES + 1 + 2 n of cl_da).
M_SCALE = 0  # effectiveness_scale, -
M_AREA = 1  # wing area, m^2
M_SPAN = 2  # span, m
M_CHORD = 3  # mean chord, m
M_CL_DR = 4  # roll moment coefficient per rad rudder
M_CN_DA = 5  # yaw moment coefficient per rad aileron
M_CM_DE = 6  # pitch moment coefficient per rad elevator
M_I11 = 7  # inverse lateral inertia [[i11, i13], [i13, i33]], 1/(kg m^2)
M_I13 = 8
M_I33 = 9
M_IYY = 10  # pitch inertia, kg m^2
M_AIL_POS = 11  # surface travel (rad) at +1 and at -1 (magnitude): aileron, elevator, rudder
M_AIL_NEG = 12
M_ELE_POS = 13
M_ELE_NEG = 14
M_RUD_POS = 15
M_RUD_NEG = 16
M_TABLES = 17  # cl_da (roll per rad aileron vs alpha rad), then cn_dr (yaw per rad rudder)


def _model_example() -> tuple:
    return (0.05, 30000.0, OnboardModel().vector)


@kernel(_model_example)
def effectiveness_of(alpha_rad, qbar_pa, m):
    """Angular acceleration (rad/s^2) per rad of deflection at ``alpha_rad`` (rad) and dynamic
    pressure ``qbar_pa`` (Pa), from the model vector ``m``: (p_a, p_r, q_e, r_a, r_r)."""
    cl_da = m[M_TABLES:]
    cn_dr = m[M_TABLES + 1 + 2 * int(m[M_TABLES]):]
    k = m[M_SCALE] * qbar_pa * m[M_AREA]
    l_a = k * m[M_SPAN] * table_lookup(cl_da, alpha_rad)
    l_r = k * m[M_SPAN] * m[M_CL_DR]
    n_a = k * m[M_SPAN] * m[M_CN_DA]
    n_r = k * m[M_SPAN] * table_lookup(cn_dr, alpha_rad)
    m_e = k * m[M_CHORD] * m[M_CM_DE]
    i11, i13, i33 = m[M_I11], m[M_I13], m[M_I33]
    return (i11 * l_a + i13 * n_a, i11 * l_r + i13 * n_r, m_e / m[M_IYY],
            i13 * l_a + i33 * n_a, i13 * l_r + i33 * n_r)


class OnboardModel:
    """Control effectiveness of the f15 at a flight condition, scaled by the mismatch knob."""

    def __init__(self, effectiveness_scale: float = 1.0, lift_scale: float = 1.0,
                 data: F15Data | None = None):
        self.data = data or load_f15_data()
        self.scale = effectiveness_scale
        self.lift_scale = lift_scale
        d = self.data
        det = d.ixx_kgm2 * d.izz_kgm2 - d.ixz_kgm2 ** 2
        # Inverse of the lateral inertia block [[Ixx, -Ixz], [-Ixz, Izz]] (JSBSim's convention).
        i11, i13, i33 = d.izz_kgm2 / det, d.ixz_kgm2 / det, d.ixx_kgm2 / det
        #: everything the kernels read, laid out by the ``M_*`` indices (float64)
        self.vector = np.array(
            [self.scale, d.wing_area_m2, d.span_m, d.chord_m, d.cl_dr, d.cn_da, d.cm_de,
             i11, i13, i33, d.iyy_kgm2, d.aileron.pos_rad, d.aileron.neg_rad,
             d.elevator.pos_rad, d.elevator.neg_rad, d.rudder.pos_rad, d.rudder.neg_rad,
             *d.cl_da.packed, *d.cn_dr.packed], dtype=np.float64)

    def effectiveness(self, alpha_rad: float, qbar_pa: float) -> Effectiveness:
        return Effectiveness(*effectiveness_of(alpha_rad, qbar_pa, self.vector))

    def alpha_for_lift(self, cl: float, mach: float) -> float:
        """Angle of attack (rad) giving lift coefficient ``cl`` at ``mach``.

        Exact inverse of the CLalpha table (linear in alpha between breakpoints, interpolated
        in Mach) on its monotonic branch, -0.349..0.559 rad; clamped outside it. The model's
        ``lift_scale`` mismatch knob is applied here.
        """
        tab = self.data.cl_alpha
        target = cl / self.lift_scale
        ys = tab.ys
        if mach <= ys[0]:
            j, w = 0, 0.0
        elif mach >= ys[-1]:
            j, w = len(ys) - 2, 1.0
        else:
            j = bisect.bisect_right(ys, mach) - 1
            w = (mach - ys[j]) / (ys[j + 1] - ys[j])
        xs = tab.xs
        lo_col, hi_col = tab.rows[j].ys, tab.rows[min(j + 1, len(ys) - 1)].ys
        prev_x = prev_c = None
        for k, x in enumerate(xs):
            if x > 0.559 + 1e-9:
                break
            c = (1.0 - w) * lo_col[k] + w * hi_col[k]
            if prev_x is not None and x >= -0.349 - 1e-9 and c >= target:
                return prev_x + (target - prev_c) * (x - prev_x) / (c - prev_c)
            if x >= -0.349 - 1e-9:
                if prev_x is None and c >= target:
                    return x
                prev_x, prev_c = x, c
        return prev_x
