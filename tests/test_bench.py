"""`formation bench` runs end to end on small sizes (its figures are timed: not checked here)."""

from tools.bench import suite as bench


def test_vehicle_bench_splits_the_step():
    r = bench.bench_vehicle(steps=240, batches=1)
    assert r["frames_out"] > 0
    assert r["bare_jsbsim_step_us"] > 0 and r["jsbsim_step_in_vehicle_us"] > 0
    assert abs(r["vehicle_python_us"] + r["jsbsim_step_in_vehicle_us"] - r["vehicle_step_us"]) < 0.05


def test_sim_bench_splits_a_simulated_second():
    r = bench.bench_sim(duration_s=2.0, runs=1)
    ms = r["sim_ms_per_sim_s"]
    assert r["sim_seconds"] >= 2.0 and r["sim_realtime_factor"] > 0
    assert ms["vehicles"] > 0 and ms["gcs"] > 0 and ms["jsbsim_alone"] > 0
    assert ms["vehicles"] + ms["gcs"] <= ms["total"] * 1.01


def test_mavlink_bench_counts_both_codecs():
    r = bench.bench_mavlink()
    assert r["mavlink_msgs_per_s"] > 0 and r["mavlink_msgs_per_s_pymavlink"] > 0


def test_sim_command_bench_times_the_whole_command():
    r = bench.bench_sim_command(duration_s=2.0)
    cs = r["sim_command_s"]
    assert r["sim_command_realtime_factor"] > 0
    assert cs["flight"] > 0 and abs(cs["flight"] + cs["startup_and_report"] - cs["total"]) < 0.02
