"""The layout keeps its rules: imports go one way, no private names across modules, PDDL text only
under kitcomp.pddl, small modules, and the command line starts without the heavy libraries."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
MAX_LINES = 450
#: Layers, lowest first: a module may import its own layer and the ones below.
LAYERS = (
    ("errors", "resources", "progress", "fileio", "kept"),
    ("model", "geometry"),
    ("loaders", "pddl"),
    ("planning", "perception"),
    ("execution", "tools"),
    ("api", "cli"),
)
PDDL_MARKERS = ("(:action", "(define (domain", "(define (problem", "(:init")


def _modules() -> dict[str, Path]:
    found = {}
    for path in sorted((SRC / "kitcomp").rglob("*.py")):
        parts = path.relative_to(SRC).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        found[name] = path
    return found


MODULES = _modules()


def _imports(name: str, path: Path) -> set[str]:
    """kitcomp modules that `name` imports, at any depth of its code."""
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        targets: list[str] = []
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*up, base] if base else up)
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base
                       for a in node.names]
        out |= {t for t in targets if t in MODULES and t != name}
    return out


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def _layer(module: str) -> int:
    top = module.split(".")[1] if "." in module else ""
    for i, group in enumerate(LAYERS):
        if top in group:
            return i
    return len(LAYERS)


def test_no_import_cycles() -> None:
    # a package importing its own submodules (re-exports) is not a cycle of design
    edges = {m: {t for t in ts if not t.startswith(m + ".")} for m, ts in GRAPH.items()}
    seen: dict[str, int] = {}

    def visit(m: str, path: list[str]) -> None:
        seen[m] = 1
        for t in sorted(edges[m]):
            assert seen.get(t) != 1, "import cycle: " + " -> ".join([*path, m, t])
            if t not in seen:
                visit(t, [*path, m])
        seen[m] = 2

    for m in sorted(edges):
        if m not in seen:
            visit(m, [])


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_go_downward(module: str) -> None:
    upward = [t for t in GRAPH[module] if _layer(t) > _layer(module)]
    assert not upward, f"{module} imports an upper layer: {upward}"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_private_names_across_modules(module: str) -> None:
    tree = ast.parse(MODULES[module].read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("kitcomp"):
            private = [a.name for a in node.names
                       if a.name.startswith("_") and not a.name.startswith("__")]
            assert not private, f"{module} imports private {private} from {node.module}"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_pddl_text_only_in_pddl(module: str) -> None:
    if module.startswith("kitcomp.pddl"):
        return
    for node in ast.walk(ast.parse(MODULES[module].read_text())):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            assert not any(m in node.value for m in PDDL_MARKERS), \
                f"{module} line {node.lineno} writes PDDL text"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_modules_stay_small(module: str) -> None:
    lines = len(MODULES[module].read_text().splitlines())
    assert lines <= MAX_LINES, f"{module}: {lines} lines"


def test_the_command_line_starts_without_heavy_libraries() -> None:
    code = ("import sys, kitcomp.cli; heavy = ('unified_planning', 'up_enhsp', 'owlready2', "
            "'rdflib', 'matplotlib', 'trimesh', 'numpy', 'lxml', 'pyhornedowl', 'mujoco'); "
            "print(sorted({m.split('.')[0] for m in sys.modules if m.startswith(heavy)}))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    assert done.stdout.strip() == "[]"
