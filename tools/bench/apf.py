"""The APF modes' cost at scale: :func:`benchmark_apf` (docs/avoidance.md)."""

from __future__ import annotations

import time

import numpy as np

from gcs.apf import load_apf_config
from gcs.apf_lookahead import lookahead_commands
from gcs.apf_paper import paper_commands
from gcs.obstacles import ObstacleSet, moving_obstacles, static_obstacles


def benchmark_apf(n_aircraft: int = 1000, n_obstacles: int = 50, repeats: int = 20,
                  seed: int = 0, area_m: float = 100_000.0) -> dict[str, float]:
    """Median wall time (ms) of one evaluation of the look-ahead and paper modes for random
    aircraft and obstacles.

    Aircraft uniform over an ``area_m`` square at 2500-3500 m, 200 m/s on random tracks; half the
    obstacles static, half moving at 50 m/s. Returns ``{"lookahead_ms", "paper_ms", ...}``.
    """
    rng_ = np.random.default_rng(seed)
    cfg = load_apf_config()
    pos = np.column_stack([rng_.uniform(0, area_m, (n_aircraft, 2)),
                           rng_.uniform(2500, 3500, n_aircraft)])
    chi = rng_.uniform(-np.pi, np.pi, n_aircraft)
    vel = np.column_stack([200 * np.cos(chi), 200 * np.sin(chi), np.zeros(n_aircraft)])
    ns = n_obstacles // 2
    xy = rng_.uniform(0, area_m, (n_obstacles, 2))
    obs = ObstacleSet.concat(
        static_obstacles(xy[:ns, 0], xy[:ns, 1], 200.0, 4000.0),
        moving_obstacles(xy[ns:, 0], xy[ns:, 1], 50.0 * np.cos(chi[: n_obstacles - ns]),
                         50.0 * np.sin(chi[: n_obstacles - ns]), 150.0, 5000.0))
    goal = np.array([area_m, area_m / 2, 3000.0])
    modes = {"lookahead": lambda: lookahead_commands(cfg, pos, vel, obs,
                                                     side_hint=np.sign(pos[:, 1])),
             "paper": lambda: paper_commands(cfg, pos, vel, obs, goal)}
    out = {"n_aircraft": float(n_aircraft), "n_obstacles": float(n_obstacles)}
    for name, evaluate in modes.items():
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            evaluate()
            times.append(time.perf_counter() - t0)
        out[f"{name}_ms"] = 1e3 * float(np.median(times))
    return out
