"""Atomic file writes: a temp file in the target's folder, renamed over it when complete.

A reader never sees half a file, and a write that fails leaves the old file (or none) and no
temp file behind. The finished file gets the permissions an ordinary ``open(path, "w")``
would give it (``0666 & ~umask``), not ``tempfile.mkstemp``'s 0600.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def atomic_open(path: str | Path, mode: str = "w", **open_kw: Any) -> Iterator[IO]:
    """``with atomic_open(path, "wb") as f: ...``: ``f`` is a temp file beside ``path``; on a
    clean exit it replaces ``path``, on an exception it is deleted and ``path`` is untouched.
    ``mode`` is "w" (text, UTF-8 unless ``encoding`` is given) or "wb"."""
    if mode not in ("w", "wb"):
        raise ValueError("mode must be 'w' or 'wb'")
    p = Path(path)
    if mode == "w":
        open_kw.setdefault("encoding", "utf-8")
    fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, mode, **open_kw) as f:
            yield f
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text_atomic(path: str | Path, text: str, **open_kw: Any) -> Path:
    """Write ``text`` to ``path`` atomically; returns the path."""
    with atomic_open(path, "w", **open_kw) as f:
        f.write(text)
    return Path(path)


def write_bytes_atomic(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; returns the path."""
    with atomic_open(path, "wb") as f:
        f.write(data)
    return Path(path)


def write_json_atomic(path: str | Path, data: Any, *, indent: int | None = 2) -> Path:
    """Write ``data`` as JSON (``indent`` spaces, a final newline when indented) atomically."""
    text = json.dumps(data, indent=indent)
    return write_text_atomic(path, text + "\n" if indent is not None else text)
