"""The numeric kernels' one compiler policy: numba's ``njit`` with an on-disk cache.

Every law that runs per step or per follower is written once, as a plain Python function over
floats and numpy arrays, and decorated with :func:`kernel`. numba compiles it to machine code
on its first call and caches the result under the module's ``__pycache__``, so a later process
loads it in milliseconds. ``NUMBA_DISABLE_JIT=1`` runs the very same source as Python (for a
debugger or a coverage run); there is no second copy of any law.

:func:`warm_up` compiles (or loads) every registered kernel from its example arguments before a
flight starts, with one progress line when something actually had to be compiled (a fresh
clone's first run), so the first simulated seconds are not charged with compilation.
No ``fastmath``: the kernels keep IEEE semantics, so they agree with the numpy they replaced to
the last bit or a few ulps (docs/performance.md, "Kernels"); numpy's error model, so a float
division by zero gives inf or NaN as numpy does instead of raising.
"""
from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import Any

import numba

#: (kernel, a function returning one set of example arguments) for every kernel declared
_REGISTRY: list[tuple[Any, Callable[[], tuple]]] = []


def kernel(examples: Callable[[], tuple] | None = None):
    """Decorate a law as a cached numba kernel. ``examples`` returns arguments of the types
    the callers pass, used by :func:`warm_up` to compile it ahead of the flight."""
    def wrap(fn):
        disp = numba.njit(cache=True, error_model="numpy")(fn)
        if examples is not None:
            _REGISTRY.append((disp, examples))
        return disp
    return wrap


def jit_enabled() -> bool:
    """False when ``NUMBA_DISABLE_JIT=1`` (the kernels then run as plain Python)."""
    return not numba.config.DISABLE_JIT


def warm_up(stream=None, *, quiet: bool = False) -> dict:
    """Compile or load every registered kernel (import the modules that declare them first).
    Returns ``{"kernels": n, "compiled": k, "seconds": s}``; prints one line to ``stream`` when
    ``k > 0`` unless ``quiet``."""
    stream = stream or sys.stderr
    t0 = time.perf_counter()
    compiled = 0
    if not jit_enabled():
        return {"kernels": len(_REGISTRY), "compiled": 0, "seconds": 0.0}
    pending = [(k, ex) for k, ex in _REGISTRY if not k.signatures]
    for i, (disp, examples) in enumerate(pending):
        misses = sum(disp.stats.cache_misses.values())
        disp(*examples())
        if sum(disp.stats.cache_misses.values()) > misses:
            compiled += 1
            if not quiet:
                print(f"\rcompiling numeric kernels (first run only, cached afterwards): "
                      f"{i + 1}/{len(pending)}", end="", file=stream, flush=True)
    seconds = time.perf_counter() - t0
    if compiled and not quiet:
        print(f"\rcompiled {compiled} numeric kernels in {seconds:.1f} s "
              f"(cached for later runs)            ", file=stream, flush=True)
    return {"kernels": len(_REGISTRY), "compiled": compiled, "seconds": round(seconds, 2)}
