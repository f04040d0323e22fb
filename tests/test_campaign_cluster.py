"""`formation campaign --scheduler`: a real `dask scheduler` and two `dask worker` processes on
loopback; one worker is killed mid-campaign and its runs are retried on the other."""

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tools.campaign.engine import run_campaign
from tools.campaign.results import read_rows

pytestmark = pytest.mark.slow  # flights of over ~10 s: left out by `make test-fast`

ROOT = Path(__file__).resolve().parent.parent
DASK = Path(sys.executable).with_name("dask")

CAMPAIGN = """\
name: cluster
scenario: quick_trio
duration_s: 20
timeout_s: 120
seeds: [0, 1, 2, 3]
fixed: {controller: pid}
grid:
  latency_s: [0.0, 0.1]
"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start(args, log: Path) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen([str(DASK), *args], cwd=ROOT, env=env, stdout=log.open("w"),
                            stderr=subprocess.STDOUT, start_new_session=True)


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(5)


@pytest.fixture
def cluster(tmp_path):
    assert DASK.exists(), f"dask CLI missing at {DASK}: run `make install` (dask[distributed])"
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    procs = {"scheduler": _start(["scheduler", "--host", "127.0.0.1", "--port", str(port),
                                  "--no-dashboard"], tmp_path / "scheduler.log")}
    from distributed import Client

    try:
        for name in ("wA", "wB"):  # --no-nanny: the worker IS the process we kill
            procs[name] = _start(["worker", addr, "--nthreads", "1", "--no-nanny", "--name", name,
                                  "--no-dashboard", "--host", "127.0.0.1"],
                                 tmp_path / f"{name}.log")
        with Client(addr, timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
        yield addr, procs
    finally:
        for p in reversed(list(procs.values())):
            _stop(p)


def test_worker_killed_midway_all_runs_complete_and_resume(cluster, tmp_path):
    addr, procs = cluster
    camp = tmp_path / "cluster.yaml"
    camp.write_text(CAMPAIGN)
    out = tmp_path / "out"
    killed = {}

    def on_row(row):
        # once both workers have finished a run each, kill wA while it is flying its next one
        if not killed and {r["worker"] for r in read_rows(out)} >= {"wA", "wB"}:
            from distributed import Client

            with Client(addr, timeout="30s") as spy:
                info = spy.scheduler_info()["workers"]
                a_addr = next(a for a, w in info.items() if w["name"] == "wA")
                # the scheduler hands wA its next run as wA reports its last: ask until it
                # shows (each ask is a round trip to the scheduler; bounded)
                end = time.monotonic() + 10.0
                while not (keys := spy.processing()[a_addr]) and time.monotonic() < end:
                    pass
                killed["in_flight"] = [k.removeprefix("formation-run-") for k in keys]
            os.kill(procs["wA"].pid, signal.SIGKILL)
            killed["t"] = time.monotonic()
            killed["rows_before"] = len(read_rows(out))

    s = run_campaign(camp, out, scheduler=addr, on_row=on_row)
    assert killed, "the kill never happened"
    assert procs["wA"].wait(10) == -signal.SIGKILL
    rows = read_rows(out)
    assert (s.planned, s.flown) == (8, 8)
    assert len(rows) == 8 and all(r["status"] == "ok" for r in rows), \
        [(r["status"], r["error"]) for r in rows]
    assert killed["rows_before"] < 8
    by_key = {r["key"]: r for r in rows}
    assert killed["in_flight"], "wA had no run in flight when killed"
    assert all(by_key[k]["worker"] == "wB" for k in killed["in_flight"])  # retried on wB
    workers = [r["worker"] for r in rows]
    assert workers[killed["rows_before"]:] == ["wB"] * (8 - killed["rows_before"])
    # the same campaign again, through the CLI: nothing new to fly
    res = subprocess.run([sys.executable, "-m", "tools.cli", "campaign", str(camp), "--scheduler",
                          addr, "--out", str(out), "--quiet"], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert "8 done before, 0 flown now" in res.stdout
    assert len((out / "rows.jsonl").read_text().splitlines()) == 8
