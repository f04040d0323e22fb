"""The campaigns committed as evidence (docs/results/data/campaigns/*/): each folder's report.md
is what `formation campaign-report` renders from its committed rows.jsonl, byte for byte, so a
table on the results pages can only change with its data. A mechanism check: it says nothing
of which runs were safe."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from tools.campaign.report import write_campaign_report

ROOT = Path(__file__).resolve().parents[1]
SETS = sorted(p.parent for p in (ROOT / "docs" / "results" / "data" / "campaigns").glob(
    "*/rows.jsonl"))


def test_there_is_campaign_evidence():
    assert SETS, "no campaign rows under docs/results/data/campaigns/"


@pytest.mark.parametrize("folder", SETS, ids=[p.name for p in SETS])
def test_a_committed_campaign_report_renders_from_its_rows(folder, tmp_path):
    shutil.copy(folder / "rows.jsonl", tmp_path / "rows.jsonl")
    made = write_campaign_report(tmp_path)
    assert made.read_text(encoding="utf-8") == (folder / "report.md").read_text(encoding="utf-8")
    for png in ("campaign_obstacles.png", "campaign_limits.png"):
        assert (tmp_path / png).exists() == (folder / png).exists(), png
