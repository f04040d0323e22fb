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


def _module_graph() -> dict[str, set[str]]:
    """Project module -> the project modules it imports (anywhere in it, lazily too; not under
    ``if TYPE_CHECKING``)."""
    mods = {}
    for pkg in ("mission", "vehicle_sim", "gcs", "tools"):
        for p in (ROOT / pkg).rglob("*.py"):
            parts = p.relative_to(ROOT).with_suffix("").parts
            mods[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = p
    graph = {}
    for name, path in mods.items():
        tree = ast.parse(path.read_text())
        typing_only = {id(k) for n in ast.walk(tree) if isinstance(n, ast.If)
                       and "TYPE_CHECKING" in ast.unparse(n.test) for k in ast.walk(n)}
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        deps = set()
        for node in ast.walk(tree):
            if id(node) in typing_only or not isinstance(node, (ast.Import, ast.ImportFrom)):
                continue
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            else:
                base = node.module or ""
                if node.level:
                    up = package.split(".")[:len(package.split(".")) - node.level + 1]
                    base = ".".join(up + ([base] if base else []))
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base
                           for a in node.names]
            for t in targets:
                while t and t not in mods:
                    t = t.rpartition(".")[0]
                if t and t != name and "." in t:
                    deps.add(t)
        graph[name] = deps
    return graph


def test_no_import_cycles():
    graph = _module_graph()
    state: dict[str, int] = {}  # 1 on the current path, 2 done
    cycles = []

    def visit(v, path):
        state[v] = 1
        for w in sorted(graph[v]):
            if state.get(w) == 1:
                cycles.append(path[path.index(w):] + [w])
            elif w not in state:
                visit(w, path + [w])
        state[v] = 2

    for v in sorted(graph):
        if v not in state:
            visit(v, [v])
    assert not cycles, [" -> ".join(c) for c in cycles]


@pytest.mark.parametrize("package", ["gcs", "vehicle_sim", "tools"])
def test_packages_run_with_python_m(package):
    import subprocess
    import sys
    r = subprocess.run([sys.executable, "-m", package, "--help"], cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0 and "usage:" in r.stdout, r.stderr


SUBPACKAGES = ("runtime", "campaign", "tuning", "report", "links", "bench", "dev", "compare")


def _group(module: str) -> str:
    parts = module.split(".")
    if parts[0] != "tools":
        return parts[0]
    return f"tools.{parts[1]}" if len(parts) > 1 and parts[1] in SUBPACKAGES else "tools"


def test_architecture_doc_draws_the_import_graph():
    """docs/architecture.md's import-graph table is the source's graph between the packages and
    the subpackages of tools/, and that graph has no cycle."""
    graph: dict[str, set[str]] = {}
    for a, deps in _module_graph().items():
        graph.setdefault(_group(a), set()).update(_group(b) for b in deps if _group(b) != _group(a))
    text = (ROOT / "docs" / "architecture.md").read_text()
    table = text.split("<!-- import-graph -->")[1].split("<!-- /import-graph -->")[0]
    drawn = {}
    for line in table.strip().splitlines()[2:]:
        src, dst = (c.strip() for c in line.strip("|").split("|"))
        names = [n.strip("` ") for n in dst.split(",") if n.strip().startswith("`")]
        drawn[src.split()[0].strip("`")] = set(names)
    assert set(graph) <= set(drawn)
    assert drawn == {k: graph.get(k, set()) for k in drawn}
    seen = set()

    def visit(v, path):
        assert v not in path, " -> ".join(path + [v])
        if v not in seen:
            for w in sorted(graph.get(v, ())):
                visit(w, path + [v])
            seen.add(v)

    for v in sorted(graph):
        visit(v, [])
