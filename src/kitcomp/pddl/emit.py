"""The PDDL writer: one core writer per file kind to any text stream; thin wrappers around it.

Every section is sorted, so the same model always gives byte-identical text.
"""

from __future__ import annotations

import io
from collections import defaultdict
from collections.abc import Iterable
from pathlib import Path
from typing import TextIO

from kitcomp.fileio import write_texts
from kitcomp.model import (
    Action,
    Compiled,
    Domain,
    FunctionDef,
    KittingClass,
    Literal,
    PredicateDef,
    Problem,
)
from kitcomp.model.text import Naming
from kitcomp.pddl.names import NameMap, Names, safe

OBJECTS_PER_LINE = 8


def _vars(types: Iterable[str]) -> list[str]:
    """Variable names for a declaration: the type name in lower case, numbered when repeated."""
    types = list(types)
    base = [safe(t).lower() for t in types]
    repeated = {b for b in base if base.count(b) > 1}
    count: dict[str, int] = defaultdict(int)
    names = []
    for b in base:
        count[b] += 1
        names.append(f"{b}{count[b]}" if b in repeated else b)
    return names


def _naming(names: Names, variables: bool) -> Naming:
    """Names as the PDDL text writes them; arguments as `?variables` in actions."""
    def arg(name: str) -> str:
        return f"?{safe(name)}"

    return Naming(names.predicates.pddl, names.functions.pddl, names.actions.pddl,
                  arg if variables else names.objects.pddl)


def _conjunction(out: TextIO, items: list[str], indent: str) -> None:
    if len(items) == 1:
        out.write(f" {items[0]}")
        return
    out.write(" (and")
    for item in items:
        out.write(f"\n{indent}{item}")
    out.write(")")


def _comment(out: TextIO, text: str, indent: str) -> None:
    if text:
        out.write(f"{indent}; {text}\n")


def write_types(out: TextIO, types: tuple[KittingClass, ...], names: NameMap) -> None:
    """The :types section: each parent with its children, the roots under `object`.

    Parents come before their children (`SolidObject - object` first, then the types under
    it, level by level), as PDDL readers that declare a type on first use require.
    """
    children: defaultdict[str, list[str]] = defaultdict(list)
    parent_of = {t.name: t.parent for t in types}
    for t in types:
        children[t.parent or "object"].append(names.pddl(t.name))

    def depth(name: str) -> int:
        seen = 0
        while name != "object" and seen <= len(parent_of):
            name, seen = parent_of.get(name) or "object", seen + 1
        return seen

    out.write("  (:types\n")
    for parent in sorted(children, key=lambda p: (depth(p), p)):
        pddl_parent = parent if parent == "object" else names.pddl(parent)
        out.write(f"    {' '.join(sorted(children[parent]))} - {pddl_parent}\n")
    out.write("  )\n")


def requirements(domain: Domain) -> str:
    """The :requirements a domain needs (negative preconditions, numeric fluents)."""
    reqs = [":strips", ":typing"]
    negative = any(
        isinstance(c, Literal) and not c.positive for a in domain.actions for c in a.precondition
    )
    if negative:
        reqs.append(":negative-preconditions")
    if domain.functions:
        reqs.append(":numeric-fluents")
    return " ".join(reqs)


def _signature(params: Iterable[tuple[str, str]], types: NameMap) -> str:
    return " ".join(f"?{safe(n)} - {types.pddl(t)}" for n, t in params)


def _declarations(out: TextIO, section: str, declared: Iterable[PredicateDef | FunctionDef],
                  pddl: NameMap, types: NameMap) -> None:
    """A domain's `(:predicates ...)` or `(:functions ...)`: each name with its typed
    parameters, after its comment."""
    out.write(f"  ({section}\n")
    for d in declared:
        _comment(out, d.comment, "    ")
        sig = _signature(zip(_vars(d.params), d.params, strict=True), types)
        out.write(f"    ({pddl.pddl(d.name)}{' ' + sig if sig else ''})\n")
    out.write("  )\n")


def write_domain(domain: Domain, out: TextIO, names: Names) -> None:
    """Write the PDDL domain of `domain` to `out`."""
    out.write(f"(define (domain {names.domain})\n")
    out.write(f"  (:requirements {requirements(domain)})\n")
    write_types(out, domain.types, names.types)
    _declarations(out, ":predicates", domain.predicates, names.predicates, names.types)
    if domain.functions:
        _declarations(out, ":functions", domain.functions, names.functions, names.types)
    for action in domain.actions:
        _write_action(out, action, names)
    out.write(")\n")


def _write_action(out: TextIO, action: Action, names: Names) -> None:
    w = _naming(names, variables=True)
    out.write("\n")
    _comment(out, action.comment, "  ")
    out.write(f"  (:action {names.actions.pddl(action.name)}\n")
    params = _signature(((p.name, p.type) for p in action.parameters), names.types)
    out.write(f"    :parameters ({params})\n")
    out.write("    :precondition")
    pre = [c.text(w) for c in action.precondition]
    if pre:
        _conjunction(out, pre, "      ")
    else:
        out.write(" (and)")
    out.write("\n    :effect")
    _conjunction(out, [e.text(w) for e in action.effect], "      ")
    out.write(")\n")


def write_problem(problem: Problem, out: TextIO, names: Names) -> None:
    """Write the PDDL problem of `problem` to `out`."""
    w = _naming(names, variables=False)
    out.write(f"(define (problem {names.problem})\n")
    out.write(f"  (:domain {names.problem_domain})\n")
    out.write("  (:objects\n")
    by_type: defaultdict[str, list[str]] = defaultdict(list)
    for o in problem.objects:
        by_type[o.type].append(names.objects.pddl(o.name))
    for type_name in sorted(by_type):
        members = sorted(by_type[type_name])
        for i in range(0, len(members), OBJECTS_PER_LINE):
            chunk = " ".join(members[i : i + OBJECTS_PER_LINE])
            out.write(f"    {chunk} - {names.types.pddl(type_name)}\n")
    out.write("  )\n  (:init\n")
    for atom in problem.init:
        out.write(f"    {atom.text(w)}\n")
    for term, value in problem.values:
        out.write(f"    {term.equals_text(value, w)}\n")
    out.write("  )\n  (:goal")
    _conjunction(out, [c.text(w) for c in problem.goal], "    ")
    out.write(")\n)\n")


def domain_text(compiled: Compiled, names: Names | None = None) -> str:
    """The PDDL domain as a string."""
    out = io.StringIO()
    write_domain(compiled.domain, out, names or Names(compiled))
    return out.getvalue()


def problem_text(compiled: Compiled, names: Names | None = None) -> str:
    """The PDDL problem as a string."""
    out = io.StringIO()
    write_problem(compiled.problem, out, names or Names(compiled))
    return out.getvalue()


def write_files(compiled: Compiled, out_dir: Path) -> tuple[Path, Path]:
    """domain.pddl and problem.pddl in `out_dir`, both or neither."""
    names = Names(compiled)
    domain, problem = write_texts(out_dir, {
        "domain.pddl": domain_text(compiled, names),
        "problem.pddl": problem_text(compiled, names),
    })
    return domain, problem
