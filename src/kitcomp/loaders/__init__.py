"""Loaders: files in any supported syntax → the typed model. Nothing parsed leaks out."""

from __future__ import annotations

from kitcomp.loaders.cell import (
    DEFAULT_DOMAIN,
    DEFAULT_PROBLEM,
    find_cell_files,
    instance_paths,
    load_knowledge,
    read_cell_files,
    read_ontologies,
)
from kitcomp.loaders.registry import read_graph

__all__ = ["DEFAULT_DOMAIN", "DEFAULT_PROBLEM", "find_cell_files", "instance_paths",
           "load_knowledge", "read_cell_files", "read_graph", "read_ontologies"]
