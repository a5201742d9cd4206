"""Writing output files as one set: all of them or, on any error, none (the old set stays).

Every file is first written whole under a hidden temporary name in its target folder; only then
are the targets swapped in, the files they replace being moved aside first. If any step fails
the swap is undone in reverse: the files that were there before are back under their names, the
new ones are gone, and no temporary file is left. So `domain.pddl` and `problem.pddl` (or
`plan.txt` and `plan.json`, or a monitor's reports) never come from two different runs.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import TextIO

from kitcomp.errors import EmitError

#: What a file holds: text, bytes, or a function that writes the text to a stream (so a large
#: output is written as it is made, never built as one string).
Content = str | bytes | Callable[[TextIO], None]


def _read_umask() -> int:
    """The process's umask. Reading it means setting it: done once, at import, never while
    other threads (the planner's read-back of the PDDL) may be creating files."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


#: The mode new output files get, as any file the user's programs create would.
_FILE_MODE = 0o666 & ~_read_umask()


def ensure_folder(folder: Path) -> Path:
    """`folder`, created with its parents if need be; an existing file there is an error."""
    if folder.exists() and not folder.is_dir():
        raise EmitError("is a file, not a folder: give a folder for the output", str(folder))
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise EmitError(f"cannot create the output folder: {e.strerror}", str(folder)) from None
    return folder


def refuse_overwriting(outputs: Iterable[Path], inputs: Iterable[Path]) -> None:
    """EmitError naming both when one of `outputs` would be written over one of `inputs`: the
    same path once resolved (links and `..` followed), or the same file (`os.path.samefile`,
    where both exist: another name or a hard link for it)."""
    sources = [(p, _resolved(p)) for p in inputs]
    for out in outputs:
        target = _resolved(out)
        for source, resolved in sources:
            if target == resolved or _same_file(out, source):
                raise EmitError(f"would be written over the input {source} (the same file); "
                                "give another output path", str(out))


def _resolved(path: Path) -> Path:
    try:
        return path.resolve()
    except (OSError, RuntimeError):  # a loop of links: compare as given
        return path.absolute()


def _same_file(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):  # one of them does not exist (yet)
        return False


def write_texts(out_dir: Path, texts: Mapping[str, Content],
                stale: Callable[[str], bool] | None = None) -> list[Path]:
    """Write each `name: text` into `out_dir` as one set (see the module docstring).

    Files already in `out_dir` whose name `stale` accepts and that are not in `texts` belong to
    the old set: they are removed when the new set is in place, and kept if it cannot be.
    """
    ensure_folder(out_dir)
    for name in texts:
        if (out_dir / name).is_dir():
            raise EmitError("is a folder; it cannot be replaced by an output file",
                            str(out_dir / name))
    old = sorted(p.name for p in out_dir.iterdir() if stale is not None and p.is_file()
                 and not p.name.startswith(".") and stale(p.name) and p.name not in texts)
    staged: dict[str, str] = {}
    try:
        for name, text in texts.items():
            staged[name] = _stage(out_dir, name, text)
        _swap(out_dir, staged, old)
    except OSError as e:
        raise EmitError(f"cannot write: {e.strerror}", str(out_dir)) from None
    finally:
        for tmp in staged.values():
            Path(tmp).unlink(missing_ok=True)
    return [out_dir / name for name in texts]


def write_bytes(path: Path, data: bytes) -> Path:
    """Write `data` to `path` whole or not at all (the file there before stays on a failure)."""
    folder = path.parent if str(path.parent) else Path(".")
    return write_texts(folder, {path.name: data})[0]


def write_tree(out: Path, files: Mapping[str, Content]) -> list[Path]:
    """Write `relative/path: text` files as a new folder `out` (absent, or an empty folder):
    staged in a hidden folder beside it and renamed into place, so `out` appears whole or not
    at all."""
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise EmitError("exists and is not an empty folder; give a new one", str(out))
    parent = ensure_folder(out.parent if str(out.parent) else Path("."))
    try:
        stage = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".new", dir=parent))
    except OSError as e:
        raise EmitError(f"cannot write: {e.strerror}", str(out)) from None
    try:
        for rel, content in files.items():
            target = stage / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            _place_whole(target, content)
        if out.is_dir():
            out.rmdir()
        os.replace(stage, out)
    except OSError as e:
        raise EmitError(f"cannot write: {e.strerror}", str(out)) from None
    finally:
        if stage.exists():
            shutil.rmtree(stage, ignore_errors=True)
    return sorted(out / rel for rel in files)


def _place_whole(target: Path, content: Content) -> None:
    if isinstance(content, bytes):
        target.write_bytes(content)
    else:
        with target.open("w", encoding="utf-8", newline="\n") as f:
            if isinstance(content, str):
                f.write(content)
            else:
                content(f)
    os.chmod(target, _FILE_MODE)




def _stage(folder: Path, name: str, content: Content) -> str:
    """`content` written whole to a new hidden file beside `name`; its path."""
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".new", dir=folder)
    try:
        os.fchmod(fd, _FILE_MODE)
        if isinstance(content, bytes):
            with os.fdopen(fd, "wb") as f:
                f.write(content)
        else:
            with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
                if isinstance(content, str):
                    f.write(content)
                else:
                    content(f)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return tmp


def _aside(folder: Path, name: str) -> str:
    """Move `name` in `folder` to a new hidden name; that name."""
    fd, hidden = tempfile.mkstemp(prefix=f".{name}.", suffix=".old", dir=folder)
    os.close(fd)
    try:
        os.replace(folder / name, hidden)
    except BaseException:
        Path(hidden).unlink(missing_ok=True)
        raise
    return hidden


def _swap(folder: Path, staged: dict[str, str], old: list[str]) -> None:
    """Put every staged file in place and remove `old`; on any failure undo what was done."""
    done: list[tuple[str, str | None]] = []  # (name, where the file it replaced went)
    try:
        for name in old:
            done.append((name, _aside(folder, name)))
        for name, tmp in staged.items():
            previous = _aside(folder, name) if os.path.lexists(folder / name) else None
            done.append((name, previous))
            os.replace(tmp, folder / name)
    except BaseException:
        _undo(folder, done, staged)
        raise
    for _, previous in done:
        if previous is not None:
            Path(previous).unlink(missing_ok=True)


def _undo(folder: Path, done: list[tuple[str, str | None]], staged: dict[str, str]) -> None:
    for name, previous in reversed(done):
        target = folder / name
        if name in staged and not os.path.lexists(staged[name]):
            target.unlink(missing_ok=True)  # the new file had been put in place
        if previous is not None:
            os.replace(previous, target)
