"""Output files as one set: a failure at any point leaves the old set (or none), never a mix.

Every command that writes files stages them under hidden names in the target folder and then
swaps them in. The tests break the swap at every step (an `os.replace` that fails, as a full
disk or a vanished folder would make it) and check that exactly the old files are there, byte
for byte, with no temporary file left.
"""

from __future__ import annotations

import errno
import os
from collections.abc import Callable
from pathlib import Path

import pytest

from kitcomp import fileio
from kitcomp.errors import EmitError

from .conftest import EXAMPLE
from .refusals import invoke, refused

SCENE = EXAMPLE / "scenes" / "00-initial.json"
RUN = EXAMPLE / "runs" / "part-dropped"
PLAN = Path(__file__).parent / "data" / "a2b2c1-plan.txt"


def _contents(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def _failing_replace(monkeypatch: pytest.MonkeyPatch, fails: Callable[[int, str, str], bool]
                     ) -> list[int]:
    """Make `os.replace` in kitcomp.fileio fail (ENOSPC) when `fails(call, src, dst)`."""
    calls = [0]
    real = os.replace

    def replace(src: str | Path, dst: str | Path) -> None:
        calls[0] += 1
        if fails(calls[0], str(src), str(dst)):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(src, dst)

    monkeypatch.setattr(fileio.os, "replace", replace)
    return calls


def _old_set(folder: Path) -> dict[str, bytes]:
    folder.mkdir(parents=True, exist_ok=True)
    for name in ("a.txt", "b.txt", "003-stale.json"):
        (folder / name).write_text(f"old {name}\n", encoding="utf-8")
    return _contents(folder)


def _json(name: str) -> bool:
    return name.endswith(".json")


@pytest.mark.parametrize("stale", [None, _json])
def test_a_failure_at_every_step_of_the_swap_leaves_the_old_set(
    stale: Callable[[str], bool] | None, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    new = {"a.txt": "new a\n", "b.txt": "new b\n", "c.txt": "new c\n"}
    kwargs = {"stale": stale} if stale else {}
    folder = tmp_path / "probe"
    old = _old_set(folder)
    calls = _failing_replace(monkeypatch, lambda call, src, dst: False)
    fileio.write_texts(folder, new, **kwargs)
    total = calls[0]
    expected = {name: text.encode() for name, text in new.items()}
    if not stale:
        expected["003-stale.json"] = old["003-stale.json"]
    assert _contents(folder) == expected
    for k in range(1, total + 1):
        folder = tmp_path / f"fail-{k}"
        before = _old_set(folder)
        _failing_replace(monkeypatch, lambda call, src, dst, k=k: call == k)
        with pytest.raises(EmitError, match="cannot write"):
            fileio.write_texts(folder, new, **kwargs)
        assert _contents(folder) == before, f"a failure at step {k} of {total} left a mix"


def test_a_first_set_that_fails_leaves_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    _failing_replace(monkeypatch, lambda call, src, dst: call == 2)
    with pytest.raises(EmitError):
        fileio.write_texts(tmp_path / "out", {"a.txt": "a", "b.txt": "b"})
    assert _contents(tmp_path / "out") == {}


def test_compile_into_a_folder_where_a_file_should_be(tmp_path: Path) -> None:
    """The reported case: problem.pddl is a folder; the old domain.pddl must stay."""
    out = tmp_path / "o"
    (out / "problem.pddl").mkdir(parents=True)
    (out / "domain.pddl").write_text("OLD\n", encoding="utf-8")
    result = invoke(["compile", EXAMPLE, "-o", out])
    refused(result, out / "problem.pddl", None, ("is a folder",))
    assert (out / "domain.pddl").read_text(encoding="utf-8") == "OLD\n"
    assert sorted(p.name for p in out.iterdir()) == ["domain.pddl", "problem.pddl"]


def _commands(tmp_path: Path) -> dict[str, tuple[list[object], Path, str]]:
    """command -> (argv, output folder, the file whose swap fails)."""
    out = tmp_path / "out"
    return {
        "compile": (["compile", EXAMPLE, "-o", out], out, "problem.pddl"),
        "plan": (["plan", EXAMPLE, "-o", out], out, "plan.json"),
        "monitor": (["monitor", EXAMPLE, "--scenes", RUN, "--plan", RUN / "plan.txt",
                     "--simulate", "-o", out], out, "report.txt"),
        "simulate": (["simulate", EXAMPLE, "--scene", SCENE, "--plan", PLAN, "--steps", "2",
                      "-o", out], out, "plan.txt"),
        "convert": (["convert", EXAMPLE / "init.owl", "-o", out / "init.xml"], out, "init.xml"),
        "commands": (["commands", PLAN, "--cell", EXAMPLE, "--scene", SCENE,
                      "-o", out / "program.xml"], out, "program.xml"),
    }


OLD_FILES = {
    "compile": ("domain.pddl", "problem.pddl"),
    "plan": ("plan.txt", "plan.json", "domain.pddl", "problem.pddl"),
    "monitor": ("report.json", "report.txt"),
    "simulate": ("000-initial.json", "001-attach-eff.json", "002-take-kit-tray.json",
                 "003-put-kit-tray.json", "plan.txt"),
    "convert": ("init.xml",),
    "commands": ("program.xml",),
}


@pytest.mark.slow
@pytest.mark.parametrize("command", sorted(OLD_FILES))
def test_every_command_keeps_the_old_set_when_writing_fails(
    command: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    argv, out, last = _commands(tmp_path)[command]
    out.mkdir()
    for name in OLD_FILES[command]:
        (out / name).write_text(f"old {name}\n", encoding="utf-8")
    if command == "monitor":  # its world model is a store, not part of the set
        (out / "world.sqlite").unlink(missing_ok=True)
    before = _contents(out)
    _failing_replace(monkeypatch, lambda call, src, dst: dst.endswith(os.sep + last)
                     and not src.endswith(".old"))
    result = invoke(argv)
    assert result.exit_code == 2, (result.stdout, result.stderr)
    assert "cannot write" in result.stderr and len(result.stderr.splitlines()) == 1
    after = {name: data for name, data in _contents(out).items() if name != "world.sqlite"}
    assert after == before


def test_simulate_replaces_an_earlier_runs_snapshots(tmp_path: Path) -> None:
    """A shorter run after a longer one leaves no snapshot of the longer run behind."""
    out = tmp_path / "run"
    base = ["simulate", EXAMPLE, "--scene", SCENE, "--plan", PLAN, "-o", out]
    assert invoke([*base, "--steps", "4"]).exit_code == 0
    assert invoke([*base, "--steps", "2"]).exit_code == 0
    assert sorted(p.name for p in out.iterdir()) == [
        "000-initial.json", "001-attach-eff.json", "002-take-kit-tray.json", "plan.txt"]


def test_monitor_output_that_is_a_file_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "report"
    out.write_text("mine\n", encoding="utf-8")
    result = invoke(["monitor", EXAMPLE, "--scenes", RUN, "--plan", RUN / "plan.txt",
                     "-o", out])
    refused(result, out, None, ("is a file, not a folder",))
    assert out.read_text(encoding="utf-8") == "mine\n"


def test_a_plot_onto_a_folder_is_refused(tmp_path: Path) -> None:
    folder = tmp_path / "pictures"
    folder.mkdir()
    result = invoke(["check-predicates", SCENE, "--plot", folder])
    refused(result, folder, None, ("is a folder",))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pictures"]
    assert not list(folder.iterdir())


def test_example_appears_whole_or_not_at_all(tmp_path: Path,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    real = fileio._place_whole
    placed = [0]

    def place(target: Path, content: fileio.Content) -> None:
        placed[0] += 1
        if placed[0] == 10:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(target, content)

    monkeypatch.setattr(fileio, "_place_whole", place)
    out = tmp_path / "cell"
    result = invoke(["example", "a2b2c1", "-o", out])
    refused(result, out, None, ("cannot write",))
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # no cell, no staging folder


def test_writing_never_changes_the_umask_other_threads_see(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The umask is the process's: setting it, even for a moment, would give a file another
    thread creates then (the planner's read-back of the PDDL) the wrong mode."""
    mask = os.umask(0o022)
    os.umask(mask)

    def no_umask(new: int) -> int:
        raise AssertionError("os.umask called while writing")

    monkeypatch.setattr(fileio.os, "umask", no_umask)
    fileio.write_texts(tmp_path, {"a.txt": "a", "b.bin": b"b"})
    fileio.write_tree(tmp_path / "tree", {"c/d.txt": "d"})
    for path in (tmp_path / "a.txt", tmp_path / "b.bin", tmp_path / "tree" / "c" / "d.txt"):
        assert path.stat().st_mode & 0o777 == 0o666 & ~mask, path
