"""A flood at the GCS (docs/security.md): 100,000 datagrams per second into its links while it flies.

The lockstep world (three in-process vehicles, in-memory links, the real GroundStation): every
20 ms of simulation time each link gets its share of a 100,000 per (simulated) second flood of
fuzzed frames (bad CRC, truncated, unknown ids, other systems' messages...) before the station
polls. Links parse at most MAX_POLL datagrams per poll and the inbox keeps at most MAX_QUEUE
(dropping the oldest); memory stays within 30 MB and guidance keeps 50 Hz of simulation time.
No wall clock paces it (the same frames and ticks on any machine); the wall-clock rate the
loop reached is printed (a performance figure, not asserted).
"""

from __future__ import annotations

import time

import pytest

from gcs.link import MAX_QUEUE
from tests.test_fuzz_live import rss_kb
from tools.dev.fuzz import Fuzzer

FLOOD_PER_S = 100_000
DURATION_S = 5.0


@pytest.mark.timeout(60)
def test_gcs_keeps_50_hz_and_bounded_memory_under_flood():
    import os

    from gcs.controllers import make_controller
    from tools.runtime.world import build_world

    w = build_world("config/missions/quick_trio.yaml", 0, lambda n: make_controller("affc", n))
    for _ in range(120):
        w.step()
    junk = [Fuzzer(s, 5).datagram()[1] for s in (1, 2, 3) for _ in range(700)]
    links = list(w.links.values())
    per_slot = int(FLOOD_PER_S * 0.02)
    rss0 = rss_kb(os.getpid())
    ticks0, t_sim0 = w.station.ticks, w.t_s
    wall0 = time.monotonic()
    fed = k = 0
    for slot in range(round(DURATION_S / 0.02)):
        for i in range(per_slot):  # this 20 ms slot's share of the flood
            links[i % len(links)].transport.feed(junk[k % len(junk)])
            k += 1
        fed += per_slot
        slot_end_s = t_sim0 + 0.02 * (slot + 1)
        while w.t_s < slot_end_s - 1e-9:  # vehicles and the station fly the slot
            w.step()
    wall = time.monotonic() - wall0
    rss1 = rss_kb(os.getpid())
    ticks = w.station.ticks - ticks0
    rate = ticks / wall
    dropped = sum(link.transport.dropped_overflow for link in links)
    print(f"GCS flood: {fed} frames in {wall:.2f} s ({fed / wall:.0f}/s), {ticks} guidance ticks "
          f"= {rate:.1f} Hz of wall time, sim {w.t_s - t_sim0:.2f} s; inbox drops {dropped}; "
          f"RSS {rss0} -> {rss1} kB")
    # Bounds: queues capped, memory flat, guidance still ticking at 50 Hz of simulation time
    # with finite errors. The wall-clock rates printed above (frames and ticks per wall second:
    # is the loop faster than real time under this flood?) are performance figures, not
    # asserted.
    sim_s = w.t_s - t_sim0
    assert abs(ticks / sim_s - 50.0) <= 2.5
    assert all(link.transport.queued <= MAX_QUEUE for link in links)
    assert rss1 - rss0 < 30_000
    import numpy as np

    assert np.isfinite(w.station.last_errors).all()
