"""The campaigns committed as evidence (docs/results/data/campaigns/*/): each folder's report.md
is what `formation campaign-report` renders from its committed rows.jsonl, byte for byte, so a
table on the results pages can only change with its data. A mechanism check: it says nothing
of which runs were safe."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from tools.campaign.report import AGAINST_FILE, write_campaign_report
from tools.campaign.results import publish_rows

ROOT = Path(__file__).resolve().parents[1]
SETS = sorted(p.parent for p in (ROOT / "docs" / "results" / "data" / "campaigns").glob(
    "*/rows.jsonl"))


def test_there_is_campaign_evidence():
    assert SETS, "no campaign rows under docs/results/data/campaigns/"


@pytest.mark.parametrize("folder", SETS, ids=[p.name for p in SETS])
def test_a_committed_campaign_report_renders_from_its_rows(folder, tmp_path):
    shutil.copy(folder / "rows.jsonl", tmp_path / "rows.jsonl")
    named = folder / AGAINST_FILE
    against = (folder / named.read_text(encoding="utf-8").strip()).resolve() if named.exists() \
        else None
    assert against is None or (against / "rows.jsonl").exists(), against
    made = write_campaign_report(tmp_path, against)
    assert made.read_text(encoding="utf-8") == (folder / "report.md").read_text(encoding="utf-8")
    for png in ("campaign_obstacles.png", "campaign_limits.png"):
        assert (tmp_path / png).exists() == (folder / png).exists(), png


def test_publishing_drops_only_columns_no_report_reads(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    row = {"key": "k1", "status": "ok", "safe": True, "controller": "affc", "latency_s": 0.0,
           "loss_prob": 0.0, "min_separation_overall_m": 300.0, "min_separation_m.1-2": 300.0,
           "links.2.loss_pct": 0.0, "fuzzy_activity.2.x": 0.1, "started_at": 1.0}
    (src / "rows.jsonl").write_text(json.dumps(row) + "\n", encoding="utf-8")
    dest = publish_rows(src, tmp_path / "dest")
    (kept,) = [json.loads(line) for line in (dest / "rows.jsonl").read_text().splitlines()]
    assert kept == {k: v for k, v in row.items() if k in (
        "key", "status", "safe", "controller", "latency_s", "loss_prob",
        "min_separation_overall_m")}
    a = write_campaign_report(src).read_text(encoding="utf-8")
    b = write_campaign_report(dest).read_text(encoding="utf-8")
    assert a == b
