"""On-disk cache of compiled fuzzy tables, so each run does not recompile them.

Compiling a Table 1 / Table 2 system on its grid takes ~1-3 s (scikit-fuzzy memberships,
up-sampling and centroids at every node); a campaign pays that per run. The cache keeps each
compiled value array as ``<key>.npy`` where ``key`` is a SHA-256 of the system's full config
value (every set, rule, universe and the grid size) and of :data:`FORMAT`, so any change to the
config or to the compiler's format misses and recompiles. Files are written atomically (a
temporary file renamed into place): a concurrent reader sees a whole table or none.

Location: ``$FORMATION_CACHE_DIR``, else ``$XDG_CACHE_HOME/formation-sitl``, else
``~/.cache/formation-sitl``; ``FORMATION_CACHE_DIR=off`` disables it. An unreadable or
unwritable cache is never an error: the table is compiled as if there were none.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path
from typing import Callable

import numpy as np

from mission.atomicio import atomic_open

FORMAT = "fuzzy-table-v1"  # bump when the compiler's output changes for the same config


def cache_dir() -> Path | None:
    """Where tables are kept, or None when caching is off."""
    env = os.environ.get("FORMATION_CACHE_DIR")
    if env:
        return None if env.lower() == "off" else Path(env) / "fuzzy"
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "formation-sitl" / "fuzzy"


def table_key(config_repr: str) -> str:
    return hashlib.sha256(f"{FORMAT}\n{config_repr}".encode()).hexdigest()[:32]


def cached_values(config_repr: str, shape: tuple[int, ...],
                  compile_values: Callable[[], np.ndarray]) -> np.ndarray:
    """The compiled values for ``config_repr`` from the cache, else ``compile_values()`` (then
    stored). ``shape`` is the expected array shape: a file of any other shape is ignored."""
    d = cache_dir()
    path = d / f"{table_key(config_repr)}.npy" if d is not None else None
    if path is not None:
        try:
            values = np.load(path, allow_pickle=False)
            if values.shape == shape and values.dtype == np.float64 and np.all(
                    np.isfinite(values)):
                return values
        except (OSError, ValueError):
            pass
    values = compile_values()
    if path is not None:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            with atomic_open(path, "wb") as fh:
                np.save(fh, values, allow_pickle=False)
        except OSError:
            pass
    return values
