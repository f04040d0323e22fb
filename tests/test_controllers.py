"""PID / FC / AFFC formation controllers (docs/model.md) on a vectorised point-mass plant."""

import copy

import numpy as np
import pytest

from gcs import controllers as C
from mission.configio import ConfigError, from_mapping, read_yaml

G = 9.81
DT = 0.02
KINDS = ("pid", "fc", "affc")
TOY_TRIM = (0.032, 0.30, 0.0)  # the point-mass plant's alpha (rad), thrust and bank (rad) trims


class PointMassPlant:
    """Followers relative to a straight, level leader at 200 m/s, vectorised over followers.

    x'' = k_T (T - T_trim) (k_T 8 m/s^2 up, 15 down: afterburner vs idle + speed brake);
    bank: first-order lag 0.5 s, rate limit 0.8 rad/s; psi' = g tan(mu) / V; y' = V sin(psi);
    alpha: lag 0.3 s; gamma' = 230 (alpha - alpha_trim) / V; z' = V sin(gamma).
    """

    def __init__(self, n, v_m_s=200.0):
        self.v = v_m_s
        self.x, self.u, self.y, self.psi, self.mu, self.z, self.gamma = np.zeros((7, n))
        self.alpha = np.full(n, TOY_TRIM[0])

    def errors(self, xd, yd, zd):
        return np.stack([xd - self.x, yd - self.y, zd - self.z, -self.u, -self.gamma,
                         -self.psi, -self.mu], axis=1)

    def step(self, cmd, dt):
        a_c, t_c, mu_c = cmd[:, 0], cmd[:, 1], cmd[:, 2]
        self.u += np.where(t_c > TOY_TRIM[1], 8.0, 15.0) * (t_c - TOY_TRIM[1]) * dt
        self.x += self.u * dt
        self.mu += np.clip((mu_c - self.mu) / 0.5, -0.8, 0.8) * dt
        self.psi += G * np.tan(self.mu) / self.v * dt
        self.y += self.v * np.sin(self.psi) * dt
        self.alpha += (a_c - self.alpha) / 0.3 * dt
        self.gamma += 230.0 * (self.alpha - TOY_TRIM[0]) / self.v * dt
        self.z += self.v * np.sin(self.gamma) * dt


def fly(ctrl, steps, t_s=150.0):
    n = ctrl.n_followers
    plant = PointMassPlant(n)
    steps = np.broadcast_to(np.asarray(steps, dtype=float), (n, 3))
    trim = np.tile(TOY_TRIM, (n, 1))  # the station supplies the aircraft's trims as feed-forward
    hist = []
    for _ in range(int(t_s / DT)):
        e = plant.errors(steps[:, 0], steps[:, 1], steps[:, 2])
        hist.append(e[:, :3].copy())
        plant.step(ctrl.update(e, DT, feedforward=trim), DT)
    return np.array(hist)          # (T, n, 3) position errors


# Test-local gains for the point-mass plant above (first-principles values of the formation change's
# physical budget, which suit this plant's 15 m/s^2 idle deceleration). The production gains in
# config/controllers/ are tuned on the JSBSim f15 (tools/tuning/tune.py) and are judged there, not
# on this toy plant; the step test checks the MECHANICS (convergence, limits, anti-windup).
_TOY_CH = {
    "x": dict(kp=0.005, ki=0.0002, out_min=-5.0, out_max=5.0, i_limit=0.3,
              rate_limit=100.0),
    "v": dict(kp=0.05, out_min=-2.0, out_max=2.0, rate_limit=20.0),
    "y": dict(kp=0.0092, ki=0.0001, out_min=-6.0, out_max=6.0, i_limit=0.2,
              rate_limit=200.0),
    "chi": dict(kp=11.0, out_min=-6.0, out_max=6.0, rate_limit=0.5),
    "mu": dict(kp=0.1, out_min=-0.3, out_max=0.3, rate_limit=2.0),
    "z": dict(kp=0.00027, ki=0.00002, out_min=-0.5, out_max=0.5, i_limit=0.05,
              rate_limit=50.0),
    "gamma": dict(kp=0.6, out_min=-0.5, out_max=0.5, rate_limit=0.5),
}
_TOY_FC = {
    "x": [500.0, 50.0, 0.0025, 0.0001, 0.015], "v": [30.0, 5.0, 0.025, 0.0, 0.0],
    "y": [500.0, 60.0, 0.0046, 0.00005, 0.016], "chi": [0.5, 0.2, 5.5, 0.0, 0.0],
    "mu": [1.0, 1.0, 0.05, 0.0, 0.0], "z": [100.0, 20.0, 0.000135, 0.00001, 0.00065],
    "gamma": [0.1, 0.1, 0.2, 0.0, 0.0],
}


def toy_controller(kind, n, folder, error_sign="signed"):
    """``kind`` built from the test-local gains above (files written into ``folder``)."""
    import yaml
    from mission.configio import config_path
    pid = read_yaml(C.CONTROLLER_DIR / "pid.yaml")
    pid["channels"] = {c: dict(v, kd=0.0, d_filter_tau_s=0.2) for c, v in _TOY_CH.items()}
    keys = ("e_max", "ec_max", "dkp_max", "dki_max", "dkd_max")
    fc = {"pid_config": "pid.yaml", "gain_table": str(config_path("fuzzy", "table1_pid_gains.yaml")),
          "error_sign": error_sign, "channels": {c: dict(zip(keys, v)) for c, v in _TOY_FC.items()}}
    affc = {"fc_config": "fc.yaml",
            "factor_table": str(config_path("fuzzy", "table2_factor.yaml"))}
    for name, data in (("pid", pid), ("fc", fc), ("affc", affc)):
        (folder / f"{name}.yaml").write_text(yaml.safe_dump(data))
    return C.make_controller(kind, n, folder / f"{kind}.yaml")


@pytest.mark.parametrize("kind,error_sign", [("pid", "signed"), ("fc", "signed"),
                                             ("affc", "signed"), ("fc", "magnitude"),
                                             ("affc", "magnitude")])
def test_step_500_m_converges_with_bounded_overshoot(kind, error_sign, tmp_path):
    ctrl = toy_controller(kind, 2, tmp_path, error_sign)
    steps = np.array([[500.0, -500.0, 50.0], [-500.0, 500.0, -50.0]])
    hist = fly(ctrl, steps)
    # all errors settle near zero (within 0.5 % of the step; Table 1 as written schedules a
    # positive step more slowly than a negative one), overshoot (% of step) bounded
    assert (np.abs(hist[-1]) < 0.005 * np.abs(steps)).all()
    overshoot = (-np.sign(steps) * hist).max(axis=0) / np.abs(steps) * 100.0
    # bounded, not small: the toy's z loop (P + I, T_i 13.5 s, 0.3 s alpha lag) overshoots
    # ~11 % under the closing-rate integral condition (gcs/pid.py)
    # (Table 1 as written lowers Kp and raises Ki on a large positive error: the +500 m x step
    # of the toy overshoots ~10 % and its +50 m z step ~23 %; the magnitude variant schedules
    # both signs alike)
    xy_bound, z_bound = (15.0, 30.0) if kind != "pid" and error_sign == "signed" else (3.0, 15.0)
    assert overshoot[:, :2].max() < xy_bound and overshoot[:, 2].max() < z_bound
    t90 = [np.argmax(np.abs(hist[:, 0, i]) <= 0.1 * abs(steps[0, i])) * DT for i in range(3)]
    assert t90[0] < 40.0 and t90[1] < 20.0


def test_vectorised_equals_single_calls():
    gen = np.random.default_rng(5)
    for kind in KINDS:
        many = C.make_controller(kind, 5)
        singles = [C.make_controller(kind, 1) for _ in range(5)]
        for _ in range(40):
            e = gen.normal(0, 1, (5, 7)) * [300, 300, 50, 10, 0.05, 0.3, 0.3]
            out = many.update(e, DT)
            ref = np.vstack([s.update(e[i:i + 1], DT) for i, s in enumerate(singles)])
            np.testing.assert_allclose(out, ref, rtol=0, atol=1e-12)


@pytest.mark.parametrize("kind", KINDS)
def test_anti_windup(kind):
    """Saturated for 10 minutes with the integrators active: they stay put and recover at once."""
    ctrl = C.make_controller(kind, 1)
    e = np.array([[25.0, 25.0, 8.0, 0, 0, 0, 0]])       # a steady error: integrated
    ff = np.array([[0.17, 0.99, 1.04]])                  # biases that drive all commands to max
    ctrl.update(e, DT, feedforward=ff)
    i0 = ctrl.bank.integ.copy()
    for _ in range(int(600 / DT)):
        out = ctrl.update(e, DT, feedforward=ff)
    np.testing.assert_allclose(out, [[0.1745, 1.0, 1.0472]])
    np.testing.assert_allclose(ctrl.bank.integ, i0, atol=1e-3 * ctrl.bank.i_bound.max())
    assert (np.abs(ctrl.bank.integ) <= ctrl.bank.i_bound + 1e-12).all()
    # recovery: the error reverses -> every output leaves saturation on the next step
    out = ctrl.update(-e, DT, feedforward=ff)
    assert out[0, 0] < 0.1745 and out[0, 1] < 1.0 and out[0, 2] < 1.0472


def test_conditional_integration_blocks_growth_in_saturation():
    ctrl = C.make_controller("pid", 1)
    e = np.array([[20.0, 0, 0, 0, 0, 0, 0]])       # steady: the integrator grows
    ctrl.update(e, DT)
    ctrl.update(e, DT)
    i1 = ctrl.bank.integ[0, 0]
    assert i1 > 0
    ff = np.array([[0.032, 0.99, 0.0]])             # thrust bias pushes the command to its max
    for _ in range(500):
        out = ctrl.update(e, DT, feedforward=ff)
    assert out[0, 1] == 1.0 and ctrl.bank.integ[0, 0] == pytest.approx(i1, abs=1e-4)


@pytest.mark.parametrize("kind", KINDS)
def test_reset(kind):
    ctrl = C.make_controller(kind, 3)
    e = np.full((3, 7), 5.0) * [1, 1, 1, 0.1, 0.001, 0.001, 0.001]
    fresh = C.make_controller(kind, 3).update(e, DT)
    for _ in range(200):
        ctrl.update(e * (1 + np.arange(3))[:, None], DT)
    ctrl.reset(mask=np.array([True, False, False]))
    out = ctrl.update(e, DT)
    np.testing.assert_allclose(out[0], fresh[0], atol=1e-15)
    assert not np.allclose(out[1], fresh[1])
    ctrl.reset()
    np.testing.assert_allclose(ctrl.update(e, DT), fresh, atol=1e-15)


@pytest.mark.parametrize("kind", KINDS)
def test_bumpless_handover(kind):
    """A controller taking over continues exactly from the outputs in force."""
    prev = C.make_controller("pid", 2)
    plant = PointMassPlant(2)
    for _ in range(300):
        e = plant.errors(np.array([300.0, -200.0]), np.array([-250.0, 100.0]), 20.0)
        u = prev.update(e, DT)
        plant.step(u, DT)
    e = plant.errors(np.array([300.0, -200.0]), np.array([-250.0, 100.0]), 20.0)
    u = prev.update(e, DT)
    new = C.make_controller(kind, 2)
    new.handover(u, errors=e)
    np.testing.assert_allclose(new.update(e, DT), u, rtol=0, atol=1e-9)
    # rejoin of one follower: reset it, then hand over from its last command; the other row
    # carries on exactly as it would have without the rejoin (its own integrators and decaying
    # hand-over offsets evolve, so it is compared with an untouched copy, not with u_now)
    u_now = new.update(e, DT)
    untouched = copy.deepcopy(new)
    new.reset(mask=np.array([False, True]))
    new.handover(u_now, np.array([False, True]), errors=e)
    out = new.update(e, DT)
    np.testing.assert_allclose(out[1], u_now[1], rtol=0, atol=1e-9)
    np.testing.assert_allclose(out[0], untouched.update(e, DT)[0], rtol=0, atol=1e-12)


def test_handover_offset_decays():
    """A hand-over residual (channels with handover_decay_s) fades out: it is not a trim
    estimate, so it must not hold the aircraft off its slot once the transfer is done."""
    ctrl = C.make_controller("pid", 1)
    tau = ctrl.bank.decay_s
    assert np.isfinite(tau).any()
    # errors small enough that neither controller saturates a command (saturation stops
    # integration, and the two would then integrate for different times)
    e = np.array([[10.0, -8.0, 4.0, 0.0, 0.0, 0.0, 0.0]])
    fresh = C.make_controller("pid", 1)
    fresh.bank.prime(e, np.ones(1, dtype=bool))    # its derivative starts as the hand-over's
    # a residual small beside the channels' output limits (whatever the installed gains), so
    # that the hand-over does not put a channel into saturation the fresh one is not in
    target = fresh.update(e, DT)[0] + np.array([0.005, 0.02, 0.02])
    ctrl.handover(target, errors=e)
    np.testing.assert_allclose(ctrl.update(e, DT)[0], target, atol=1e-9)
    for _ in range(int(8 * np.max(tau[np.isfinite(tau)]) / DT)):
        out = ctrl.update(e, DT)
        ref = fresh.update(e, DT)
    # the residual has faded: the output is what a controller without it gives, and the
    # integrators hold only what the steady error put there, nothing of the residual
    np.testing.assert_allclose(out, ref, atol=1e-3)
    np.testing.assert_allclose(ctrl.bank.integ, fresh.bank.integ, atol=1e-12)


def test_deferred_handover_completes_on_next_update():
    """handover(current, mask) without errors: the next update continues from ``current``."""
    ctrl = C.make_controller("affc", 2)
    e = np.array([[40.0, -30.0, 5.0, 2.0, 0.01, 0.02, 0.05]] * 2)
    for _ in range(5):
        ctrl.update(e, DT)
    e_new = e * [[1.0], [3.0]]                     # errors jumped while the link was down
    target = np.array([0.05, 0.6, -0.3])
    ctrl.handover(target, np.array([False, True]))
    out = ctrl.update(e_new, DT)
    np.testing.assert_allclose(out[1], target, rtol=0, atol=1e-9)
    ref = C.make_controller("affc", 1)
    for _ in range(5):
        ref.update(e[:1], DT)
    np.testing.assert_allclose(out[0], ref.update(e_new[:1], DT)[0], atol=1e-12)
    # and it keeps going smoothly from there (no derivative kick)
    assert np.abs(ctrl.update(e_new, DT)[1] - target).max() < 0.01


def test_affc_factor_follows_table2():
    """Table 2 as written (factor range center 1, spread 1; the tuned range is an affine map
    of it, tests/test_protocol.py)."""
    shipped = C.make_controller("affc", 3)
    ctrl = C.AFFCController(3, shipped.config, shipped.fc_config, shipped.gain_table,
                            C.AFFCConfig(), shipped.factor_table)
    emax = np.array([c.e_max for c in ctrl.fc_config.channels.as_tuple()])
    ecmax = np.array([c.ec_max for c in ctrl.fc_config.channels.as_tuple()])
    e = np.stack([0.0 * emax, 1.0 * emax, -1.0 * emax])
    ec = np.stack([0.0 * ecmax, 1.0 * ecmax, 1.0 * ecmax])
    f = ctrl.factor(e, ec)
    assert (f[0] > 1.5).all()                      # small |e|, |ec| -> VL: larger k_e, k_ec
    assert (f[1:] < 0.5).all()                     # large |e| and |ec| -> VS: smaller
    k_e, k_ec, k_u = ctrl.scales(e, ec)
    np.testing.assert_allclose(k_e, ctrl.k_e0 * f)
    np.testing.assert_allclose(k_ec, ctrl.k_ec0 * f)
    np.testing.assert_allclose(k_u, ctrl.k_u0 / f[..., None])
    mid = ctrl.factor(0.5 * emax[None], 0.0 * ecmax[None])       # e* = 1.5, ec* = 0
    assert (np.abs(mid - 1.1) < 0.05).all()        # between ML and M per Table 2 row NS/PS


def test_the_table2_variant_is_table2_as_written_over_the_installed_fc():
    """``affc_t2`` (mission/cliargs.py CONTROLLER_VARIANTS): the AFFC at factor centre 1 and
    spread 1 on the same FC as the installed AFFC."""
    t2, affc = C.make_controller("affc_t2", 3), C.make_controller("affc", 3)
    assert isinstance(t2, C.AFFCController)
    assert (t2.affc_config.factor_center, t2.affc_config.factor_spread) == (1.0, 1.0)
    assert t2.fc_config == affc.fc_config and t2.config == affc.config


def test_fc_gains_follow_table1():
    ctrl = C.make_controller("fc", 1)
    # e NL, ec ZE -> dKp PM, dKi NM: kp above base, ki below base (where u_max > 0)
    emax = np.array([c.e_max for c in ctrl.fc_config.channels.as_tuple()])
    kp, ki, kd = ctrl.gains(-emax[None], np.zeros((1, 7)))
    b = ctrl.bank
    up = ctrl.k_u0[:, 0] > 0
    assert (kp[0, up] > b.kp0[up]).all()
    dn = (ctrl.k_u0[:, 1] > 0) & (b.ki0 > 0)
    assert (ki[0, dn] < b.ki0[dn]).all()
    assert (kp >= 0).all() and (ki >= 0).all() and (kd >= 0).all()


def test_nan_rows_are_isolated():
    ctrl = C.make_controller("affc", 2)
    e = np.ones((2, 7))
    e[1, 3] = np.nan
    out = ctrl.update(e, DT)
    assert np.isfinite(out[0]).all() and np.isnan(out[1]).all()
    assert np.isfinite(ctrl.bank.integ).all()


def test_configs_are_strict():
    data = read_yaml(C.CONTROLLER_DIR / "pid.yaml")
    data["channels"]["x"]["kq"] = 1.0
    with pytest.raises(ConfigError, match="kq"):
        from_mapping(C.PIDConfig, data)
    data = read_yaml(C.CONTROLLER_DIR / "fc.yaml")
    data["channels"]["y"]["e_max"] = 0.0
    with pytest.raises(ConfigError, match="e_max"):
        from_mapping(C.FCConfig, data)
    with pytest.raises(ValueError):
        C.make_controller("lqr", 1)
    with pytest.raises(ValueError):
        C.make_controller("pid", 2).update(np.zeros((3, 7)), DT)


def test_fuzzy_activity_counts_saturation_and_corrections():
    """gcs/fuzzy_activity.py: errors beyond e_max read Table 1's edge (saturated); zero error
    and rate is the table's centre; PID has no fuzzy layer."""
    assert C.make_controller("pid", 1).activity() is None
    ctrl = C.make_controller("fc", 2)
    emax = np.array([c.e_max for c in ctrl.fc_config.channels.as_tuple()])
    e = np.stack([np.zeros(7), 2.0 * emax])      # follower 0 at its slot, 1 far beyond e_max
    for _ in range(10):
        ctrl.update(e, DT, error_rates=np.zeros((2, 7)))
    a = ctrl.activity()
    assert set(a) == {"x", "y", "z"}
    for ch in a.values():
        assert ch["ticks"] == 20
        assert ch["e_saturated_frac"] == pytest.approx(0.5)
        assert ch["ec_saturated_frac"] == 0.0
        assert ch["dkp_of_full"] > 0.0
    affc = C.make_controller("affc", 1)
    affc.update(np.zeros((1, 7)), DT, error_rates=np.zeros((1, 7)))
    assert affc.activity()["x"]["mean_factor"] > 0.0
    nan_row = np.full((1, 7), np.nan)
    affc.update(nan_row, DT)                      # a lost follower's row is not counted
    assert affc.activity()["x"]["ticks"] == 1
