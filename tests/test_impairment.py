"""The link-impairment model (tools/runtime/impairment.py) on an injected clock, against analytic values."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from mission.configio import ConfigError, config_path
from tools.runtime.impairment import (DirectionProfile, GilbertElliott, Impairment, LinkImpairment,
                              LinkProfile, SettingError, load_link_profiles, parse_burst,
                              parse_duration_s, parse_fraction, parse_outage, parse_rate_bps,
                              parse_setting)


def dg(i: int, size: int = 8) -> bytes:
    return i.to_bytes(4, "big") + bytes(max(0, size - 4))


def idx(d: bytes) -> int:
    return int.from_bytes(d[:4], "big")


def fates(imp: Impairment, n: int, dt: float = 1e-3) -> np.ndarray:
    """Submit n datagrams (zero-latency profile expected); True where delivered."""
    ok = np.zeros(n, bool)
    for i in range(n):
        imp.submit(dg(i), i * dt)
        for d in imp.due(i * dt):
            ok[idx(d)] = True
    return ok


def latencies(params: DirectionProfile, n: int, seed: int = 0) -> np.ndarray:
    imp = Impairment(params, seed)
    out = np.empty(n)
    for i in range(n):
        imp.submit(dg(i), float(i))
        out[i] = imp.next_due_s() - i
        imp.due(math.inf)
    return out


def run_lengths(lost: np.ndarray) -> np.ndarray:
    padded = np.concatenate(([0], lost.astype(int), [0]))
    edges = np.flatnonzero(np.diff(padded))
    return edges[1::2] - edges[::2]


# --- latency ------------------------------------------------------------------------------
def test_fixed_delay_is_exact():
    imp = Impairment(DirectionProfile(delay_s=0.1))
    imp.submit(b"a", 1.0)
    assert_allclose(imp.next_due_s(), 1.1)
    assert imp.due(1.0999) == []
    assert imp.due(1.1) == [b"a"]
    assert imp.next_due_s() is None and imp.counters.delivered == 1


def test_uniform_jitter_bounds_and_moments():
    lat = latencies(DirectionProfile(delay_s=0.1, jitter_s=0.02, jitter_reorders=True), 5000)
    assert lat.min() >= 0.08 - 1e-12 and lat.max() <= 0.12 + 1e-12
    assert lat.min() < 0.081 and lat.max() > 0.119
    assert_allclose(lat.mean(), 0.1, atol=0.001)
    assert_allclose(lat.std(), 0.02 / math.sqrt(3), rtol=0.05)


def test_normal_jitter_is_truncated_at_zero():
    lat = latencies(DirectionProfile(delay_s=0.1, jitter_s=0.02, jitter_dist="normal",
                                     jitter_reorders=True), 5000)
    assert_allclose(lat.mean(), 0.1, atol=0.001)
    assert_allclose(lat.std(), 0.02, rtol=0.05)
    low = latencies(DirectionProfile(delay_s=0.005, jitter_s=0.02, jitter_dist="normal",
                                     jitter_reorders=True), 2000)
    assert low.min() == 0.0 and 0.3 < np.mean(low == 0.0) < 0.5  # P(N < -0.25 sigma) = 0.40


def test_jitter_keeps_order_by_default():
    imp = Impairment(DirectionProfile(delay_s=0.05, jitter_s=0.02), seed=3)
    for i in range(2000):
        imp.submit(dg(i), i * 1e-3)
    out = [idx(d) for d in imp.due(math.inf)]
    assert out == list(range(2000)) and imp.counters.reordered == 0


# --- loss ---------------------------------------------------------------------------------
def test_bernoulli_loss_rate_over_100k():
    imp = Impairment(DirectionProfile(loss_prob=0.05), seed=7)
    ok = fates(imp, 100_000)
    assert abs((1 - ok.mean()) - 0.05) < 0.005
    assert imp.counters.dropped == {"loss": int((~ok).sum())}
    assert imp.counters.delivered + imp.counters.dropped_total == 100_000


def test_gilbert_elliott_mean_loss_and_burst_length():
    ge = GilbertElliott(0.0132, 0.25)  # bad state loses all, good none
    imp = Impairment(DirectionProfile(burst=ge), seed=11)
    lost = ~fates(imp, 200_000)
    assert_allclose(ge.mean_loss(), 0.0132 / 0.2632)
    assert abs(lost.mean() - ge.mean_loss()) < 0.005
    assert_allclose(run_lengths(lost).mean(), 1 / 0.25, rtol=0.06)  # geometric, mean 1/r
    # the same mean loss, independent: runs of about 1/(1 - 0.05)
    bern = ~fates(Impairment(DirectionProfile(loss_prob=ge.mean_loss()), seed=11), 200_000)
    assert run_lengths(bern).mean() < 1.1 < 3.5 < run_lengths(lost).mean()


def test_gilbert_elliott_partial_loss_in_both_states():
    ge = GilbertElliott(0.02, 0.1, loss_good=0.01, loss_bad=0.6)
    lost = ~fates(Impairment(DirectionProfile(burst=ge), seed=5), 200_000)
    expected = (0.1 * 0.01 + 0.02 * 0.6) / 0.12
    assert_allclose(ge.mean_loss(), expected)
    assert abs(lost.mean() - expected) < 0.006


# --- duplication and reordering -----------------------------------------------------------
def test_duplication_counts_and_adjacent_copies():
    imp = Impairment(DirectionProfile(duplicate_prob=0.1), seed=2)
    n = 50_000
    got = []
    for i in range(n):
        imp.submit(dg(i), i * 1e-3)
        got.extend(idx(d) for d in imp.due(i * 1e-3))
    c = imp.counters
    assert abs(c.duplicated / n - 0.1) < 0.005
    assert c.delivered == n + c.duplicated == len(got)
    assert sorted(set(got)) == list(range(n)) and got == sorted(got)  # copy follows original


def test_reorder_holds_back_so_later_datagrams_overtake():
    imp = Impairment(DirectionProfile(delay_s=0.02, reorder_prob=0.02, reorder_extra_s=0.05),
                     seed=4)
    n = 20_000
    for i in range(n):
        imp.submit(dg(i), i * 0.01)
    out = [idx(d) for d in imp.due(math.inf)]
    assert sorted(out) == list(range(n))
    late = sum(1 for k, v in enumerate(out) if any(w > v for w in out[max(0, k - 8):k]))
    assert abs(imp.counters.reordered / n - 0.02) < 0.003
    assert late == imp.counters.reordered  # every held-back datagram was overtaken (by 4-5)


# --- bandwidth ----------------------------------------------------------------------------
def test_bandwidth_serialises_at_the_rate():
    imp = Impairment(DirectionProfile(rate_bps=64_000, overhead_bytes=20, queue_packets=100))
    for i in range(50):
        imp.submit(dg(i, 80), 0.0)  # (80 + 20) * 8 bits = 12.5 ms each
    times = []
    while imp.next_due_s() is not None:
        times.append(imp.next_due_s())
        imp.due(times[-1])
    assert_allclose(times, 0.0125 * np.arange(1, 51), atol=1e-12)


def test_bandwidth_throughput_and_queue_bound():
    rate, size, queue = 32_000, 100, 10  # 25 ms per datagram; offered at twice the rate
    imp = Impairment(DirectionProfile(rate_bps=rate, queue_packets=queue))
    delivered_bits, worst_wait = 0, 0.0
    sent_at = {}
    for k in range(800):  # 10 s
        t = k * 0.0125
        imp.submit(dg(k, size), t)
        sent_at[k] = t
        for d in imp.due(t):
            delivered_bits += 8 * len(d)
            worst_wait = max(worst_wait, t - sent_at[idx(d)])
    assert_allclose(delivered_bits / 10.0, rate, rtol=0.01)
    assert worst_wait <= queue * 0.025 + 0.0125 + 1e-9  # never more than the queue ahead of it
    c = imp.counters
    assert c.dropped["queue"] > 350 and c.submitted == c.delivered + c.dropped_total + imp.in_flight


# --- outages and runtime control ----------------------------------------------------------
def test_scheduled_outage_drops_exactly_in_its_window():
    imp = Impairment(DirectionProfile(outages_s=((1.0, 0.5),)))
    t = np.arange(300) / 100
    ok = fates(imp, 300, 0.01)
    assert np.array_equal(~ok, (t >= 1.0) & (t < 1.5))
    assert imp.counters.dropped == {"outage": 50}


def test_outage_also_kills_datagrams_in_flight():
    imp = Impairment(DirectionProfile(delay_s=0.1, outages_s=((1.0, 0.5),)))
    t = np.arange(300) / 100
    for i, ti in enumerate(t):
        imp.submit(dg(i), ti)
    got = {idx(d) for d in imp.due(10.0)}
    lost = ~np.isin(np.arange(300), list(got))
    assert np.array_equal(lost, (t >= 0.9 - 1e-9) & (t < 1.5))


def test_cut_and_restore():
    imp = Impairment(DirectionProfile(delay_s=0.1))
    imp.submit(b"early", 0.95)     # arrives 1.05, before the cut
    imp.submit(b"flying", 1.05)    # due 1.15, inside the cut
    imp.cut(1.1)
    assert imp.is_cut
    imp.submit(b"during", 1.5)
    imp.restore(2.0)
    imp.submit(b"after", 2.0)
    assert imp.due(1.2) == [b"early"]   # polled late: still delivered
    assert imp.due(3.0) == [b"after"]
    assert imp.counters.dropped == {"cut": 2} and not imp.is_cut


def test_runtime_parameter_change():
    link = LinkImpairment(LinkProfile())
    link.up.submit(b"a", 0.0)
    link.update("up", delay_s=0.2)
    link.up.submit(b"b", 0.0)
    assert link.up.due(0.0) == [b"a"] and link.up.next_due_s() == pytest.approx(0.2)
    with pytest.raises(ValueError, match="loss_prob"):
        link.update("both", loss_prob=1.5)
    assert link.down.params.loss_prob == 0.0 and link.up.params.delay_s == 0.2


def test_in_flight_bound():
    imp = Impairment(DirectionProfile(delay_s=10.0), max_in_flight=5)
    for i in range(8):
        imp.submit(dg(i), 0.0)
    assert imp.in_flight == 5 and imp.counters.dropped == {"overflow": 3}


# --- seeds --------------------------------------------------------------------------------
LOSSY = DirectionProfile(delay_s=0.01, jitter_s=0.005, loss_prob=0.1, duplicate_prob=0.05,
                         reorder_prob=0.05, burst=GilbertElliott(0.01, 0.3))


def trace(imp: Impairment, n: int = 3000) -> list[tuple[float, int]]:
    out = []
    for i in range(n):
        t = i * 0.002
        imp.submit(dg(i), t)
        out.extend((t, idx(d)) for d in imp.due(t))
    return out


def test_deterministic_for_a_seed():
    a, b = Impairment(LOSSY, 42), Impairment(LOSSY, 42)
    assert trace(a) == trace(b) and a.stats() == b.stats()
    assert trace(Impairment(LOSSY, 43)) != trace(Impairment(LOSSY, 42))


def test_directions_are_independent():
    link = LinkImpairment(LinkProfile(LOSSY, LOSSY), seed=1)
    assert trace(link.up) != trace(link.down)
    # changing one direction's settings leaves the other's fates untouched
    other = LinkImpairment(LinkProfile(LOSSY, DirectionProfile(delay_s=1.0)), seed=1)
    assert trace(LinkImpairment(LinkProfile(LOSSY, LOSSY), seed=1).up) == trace(other.up)
    # and different streams (sysids) under one seed differ
    assert trace(LinkImpairment(LinkProfile(LOSSY, LOSSY), 1, stream=2).up) != trace(other.up)


def test_loss_fates_do_not_depend_on_delay():
    a = fates(Impairment(DirectionProfile(loss_prob=0.2), 9), 5000)
    imp = Impairment(DirectionProfile(loss_prob=0.2, delay_s=0.3, jitter_s=0.1), 9)
    for i in range(5000):
        imp.submit(dg(i), i * 1e-3)
    b = np.isin(np.arange(5000), [idx(d) for d in imp.due(math.inf)])
    assert np.array_equal(a, b)


# --- profiles -----------------------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(p.stem for p in config_path("links").glob("*.yaml")))
def test_shipped_profiles_load(name):
    profiles = load_link_profiles(name)
    assert profiles.description
    assert isinstance(profiles.default.up, DirectionProfile)


def test_shipped_profile_values():
    p = load_link_profiles("latency_100ms_loss_5").default
    assert p.up == p.down and p.up.delay_s == 0.1 and p.up.loss_prob == 0.05
    assert abs(load_link_profiles("burst").default.up.burst.mean_loss() - 0.05) < 0.002
    assert load_link_profiles("outage_10s").default.down.outages_s == ((60.0, 10.0),)
    per = load_link_profiles(config_path("links", "follower2_degraded.yaml"))
    assert per.for_sysid(3).up.delay_s == 0.25 and per.for_sysid(3).up.rate_bps == 64000.0
    assert per.for_sysid(2) == per.default and per.for_sysid(None) == per.default


def test_profile_unknown_key_is_named(tmp_path: Path):
    f = tmp_path / "bad.yaml"
    f.write_text("default:\n  up: {delay_s: 0.1, dealy_s: 0.2}\n")
    with pytest.raises(ConfigError) as err:
        load_link_profiles(f)
    assert err.value.key_path == "default.up.dealy_s" and str(f) in str(err.value)
    f.write_text("aircraft:\n  3:\n    down: {loss_prob: 5}\n")
    with pytest.raises(ConfigError, match=r"aircraft\.3\.down\.loss_prob"):
        load_link_profiles(f)
    f.write_text("default:\n  up: {outages_s: [[10, -1]]}\n")
    with pytest.raises(ConfigError, match="duration_s > 0"):
        load_link_profiles(f)


# --- CLI-style settings -------------------------------------------------------------------
@pytest.mark.parametrize("fn, text, value", [
    (parse_duration_s, "100ms", 0.1), (parse_duration_s, "1.5s", 1.5),
    (parse_duration_s, "250us", 250e-6), (parse_duration_s, "0", 0.0),
    (parse_fraction, "5%", 0.05), (parse_fraction, "0.05", 0.05), (parse_fraction, "100%", 1.0),
    (parse_rate_bps, "64kbit", 64e3), (parse_rate_bps, "1.5Mbit/s", 1.5e6),
    (parse_rate_bps, "9600bit", 9600.0), (parse_rate_bps, "off", None),
    (parse_outage, "120s+30s", (120.0, 30.0)), (parse_outage, "500ms+2s", (0.5, 2.0)),
    (parse_burst, "off", None),
])
def test_setting_parsers(fn, text, value):
    assert fn(text) == pytest.approx(value) if value is not None else fn(text) is None


@pytest.mark.parametrize("fn, text", [
    (parse_duration_s, "100"), (parse_duration_s, "5 parsecs"), (parse_fraction, "120%"),
    (parse_fraction, "2"), (parse_rate_bps, "64kbps"), (parse_rate_bps, "-3kbit"),
    (parse_outage, "120s"), (parse_outage, "10s+0s"), (parse_burst, "1%"),
    (parse_burst, "1%,0%"), (parse_burst, "a,b"),
])
def test_setting_parsers_reject(fn, text):
    with pytest.raises(SettingError, match="expected"):
        fn(text)


def test_burst_syntax_is_gilbert_elliott_k_h():
    assert parse_burst("1.3%,25%") == GilbertElliott(0.013, 0.25, 0.0, 1.0)
    g = parse_burst("1%,20%,99%,10%")  # K, H = delivery probabilities in good, bad
    assert (g.p_good_to_bad, g.p_bad_to_good, g.loss_good, g.loss_bad) == pytest.approx(
        (0.01, 0.2, 0.01, 0.9))
    assert parse_setting("outage", "10s+1s,20s+2s") == {"outages_s": ((10.0, 1.0), (20.0, 2.0))}
    with pytest.raises(SettingError, match="delay, jitter"):
        parse_setting("latency", "1s")
