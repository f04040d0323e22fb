"""A campaign's results folder: an append-only row journal, materialised as Parquet and CSV.

- ``rows.jsonl``: one JSON object per finished run, appended (flushed and fsynced) the moment
  the run ends; the source of truth, and what resuming reads. A torn last line (a crash while
  appending) is ignored.
- ``results.parquet`` (pyarrow) and ``results.csv``: the same rows as a table, rewritten
  atomically (temp file + rename) every few seconds while the campaign runs and at its end. Their
  columns are the union over all rows; a value a row lacks (a failed run has no metrics) is null.
  If a key was flown twice (``--retry-failed``), the last row wins.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path

from mission.atomicio import write_bytes_atomic

JOURNAL = "rows.jsonl"
PARQUET = "results.parquet"
CSV = "results.csv"
FIRST_COLUMNS = ("key", "index", "campaign", "scenario", "status", "error", "wall_time_s",
                 "worker")


def read_rows(out_dir: Path) -> list[dict]:
    """All rows of the journal, latest row per key, in journal order."""
    path = Path(out_dir) / JOURNAL
    if not path.exists():
        return []
    rows: dict[str, dict] = {}
    with path.open(encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue  # a torn last line
            rows.pop(row.get("key"), None)
            rows[row.get("key")] = row
    return list(rows.values())


class ResultStore:
    """Append rows to the journal; rewrite the Parquet/CSV tables now and then."""

    def __init__(self, out_dir: Path):
        self.out_dir = Path(out_dir)
        self._f = None

    def start(self) -> None:
        self.out_dir.mkdir(parents=True, exist_ok=True)
        self._f = (self.out_dir / JOURNAL).open("a", encoding="utf-8")

    def append(self, row: dict) -> None:
        self._f.write(json.dumps(row, default=_json_default) + "\n")
        self._f.flush()
        os.fsync(self._f.fileno())

    def close(self) -> None:
        if self._f is not None:
            self._f.close()
            self._f = None

    def materialise(self) -> None:
        write_tables(self.out_dir, read_rows(self.out_dir))


def _json_default(v):
    if hasattr(v, "item"):  # numpy scalars
        return v.item()
    return str(v)


def columns(rows: list[dict]) -> list[str]:
    seen = dict.fromkeys(c for c in FIRST_COLUMNS if any(c in r for r in rows))
    for r in rows:
        for k in r:
            seen.setdefault(k, None)
    return list(seen)


def write_tables(out_dir: Path, rows: list[dict]) -> None:
    """Write results.parquet (if pyarrow is installed) and results.csv from ``rows``."""
    out_dir = Path(out_dir)
    cols = columns(rows)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols, extrasaction="ignore")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in cols})
    write_bytes_atomic(out_dir / CSV, buf.getvalue().encode("utf-8"))
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return
    data = {}
    for c in cols:
        vals = [r.get(c) for r in rows]
        kinds = {type(v) for v in vals if v is not None}
        if kinds <= {int, float} and float in kinds:
            vals = [None if v is None else float(v) for v in vals]
        elif len(kinds) > 1:
            vals = [None if v is None else str(v) for v in vals]
        data[c] = pa.array(vals)
    table = pa.table(data)
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    write_bytes_atomic(out_dir / PARQUET, sink.getvalue().to_pybytes())


# row columns no report reads: per-pair distances (the reports read the overall ones), the
# per-follower slot errors (the overall largest is kept), the fuzzy layers' activity, link
# statistics and the run's wall-clock stamps
UNPUBLISHED_PREFIXES = ("fuzzy_activity.", "truth.fuzzy_activity.", "links.", "min_separation_m.",
                        "truth.min_separation_m.", "min_obstacle_distance_m.",
                        "truth.min_obstacle_distance_m.", "started_at", "finished_at",
                        "worker_fingerprint", "slot_error.", "truth.slot_error.")


def publish_rows(src_dir: Path, dest_dir: Path) -> Path:
    """Write ``src_dir``'s rows (latest per key, in journal order) to ``dest_dir``'s journal
    without the :data:`UNPUBLISHED_PREFIXES` columns, atomically; returns ``dest_dir``."""
    rows = read_rows(src_dir)
    if not rows:
        raise FileNotFoundError(f"{src_dir}: no rows ({JOURNAL}) to publish")
    dest_dir = Path(dest_dir)
    dest_dir.mkdir(parents=True, exist_ok=True)
    text = "".join(json.dumps({k: v for k, v in r.items()
                               if not k.startswith(UNPUBLISHED_PREFIXES)}, sort_keys=True) + "\n"
                   for r in rows)
    write_bytes_atomic(dest_dir / JOURNAL, text.encode("utf-8"))
    return dest_dir
