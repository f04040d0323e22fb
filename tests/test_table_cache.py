"""The on-disk cache of compiled fuzzy tables: hits, misses on any config change, bad files."""

import dataclasses

import numpy as np

from gcs import table_cache
from gcs.fuzzy import TABLE2_PATH, _compile_values, compile_system, load_fuzzy_system


def test_cache_hit_returns_the_stored_table(tmp_path, monkeypatch):
    monkeypatch.setenv("FORMATION_CACHE_DIR", str(tmp_path))
    calls = []

    def compile_values():
        calls.append(1)
        return np.arange(12.0).reshape(2, 2, 3)

    a = table_cache.cached_values("cfg-a", (2, 2, 3), compile_values)
    b = table_cache.cached_values("cfg-a", (2, 2, 3), compile_values)
    assert len(calls) == 1 and np.array_equal(a, b)
    table_cache.cached_values("cfg-b", (2, 2, 3), compile_values)  # another config misses
    assert len(calls) == 2
    assert not list((tmp_path / "fuzzy").glob("*.tmp"))  # written atomically


def test_corrupt_or_wrong_shape_file_is_recompiled(tmp_path, monkeypatch):
    monkeypatch.setenv("FORMATION_CACHE_DIR", str(tmp_path))
    path = tmp_path / "fuzzy" / f"{table_cache.table_key('cfg')}.npy"
    path.parent.mkdir(parents=True)
    path.write_bytes(b"not a numpy file")
    out = table_cache.cached_values("cfg", (1, 1, 1), lambda: np.ones((1, 1, 1)))
    assert out.shape == (1, 1, 1)
    out = table_cache.cached_values("cfg", (2, 1, 1), lambda: np.zeros((2, 1, 1)))
    assert out.shape == (2, 1, 1) and not out.any()


def test_off_and_unwritable_never_fail(tmp_path, monkeypatch):
    monkeypatch.setenv("FORMATION_CACHE_DIR", "off")
    assert table_cache.cache_dir() is None
    assert table_cache.cached_values("x", (1,), lambda: np.ones(1))[0] == 1.0
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setenv("FORMATION_CACHE_DIR", str(blocker))  # a file where a folder should be
    assert table_cache.cached_values("x", (1,), lambda: np.ones(1))[0] == 1.0


def test_cached_table_equals_a_fresh_compile_and_keys_on_the_config(tmp_path, monkeypatch):
    monkeypatch.setenv("FORMATION_CACHE_DIR", str(tmp_path))
    cfg = dataclasses.replace(load_fuzzy_system(TABLE2_PATH), grid_points=21)
    compile_system.cache_clear()
    first = compile_system(cfg).values
    compile_system.cache_clear()
    second = compile_system(cfg).values  # from disk
    assert np.array_equal(first, second)
    assert np.array_equal(first, _compile_values(cfg))
    other = dataclasses.replace(cfg, grid_points=23)
    assert table_cache.table_key(repr(other)) != table_cache.table_key(repr(cfg))
    compile_system.cache_clear()
