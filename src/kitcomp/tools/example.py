"""The shipped example cells, copied out of the installed package so they can be tried anywhere.

An example folder holds the cell's init and goal files, scene snapshots, recorded runs, its own
domain ontology when it has one, and a Protégé catalog; the catalog is rewritten for the folder
it is copied to, so that it points at the ontologies of this installation (and at the cell's own
files as they are).
"""

from __future__ import annotations

from pathlib import Path

from kitcomp.errors import KitcompError, LoadError
from kitcomp.fileio import write_tree
from kitcomp.resources import data_dir, examples
from kitcomp.tools.catalog import CATALOG, catalog_text, own_entries


def example_files(name: str) -> dict[str, str]:
    """Relative path -> text of every file of shipped example `name`."""
    if name not in examples():
        raise KitcompError(f"no example named {name!r}; shipped: {', '.join(examples())}")
    root = data_dir("examples") / name
    return {p.relative_to(root).as_posix(): p.read_text(encoding="utf-8")
            for p in sorted(root.rglob("*")) if p.is_file()}


def write_example(name: str, out: Path) -> list[Path]:
    """Copy example `name` into `out` (a new or empty folder); the files written, sorted."""
    files = example_files(name)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise LoadError("exists and is not an empty folder; give a new one", str(out))
    files[CATALOG] = catalog_text(out, own_entries(files[CATALOG]) if CATALOG in files else [])
    return write_tree(out, files)  # the whole folder, or nothing
