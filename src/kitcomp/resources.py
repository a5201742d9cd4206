"""Where the shipped ontologies and schemas are (in the installed package, or in the source
tree), and kitcomp's cache folder."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

ONTOLOGY_FILES = ("kitting.owl", "soap-core.owl", "soap.owl", "fmea.owl")


def data_dir(kind: str) -> Path:
    """The folder of shipped `kind` files ("ontologies", "schemas", "examples" or "docs"): in the
    package's data/ where it is installed, else in the source tree."""
    packaged = Path(__file__).resolve().parent / "data" / kind
    if packaged.is_dir():
        return packaged
    return Path(__file__).resolve().parents[2] / kind


def default_ontologies() -> list[Path]:
    """The shipped Kitting ontology, SOAP core, kitting domain (soap.owl) and FMEA ontology."""
    folder = data_dir("ontologies")
    return [folder / name for name in ONTOLOGY_FILES]


def examples() -> list[str]:
    """Names of the shipped example cells (a2b2c1, ...)."""
    folder = data_dir("examples")
    return sorted(p.name for p in folder.iterdir() if p.is_dir()) if folder.is_dir() else []


def optional_import(module: str, extra: str, feature: str) -> Any:
    """Import `module` of an optional extra; MissingExtra naming the extra when it is absent."""
    import importlib

    from kitcomp.errors import MissingExtra

    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingExtra(f"{feature} needs {module.split('.')[0]}, which is not installed: "
                           f"pip install 'kitcomp[{extra}]'") from None


def cache_folder() -> Path | None:
    """Where kitcomp keeps what it can make again (a planner's class archive, a parser's grammar
    tables): KITCOMP_CACHE, else the user's cache folder; None when KITCOMP_CACHE is `off`."""
    chosen = os.environ.get("KITCOMP_CACHE")
    if chosen == "off":
        return None
    if chosen:
        return Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base, "kitcomp")
