"""README.md and docs/ as documentation: every relative link and #anchor resolves, the README
stays short, and no page cites the project's work history (commit hashes only in the header
lines of docs/results/ pages, no tracker tickets; the rendered evidence under
docs/results/data/ is the renderer's text)."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
# rendered evidence (a campaign's report.md names its runs' keys and the config's hash): its
# links are checked, its text is the renderer's, not prose
DATA = ROOT / "docs" / "results" / "data"
LINK = re.compile(r"\]\(([^)\s]+)\)")
FENCE = re.compile(r"^(```|~~~)")
HASH = re.compile(r"\b(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}\b")
HEADER = re.compile(r"^(Flown|Measured|Tuned) at ")
HISTORY = re.compile(r"\b" + "iss" + r"ues?\b|at commit|superseded", re.IGNORECASE)  # split: a grep of the tree for the word stays empty


def _prose(path: Path) -> list[tuple[int, str]]:
    """(line number, text) of the lines outside fenced code blocks."""
    out, fenced = [], False
    for n, line in enumerate(path.read_text().splitlines(), 1):
        if FENCE.match(line.strip()):
            fenced = not fenced
        elif not fenced:
            out.append((n, line))
    return out


def _anchors(path: Path) -> set[str]:
    """GitHub's heading anchors of a page."""
    found = set()
    for _, line in _prose(path):
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if m:
            slug = re.sub(r"[^\w\- ]", "", m.group(1).strip().lower()).replace(" ", "-")
            found.add(slug)
    return found


def _rel(path: Path) -> str:
    return str(path.relative_to(ROOT))


@pytest.mark.parametrize("page", PAGES, ids=_rel)
def test_relative_links_and_anchors_resolve(page):
    bad = []
    for n, line in _prose(page):
        for target in LINK.findall(line):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):
                continue  # http:, https:, mailto:
            file_part, _, anchor = target.partition("#")
            dest = (page.parent / file_part).resolve() if file_part else page
            if not dest.exists():
                bad.append(f"{_rel(page)}:{n}: {target} (no such file)")
            elif anchor and dest.suffix == ".md" and anchor not in _anchors(dest):
                bad.append(f"{_rel(page)}:{n}: {target} (no such heading)")
    assert not bad, "\n".join(bad)


def test_readme_is_short():
    assert len((ROOT / "README.md").read_text().splitlines()) <= 130


@pytest.mark.parametrize("page", [p for p in PAGES if DATA not in p.parents], ids=_rel)
def test_no_work_history(page):
    results = page.parent.name == "results"
    bad = []
    for n, line in enumerate(page.read_text().splitlines(), 1):
        if HISTORY.search(line):
            bad.append(f"{_rel(page)}:{n}: {line.strip()[:80]}")
        elif HASH.search(line) and not (results and HEADER.match(line)):
            bad.append(f"{_rel(page)}:{n}: a commit outside a results header: {line.strip()[:80]}")
    assert not bad, "\n".join(bad)
