"""Writing output files atomically: all of them or, on any error, none."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from kitcomp.errors import EmitError


def write_texts(out_dir: Path, texts: dict[str, str]) -> list[Path]:
    """Write each `name: text` into `out_dir`; every file appears whole or not at all."""
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise EmitError(f"cannot create the output folder: {e.strerror}", str(out_dir)) from None
    umask = os.umask(0)
    os.umask(umask)
    staged: list[tuple[str, Path]] = []
    try:
        for name, text in texts.items():
            fd, tmp = tempfile.mkstemp(prefix=f".{name}.", dir=out_dir)
            staged.append((tmp, out_dir / name))
            os.fchmod(fd, 0o666 & ~umask)
            with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
                f.write(text)
        for tmp, final in staged:
            os.replace(tmp, final)
    except OSError as e:
        for tmp, _ in staged:
            Path(tmp).unlink(missing_ok=True)
        raise EmitError(f"cannot write: {e.strerror}", str(out_dir)) from None
    return [final for _, final in staged]


def write_bytes(path: Path, data: bytes) -> Path:
    """Write `data` to `path` atomically (whole or not at all)."""
    folder = path.parent if str(path.parent) else Path(".")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=folder)
    except OSError as e:
        raise EmitError(f"cannot write: {e.strerror}", str(path)) from None
    umask = os.umask(0)
    os.umask(umask)
    try:
        os.fchmod(fd, 0o666 & ~umask)
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except OSError as e:
        Path(tmp).unlink(missing_ok=True)
        raise EmitError(f"cannot write: {e.strerror}", str(path)) from None
    return path
