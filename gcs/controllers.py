"""Formation controllers PID, FC (fuzzy PID) and AFFC behind one interface (docs/model.md).

Every controller maps the error matrix ``errors`` (n_followers, 7), columns in the order of
the paper's E = (e_x, e_y, e_z, e_V, e_gamma, e_chi, e_mu) (m, m, m, m/s, rad, rad, rad; position
errors in the formation's frame of :mod:`gcs.formation_frame`, x forward, y right, z up), to
commands (n_followers, 3):
``(alpha_c rad, T_c thrust 0..1, mu_c bank rad)``, vectorised over followers, per Eq. 12:

    alpha_c = alpha_ff + PID_z(e_z) + PID_gamma(e_gamma)
    T_c     = T_ff     + PID_x(e_x) + PID_V(e_V)
    mu_c    = mu_ff    + PID_y(e_y) + PID_chi(e_chi) + PID_mu(e_mu)

e_chi is its own channel summed into the bank command: for a leader flying straight,
d(e_y)/dt ~ V e_chi, so PID_chi is the lateral damping (as PID_V is for x and PID_gamma for z).
The feed-forward ``(alpha_ff, T_ff, mu_ff)`` is given per call (``feedforward`` (n, 3)): the
ground station derives it from the aircraft's flight condition each tick (the leader's 1-g
alpha and thrust trim, the slot's coordinated bank in a turn; docs/turns.md); where it is not
given (NaN, or no ``feedforward``) it is 0. Each channel is a :class:`gcs.pid.PIDBank` channel
(own limits, conditional-integration anti-windup, filtered or supplied derivative, reset,
bumpless hand-over); the three commands are clipped to the ``commands`` limits.

FC: per channel, e* = k_e e and ec* = k_ec ec with k_e = n/e_max, k_ec = n/ec_max (n = 3, the
half-width of the Table 1 universe) feed Table 1, whose (dKp, dKi, dKd) in [-3, 3] are scaled
by k_u = u_max/n (u_max = dkp_max, dki_max, dkd_max) and added to the base gains (floored at 0).
AFFC: FC whose k_e, k_ec are multiplied, and k_u divided, by the Table 2 factor f(k_e0 e,
k_ec0 ec) evaluated with the nominal factors; f is about 1.53 near zero error, 0.47 for large
|e| and |ec| (config/fuzzy/table2_factor.yaml).
"""

from __future__ import annotations

import abc
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal, Mapping

import numpy as np

from gcs.fuzzy import FuzzyTable, load_table, lookup_point
from gcs.fuzzy_activity import FuzzyActivity
from gcs.pid import PIDBank, PIDChannelConfig, _mask
from mission.cliargs import CONTROLLER_VARIANTS
from mission.configio import (ConfigError, config_path, from_mapping, load_yaml, parse_yaml,
                              rng)
from mission.jit import kernel

CHANNELS = ("x", "y", "z", "v", "gamma", "chi", "mu")   # columns of the error matrix
COMMANDS = ("alpha_rad", "thrust", "bank_rad")           # columns of the command matrix
CHANNEL_COMMAND = (1, 2, 0, 1, 0, 2, 2)                  # command fed by each channel
HANDOVER_ORDER = ((2, 4), (0, 3), (1, 5, 6))             # I-terms that absorb a hand-over
CONTROLLER_DIR = config_path("controllers")


@dataclass(frozen=True, kw_only=True)
class CommandLimit:
    """Limits of one command, in its unit."""

    min: float
    max: float

    def __post_init__(self) -> None:
        if not self.min < self.max:
            raise ValueError("need min < max")


@dataclass(frozen=True, kw_only=True)
class CommandLimits:
    alpha_rad: CommandLimit
    thrust: CommandLimit
    bank_rad: CommandLimit

    def as_tuple(self) -> tuple[CommandLimit, CommandLimit, CommandLimit]:
        return (self.alpha_rad, self.thrust, self.bank_rad)


@dataclass(frozen=True, kw_only=True)
class PIDChannels:
    """One PID channel per error component (units in config/controllers/pid.yaml)."""

    x: PIDChannelConfig
    y: PIDChannelConfig
    z: PIDChannelConfig
    v: PIDChannelConfig
    gamma: PIDChannelConfig
    chi: PIDChannelConfig
    mu: PIDChannelConfig

    def as_tuple(self) -> tuple[PIDChannelConfig, ...]:
        return tuple(getattr(self, c) for c in CHANNELS)


@dataclass(frozen=True, kw_only=True)
class PIDConfig:
    description: str = ""
    commands: CommandLimits
    channels: PIDChannels


@dataclass(frozen=True, kw_only=True)
class FuzzyChannelConfig:
    """Quantisation ranges (error units, error units/s) and gain-correction ranges u_max."""

    e_max: float = field(metadata=rng(0.0, None, lo_open=True))
    ec_max: float = field(metadata=rng(0.0, None, lo_open=True))
    dkp_max: float = field(metadata=rng(0.0, None))
    dki_max: float = field(metadata=rng(0.0, None))
    dkd_max: float = field(metadata=rng(0.0, None))


@dataclass(frozen=True, kw_only=True)
class FuzzyChannels:
    x: FuzzyChannelConfig
    y: FuzzyChannelConfig
    z: FuzzyChannelConfig
    v: FuzzyChannelConfig
    gamma: FuzzyChannelConfig
    chi: FuzzyChannelConfig
    mu: FuzzyChannelConfig

    def as_tuple(self) -> tuple[FuzzyChannelConfig, ...]:
        return tuple(getattr(self, c) for c in CHANNELS)


@dataclass(frozen=True, kw_only=True)
class FCConfig:
    """Fuzzy PID: base PID file and Table 1 file (paths relative to this file's folder)."""

    description: str = ""
    pid_config: str = "pid.yaml"
    gain_table: str = "../fuzzy/table1_pid_gains.yaml"
    channels: FuzzyChannels
    # "signed" (default) is Table 1 as the paper writes it: e* and ec* of e = desired - current
    # and its rate. Table 1 is antisymmetric in sign (row NL raises Kp where row PL lowers it),
    # so it schedules a positive step differently from a negative one. "magnitude" evaluates
    # it at (-|e*|, -sign(e) ec*): the same schedule for a step either way (the error's size,
    # and whether it is shrinking or growing). docs/tuning.md gives results of both.
    error_sign: Literal["magnitude", "signed"] = "signed"


@dataclass(frozen=True, kw_only=True)
class AFFCConfig:
    """AFFC: an FC file plus the Table 2 file (paths relative to this file's folder)."""

    description: str = ""
    fc_config: str = "fc.yaml"
    factor_table: str = "../fuzzy/table2_factor.yaml"
    adapt_k_u: bool = True      # divide k_u by the factor; False: adapt k_e, k_ec only
    # Table 2's output range (the adaptive layer the AFFC's tuning may move): the output
    # memberships placed at center + spread (p - 1) for the table's own peaks p, so the factor
    # is f = center + spread (f_table - 1) (the centroid moves with an affine map of its
    # universe). 1, 1: Table 2 as written. Dimensionless.
    factor_center: float = field(default=1.0, metadata=rng(0.0, None, lo_open=True))
    factor_spread: float = field(default=1.0, metadata=rng(0.0, None))


def _resolve(base_file: Path, ref: str) -> Path:
    p = Path(ref)
    return p if p.is_absolute() else (base_file.parent / p).resolve()


# the folder of in-memory controller files (``make_controller(files=...)``)
IN_MEMORY_DIR = Path("/<in-memory controller files>")


class _Folder:
    """Where controller files are read: the disk, or in-memory files (name -> YAML text)
    standing in for :data:`IN_MEMORY_DIR`; the rule tables named by absolute path stay on
    disk."""

    def __init__(self, files: Mapping[str, str] | None = None):
        self.files = dict(files or {})

    def load(self, cls, path: Path):
        if path.parent == IN_MEMORY_DIR:
            if path.name not in self.files:
                raise ConfigError(str(path), "", f"one of the in-memory files {sorted(self.files)}")
            return from_mapping(cls, parse_yaml(self.files[path.name], str(path)), str(path))
        return load_yaml(cls, path)


def load_pid_config(path: str | Path | None = None, folder: _Folder | None = None) -> PIDConfig:
    return (folder or _Folder()).load(PIDConfig, Path(path or CONTROLLER_DIR / "pid.yaml"))


def load_fc_config(path: str | Path | None = None, folder: _Folder | None = None
                   ) -> tuple[FCConfig, PIDConfig, FuzzyTable]:
    """FC config with the base PID config and the compiled Table 1 it references."""
    folder = folder or _Folder()
    p = Path(path or CONTROLLER_DIR / "fc.yaml")
    fc = folder.load(FCConfig, p)
    return (fc, load_pid_config(_resolve(p, fc.pid_config), folder),
            load_table(_resolve(p, fc.gain_table)))


def _as_errors(errors: np.ndarray, n: int) -> np.ndarray:
    e = np.asarray(errors, dtype=np.float64)
    if e.shape != (n, len(CHANNELS)):
        raise ValueError(f"errors must have shape ({n}, {len(CHANNELS)}), got {e.shape}")
    return e


class FormationController(abc.ABC):
    """Common interface: ``update`` / ``reset`` / ``handover``, vectorised over followers."""

    kind: str = ""

    def __init__(self, n_followers: int, pid: PIDConfig):
        self.n_followers = int(n_followers)
        self.config = pid
        lim = pid.commands.as_tuple()
        self.zero_ff = np.zeros(len(lim))
        self.bank = PIDBank(self.n_followers, pid.channels.as_tuple(), CHANNEL_COMMAND,
                            [c.min for c in lim], [c.max for c in lim], HANDOVER_ORDER)
        self.last_gains = (self.bank.kp0[None, :], self.bank.ki0[None, :], self.bank.kd0[None, :])
        self.last_outputs = np.zeros((self.n_followers, len(lim)))
        self._pending = np.zeros(self.n_followers, dtype=bool)        # deferred hand-overs
        self._pending_target = np.zeros((self.n_followers, 3))

    @abc.abstractmethod
    def gains(self, e: np.ndarray, ec: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(kp, ki, kd), each (n, 7), or (1, 7) for every follower, scheduled at errors ``e``
        and rates ``ec``."""

    def observe(self, e, ec, kp, ki, kd, rows: np.ndarray) -> None:
        """Called once per :meth:`update` with the tick's errors, rates, gains and the rows
        flown (n,) bool; the fuzzy controllers record their activity."""

    def activity(self) -> dict | None:
        """metrics.json's ``fuzzy_activity`` (:mod:`gcs.fuzzy_activity`); None: no fuzzy layer."""
        return None

    def _bias(self, feedforward: np.ndarray | None) -> np.ndarray:
        if feedforward is None:
            return self.zero_ff
        ff = np.asarray(feedforward, dtype=np.float64)
        return np.where(np.isfinite(ff), ff, 0.0)

    def update(self, errors: np.ndarray, dt_s: float, *, error_rates: np.ndarray | None = None,
               feedforward: np.ndarray | None = None,
               gain_scales: np.ndarray | None = None) -> np.ndarray:
        """Commands (n, 3) = (alpha_c rad, T_c 0..1, mu_c rad) for ``errors`` (n, 7).

        ``dt_s`` (s) is the time since the previous call. ``error_rates`` (n, 7, error units/s;
        NaN = not known) replaces the filtered difference where finite. ``feedforward`` (n, 3) is
        the bias each command's channels add to (0 where not finite). ``gain_scales`` (n, 7)
        multiplies each follower's scheduled gains per channel (a follower of another aircraft
        type than the gains were tuned on, :mod:`gcs.type_trims`). Rows with a non-finite error
        give NaN commands and leave their state untouched.
        """
        e = _as_errors(errors, self.n_followers)
        bad = ~np.isfinite(e).all(axis=1)
        snap = self.bank.snapshot() if bad.any() else None
        if snap is not None:
            e = np.where(bad[:, None], 0.0, e)
        pend = self._pending & ~bad if self._pending.any() else None
        if pend is not None:
            self.bank.prime(e, pend)
        ec = self.bank.update_rate(e, float(dt_s), error_rates)
        kp, ki, kd = self.gains(e, ec)
        self.observe(e, ec, kp, ki, kd, ~bad)
        if gain_scales is not None:
            kp, ki, kd = kp * gain_scales, ki * gain_scales, kd * gain_scales
        self.last_gains = (kp, ki, kd)
        bias = self._bias(feedforward)
        if pend is not None:
            self.bank.handover(self._pending_target, e, ec, kp, kd, bias, pend)
            self._pending[pend] = False
        out = self.bank.compute(e, ec, kp, ki, kd, bias, float(dt_s))
        if snap is not None:
            self.bank.restore_rows(snap, bad)
            out[bad] = np.nan
        self.last_outputs = out
        return out

    def reset(self, mask: np.ndarray | None = None) -> None:
        """Clear integrators, derivative state and pending hand-overs in ``mask`` (default all)."""
        self.bank.reset(mask)
        self._pending[_mask(mask, self.n_followers)] = False

    def begin_approach(self, stepped: np.ndarray, coupled: np.ndarray | None = None,
                       restart: bool = True) -> None:
        """Tell the controller that set-points stepped: ``stepped`` (n, 7) bool, True where
        a follower's channel was given a new set-point (a formation change moves its slot).
        Those channels hold their integrators until the first approach ends, and the channels
        in ``coupled`` (n, 7) until every stepped channel of their row has (gcs/pid.py,
        "Set-point steps"); ``restart=False`` leaves channels already approaching alone."""
        self.bank.begin_approach(np.asarray(stepped, dtype=bool),
                                 None if coupled is None else np.asarray(coupled, dtype=bool),
                                 restart)

    def hold(self, held: np.ndarray) -> None:
        """Hold the channels in ``held`` (n, 7) bool from the next :meth:`update` on, until
        called again: no integration while the formation's set-points move in a known way
        (a planned turn; gcs/pid.py, "Holds")."""
        self.bank.set_hold(held)

    def handover(self, current_outputs: np.ndarray, mask: np.ndarray | None = None, *,
                 errors: np.ndarray | None = None, error_rates: np.ndarray | None = None,
                 feedforward: np.ndarray | None = None) -> None:
        """Bumpless transfer of the followers in ``mask`` (default all) at ``current_outputs``.

        ``current_outputs``: (n, 3) or (3,) commands in force (alpha rad, thrust, bank rad).
        Without ``errors`` the transfer completes on the next :meth:`update`, which returns
        ``current_outputs`` for these followers whatever errors it gets (derivative restarted
        there at zero rate, or at its ``error_rates``). With ``errors`` (n, 7) it completes now
        and an update with these errors (and the same ``feedforward``) returns them. Exact
        within the limits; integrators are set, nothing else changes.
        """
        rows = _mask(mask, self.n_followers)
        target = np.broadcast_to(np.asarray(current_outputs, dtype=np.float64),
                                 (self.n_followers, 3))
        if errors is None:
            self._pending[rows] = True
            self._pending_target[rows] = target[rows]
            return
        e = np.where(rows[:, None], _as_errors(errors, self.n_followers), self.bank.e_prev)
        self.bank.prime(e, rows)
        ec = self.bank.ec_filt.copy()
        if error_rates is not None:
            r = np.asarray(error_rates, dtype=np.float64)
            ec = np.where(np.isfinite(r), np.clip(r, -self.bank.rate_limit,
                                                  self.bank.rate_limit), ec)
        kp, _, kd = self.gains(e, ec)
        self.bank.handover(target, e, ec, kp, kd, self._bias(feedforward), rows)
        self._pending[rows] = False


class PIDController(FormationController):
    """Eq. 12 with fixed base gains."""

    kind = "pid"

    def gains(self, e, ec):
        b = self.bank  # one row of base gains for every follower
        return b.kp0[None, :], b.ki0[None, :], b.kd0[None, :]


class FCController(FormationController):
    """Fuzzy PID: Table 1 corrections on top of the base gains."""

    kind = "fc"

    def __init__(self, n_followers: int, pid: PIDConfig, fc: FCConfig, gain_table: FuzzyTable):
        super().__init__(n_followers, pid)
        if gain_table.output_names != ("dkp", "dki", "dkd"):
            raise ValueError("the gain table must have outputs dkp, dki, dkd")
        self.fc_config = fc
        self.gain_table = gain_table
        self.levels = float(max(abs(v) for v in gain_table.e_range))   # n = 3
        ch = fc.channels.as_tuple()
        self.k_e0 = self.levels / np.array([c.e_max for c in ch])
        self.k_ec0 = self.levels / np.array([c.ec_max for c in ch])
        self.k_u0 = np.array([[c.dkp_max, c.dki_max, c.dkd_max] for c in ch]) / self.levels
        self._k_e0_row, self._k_ec0_row = self.k_e0[None, :], self.k_ec0[None, :]
        self._k_u0_row = self.k_u0[None, :, :]
        self._scales_used = (self._k_e0_row, self._k_ec0_row)
        b = self.bank
        self._activity = FuzzyActivity(self.levels, b.kp0, b.ki0, b.kd0, CHANNELS)

    def observe(self, e, ec, kp, ki, kd, rows):
        self._activity.add(e, ec, *self._scales_used, kp, ki, kd, rows, self._factor_used())

    def _factor_used(self):
        return None

    def activity(self) -> dict | None:
        return self._activity.summary(self._factor_used() is not None,
                                      (self.k_u0 * self.levels).T)

    def scales(self, e: np.ndarray, ec: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(k_e, k_ec, k_u) at (e, ec), (n, 7), (n, 7) and (n, 7, 3), or one row (1, 7) and
        (1, 7, 3) for every follower: fixed for FC."""
        return self._k_e0_row, self._k_ec0_row, self._k_u0_row

    def gains(self, e, ec):
        k_e, k_ec, k_u = self.scales(e, ec)
        self._scales_used = (k_e, k_ec)
        b = self.bank
        kp, ki, kd = np.empty(e.shape), np.empty(e.shape), np.empty(e.shape)
        scheduled_gains(e, ec, k_e, k_ec, k_u, self.fc_config.error_sign == "magnitude",
                        *self.gain_table.kernel_args, b.kp0, b.ki0, b.kd0, kp, ki, kd)
        return kp, ki, kd


class AFFCController(FCController):
    """FC whose k_e, k_ec (times f) and k_u (divided by f) adapt through Table 2."""

    kind = "affc"

    def __init__(self, n_followers: int, pid: PIDConfig, fc: FCConfig, gain_table: FuzzyTable,
                 affc: AFFCConfig, factor_table: FuzzyTable):
        super().__init__(n_followers, pid, fc, gain_table)
        if factor_table.n_outputs != 1:
            raise ValueError("the factor table must have one output")
        lowest = affc.factor_center + affc.factor_spread * (min(factor_table.output_ranges[0])
                                                           - 1.0)
        if lowest <= 0.0:
            raise ValueError(f"factor_center {affc.factor_center} and factor_spread "
                             f"{affc.factor_spread} put Table 2's lowest output at {lowest:.3g}: "
                             "it must stay > 0")
        self.affc_config = affc
        self.factor_table = factor_table
        self.last_factor = np.ones((self.n_followers, len(CHANNELS)))

    def factor(self, e: np.ndarray, ec: np.ndarray) -> np.ndarray:
        """Table 2 factor (n, 7) from the nominally quantised (e, ec), in the configured range."""
        return self._scales(e, ec)[0]

    def _scales(self, e: np.ndarray, ec: np.ndarray) -> tuple[np.ndarray, ...]:
        """(f, k_e, k_ec, k_u) at (e, ec) (:func:`adapted_scales`)."""
        e = np.asarray(e, dtype=np.float64)
        ec = np.asarray(ec, dtype=np.float64)
        shape = e.shape
        if ec.shape != shape:  # (a broadcast view only where needed: slow to pass to a kernel)
            shape = np.broadcast_shapes(e.shape, ec.shape)
            e, ec = np.broadcast_to(e, shape), np.broadcast_to(ec, shape)
        e2, ec2 = e.reshape(-1, len(CHANNELS)), ec.reshape(-1, len(CHANNELS))
        n = e2.shape[0]
        f, k_e, k_ec = np.empty((n, len(CHANNELS))), np.empty((n, len(CHANNELS))), \
            np.empty((n, len(CHANNELS)))
        k_u = np.empty((n, len(CHANNELS), 3))
        a = self.affc_config
        adapted_scales(e2, ec2, self.k_e0, self.k_ec0, self.k_u0, *self.factor_table.kernel_args,
                       a.factor_center, a.factor_spread, a.adapt_k_u, f, k_e, k_ec, k_u)
        return (f.reshape(shape), k_e.reshape(shape), k_ec.reshape(shape),
                k_u.reshape(shape + (3,)))

    def scales(self, e, ec):
        f, k_e, k_ec, k_u = self._scales(e, ec)
        self.last_factor = f
        return k_e, k_ec, k_u

    def _factor_used(self):
        return self.last_factor


def _example_scales():
    n, m = 2, 7
    from gcs.fuzzy import _example_lookup
    t = _example_lookup()
    t = (np.ones_like(t[0][:, :, :1]), *t[1:8])
    z = np.zeros((n, m))
    return (z, z, np.ones(m), np.ones(m), np.ones((m, 3)), *t, 1.0, 1.0, True,
            np.empty((n, m)), np.empty((n, m)), np.empty((n, m)), np.empty((n, m, 3)))


@kernel(_example_scales)
def adapted_scales(e, ec, k_e0, k_ec0, k_u0, cells, gec, e0, e1, c0, c1, inv_he, inv_hec,
                   center, spread, adapt_k_u, f, k_e, k_ec, k_u):
    """AFFC's scales (module doc) into ``f``, ``k_e``, ``k_ec`` (n, 7) and ``k_u`` (n, 7, 3):
    the factor f = center + spread (Table 2(k_e0 e, k_ec0 ec) - 1) (the table ``cells`` ...
    ``inv_hec``), k_e = k_e0 f, k_ec = k_ec0 f, k_u = k_u0 / f (k_u0 when not ``adapt_k_u``)."""
    n, m = e.shape
    unity = center == 1.0 and spread == 1.0
    for i in range(n):
        for j in range(m):
            lookup_point(cells, gec, e0, e1, c0, c1, inv_he, inv_hec, k_e0[j] * e[i, j],
                         k_ec0[j] * ec[i, j], f[i:i + 1, j:j + 1], 0)
            fij = f[i, j] if unity else center + spread * (f[i, j] - 1.0)
            f[i, j] = fij
            k_e[i, j] = k_e0[j] * fij
            k_ec[i, j] = k_ec0[j] * fij
            for o in range(3):
                k_u[i, j, o] = k_u0[j, o] / fij if adapt_k_u else k_u0[j, o]


def _example_gains():
    n, m = 2, 7
    z = np.zeros((n, m))
    from gcs.fuzzy import _example_lookup
    t = _example_lookup()[:8]
    return (z, z, np.ones((1, m)), np.ones((1, m)), np.ones((1, m, 3)), True, *t,
            np.ones(m), np.ones(m), np.ones(m), np.empty((n, m)), np.empty((n, m)),
            np.empty((n, m)))


@kernel(_example_gains)
def scheduled_gains(e, ec, k_e, k_ec, k_u, magnitude, cells, gec, e0, e1, c0, c1, inv_he,
                    inv_hec, kp0, ki0, kd0, kp, ki, kd):
    """FC's gain schedule (module doc) into ``kp``, ``ki``, ``kd`` (n, 7): Table 1 (the
    compiled table ``cells`` ... ``inv_hec``) at (k_e e, k_ec ec), its (dKp, dKi, dKd) times
    ``k_u`` added to the base gains ``kp0``/``ki0``/``kd0`` (7,) and floored at 0.
    ``k_e``, ``k_ec`` (n, 7) or (1, 7), ``k_u`` (n, 7, 3) or (1, 7, 3); ``magnitude``: Table 1
    read with the error's sign folded out (``error_sign: magnitude``)."""
    n, m = e.shape
    d = np.empty((1, 3))
    for i in range(n):
        ik = i if k_e.shape[0] > 1 else 0
        iu = i if k_u.shape[0] > 1 else 0
        for j in range(m):
            es = k_e[ik, j] * e[i, j]
            ecs = k_ec[ik, j] * ec[i, j]
            if magnitude:
                flip = -1.0 if es > 0.0 else 1.0
                es, ecs = es * flip, ecs * flip
            lookup_point(cells, gec, e0, e1, c0, c1, inv_he, inv_hec, es, ecs, d, 0)
            v = kp0[j] + d[0, 0] * k_u[iu, j, 0]
            kp[i, j] = 0.0 if v < 0.0 else v
            v = ki0[j] + d[0, 1] * k_u[iu, j, 1]
            ki[i, j] = 0.0 if v < 0.0 else v
            v = kd0[j] + d[0, 2] * k_u[iu, j, 2]
            kd[i, j] = 0.0 if v < 0.0 else v


def make_controller(kind: Literal["pid", "fc", "affc", "affc_t2"], n_followers: int,
                    path: str | Path | None = None,
                    files: Mapping[str, str] | None = None) -> FormationController:
    """Build a controller from ``path`` (default config/controllers/<kind>.yaml).

    ``files`` (name -> YAML text): controller files held in memory, e.g. a `formation tune`
    candidate's pid.yaml, fc.yaml and affc.yaml naming each other by name (and the rule tables
    by absolute path); the controller is then ``files``' ``<kind>.yaml`` unless ``path`` names
    another of them. A variant's name (``affc_t2``, :data:`mission.cliargs.CONTROLLER_VARIANTS`)
    is its kind flown from its own file under config/controllers/ unless ``path`` is given."""
    if kind in CONTROLLER_VARIANTS:
        kind, name = CONTROLLER_VARIANTS[kind]
        path = path or (IN_MEMORY_DIR if files and name in files else CONTROLLER_DIR) / name
    folder = _Folder(files)
    if files and path is None:
        path = IN_MEMORY_DIR / f"{kind}.yaml"
    if kind == "pid":
        return PIDController(n_followers, load_pid_config(path, folder))
    if kind == "fc":
        fc, pid, table1 = load_fc_config(path, folder)
        return FCController(n_followers, pid, fc, table1)
    if kind == "affc":
        p = Path(path or CONTROLLER_DIR / "affc.yaml")
        affc = folder.load(AFFCConfig, p)
        fc, pid, table1 = load_fc_config(_resolve(p, affc.fc_config), folder)
        return AFFCController(n_followers, pid, fc, table1, affc,
                              load_table(_resolve(p, affc.factor_table)))
    raise ValueError(f"unknown controller kind {kind!r} (pid, fc, affc)")


__all__ = ["AFFCConfig", "AFFCController", "CHANNELS", "COMMANDS", "CommandLimit",
           "CommandLimits", "FCConfig", "FCController", "FormationController",
           "FuzzyChannelConfig", "PIDConfig", "PIDController", "load_fc_config",
           "load_pid_config", "make_controller"]
