"""What kitcomp can make again from a file's text, kept in its cache folder (KITCOMP_CACHE;
`off` keeps nothing) so that the next run reads it back instead of making it: the triples of an
ontology file (kitcomp.loaders.kept), the model of a PDDL text (kitcomp.pddl.read), the scene
schema's compiled validator (kitcomp.loaders.scene.json).

What is kept is a pure function of its key: the text it was made from, and the code that made it
(the source files of kitcomp's modules that decide it, and the installed files of the libraries
they call), so code that changed never reads what other code kept. Only what was made without an
error is kept; a file is written whole or not at all, and one that cannot be read back is made
again. At most MAX_KEPT files of each kind (the oldest go first), none larger than MAX_BYTES nor
made from a text larger than MAX_TEXT: what is kept serves start-up, which counts on small cells.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib.util
import os
import threading
from collections.abc import Iterable
from pathlib import Path

from kitcomp.resources import cache_folder

MAX_KEPT = 64
MAX_BYTES = 2 << 20
#: What is made from a text larger than this is not kept (not worth its encoding's time).
MAX_TEXT = 1 << 20
_PACKAGE = Path(__file__).parent


@functools.cache
def code_of(modules: tuple[str, ...], libraries: tuple[str, ...]) -> bytes:
    """A digest of kitcomp's source files `modules` (paths below the package, globs allowed)
    and of the installed files of the `libraries` (top-level module names; none imported)."""
    found = hashlib.sha256()
    for pattern in modules:
        for path in sorted(_PACKAGE.glob(pattern)):
            found.update(f"{path.relative_to(_PACKAGE)}\0".encode())
            found.update(path.read_bytes())
    for name in libraries:  # their files' sizes and times: importlib.metadata costs 10 ms
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.origin:
            with contextlib.suppress(OSError):
                stat = os.stat(spec.origin)
                found.update(f"{spec.origin}\0{stat.st_size}\0{stat.st_mtime_ns}\0".encode())
    return found.digest()


def key_of(code: bytes, *parts: str | bytes) -> str:
    """The key of what `code` makes from `parts`."""
    found = hashlib.sha256(code)
    for part in parts:
        data = part.encode() if isinstance(part, str) else part
        found.update(f"{len(data)}\0".encode())
        found.update(data)
    return found.hexdigest()


def _file(kind: str, key: str) -> Path | None:
    folder = cache_folder()
    return None if folder is None else folder / kind / key


def kept(kind: str, key: str) -> bytes | None:
    """What was kept of `kind` under `key`, or None."""
    path = _file(kind, key)
    if path is None:
        return None
    try:
        return path.read_bytes()
    except OSError:
        return None


def keep(kind: str, key: str, data: bytes) -> None:
    """Keep `data` of `kind` under `key` (nothing when there is no folder to write)."""
    path = _file(kind, key)
    if path is None or len(data) > MAX_BYTES:
        return
    made = path.with_name(f"{path.name}.{os.getpid()}.{threading.get_ident()}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        made.write_bytes(data)
        os.replace(made, path)  # whole or not at all: another process may be reading it
        prune(path.parent.iterdir(), MAX_KEPT)
    except OSError:
        with contextlib.suppress(OSError):
            made.unlink()


def prune(files: Iterable[Path], most: int) -> None:
    """The oldest of `files` (by modification time) beyond the `most` newest removed."""
    files = list(files)
    if len(files) <= most:
        return
    for old in sorted(files, key=_age)[:-most]:
        with contextlib.suppress(OSError):
            old.unlink()


def _age(path: Path) -> float:
    try:
        return path.stat().st_mtime
    except OSError:  # removed by another process meanwhile
        return 0.0
