"""A fleet: one `formation vehicle` process per aircraft of a scenario (`formation fleet`,
`formation run`, the UDP benchmarks).

Stopping it stops them all (SIGTERM, then SIGKILL after a grace period; each child also gets
SIGTERM if the fleet's process dies), so no process is left behind.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from mission.endpoints import vehicle_listen
from mission.scenario import load_scenario
from mission.signing import SigningKey, child_env

ROOT = Path(__file__).resolve().parents[2]
GRACE_S = 5.0
PR_SET_PDEATHSIG = 1


def _die_with_parent() -> None:
    """In the child: get SIGTERM if the fleet process dies, even by SIGKILL (Linux)."""
    try:
        import ctypes

        ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
    except OSError:
        pass


def stop_process(proc: subprocess.Popen, grace_s: float = GRACE_S) -> None:
    """SIGTERM a child, SIGKILL it if it is still there after ``grace_s``."""
    if proc.poll() is not None:
        return
    proc.send_signal(signal.SIGTERM)
    try:
        proc.wait(timeout=grace_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


@dataclass
class Member:
    sysid: int
    link: str
    proc: subprocess.Popen


def vehicle_command(scenario: str, sysid: int, link: str, speedup: float, seed: int,
                    extra: tuple[str, ...] = ()) -> list[str]:
    return [sys.executable, "-m", "tools.cli", "vehicle", "--sysid", str(sysid), "--link", link,
            "--scenario", scenario, "--speedup", str(speedup), "--seed", str(seed), *extra]


class Fleet:
    """Start, watch and stop the vehicle processes of one scenario."""

    def __init__(self, scenario_path: str, speedup: float = 1.0, seed: int = 0,
                 links: dict[int, str] | None = None, log_dir: Path | None = None,
                 signing_key: SigningKey | None = None, hold_clock: bool = False,
                 sensors: str | None = None):
        # hold_clock: every vehicle's simulation clock is held at 0 until release() (standard
        # input is then a pipe from us; docs/architecture.md, "Time")
        self.hold_clock = hold_clock
        self.signing_key = signing_key  # handed to the vehicles in their environment, not argv
        self.scenario_path = str(scenario_path)
        self.scenario = load_scenario(scenario_path)
        self.speedup = speedup
        self.seed = seed
        self.sensors = sensors  # every vehicle's --sensors (None: the scenario's)
        self.links = links or {}
        self.log_dir = log_dir
        self.members: list[Member] = []

    def start(self) -> list[Member]:
        env = {**child_env(self.signing_key),
               "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
        try:
            for ac in self.scenario.aircraft:
                link = self.links.get(ac.sysid, vehicle_listen(ac.sysid))
                out = subprocess.DEVNULL
                extra: tuple[str, ...] = ()
                if self.log_dir is not None:
                    self.log_dir.mkdir(parents=True, exist_ok=True)
                    out = open(self.log_dir / f"vehicle{ac.sysid}.log", "w")  # noqa: SIM115
                    extra = ("--stats-file", str(self.stats_path(ac.sysid)))
                if self.hold_clock:
                    extra += ("--hold-clock",)
                if self.sensors is not None:
                    extra += ("--sensors", self.sensors)
                proc = subprocess.Popen(
                    vehicle_command(self.scenario_path, ac.sysid, link, self.speedup, self.seed,
                                    extra),
                    cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=out, text=True,
                    stdin=subprocess.PIPE if self.hold_clock else None,
                    start_new_session=True, preexec_fn=_die_with_parent)
                self.members.append(Member(ac.sysid, link, proc))
            for m in self.members:  # each prints one line once its socket is open
                line = m.proc.stdout.readline()
                if not line.startswith("vehicle "):
                    raise RuntimeError(f"vehicle {m.sysid} failed to start (exit {m.proc.poll()})")
        except BaseException:
            self.stop()
            raise
        return self.members

    def stats_path(self, sysid: int) -> Path | None:
        """The vehicle's stats file (counters, host stalls) when the fleet keeps logs."""
        return None if self.log_dir is None else self.log_dir / f"vehicle{sysid}_stats.json"

    def release(self, start_monotonic_s: float) -> None:
        """Start every held vehicle's simulation clock at the ``time.monotonic()`` instant
        ``start_monotonic_s`` (the same for all: they fly one clock, as in lockstep)."""
        for m in self.members:
            if m.proc.stdin is not None and m.proc.poll() is None:
                try:
                    m.proc.stdin.write(f"start {start_monotonic_s:.6f}\n")
                    m.proc.stdin.flush()
                except OSError:  # it died meanwhile: the run reports it
                    pass

    def dead(self) -> list[Member]:
        return [m for m in self.members if m.proc.poll() is not None]

    def stop(self) -> None:
        for m in self.members:
            if m.proc.poll() is None:
                m.proc.send_signal(signal.SIGTERM)
        end = time.monotonic() + GRACE_S
        for m in self.members:
            try:
                m.proc.wait(timeout=max(0.0, end - time.monotonic()))
            except subprocess.TimeoutExpired:
                os.killpg(m.proc.pid, signal.SIGKILL)
                m.proc.wait()
            for pipe in (m.proc.stdout, m.proc.stdin):
                if pipe:
                    try:
                        pipe.close()
                    except OSError:
                        pass
