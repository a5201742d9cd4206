"""kitcomp: knowledge-driven robot kitting.

Kitting and SOAP ontologies (OWL) and init/goal instance files compile into a typed model and
PDDL domain and problem files.

    >>> from kitcomp import load, emit_domain, emit_problem
    >>> model = load("examples/a2b2c1")
    >>> print(emit_domain(model))
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from kitcomp.errors import KitcompError, LoadError, ModelError

if TYPE_CHECKING:
    from kitcomp.api import emit_domain, emit_problem, load, load_cell, write_pddl

#: The API's names, imported when first used: `import kitcomp` (and with it every command of
#: the command line) does not pay for the loaders and numpy until a cell is loaded.
_API = ("emit_domain", "emit_problem", "load", "load_cell", "write_pddl")

__all__ = [
    "KitcompError",
    "LoadError",
    "ModelError",
    "emit_domain",
    "emit_problem",
    "load",
    "load_cell",
    "write_pddl",
]
__version__ = "0.1.0"


def __getattr__(name: str) -> object:
    if name in _API:
        from kitcomp import api

        value = getattr(api, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'kitcomp' has no attribute {name!r}")
