"""Fuzzy inference engine: scikit-fuzzy systems compiled into vectorised lookup tables.

A two-input Mamdani system (docs/model.md, Tables 1 and 2) is described as data
(``config/fuzzy/*.yaml`` -> :class:`FuzzySystemConfig`). :func:`compile_system` builds it with
scikit-fuzzy's own membership functions (``skfuzzy.trimf`` ...) and membership interpolation,
runs min-AND / min-implication / max-aggregation inference on every node of a regular
``grid_points x grid_points`` grid over the input universes, up-samples each node's output
universe at the points where a term meets its activation (as ``skfuzzy.control`` does), and
defuzzifies it (centroid: the exact piecewise-linear integral of ``skfuzzy.centroid``,
vectorised and spot-checked against ``skfuzzy.defuzz`` at compile time; other methods call
``skfuzzy.defuzz`` per node, slowly). The grid nodes thus reproduce ControlSystemSimulation to
rounding; between nodes the table interpolates bilinearly. Output sets must be unimodal
(trimf, trapmf, gaussmf, gbellmf are).
``FuzzyTable.evaluate(e, ec)`` then answers any array of inputs by bilinear interpolation in one
compiled kernel call (all followers and channels at once; :func:`bilinear_lookup`).

The reference implementation (``skfuzzy.control.ControlSystemSimulation``, about 22 ms per
inference) is built by :func:`build_control_system` from the same config; the test suite and
:func:`benchmark_fuzzy` compare the two.

Inputs and outputs are dimensionless (the controller scales them by k_e, k_ec, k_u).
"""

from __future__ import annotations

import functools
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import skfuzzy

from mission.configio import config_path, load_yaml, rng
from mission.jit import kernel

from .table_cache import cached_values

TABLE1_PATH = config_path("fuzzy", "table1_pid_gains.yaml")
TABLE2_PATH = config_path("fuzzy", "table2_factor.yaml")

_MF_PARAMS = {"trimf": 3, "trapmf": 4, "gaussmf": 2, "gbellmf": 3}
_CHUNK_VALUES = 2_000_000  # floats per compilation chunk (~16 MB)


@dataclass(frozen=True, kw_only=True)
class FuzzySetConfig:
    """One linguistic term: ``label`` with a scikit-fuzzy membership function ``kind``.

    ``params`` as scikit-fuzzy takes them: trimf [a, b, c], trapmf [a, b, c, d],
    gaussmf [mean, sigma], gbellmf [a, b, c] (universe units).
    """

    label: str
    kind: Literal["trimf", "trapmf", "gaussmf", "gbellmf"]
    params: tuple[float, ...]

    def __post_init__(self) -> None:
        need = _MF_PARAMS[self.kind]
        if len(self.params) != need:
            raise ValueError(f"set {self.label}: {self.kind} takes {need} params")
        if self.kind in ("trimf", "trapmf") and list(self.params) != sorted(self.params):
            raise ValueError(f"set {self.label}: {self.kind} params must be non-decreasing")

    def membership(self, x: np.ndarray) -> np.ndarray:
        """Membership degree over the sample points ``x`` (scikit-fuzzy function)."""
        p = self.params
        if self.kind == "trimf":
            return skfuzzy.trimf(x, list(p))
        if self.kind == "trapmf":
            return skfuzzy.trapmf(x, list(p))
        if self.kind == "gaussmf":
            return skfuzzy.gaussmf(x, p[0], p[1])
        return skfuzzy.gbellmf(x, p[0], p[1], p[2])


@dataclass(frozen=True, kw_only=True)
class FuzzyVariableConfig:
    """A fuzzy variable: universe [lo, hi] sampled every ``step``, and its terms in order."""

    name: str
    universe: tuple[float, float]
    step: float = field(default=0.01, metadata=rng(0.0, None, lo_open=True))
    sets: tuple[FuzzySetConfig, ...]

    def __post_init__(self) -> None:
        lo, hi = self.universe
        if not hi > lo:
            raise ValueError(f"variable {self.name}: universe must have lo < hi")
        n = (hi - lo) / self.step
        if abs(n - round(n)) > 1e-6 or round(n) < 2:
            raise ValueError(f"variable {self.name}: step must divide the universe")
        labels = [s.label for s in self.sets]
        if len(set(labels)) != len(labels) or not labels:
            raise ValueError(f"variable {self.name}: set labels must be unique and non-empty")

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(s.label for s in self.sets)

    def samples(self) -> np.ndarray:
        """The sampled universe (what scikit-fuzzy's Antecedent/Consequent get)."""
        lo, hi = self.universe
        return np.linspace(lo, hi, int(round((hi - lo) / self.step)) + 1)

    def memberships(self) -> np.ndarray:
        """Membership functions sampled on :meth:`samples`, shape (n_sets, n_samples)."""
        x = self.samples()
        return np.stack([s.membership(x) for s in self.sets])


@dataclass(frozen=True, kw_only=True)
class FuzzySystemConfig:
    """Two-input Mamdani system: ``rules[i][j]`` is the cell for e-set i and ec-set j.

    Each cell holds one output label per output, joined by "/" (Table 1: "dKp/dKi/dKd").
    """

    name: str
    description: str = ""
    inputs: tuple[FuzzyVariableConfig, FuzzyVariableConfig]
    outputs: tuple[FuzzyVariableConfig, ...]
    rules: tuple[tuple[str, ...], ...]
    defuzz_method: Literal["centroid", "bisector", "mom", "som", "lom"] = "centroid"
    grid_points: int = field(default=121, metadata=rng(3, 2001))

    def __post_init__(self) -> None:
        e_var, ec_var = self.inputs
        if not self.outputs:
            raise ValueError("a fuzzy system needs at least one output")
        if len(self.rules) != len(e_var.sets) or any(len(r) != len(ec_var.sets)
                                                     for r in self.rules):
            raise ValueError(f"rules must be {len(e_var.sets)} rows x {len(ec_var.sets)} columns")
        for i, row in enumerate(self.rules):
            for j, cell in enumerate(row):
                parts = cell.split("/")
                if len(parts) != len(self.outputs):
                    raise ValueError(f"rules[{i}][{j}] {cell!r}: need {len(self.outputs)} labels")
                for out, lab in zip(self.outputs, parts):
                    if lab.strip() not in out.labels:
                        raise ValueError(f"rules[{i}][{j}]: {lab!r} is not a set of {out.name}")

    def rule_index(self) -> np.ndarray:
        """Consequent set index per rule, shape (n_e_sets, n_ec_sets, n_outputs)."""
        idx = np.empty((len(self.rules), len(self.rules[0]), len(self.outputs)), dtype=np.intp)
        for i, row in enumerate(self.rules):
            for j, cell in enumerate(row):
                for k, (out, lab) in enumerate(zip(self.outputs, cell.split("/"))):
                    idx[i, j, k] = out.labels.index(lab.strip())
        return idx


def load_fuzzy_system(path: str | Path) -> FuzzySystemConfig:
    """Load and validate a fuzzy-system YAML file."""
    return load_yaml(FuzzySystemConfig, path)


class FuzzyTable:
    """A compiled fuzzy system: output values on a regular (e, ec) grid, bilinear lookup.

    ``values`` has shape (grid_e, grid_ec, n_outputs). Inputs outside the universes are clipped
    to them (as ``ControlSystemSimulation(clip_to_bounds=True)`` does); NaN inputs give NaN.
    """

    __slots__ = ("name", "output_names", "output_ranges", "e_range", "ec_range", "values",
                 "_cells", "_gec", "_inv_he", "_inv_hec")

    def __init__(self, name: str, output_names: tuple[str, ...],
                 output_ranges: tuple[tuple[float, float], ...], e_range: tuple[float, float],
                 ec_range: tuple[float, float], values: np.ndarray):
        self.name = name
        self.output_names = output_names
        self.output_ranges = output_ranges
        self.e_range = (float(e_range[0]), float(e_range[1]))
        self.ec_range = (float(ec_range[0]), float(ec_range[1]))
        self.values = np.ascontiguousarray(values, dtype=np.float64)
        self.values.setflags(write=False)
        ge, self._gec = values.shape[0], values.shape[1]
        self._inv_he = (ge - 1) / (self.e_range[1] - self.e_range[0])
        self._inv_hec = (self._gec - 1) / (self.ec_range[1] - self.ec_range[0])
        # per grid cell (i, j) with i < ge - 1, j < gec - 1, flattened as i * gec + j: the two
        # lower corners and their differences along e, (v[i, j], v[i+1, j] - v[i, j],
        # v[i, j+1], v[i+1, j+1] - v[i, j+1]), so one gather serves a lookup
        v = self.values
        cells = np.zeros((ge, self._gec, 4, v.shape[2]))
        cells[:-1, :-1, 0] = v[:-1, :-1]
        cells[:-1, :-1, 1] = v[1:, :-1] - v[:-1, :-1]
        cells[:-1, :-1, 2] = v[:-1, 1:]
        cells[:-1, :-1, 3] = v[1:, 1:] - v[:-1, 1:]
        self._cells = cells.reshape(ge * self._gec, 4, v.shape[2])

    @property
    def kernel_args(self) -> tuple:
        """The table as :func:`lookup_point` takes it: (cells, gec, e0, e1, c0, c1, inv_he,
        inv_hec)."""
        return (self._cells, self._gec, self.e_range[0], self.e_range[1], self.ec_range[0],
                self.ec_range[1], self._inv_he, self._inv_hec)

    @property
    def n_outputs(self) -> int:
        return self.values.shape[2]

    def evaluate(self, e: Any, ec: Any) -> np.ndarray:
        """All outputs at (e, ec): shape ``broadcast(e, ec).shape + (n_outputs,)``."""
        e = np.asarray(e, dtype=np.float64)
        ec = np.asarray(ec, dtype=np.float64)
        if e.shape != ec.shape:
            shape = np.broadcast_shapes(e.shape, ec.shape)
            e, ec = np.broadcast_to(e, shape), np.broadcast_to(ec, shape)
        shape = e.shape
        out = np.empty((e.size, self.values.shape[2]))
        bilinear_lookup(*self.kernel_args, e.reshape(-1), ec.reshape(-1), out)
        return out.reshape(shape + (self.values.shape[2],))

    def evaluate_output(self, e: Any, ec: Any, name: str) -> np.ndarray:
        """One named output at (e, ec), shape ``broadcast(e, ec).shape``."""
        return self.evaluate(e, ec)[..., self.output_names.index(name)]


def _example_lookup():
    cells = np.zeros((9, 4, 3))
    return (cells, 3, -3.0, 3.0, -3.0, 3.0, 1 / 3, 1 / 3, np.zeros(2), np.zeros(2),
            np.zeros((2, 3)))


@kernel()
def lookup_point(cells, gec, e0, e1, c0, c1, inv_he, inv_hec, x, y, out, p):
    """A compiled table's bilinear lookup at one point (``x``, ``y``) into ``out[p, :]``: the
    inputs clipped to the universes [e0, e1] x [c0, c1], the cell found on the regular grid
    (``inv_he``, ``inv_hec``: cells per input unit; ``gec`` nodes along ec), its two lower
    corners and their differences along e (``cells``, :class:`FuzzyTable`) blended. NaN
    inputs give NaN."""
    if np.isnan(x) or np.isnan(y):
        for o in range(out.shape[1]):
            out[p, o] = np.nan
        return
    ge = cells.shape[0] // gec
    x = e0 if x < e0 else (e1 if x > e1 else x)
    y = c0 if y < c0 else (c1 if y > c1 else y)
    fe = (x - e0) * inv_he
    fc = (y - c0) * inv_hec
    i = min(int(fe), ge - 2)
    j = min(int(fc), gec - 2)
    te = fe - i
    tc = fc - j
    c = i * gec + j
    for o in range(out.shape[1]):
        lo = cells[c, 0, o] + cells[c, 1, o] * te
        hi = cells[c, 2, o] + cells[c, 3, o] * te
        out[p, o] = lo + (hi - lo) * tc


@kernel(_example_lookup)
def bilinear_lookup(cells, gec, e0, e1, c0, c1, inv_he, inv_hec, e, ec, out):
    """:func:`lookup_point` at every point of (``e``, ``ec``) (P,) into ``out`` (P, n_outputs)."""
    for p in range(e.shape[0]):
        lookup_point(cells, gec, e0, e1, c0, c1, inv_he, inv_hec, e[p], ec[p], out, p)


def centroid_rows(x: np.ndarray, mf: np.ndarray) -> np.ndarray:
    """Centroid of each row of ``mf`` (..., M) over abscissae ``x`` ((M,) or (..., M), sorted).

    The exact integral of the piecewise-linear membership, i.e. what ``skfuzzy.centroid``
    computes segment by segment, vectorised. Rows with zero area give NaN.
    """
    x1, x2 = x[..., :-1], x[..., 1:]
    y1, y2 = mf[..., :-1], mf[..., 1:]
    dx = x2 - x1
    area = (0.5 * dx * (y1 + y2)).sum(axis=-1)
    moment = (dx / 6.0 * ((2.0 * x1 + x2) * y1 + (x1 + 2.0 * x2) * y2)).sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(area > 0.0, moment / np.where(area > 0.0, area, 1.0), np.nan)


def _grid(var: FuzzyVariableConfig, n: int) -> np.ndarray:
    return np.linspace(var.universe[0], var.universe[1], n)


def _input_memberships(var: FuzzyVariableConfig, points: np.ndarray) -> np.ndarray:
    """Degrees of every set at ``points`` as the control module computes them, (P, n_sets)."""
    x = var.samples()
    return np.stack([skfuzzy.interp_membership(x, s.membership(x), points) for s in var.sets],
                    axis=1)


def _unimodal_parts(var: FuzzyVariableConfig, mf: np.ndarray, label: str) -> tuple[int, int]:
    """Indices of the first and last peak sample; raises unless rising-then-falling."""
    peak = mf.max()
    idx = np.flatnonzero(mf == peak)
    p0, p1 = int(idx[0]), int(idx[-1])
    if np.any(np.diff(mf[:p0 + 1]) < 0) or np.any(np.diff(mf[p1:]) > 0) or np.any(
            mf[p0:p1 + 1] != peak):
        raise ValueError(f"{var.name}.{label}: the compiler needs unimodal output sets")
    return p0, p1


def _cut_points(u: np.ndarray, mf: np.ndarray, parts: tuple[int, int],
                cut: np.ndarray) -> np.ndarray:
    """Where ``mf`` reaches level ``cut`` (left, right), shape cut.shape + (2,).

    Mirrors the up-sampling of ``skfuzzy.control`` (points where a term's membership equals its
    activation); levels 0 or above the peak add a harmless duplicate of ``u[0]``.
    """
    p0, p1 = parts
    left = np.interp(cut, mf[:p0 + 1], u[:p0 + 1])
    right = np.interp(cut, mf[p1:][::-1], u[p1:][::-1])
    ok = (cut > 0.0) & (cut <= mf[p0])
    pts = np.stack([left, right], axis=-1)
    return np.where(ok[..., None], pts, u[0])


def _compile_output(cfg: FuzzySystemConfig, k: int, fire: np.ndarray,
                    rule_idx: np.ndarray) -> np.ndarray:
    """Defuzzified output ``k`` on the grid; ``fire`` is (G, G, n_e, n_ec) rule strengths."""
    out = cfg.outputs[k]
    n_terms = len(out.sets)
    g_e, g_ec = fire.shape[:2]
    # activation of each consequent term = max over the rules that conclude it
    act = np.zeros((g_e * g_ec, n_terms))
    flat_fire = fire.reshape(g_e * g_ec, -1)
    for t in range(n_terms):
        sel = (rule_idx[:, :, k] == t).reshape(-1)
        if sel.any():
            act[:, t] = flat_fire[:, sel].max(axis=-1)
    u = out.samples()
    mfs = out.memberships()                                  # (T, U)
    parts = [_unimodal_parts(out, mfs[t], out.sets[t].label) for t in range(n_terms)]
    result = np.empty(g_e * g_ec)
    rows = max(1, _CHUNK_VALUES // (u.size + 2 * n_terms))
    for r0 in range(0, act.shape[0], rows):
        a = act[r0:r0 + rows]                                # (r, T)
        extra = [_cut_points(u, mfs[t], parts[t], a[:, t]) for t in range(n_terms)]
        x = np.sort(np.concatenate([np.broadcast_to(u, (a.shape[0], u.size))] + extra,
                                   axis=1), axis=1)          # per-node up-sampled universe
        agg = np.zeros_like(x)
        for t in range(n_terms):
            np.maximum(agg, np.minimum(a[:, t, None], np.interp(x, u, mfs[t])), out=agg)
        if cfg.defuzz_method == "centroid":
            result[r0:r0 + rows] = centroid_rows(x, agg)
            # spot-check the vectorised centroid against scikit-fuzzy's own defuzz
            for m in range(0, a.shape[0], max(1, a.shape[0] // 5)):
                ref = skfuzzy.defuzz(x[m], agg[m], "centroid")
                if not abs(ref - result[r0 + m]) <= 1e-9 * max(1.0, abs(ref)):
                    raise RuntimeError(f"{cfg.name}: vectorised centroid disagrees with skfuzzy")
        else:  # slow path: scikit-fuzzy per node
            result[r0:r0 + rows] = [skfuzzy.defuzz(xm, am, cfg.defuzz_method)
                                    for xm, am in zip(x, agg)]
    if not np.all(np.isfinite(result)):
        raise ValueError(f"{cfg.name}: output {out.name} has empty memberships on the grid "
                         "(the rule base leaves gaps)")
    return result.reshape(g_e, g_ec)


def _compile_values(cfg: FuzzySystemConfig) -> np.ndarray:
    """The defuzzified outputs on the grid, shape (grid_points, grid_points, n_outputs)."""
    e_var, ec_var = cfg.inputs
    ge, gec = _grid(e_var, cfg.grid_points), _grid(ec_var, cfg.grid_points)
    mu_e = _input_memberships(e_var, ge)                    # (G, n_e)
    mu_ec = _input_memberships(ec_var, gec)                 # (G, n_ec)
    fire = np.minimum(mu_e[:, None, :, None], mu_ec[None, :, None, :])
    rule_idx = cfg.rule_index()
    return np.stack([_compile_output(cfg, k, fire, rule_idx)
                     for k in range(len(cfg.outputs))], axis=-1)


@functools.lru_cache(maxsize=16)
def compile_system(cfg: FuzzySystemConfig) -> FuzzyTable:
    """Compile ``cfg`` into a :class:`FuzzyTable` (cached per config value, in this process and
    on disk: :mod:`gcs.table_cache`)."""
    e_var, ec_var = cfg.inputs
    shape = (cfg.grid_points, cfg.grid_points, len(cfg.outputs))
    values = cached_values(repr(cfg), shape, lambda: _compile_values(cfg))
    return FuzzyTable(cfg.name, tuple(o.name for o in cfg.outputs),
                      tuple(o.universe for o in cfg.outputs), e_var.universe, ec_var.universe,
                      values)


def load_table(path: str | Path) -> FuzzyTable:
    """Load a fuzzy-system YAML file and return its compiled table (cached)."""
    return compile_system(load_fuzzy_system(path))


def build_control_system(cfg: FuzzySystemConfig):
    """The same system as a ``skfuzzy.control.ControlSystem`` (reference implementation)."""
    from skfuzzy import control as ctrl  # imports networkx; only needed for the reference

    e_var, ec_var = cfg.inputs
    ante = []
    for var in (e_var, ec_var):
        a = ctrl.Antecedent(var.samples(), var.name)
        for s, m in zip(var.sets, var.memberships()):
            a[s.label] = m
        ante.append(a)
    cons = []
    for var in cfg.outputs:
        c = ctrl.Consequent(var.samples(), var.name, defuzzify_method=cfg.defuzz_method)
        for s, m in zip(var.sets, var.memberships()):
            c[s.label] = m
        cons.append(c)
    rules = []
    for i, row in enumerate(cfg.rules):
        for j, cell in enumerate(row):
            terms = [c[lab.strip()] for c, lab in zip(cons, cell.split("/"))]
            rules.append(ctrl.Rule(ante[0][e_var.sets[i].label] & ante[1][ec_var.sets[j].label],
                                   terms))
    return ctrl.ControlSystem(rules)


def reference_outputs(cfg: FuzzySystemConfig, e: np.ndarray, ec: np.ndarray, *,
                      array_inputs: bool = False,
                      system: Any = None) -> tuple[np.ndarray, float]:
    """ControlSystemSimulation outputs at 1-D inputs (e, ec): ((N, n_outputs), s per input).

    ``array_inputs=False`` runs one ``compute()`` per input (the ~22 ms/inference figure);
    ``True`` hands scikit-fuzzy the whole arrays in one ``compute()`` (its own array mode, same
    results, much faster; used by the tests to afford 1,000 reference points).
    """
    from skfuzzy import control as ctrl

    sim = ctrl.ControlSystemSimulation(system or build_control_system(cfg), cache=False)
    names = [o.name for o in cfg.outputs]
    e_name, ec_name = cfg.inputs[0].name, cfg.inputs[1].name
    with warnings.catch_warnings():
        # skfuzzy 0.5 calls np.maximum(a, b, out) positionally (numpy DeprecationWarning)
        warnings.filterwarnings("ignore", category=DeprecationWarning, module="skfuzzy")
        return _run_reference(sim, names, e_name, ec_name, e, ec, array_inputs)


def _run_reference(sim: Any, names: list[str], e_name: str, ec_name: str, e: np.ndarray,
                   ec: np.ndarray, array_inputs: bool) -> tuple[np.ndarray, float]:
    t0 = time.perf_counter()
    if array_inputs:
        sim.input[e_name] = np.asarray(e, dtype=np.float64)
        sim.input[ec_name] = np.asarray(ec, dtype=np.float64)
        sim.compute()
        out = np.stack([np.asarray(sim.output[k], dtype=np.float64) for k in names], axis=-1)
    else:
        out = np.empty((len(e), len(names)))
        for n, (a, b) in enumerate(zip(e, ec)):
            sim.input[e_name] = float(a)
            sim.input[ec_name] = float(b)
            sim.compute()
            out[n] = [sim.output[k] for k in names]
    return out, (time.perf_counter() - t0) / max(1, len(e))


def benchmark_fuzzy(n: int = 1000, n_reference: int = 100, seed: int = 0,
                    path: str | Path = TABLE1_PATH) -> dict[str, Any]:
    """Time the compiled engine against ControlSystemSimulation on the same inputs.

    The engine evaluates ``n`` random inputs (seeded) in one vectorised call (best of several
    repeats); the reference runs the first ``n_reference`` of them one ``compute()`` each
    (``speedup``), and all ``n`` in scikit-fuzzy's array mode (``speedup_vs_array_mode``).
    Differences are over all ``n`` inputs. Returns (seconds)::

        {"system", "n", "n_reference", "compile_s", "engine_s_per_call", "engine_s_per_input",
         "skfuzzy_s_per_input", "skfuzzy_array_s_per_input", "speedup",
         "speedup_vs_array_mode", "max_abs_diff", "max_abs_diff_pct_of_range"}

    ``compile_s`` is near zero when the table was already compiled in this process.
    """
    cfg = load_fuzzy_system(path)
    t0 = time.perf_counter()
    table = compile_system(cfg)
    compile_s = time.perf_counter() - t0
    gen = np.random.default_rng(seed)
    lo, hi = cfg.inputs[0].universe
    e = gen.uniform(lo, hi, n)
    lo, hi = cfg.inputs[1].universe
    ec = gen.uniform(lo, hi, n)
    table.evaluate(e, ec)
    best = np.inf
    repeats = 0
    t_start = time.perf_counter()
    while repeats < 20 or time.perf_counter() - t_start < 0.2:
        t1 = time.perf_counter()
        fast = table.evaluate(e, ec)
        best = min(best, time.perf_counter() - t1)
        repeats += 1
    m = min(n, n_reference)
    system = build_control_system(cfg)
    _, ref_s = reference_outputs(cfg, e[:m], ec[:m], system=system)
    ref, arr_s = reference_outputs(cfg, e, ec, array_inputs=True, system=system)
    span = np.array([o.universe[1] - o.universe[0] for o in cfg.outputs])
    diff = np.abs(fast - ref).max(axis=0)
    per_input = best / n
    return {"system": cfg.name, "n": n, "n_reference": m, "compile_s": compile_s,
            "engine_s_per_call": best, "engine_s_per_input": per_input,
            "skfuzzy_s_per_input": ref_s, "skfuzzy_array_s_per_input": arr_s,
            "speedup": ref_s / per_input, "speedup_vs_array_mode": arr_s / per_input,
            "max_abs_diff": float(diff.max()),
            "max_abs_diff_pct_of_range": float((100.0 * diff / span).max())}


__all__ = ["FuzzySetConfig", "FuzzyVariableConfig", "FuzzySystemConfig", "FuzzyTable",
           "TABLE1_PATH", "TABLE2_PATH", "benchmark_fuzzy", "build_control_system",
           "centroid_rows", "compile_system", "load_fuzzy_system", "load_table",
           "reference_outputs"]
