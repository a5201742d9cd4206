"""What PDDL text names, checked against what it declares, with the line that names it.

A planner given a goal over an undeclared predicate, an object of an undeclared type or an
init fact over an undeclared object answers with a crash or a wrong "unsolvable"; kitcomp's
reader refuses them first, naming the file and the line:

* the domain: every type a type, predicate or function is declared over is declared, and every
  action uses declared predicates and functions with their arities;
* the problem: every object is of a declared type, and every init fact, init value and goal
  condition uses declared predicates and functions with their arities, over declared objects.

Names compare as PDDL has them, case-insensitively.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator, Mapping, Sequence

from kitcomp.errors import LoadError
from kitcomp.model import soap
from kitcomp.model.kitting import KittingClass, KittingObject

OBJECT = "object"
#: (kind, name, arguments): one use of a predicate or a function.
Use = tuple[str, str, tuple[str, ...]]


def line_of(text: str, tokens: Sequence[str], after: Sequence[str] = (),
            bare: bool = False) -> int | None:
    """The line of the first `(TOKENS` in `text` (or, `bare`, of the tokens alone) after the
    first `(AFTER`; None when it is not there. Tokens match case-insensitively, spaced freely."""
    start = 0
    if after:
        head = re.search(rf"\(\s*{_spaced(after)}(?![\w-])", text, re.IGNORECASE)
        start = head.end() if head else 0
    pattern = rf"(?<![\w?-]){_spaced(tokens)}" if bare else rf"\(\s*{_spaced(tokens)}"
    found = re.compile(pattern + r"(?![\w-])", re.IGNORECASE).search(text, start)
    return text.count("\n", 0, found.start()) + 1 if found else None


def _spaced(tokens: Sequence[str]) -> str:
    return r"\s+".join(re.escape(t) for t in tokens)


def _fail(what: str, line: int | None, where: str) -> LoadError:
    return LoadError(f"line {line}: {what}" if line else what, where)


def _uses(item: soap.Condition | soap.EffectItem) -> Iterator[Use]:
    if isinstance(item, soap.Literal):
        yield "predicate", item.atom.predicate, item.atom.args
    elif isinstance(item, soap.Comparison):
        for side in (item.left, item.right):
            if isinstance(side, soap.FunctionTerm):
                yield "function", side.function, side.args
    elif isinstance(item, soap.NumericEffect):
        yield "function", item.term.function, item.term.args


class _Declared:
    """The types, predicates and functions a domain declares (lower case, with arities)."""

    def __init__(self, types: Iterable[str], predicates: Iterable[soap.PredicateDef],
                 functions: Iterable[soap.FunctionDef]) -> None:
        self.types = {t.lower() for t in types} | {OBJECT}
        self.arity = {"predicate": {p.name.lower(): len(p.params) for p in predicates},
                      "function": {f.name.lower(): len(f.params) for f in functions}}

    def wrong(self, uses: Iterable[Use]) -> tuple[str, Use] | None:
        """The first use of something undeclared or with the wrong arity, and what is wrong."""
        for use in uses:
            kind, name, args = use
            takes = self.arity[kind].get(name.lower())
            if takes is None:
                return f"{kind} {name}, which the domain does not declare", use
            if takes != len(args):
                return (f"{kind} {name} with {len(args)} argument"
                        f"{'s' if len(args) != 1 else ''}; it takes {takes}"), use
        return None


def check_domain(types: Sequence[KittingClass], predicates: Sequence[soap.PredicateDef],
                 functions: Sequence[soap.FunctionDef], actions: Sequence[soap.Action], text: str,
                 where: str) -> None:
    """LoadError (file, line) for a domain that uses what it does not declare."""
    known = _Declared([t.name for t in types], predicates, functions)
    for t in types:
        if t.parent is not None and t.parent.lower() not in known.types:
            raise _fail(f"type {t.name} is a {t.parent}, which the domain does not declare",
                        line_of(text, [t.name], [":types"], bare=True), where)
    for kind, items in (("predicate", predicates), ("function", functions)):
        for d in items:
            for p in d.params:
                if p.lower() not in known.types:
                    raise _fail(f"{kind} {d.name} takes a {p}, which the domain does not "
                                "declare", line_of(text, [d.name], [f":{kind}s"]), where)
    for a in actions:
        wrong = known.wrong(u for item in (*a.precondition, *a.effect) for u in _uses(item))
        if wrong is not None:
            what, (_, name, args) = wrong
            raise _fail(f"action {a.name} uses {what}",
                        line_of(text, [name, *(f"?{x}" for x in args)], [":action", a.name]),
                        where)


def check_problem(domain: soap.Domain, objects: Sequence[KittingObject],
                  init: Iterable[soap.Atom], values: Mapping[soap.FunctionTerm, object],
                  goal: Sequence[soap.Condition], text: str, where: str) -> None:
    """LoadError (file, line) for a problem that uses what it or its domain does not declare."""
    known = _Declared([t.name for t in domain.types], domain.predicates, domain.functions)
    for o in objects:
        if o.type.lower() not in known.types:
            raise _fail(f"object {o.name} is of type {o.type}, which the domain does not "
                        "declare", line_of(text, [o.name], [":objects"], bare=True), where)
    names = {o.name.lower() for o in objects}
    for section, item, uses in _facts(init, values, goal):
        wrong = known.wrong(uses)
        missing = next((a for _, _, args in uses for a in args if a.lower() not in names), None)
        if wrong is None and missing is None:
            continue
        said = _said(item)
        if wrong is not None:
            what, (_, name, args) = wrong
            raise _fail(f"{said} uses {what}", line_of(text, [name, *args], [section]), where)
        _, name, args = next(u for u in uses if missing in u[2])
        none = "" if objects else " (it has no :objects)"
        raise _fail(f"{said} names {missing}, which is not an object of the problem{none}",
                    line_of(text, [name, *args], [section]), where)


def _said(item: soap.Atom | soap.FunctionTerm | soap.Condition) -> str:
    """How a message names an init fact, an init value or a goal condition."""
    if isinstance(item, soap.Atom):
        return f"init fact {item.text()}"
    if isinstance(item, soap.FunctionTerm):
        return f"the init value of {item.text()}"
    return f"goal condition {item.text()}"


def _facts(init: Iterable[soap.Atom], values: Mapping[soap.FunctionTerm, object],
           goal: Sequence[soap.Condition]
           ) -> Iterator[tuple[str, soap.Atom | soap.FunctionTerm | soap.Condition, list[Use]]]:
    """(section, the item, its uses) of each init fact, init value and goal condition."""
    for atom in init:
        yield ":init", atom, [("predicate", atom.predicate, atom.args)]
    for term in values:
        yield ":init", term, [("function", term.function, term.args)]
    for g in goal:
        yield ":goal", g, list(_uses(g))
