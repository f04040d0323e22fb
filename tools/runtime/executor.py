"""One batch executor: a function over many items, serially, in worker processes or on Dask.

compare (serial), linktest (serial or ``--jobs`` processes), campaigns and ``formation tune``
(Dask) all fly their runs through :meth:`Executor.map`; what a run is stays with the caller
(:func:`tools.runtime.lockstep.simulate` underneath) and its row is flattened once
(:mod:`tools.runtime.outcome`).
"""

from __future__ import annotations

import enum
from typing import Any, Callable, Iterable


class Backend(str, enum.Enum):
    """Where the items run."""

    SERIAL = "serial"        # in this process, one after the other (no pickling)
    PROCESSES = "processes"  # a local process pool of ``workers``
    DASK = "dask"            # a distributed.Client's workers


class Executor:
    """Runs ``fn(item)`` for every item on its backend (``workers``: the process pool's size;
    ``client``: the Dask client)."""

    def __init__(self, backend: Backend | str = Backend.SERIAL, *, workers: int | None = None,
                 client=None):
        self.backend = Backend(backend)
        if self.backend is Backend.DASK and client is None:
            raise ValueError("the dask backend needs a distributed.Client")
        self.workers, self.client = workers, client

    def map(self, fn: Callable[[Any], Any], items: Iterable, *,
            on_result: Callable[[int, Any], None] | None = None,
            on_error: Callable[[Any, BaseException], Any] | None = None,
            key: Callable[[Any], str] | None = None, **submit_options) -> list:
        """``[fn(item) for item in items]``, in the items' order.

        ``on_result(index, result)`` is called in this process as each result arrives (in
        completion order). An item whose task raised gives ``on_error(item, exc)`` as its
        result (without ``on_error`` the exception propagates). Dask only: ``key(item)`` names
        the task, and ``submit_options`` go to ``Client.submit`` (e.g. ``workers=``)."""
        items = list(items)
        results: list = [None] * len(items)

        def done(k: int, get: Callable[[], Any]) -> None:
            try:
                results[k] = get()
            except Exception as exc:  # noqa: BLE001 - the caller's on_error decides
                if on_error is None:
                    raise
                results[k] = on_error(items[k], exc)
            if on_result is not None:
                on_result(k, results[k])

        if self.backend is Backend.SERIAL:
            for k, item in enumerate(items):
                done(k, lambda item=item: fn(item))
        elif self.backend is Backend.PROCESSES:
            from concurrent.futures import ProcessPoolExecutor, as_completed

            with ProcessPoolExecutor(max_workers=self.workers) as pool:
                futures = {pool.submit(fn, item): k for k, item in enumerate(items)}
                for fut in as_completed(futures):
                    done(futures[fut], fut.result)
        else:
            from distributed import as_completed

            futures = {}
            for k, item in enumerate(items):
                kw = dict(submit_options)
                if key is not None:
                    kw["key"] = key(item)
                futures[self.client.submit(fn, item, pure=False, **kw)] = k
            for fut in as_completed(list(futures)):
                done(futures[fut], fut.result)
                fut.release()
        return results
