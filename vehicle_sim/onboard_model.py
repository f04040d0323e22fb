"""The autopilot's own model of its aircraft: control effectiveness from the aircraft's data, not the plant.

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

The model here is read once from the aircraft's XML in the jsbsim package
(``aircraft/<model>/<model>.xml`` and the systems files it includes; :func:`load_aircraft_data`,
docs/vehicle.md "The onboard model"): geometry, inertia, the lift table, each control
derivative as a product of an alpha and a Mach table, surface travel. It then lives apart from
the plant: scaling it with ``effectiveness_scale`` makes the mismatch real.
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
class Derivative:
    """A control derivative, per rad of its surface: ``alpha(alpha_rad) * mach(Mach)`` (a
    constant is a one-point table; no Mach dependence is the one-point table 1)."""

    alpha: Table1D
    mach: Table1D

    def __call__(self, alpha_rad: float, mach: float) -> float:
        return self.alpha(alpha_rad) * self.mach(mach)

    @property
    def packed(self) -> tuple[float, ...]:
        return (*self.alpha.packed, *self.mach.packed)


@dataclass(frozen=True)
class AircraftData:
    """What the onboard model takes from an aircraft's JSBSim XML (SI units)."""

    model: str
    wing_area_m2: float
    span_m: float
    chord_m: float
    ixx_kgm2: float
    iyy_kgm2: float
    izz_kgm2: float
    ixz_kgm2: float
    empty_mass_kg: float
    cl_alpha: Table2D  # lift coefficient vs (alpha rad, Mach)
    cl_da: Derivative  # roll moment per rad left aileron
    cl_dr: Derivative  # roll per rad rudder
    cm_de: Derivative  # pitch per rad elevator
    cn_da: Derivative  # yaw per rad aileron
    cn_dr: Derivative  # yaw per rad rudder
    aileron: SurfaceTravel
    elevator: SurfaceTravel
    rudder: SurfaceTravel


class OnboardModelError(ValueError):
    """An aircraft whose XML the onboard model cannot read: the model and what is missing."""


# The surfaces the INDI commands (the deflection properties the XML's moments are products of),
# the factors a coefficient function may multiply them by, and the variables its tables may
# depend on (docs/vehicle.md, "The onboard model").
SURFACES = {"aileron": "fcs/left-aileron-pos-rad", "elevator": "fcs/elevator-pos-rad",
            "rudder": "fcs/rudder-pos-rad"}
FACTORS = {"aero/qbar-psf", "metrics/Sw-sqft", "metrics/bw-ft", "metrics/cbarw-ft"}
TABLE_VARS = {"aero/alpha-rad": "alpha", "velocities/mach": "mach"}
DERIVATIVES = {("ROLL", "aileron"): "cl_da", ("ROLL", "rudder"): "cl_dr",
               ("PITCH", "elevator"): "cm_de", ("YAW", "aileron"): "cn_da",
               ("YAW", "rudder"): "cn_dr"}
REQUIRED = ("cl_da", "cm_de", "cn_dr")   # without these the INDI cannot invert its axes
ONE = Table1D((0.0,), (1.0,))


def aircraft_xml(model: str) -> Path:
    """``aircraft/<model>/<model>.xml`` of the jsbsim package."""
    return Path(jsbsim.get_default_root_dir()) / "aircraft" / model / f"{model}.xml"


def _system_roots(root: ET.Element, xml: Path) -> list[ET.Element]:
    """The aircraft file and the ``<system file=...>`` it includes, found where JSBSim looks
    (the aircraft's folder, its Systems/, then the package's systems/)."""
    out = [root]
    base = Path(jsbsim.get_default_root_dir())
    for sys in root.iter("system"):
        name = sys.get("file")
        if not name:
            continue
        for folder in (xml.parent, xml.parent / "Systems", base / "systems"):
            f = folder / (name if name.endswith(".xml") else f"{name}.xml")
            if f.is_file():
                out.append(ET.parse(f).getroot())
                break
    return out


def _text(e: ET.Element | None) -> str | None:
    return None if e is None or e.text is None else e.text.strip()


def _table1d(model: str, name: str, tab: ET.Element) -> tuple[str, Table1D]:
    var = [_text(v) for v in tab.findall("independentVar")]
    if len(var) != 1 or var[0] not in TABLE_VARS:
        raise OnboardModelError(f"{model}: {name} depends on {', '.join(map(str, var))}; the "
                                "onboard INDI takes control derivatives over alpha and Mach only")
    vals = [float(v) for v in tab.find("tableData").text.split()]
    return TABLE_VARS[var[0]], Table1D(tuple(vals[0::2]), tuple(vals[1::2]))


def _term(model: str, fn: ET.Element) -> tuple[str, Derivative] | None:
    """(surface, derivative) of a coefficient function linear in one surface's deflection;
    None for a function of no surface; OnboardModelError for any other form."""
    name = fn.get("name", "an unnamed function")
    every = {_text(p) for p in fn.iter("property")}
    surfaces = [k for k, prop in SURFACES.items() if prop in every]
    if not surfaces:
        return None
    prod = fn.find("product")
    if len(surfaces) > 1 or prod is None or any(c.tag not in ("property", "value", "table")
                                                for c in prod):
        raise OnboardModelError(f"{model}: {name} is not a product of one surface's deflection, "
                                "constants and tables; the onboard INDI needs derivatives "
                                "linear in the surface")
    props = [_text(p) for p in prod.findall("property")]
    other = [q for q in props if q not in FACTORS and q != SURFACES[surfaces[0]]]
    if other:
        raise OnboardModelError(f"{model}: {name} multiplies the deflection by "
                                f"{', '.join(other)}; the onboard INDI takes control "
                                "derivatives over alpha and Mach only")
    value = 1.0
    for v in prod.findall("value"):
        value *= float(v.text)
    tables = dict(_table1d(model, name, t) for t in prod.findall("table"))
    if len(tables) != len(prod.findall("table")):
        raise OnboardModelError(f"{model}: {name} has two tables over one variable")
    alpha = tables.get("alpha", Table1D((0.0,), (1.0,)))
    if value != 1.0 or "alpha" not in tables:
        alpha = Table1D(alpha.xs, tuple(value * y for y in alpha.ys))
    return surfaces[0], Derivative(alpha, tables.get("mach", ONE))


def _derivatives(model: str, root: ET.Element) -> dict[str, Derivative]:
    out: dict[str, Derivative] = {}
    for axis in root.find("aerodynamics").findall("axis"):
        for fn in axis.findall("function"):
            term = _term(model, fn) if axis.get("name") in ("ROLL", "PITCH", "YAW") else None
            if term is None:
                continue
            key = DERIVATIVES.get((axis.get("name"), term[0]))
            if key is None:
                continue
            if key in out:
                raise OnboardModelError(f"{model}: two {axis.get('name').lower()} terms per "
                                        f"{term[0]} ({fn.get('name')} and another)")
            out[key] = term[1]
    missing = [k for k in REQUIRED if k not in out]
    if missing:
        raise OnboardModelError(f"{model}: no {', '.join(missing)} (a moment linear in "
                                f"{', '.join(SURFACES.values())}) in {aircraft_xml(model).name}")
    zero = Derivative(Table1D((0.0,), (0.0,)), ONE)
    return {k: out.get(k, zero) for k in DERIVATIVES.values()}


def _lift(model: str, root: ET.Element) -> Table2D:
    """The lift coefficient over alpha (rows) and Mach (columns, one column if it has none)."""
    for fn in root.find("aerodynamics").iter("function"):
        if not (fn.get("name") or "").endswith("/CLalpha"):
            continue
        tab = fn.find("product/table")
        var = {v.get("lookup", "row"): _text(v) for v in tab.findall("independentVar")}
        data = tab.find("tableData").text.strip().splitlines()
        if var == {"row": "aero/alpha-rad"}:
            vals = [float(v) for v in " ".join(data).split()]
            xs = tuple(vals[0::2])
            return Table2D(xs, (0.0,), (Table1D(xs, tuple(vals[1::2])),))
        if var == {"row": "aero/alpha-rad", "column": "velocities/mach"}:
            lines = [ln.split() for ln in data]
            cols = tuple(float(v) for v in lines[0])
            body = [[float(v) for v in ln] for ln in lines[1:]]
            xs = tuple(r[0] for r in body)
            return Table2D(xs, cols, tuple(Table1D(xs, tuple(r[j + 1] for r in body))
                                           for j in range(len(cols))))
        raise OnboardModelError(f"{model}: CLalpha over {', '.join(map(str, var.values()))}; "
                                "the onboard model takes lift over alpha and Mach only")
    raise OnboardModelError(f"{model}: no CLalpha lift function")


def _travel(model: str, roots: list[ET.Element]) -> dict[str, SurfaceTravel]:
    travel = {}
    for r in roots:
        for scale in r.iter("aerosurface_scale"):
            out = _text(scale.find("output"))
            if out is None or scale.find("range") is None:
                continue
            gain = abs(float(_text(scale.find("gain")) or 1.0))
            lo = abs(float(scale.find("range/min").text))
            hi = abs(float(scale.find("range/max").text))
            travel[out] = SurfaceTravel(pos_rad=hi * gain, neg_rad=lo * gain)
    missing = [p for p in SURFACES.values() if p not in travel]
    if missing:
        raise OnboardModelError(f"{model}: no aerosurface_scale writes {', '.join(missing)}")
    return travel


@lru_cache(maxsize=None)
def load_aircraft_data(model: str = "f15") -> AircraftData:
    """The onboard model's data of the JSBSim aircraft ``model`` (OnboardModelError: an aircraft
    whose XML it cannot read, naming the function or element)."""
    xml = aircraft_xml(model)
    if not xml.is_file():
        raise OnboardModelError(f"{model}: no {xml}")
    root = ET.parse(xml).getroot()
    m = root.find("metrics")
    mb = root.find("mass_balance")
    travel = _travel(model, _system_roots(root, xml))

    def inertia(tag: str) -> float:
        return float(_text(mb.find(tag)) or 0.0) * SLUGFT2_TO_KGM2

    return AircraftData(
        model=model,
        wing_area_m2=float(m.find("wingarea").text) * FT * FT,
        span_m=float(m.find("wingspan").text) * FT,
        chord_m=float(m.find("chord").text) * FT,
        ixx_kgm2=inertia("ixx"), iyy_kgm2=inertia("iyy"), izz_kgm2=inertia("izz"),
        ixz_kgm2=inertia("ixz"),
        empty_mass_kg=(float(mb.find("emptywt").text)
                       + sum(float(pm.find("weight").text) for pm in mb.findall("pointmass")))
        * 0.45359237,
        cl_alpha=_lift(model, root),
        **_derivatives(model, root),
        aileron=travel[SURFACES["aileron"]],
        elevator=travel[SURFACES["elevator"]],
        rudder=travel[SURFACES["rudder"]],
    )


class Effectiveness(NamedTuple):
    """Angular acceleration (rad/s^2) per rad of deflection: rows p, q, r; cols a, e, r.
    (A named tuple: built every plant step, 3x cheaper than a frozen dataclass.)"""

    p_a: float
    p_r: float
    q_e: float
    r_a: float
    r_r: float


# The model vector's layout: scalars, then the packed tables of the five derivatives in
# DERIVATIVE_ORDER, each its alpha table then its Mach table (each [n, xs, ys]).
M_SCALE = 0  # effectiveness_scale, -
M_AREA = 1  # wing area, m^2
M_SPAN = 2  # span, m
M_CHORD = 3  # mean chord, m
M_I11 = 4  # inverse lateral inertia [[i11, i13], [i13, i33]], 1/(kg m^2)
M_I13 = 5
M_I33 = 6
M_IYY = 7  # pitch inertia, kg m^2
M_AIL_POS = 8  # surface travel (rad) at +1 and at -1 (magnitude): aileron, elevator, rudder
M_AIL_NEG = 9
M_ELE_POS = 10
M_ELE_NEG = 11
M_RUD_POS = 12
M_RUD_NEG = 13
M_TABLES = 14  # cl_da, cl_dr, cm_de, cn_da, cn_dr: per rad of the surface, over alpha and Mach
DERIVATIVE_ORDER = ("cl_da", "cl_dr", "cm_de", "cn_da", "cn_dr")


def _model_example() -> tuple:
    return (0.05, 0.6, 30000.0, OnboardModel().vector)


@kernel(lambda: (0, OnboardModel().vector))
def derivative_at(k, m):
    """Start index in the model vector ``m`` of derivative ``k`` (DERIVATIVE_ORDER)'s alpha
    table; its Mach table follows it."""
    i = M_TABLES
    for _ in range(2 * k):
        i += 1 + 2 * int(m[i])
    return i


@kernel(lambda: (0, 0.05, 0.6, OnboardModel().vector))
def derivative_of(k, alpha_rad, mach, m):
    """Derivative ``k`` (DERIVATIVE_ORDER) at ``alpha_rad`` (rad) and ``mach``, per rad."""
    i = derivative_at(k, m)
    return table_lookup(m[i:], alpha_rad) * table_lookup(m[i + 1 + 2 * int(m[i]):], mach)


@kernel(_model_example)
def effectiveness_of(alpha_rad, mach, qbar_pa, m):
    """Angular acceleration (rad/s^2) per rad of deflection at ``alpha_rad`` (rad), ``mach`` and
    dynamic pressure ``qbar_pa`` (Pa), from the model vector ``m``: (p_a, p_r, q_e, r_a, r_r)."""
    k = m[M_SCALE] * qbar_pa * m[M_AREA]
    l_a = k * m[M_SPAN] * derivative_of(0, alpha_rad, mach, m)
    l_r = k * m[M_SPAN] * derivative_of(1, alpha_rad, mach, m)
    m_e = k * m[M_CHORD] * derivative_of(2, alpha_rad, mach, m)
    n_a = k * m[M_SPAN] * derivative_of(3, alpha_rad, mach, m)
    n_r = k * m[M_SPAN] * derivative_of(4, alpha_rad, mach, m)
    i11, i13, i33 = m[M_I11], m[M_I13], m[M_I33]
    return (i11 * l_a + i13 * n_a, i11 * l_r + i13 * n_r, m_e / m[M_IYY],
            i13 * l_a + i33 * n_a, i13 * l_r + i33 * n_r)


class OnboardModel:
    """Control effectiveness of an aircraft (default the f15) at a flight condition, scaled by
    the mismatch knob."""

    def __init__(self, effectiveness_scale: float = 1.0, lift_scale: float = 1.0,
                 data: AircraftData | None = None):
        self.data = data or load_aircraft_data()
        self.scale = effectiveness_scale
        self.lift_scale = lift_scale
        d = self.data
        det = d.ixx_kgm2 * d.izz_kgm2 - d.ixz_kgm2 ** 2
        # Inverse of the lateral inertia block [[Ixx, -Ixz], [-Ixz, Izz]] (JSBSim's convention).
        i11, i13, i33 = d.izz_kgm2 / det, d.ixz_kgm2 / det, d.ixx_kgm2 / det
        #: everything the kernels read, laid out by the ``M_*`` indices (float64)
        self.vector = np.array(
            [self.scale, d.wing_area_m2, d.span_m, d.chord_m,
             i11, i13, i33, d.iyy_kgm2, d.aileron.pos_rad, d.aileron.neg_rad,
             d.elevator.pos_rad, d.elevator.neg_rad, d.rudder.pos_rad, d.rudder.neg_rad,
             *(v for name in DERIVATIVE_ORDER for v in getattr(d, name).packed)],
            dtype=np.float64)

    def effectiveness(self, alpha_rad: float, mach: float, qbar_pa: float) -> Effectiveness:
        return Effectiveness(*effectiveness_of(alpha_rad, mach, qbar_pa, self.vector))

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
