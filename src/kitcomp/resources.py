"""Where the shipped ontologies and schemas are: in the installed package, or in the source tree."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

ONTOLOGY_FILES = ("kitting.owl", "soap.owl", "fmea.owl")


def data_dir(kind: str) -> Path:
    """The folder of shipped `kind` files ("ontologies" or "schemas")."""
    packaged = Path(str(resources.files("kitcomp"))) / "data" / kind
    if packaged.is_dir():
        return packaged
    return Path(__file__).resolve().parents[2] / kind


def default_ontologies() -> list[Path]:
    """The shipped Kitting, SOAP and FMEA ontologies."""
    folder = data_dir("ontologies")
    return [folder / name for name in ONTOLOGY_FILES]
