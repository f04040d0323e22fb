"""Process plumbing in mission/: atomic writes (all or nothing, no temp file left, ordinary
permissions) and the stop signal."""

import json
import os

import pytest

from mission.atomicio import atomic_open, write_bytes_atomic, write_json_atomic, write_text_atomic


def test_writes_replace_the_file_with_ordinary_permissions(tmp_path):
    mask = os.umask(0o022)
    try:
        p = write_text_atomic(tmp_path / "a.txt", "one\n")
        write_text_atomic(p, "two\n")
        assert p.read_text() == "two\n"
        assert (p.stat().st_mode & 0o777) == 0o644  # not mkstemp's 0600
        write_bytes_atomic(tmp_path / "b.bin", b"\x00\x01")
        assert (tmp_path / "b.bin").read_bytes() == b"\x00\x01"
        write_json_atomic(tmp_path / "c.json", {"k": [1, 2]})
        assert json.loads((tmp_path / "c.json").read_text()) == {"k": [1, 2]}
        assert (tmp_path / "c.json").read_text().endswith("\n")
    finally:
        os.umask(mask)
    assert sorted(q.name for q in tmp_path.iterdir()) == ["a.txt", "b.bin", "c.json"]


def test_a_failed_write_leaves_the_old_file_and_no_temp_file(tmp_path):
    p = write_text_atomic(tmp_path / "a.txt", "old")
    with pytest.raises(RuntimeError):
        with atomic_open(p, "w") as f:
            f.write("half")
            raise RuntimeError("disk full")
    assert p.read_text() == "old"
    assert [q.name for q in tmp_path.iterdir()] == ["a.txt"]
    with pytest.raises(ValueError):
        with atomic_open(p, "a"):
            pass


def test_stop_signal_is_a_flag_polled_by_the_loop():
    import signal

    from mission.stopsignal import StopSignal
    old = {s: signal.getsignal(s) for s in (signal.SIGTERM, signal.SIGINT)}
    try:
        stop = StopSignal.install()
        assert not stop()
        signal.raise_signal(signal.SIGTERM)
        assert stop()
        stop.clear()
        assert not stop()
        signal.raise_signal(signal.SIGINT)  # no KeyboardInterrupt: the loop decides
        assert stop()
    finally:
        for s, h in old.items():
            signal.signal(s, h)
