"""The compiled fuzzy engine against scikit-fuzzy's ControlSystemSimulation (docs/model.md)."""

import numpy as np
import pytest
import skfuzzy

from gcs import fuzzy
from mission.configio import ConfigError, from_mapping, read_yaml

N_INPUTS = 1000


@pytest.fixture(scope="module", params=[fuzzy.TABLE1_PATH, fuzzy.TABLE2_PATH],
                ids=["table1", "table2"])
def system(request):
    cfg = fuzzy.load_fuzzy_system(request.param)
    return cfg, fuzzy.compile_system(cfg)


def _inputs(seed):
    gen = np.random.default_rng(seed)
    return gen.uniform(-3.0, 3.0, N_INPUTS), gen.uniform(-3.0, 3.0, N_INPUTS)


def test_tables_are_the_spec_tables():
    t1 = fuzzy.load_fuzzy_system(fuzzy.TABLE1_PATH)
    t2 = fuzzy.load_fuzzy_system(fuzzy.TABLE2_PATH)
    assert t1.rules[0][0] == "PL/NL/PS" and t1.rules[6][6] == "NL/PL/PL"
    assert t1.rules[3][3] == "ZE/ZE/NS" and t1.rules[5][0] == "PS/ZE/PL"
    assert t2.rules[3][3] == "VL" and t2.rules[0][0] == "VS" and t2.rules[2][3] == "ML"
    assert [o.name for o in t1.outputs] == ["dkp", "dki", "dkd"]
    assert t1.inputs[0].labels == ("NL", "NM", "NS", "ZE", "PS", "PM", "PL")
    assert t2.outputs[0].labels == ("VS", "S", "MS", "M", "ML", "L", "VL")


def test_matches_control_system_simulation(system):
    """1,000 seeded random inputs: max |difference| <= 1 % of each output's range."""
    cfg, table = system
    e, ec = _inputs(7)
    ref, _ = fuzzy.reference_outputs(cfg, e, ec, array_inputs=True)
    got = table.evaluate(e, ec)
    span = np.array([o.universe[1] - o.universe[0] for o in cfg.outputs])
    assert (np.abs(got - ref).max(axis=0) <= 0.01 * span).all()
    # scikit-fuzzy's array mode is the same computation as one compute() per input
    scalar, _ = fuzzy.reference_outputs(cfg, e[:15], ec[:15])
    np.testing.assert_allclose(scalar, ref[:15], rtol=0, atol=1e-12)


def test_grid_nodes_reproduce_skfuzzy(system):
    cfg, table = system
    g = np.linspace(-3.0, 3.0, cfg.grid_points)
    gen = np.random.default_rng(3)
    i, j = gen.integers(0, g.size, 20), gen.integers(0, g.size, 20)
    ref, _ = fuzzy.reference_outputs(cfg, g[i], g[j], array_inputs=True)
    np.testing.assert_allclose(table.values[i, j], ref, rtol=0, atol=1e-9)


def test_vectorised_centroid_is_skfuzzy_centroid():
    gen = np.random.default_rng(1)
    x = np.linspace(-3, 3, 121)
    mf = np.clip(gen.uniform(-0.5, 1.0, (20, x.size)), 0, 1)
    want = [skfuzzy.defuzz(x, m, "centroid") for m in mf]
    np.testing.assert_allclose(fuzzy.centroid_rows(x, mf), want, rtol=1e-12)


def test_evaluate_shapes_clipping_and_nan():
    table = fuzzy.load_table(fuzzy.TABLE1_PATH)
    e = np.random.default_rng(0).uniform(-5, 5, (4, 7))
    out = table.evaluate(e, -e)
    assert out.shape == (4, 7, 3)
    np.testing.assert_allclose(out, table.evaluate(np.clip(e, -3, 3), np.clip(-e, -3, 3)))
    np.testing.assert_allclose(table.evaluate_output(e, -e, "dki"), out[..., 1])
    assert table.evaluate(0.5, np.zeros(3)).shape == (3, 3)
    bad = table.evaluate(np.array([np.nan, 0.0]), np.array([0.0, 0.0]))
    assert np.isnan(bad[0]).all() and np.isfinite(bad[1]).all()
    f = fuzzy.load_table(fuzzy.TABLE2_PATH)
    assert f.evaluate_output(0.0, 0.0, "factor") > 1.5        # VL at the set point
    assert f.evaluate_output(3.0, -3.0, "factor") < 0.5       # VS at the corners


def test_compiled_once():
    assert fuzzy.load_table(fuzzy.TABLE1_PATH) is fuzzy.load_table(fuzzy.TABLE1_PATH)


def test_config_is_strict():
    data = read_yaml(fuzzy.TABLE2_PATH)
    data["extra"] = 1
    with pytest.raises(ConfigError, match="extra"):
        from_mapping(fuzzy.FuzzySystemConfig, data)
    data = read_yaml(fuzzy.TABLE2_PATH)
    data["rules"][0][0] = "XX"
    with pytest.raises(ConfigError, match="XX"):
        from_mapping(fuzzy.FuzzySystemConfig, data)
    data = read_yaml(fuzzy.TABLE2_PATH)
    data["rules"] = data["rules"][:6]
    with pytest.raises(ConfigError, match="rows"):
        from_mapping(fuzzy.FuzzySystemConfig, data)


def test_benchmark_reports_speedup():
    res = fuzzy.benchmark_fuzzy(n=1000, n_reference=5)
    assert res["n"] == 1000 and res["speedup"] > 0 and res["max_abs_diff_pct_of_range"] <= 1.0
