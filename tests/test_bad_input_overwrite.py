"""An output is never written over an input of the same command: exit 2, one line naming both.

Every command with -o/--out or --plot names its output files and its inputs before it reads
anything (kitcomp.cli.outputs): the same path once resolved, another name for the same file (a
link), or an output folder holding an input under a name the command writes, are all refused,
and the input is left as it was.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest

from .conftest import EXAMPLE
from .refusals import invoke, refused

PLAN = Path(__file__).parent / "data" / "a2b2c1-plan.txt"


@pytest.fixture
def cell(tmp_path: Path) -> Path:
    """A copy of the example cell, so that a command that did overwrite could do no harm."""
    copy = tmp_path / "c"
    shutil.copytree(EXAMPLE, copy)
    (copy / "p").mkdir()
    shutil.copy(PLAN, copy / "p" / "plan.txt")
    return copy


def _scene(c: Path) -> Path:
    return c / "scenes" / "00-initial.json"


#: name -> (the command line, given the cell copy; the output refused; the input it would hit)
CASES: dict[str, Callable[[Path], tuple[list[object], Path, Path]]] = {
    "convert onto its source": lambda c: (
        ["convert", c / "init.owl", "-o", c / "init.owl", "--to", "xml"],
        c / "init.owl", c / "init.owl"),
    "convert into its source's folder": lambda c: (
        ["convert", c / "xml" / "init.xml", "-o", c / "xml", "--to", "xml"],
        c / "xml" / "init.xml", c / "xml" / "init.xml"),
    "commands onto its plan": lambda c: (
        ["commands", c / "p" / "plan.txt", "--cell", c, "--scene", _scene(c), "-o",
         c / "p" / "plan.txt"],
        c / "p" / "plan.txt", c / "p" / "plan.txt"),
    "commands onto its scene by another path": lambda c: (
        ["commands", c / "p" / "plan.txt", "--cell", c, "--scene", _scene(c), "-o",
         c / "p" / ".." / "scenes" / "00-initial.json"],
        c / "p" / ".." / "scenes" / "00-initial.json", _scene(c)),
    "check-predicates plot onto its scene": lambda c: (
        ["check-predicates", _scene(c), "--plot", _scene(c)], _scene(c), _scene(c)),
    "compile into the folder of its init": lambda c: (
        ["compile", "--init", _renamed(c / "init.owl", "problem.pddl"), "--goal", c / "goal.owl",
         "-o", c], c / "problem.pddl", c / "problem.pddl"),
    "plan into the folder of its domain": lambda c: (
        ["plan", "--domain", _renamed(c / "p" / "plan.txt", "plan.json"), "--problem",
         c / "init.owl", "-o", c / "p"], c / "p" / "plan.json", c / "p" / "plan.json"),
    "simulate onto its plan": lambda c: (
        ["simulate", c, "--scene", _scene(c), "--plan", c / "p" / "plan.txt", "-o", c / "p"],
        c / "p" / "plan.txt", c / "p" / "plan.txt"),
    "simulate over the snapshots it reads": lambda c: (
        ["simulate", c, "--scene", c / "runs" / "part-dropped" / "000-initial.json",
         "--plan", c / "p" / "plan.txt", "-o", c / "runs" / "part-dropped"],
        c / "runs" / "part-dropped" / "000-initial.json",
        c / "runs" / "part-dropped" / "000-initial.json"),
    "monitor over a snapshot folder holding a report": lambda c: (
        ["monitor", c, "--scenes", _with_report(c / "runs" / "part-dropped"), "--plan",
         c / "p" / "plan.txt", "-o", c / "runs" / "part-dropped"],
        c / "runs" / "part-dropped" / "report.json", c / "runs" / "part-dropped" / "report.json"),
}


def _renamed(path: Path, name: str) -> Path:
    return path.rename(path.with_name(name))


def _with_report(folder: Path) -> Path:
    (folder / "report.json").write_text('{"objects": []}\n', encoding="utf-8")
    return folder


def _tree(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file()}


@pytest.mark.parametrize("name", sorted(CASES))
def test_an_output_over_an_input_is_refused(name: str, cell: Path) -> None:
    argv, output, source = CASES[name](cell)
    before = _tree(cell)
    line = refused(invoke(argv), output, None, ("would be written over the input",))
    assert str(source) in line.split("would be written over the input", 1)[1], line
    assert _tree(cell) == before


@pytest.mark.parametrize("link", [os.symlink, os.link], ids=["symbolic", "hard"])
def test_a_link_to_an_input_is_the_input(link: Callable[[Path, Path], None], cell: Path) -> None:
    picture = cell / "picture.png"
    link(_scene(cell), picture)
    before = _scene(cell).read_bytes()
    refused(invoke(["check-predicates", _scene(cell), "--plot", picture]), picture, None,
            (f"would be written over the input {_scene(cell)}",))
    assert _scene(cell).read_bytes() == before


def test_an_output_beside_the_inputs_is_fine(cell: Path) -> None:
    """A cell compiled into its own folder: init.owl and goal.owl are read, domain.pddl and
    problem.pddl written beside them."""
    result = invoke(["compile", cell, "-o", cell])
    assert result.exit_code == 0, result.stderr
    assert (cell / "domain.pddl").is_file() and (cell / "init.owl").is_file()
    again = invoke(["compile", cell, "-o", cell])  # its own earlier output is no input
    assert again.exit_code == 0, again.stderr
