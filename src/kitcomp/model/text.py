"""The one renderer of PDDL-like text: every atom, condition, effect, step and number that a
message, an explanation or a PDDL file shows is written by the `text()` methods of the model's
values, which build on the two pieces here, with exact numbers (kitcomp.model.numbers).

A `Naming` says how names are spelt: as the ontology names them (`PLAIN`, what messages show) or
as a PDDL file writes them (kitcomp.pddl.emit: safe names, `?variables` in actions).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

from kitcomp.model.numbers import Number, number_text


def _same(name: str) -> str:
    return name


@dataclass(frozen=True)
class Naming:
    """How the names of predicates, functions, actions and arguments are written."""

    predicate: Callable[[str], str] = _same
    function: Callable[[str], str] = _same
    action: Callable[[str], str] = _same
    arg: Callable[[str], str] = _same


#: Names as the model has them.
PLAIN = Naming()


def sexp(head: str, args: Iterable[str] = ()) -> str:
    """`(head arg ...)`."""
    return f"({' '.join((head, *args))})"


def number(value: Number) -> str:
    """A number, exactly: `2`, `0.3`, never `1.23457e+06`."""
    return number_text(value)
