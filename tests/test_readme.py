"""The README works when pasted: every `kitcomp` line of its fenced blocks runs on shipped files."""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main

from .conftest import JAVA_MISSING, ROOT

README = (ROOT / "README.md").read_text()
FENCE = re.compile(r"^```(\w*)\n(.*?)^```\s*$", re.M | re.S)
JAVA = JAVA_MISSING is None


def _blocks(language: str) -> list[str]:
    return [body for lang, body in FENCE.findall(README) if lang == language]


def _commands() -> list[list[str]]:
    """Each `kitcomp ...` line of the shell blocks (continuations joined, comments dropped)."""
    found = []
    for block in _blocks(""):
        for line in block.replace("\\\n", " ").splitlines():
            if line.startswith(("kitcomp ", ".venv/bin/kitcomp ")):
                found.append(shlex.split(line, comments=True)[1:])
    return found


def test_fences_are_balanced_and_typed() -> None:
    """No fence opens with trailing prose (``` RDF/XML and ...): each is ``` or ```lang."""
    fences = re.findall(r"^```.*$", README, re.M)
    assert len(fences) % 2 == 0
    assert all(re.fullmatch(r"```\w*", f) for f in fences), fences


def test_the_seed_is_cited_by_title_authors_and_year() -> None:
    first = README.index("seed")
    cite = README[:first + 200]
    assert "Knowledge driven robotics for kitting" in cite and "Balakirsky" in cite
    assert "2013" in cite


@pytest.fixture
def workdir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A folder laid out like the repository root, where outputs may be written."""
    for name in ("examples", "ontologies", "schemas", "tests"):
        (tmp_path / name).symlink_to(ROOT / name)
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.slow
@pytest.mark.skipif(not JAVA, reason="the README's plans need Java for the planner")
def test_every_kitcomp_line_runs(runner: CliRunner, workdir: Path) -> None:
    commands = _commands()
    assert len(commands) >= 15
    for args in commands:
        result = runner.invoke(main, args)
        assert result.exit_code in (0, 1), (args, result.stdout[-500:], result.stderr[-500:])
    assert (workdir / "build" / "failed.png").stat().st_size > 10_000
    assert (workdir / "build" / "monitor" / "report.html").is_file()
    assert (workdir / "cell" / "init.owl").is_file()


@pytest.mark.slow
@pytest.mark.skipif(not JAVA, reason="the planning snippet needs Java for the planner")
def test_every_python_snippet_runs_on_its_own(workdir: Path) -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    for snippet in _blocks("python"):
        done = subprocess.run([sys.executable, "-c", snippet], cwd=workdir, env=env,
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, (snippet, done.stderr[-800:])


def test_the_architecture_tree_names_every_package_and_no_other() -> None:
    """The README's tree of src/kitcomp/ is the tree there is: a package added or removed
    shows here."""
    tree = README.split("```\nsrc/kitcomp/\n", 1)[1].split("```", 1)[0]
    named = set(re.findall(r"^  (\w+)/", tree, re.MULTILINE))
    source = ROOT / "src" / "kitcomp"
    packages = {p.name for p in source.iterdir() if p.is_dir() and list(p.glob("*.py"))}
    assert named == packages
    for module in re.findall(r"\((\w+)\.py", tree):
        assert list(source.rglob(f"{module}.py")), module
