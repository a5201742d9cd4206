"""kitcomp: knowledge-driven robot kitting.

Kitting and SOAP ontologies (OWL) and init/goal instance files compile into a typed model and
PDDL domain and problem files.

    >>> from kitcomp import load, emit_domain, emit_problem
    >>> model = load("examples/a2b2c1")
    >>> print(emit_domain(model))
"""

from __future__ import annotations

from kitcomp.api import emit_domain, emit_problem, load, load_cell, write_pddl
from kitcomp.errors import KitcompError, LoadError, ModelError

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
