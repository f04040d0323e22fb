"""The dependency direction of docs/architecture.md, checked on the source."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
FORBIDDEN = {"mission": {"vehicle_sim", "gcs", "tools"}, "vehicle_sim": {"gcs", "tools"},
             "gcs": {"vehicle_sim", "tools"}}


def _imports(path: Path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name.split(".")[0]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module.split(".")[0]


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_package_imports_go_one_way(package):
    bad = []
    for path in (ROOT / package).rglob("*.py"):
        for mod in _imports(path):
            if mod in FORBIDDEN[package]:
                bad.append(f"{path.relative_to(ROOT)} imports {mod}")
    assert not bad, bad


def test_modules_stay_small():
    big = [f"{p.relative_to(ROOT)}: {n}" for pkg in ("mission", "vehicle_sim", "gcs", "tools")
           for p in (ROOT / pkg).rglob("*.py") if (n := len(p.read_text().splitlines())) > 600]
    assert not big, big
