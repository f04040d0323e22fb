"""The inner loop's kernels: tables, surface travel, gains taken from the configs."""

import numpy as np

from mission import jit
from vehicle_sim.config import load_settings
from vehicle_sim.ndi import F_K_P, S_K_ROLL, S_MAX_P, FastLoop, SlowLoop
from vehicle_sim.onboard_model import OnboardModel, SurfaceTravel, Table1D, load_aircraft_data


def test_tables_interpolate_and_clamp_as_jsbsim():
    d = load_aircraft_data("f15")
    for tab in (d.cl_da.alpha, d.cn_dr.alpha):
        assert tab(tab.xs[0] - 1.0) == tab.ys[0] and tab(tab.xs[-1] + 1.0) == tab.ys[-1]
        for x, y in zip(tab.xs, tab.ys):
            assert tab(x) == y
        xs = np.linspace(tab.xs[0], tab.xs[-1], 101)
        assert np.allclose([tab(x) for x in xs], np.interp(xs, tab.xs, tab.ys), rtol=0, atol=1e-15)
    assert Table1D((0.0, 1.0, 3.0), (0.0, 2.0, 0.0))(2.0) == 1.0


def test_surface_travel_is_asymmetric_and_clipped():
    t = SurfaceTravel(pos_rad=0.25, neg_rad=0.5)
    assert t.to_rad(1.0) == 0.25 and t.to_rad(-1.0) == -0.5
    assert t.to_norm(-0.25) == -0.5 and t.to_norm(1.0) == 1.0 and t.to_norm(-2.0) == -1.0


def test_effectiveness_scales_with_the_mismatch_knob_and_qbar():
    e1 = OnboardModel().effectiveness(0.05, 0.6, 20000.0)
    e2 = OnboardModel(effectiveness_scale=1.2).effectiveness(0.05, 0.6, 40000.0)
    assert np.allclose(np.array(e2) / np.array(e1), 2.4)
    assert e1.q_e != 0.0 and e1.p_a * e1.r_r - e1.p_r * e1.r_a != 0.0


def test_configured_gains_reach_the_kernels():
    ndi = load_settings().ndi
    fast, slow = FastLoop(ndi.fast, OnboardModel()), SlowLoop(ndi.slow)
    fast.configure(k_p_1_s=3.0)
    slow.configure(k_roll_1_s=1.5)
    assert fast.gains[F_K_P] == 3.0 and slow.gains[S_K_ROLL] == 1.5
    assert slow.gains[S_MAX_P] == np.radians(ndi.slow.max_roll_rate_deg_s)


def test_every_kernel_compiles_from_its_examples():
    import vehicle_sim.ndi  # noqa: F401  (declares the kernels)
    out = jit.warm_up(quiet=True)
    assert out["kernels"] >= 7


def test_other_aircraft_xml_is_read_or_refused_naming_what_is_missing():
    """The onboard model reads any JSBSim aircraft whose control moments are linear in the
    surfaces over alpha and Mach (A4, F4N: Mach tables, systems files, no gains) and refuses
    the others with the model and the function or element it cannot take."""
    import pytest

    from vehicle_sim.onboard_model import OnboardModelError

    for model in ("A4", "F4N"):
        d = load_aircraft_data(model)
        e = OnboardModel(data=d).effectiveness(0.05, 0.6, 30000.0)
        assert d.model == model and e.p_a > 0.0 and e.q_e != 0.0 and e.r_r != 0.0
        assert d.cm_de(0.0, 0.3) != d.cm_de(0.0, 0.9)          # over Mach
    for model, what in (("f22", "Clda_M multiplies the deflection by aero/alpha-rad"),
                        ("T38", "no aerosurface_scale writes"),
                        ("f16", "no CLalpha"), ("no_such_jet", "no_such_jet: no ")):
        with pytest.raises(OnboardModelError, match=what):
            load_aircraft_data(model)
