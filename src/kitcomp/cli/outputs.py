"""No command writes over its own input: each names its output files and its inputs here before
it reads anything, and a clash is one line naming both (kitcomp.fileio.refuse_overwriting)."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

import click

Inputs = Path | Iterable[Path] | None


def refuse_overwrite(outputs: Iterable[Path], *inputs: Inputs) -> None:
    """EmitError when a file of `outputs` is one of `inputs` (paths, lists of paths or None);
    a cell folder among the inputs stands for its init and goal files."""
    from kitcomp.fileio import refuse_overwriting

    files: list[Path] = []
    for given in inputs:
        for path in [given] if isinstance(given, Path) else given or ():
            files.extend(_cell_files(path) if path.is_dir() else [path])
    refuse_overwriting(outputs, files)


def in_folder(folder: Path | None, *names: str) -> list[Path]:
    """The files `names` a command writes into `folder` (none when no folder is given)."""
    return [] if folder is None else [folder / name for name in names]


def _cell_files(cell: Path) -> list[Path]:
    """The init and goal files of a cell folder ([] when it has none: the loader says so)."""
    from kitcomp.errors import LoadError
    from kitcomp.loaders import find_cell_files

    try:
        return list(find_cell_files(cell))
    except LoadError:
        return []


class OutputPath(click.Path):
    """A path to write: an empty one (`-o ""`, which would mean the current folder) is refused."""

    def __init__(self) -> None:
        super().__init__(path_type=Path)

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None
                ) -> Any:
        if isinstance(value, str) and not value.strip():
            self.fail("an empty path names no file or folder; give one", param, ctx)
        return super().convert(value, param, ctx)


#: The type of every -o/--out and --plot option.
OUTPUT = OutputPath()
