"""Derivation rules (kitcomp.model.derivation) evaluated over the facts a scene shows and what the
instance files state: init facts, numeric values and goal conditions, each with where it came from.

Rules run in their file's order; a fact rule's facts are there for the rules after it. A body is
solved by joining its atoms left to right (the sizes are a cell's, not a data base's).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from kitcomp.errors import ModelError
from kitcomp.model.classes import ClassTree
from kitcomp.model.derivation import BodyAtom, Instances, Origin, Rule
from kitcomp.model.numbers import Number, UnplannableNumber, plannable, shown
from kitcomp.model.soap import (
    Atom,
    Comparison,
    Domain,
    FunctionDef,
    FunctionTerm,
    Literal,
    PredicateDef,
)

Binding = dict[str, str]


@dataclass
class Derived:
    """What the rules derived, and where each item came from."""

    facts: set[Atom] = field(default_factory=set)
    values: dict[FunctionTerm, Number] = field(default_factory=dict)
    goal: set[Literal | Comparison] = field(default_factory=set)
    origins: list[Origin] = field(default_factory=list)


class Rules:
    """The rules of one file, evaluated for one cell."""

    def __init__(self, rules: tuple[Rule, ...], where: str, domain: Domain, tree: ClassTree,
                 types: Mapping[str, str], facts: Mapping[str, set[Atom]],
                 instances: Mapping[str, Instances]) -> None:
        self.rules = rules
        self.where = where
        self.domain = domain
        self.tree = tree
        self.types = types
        self.facts = {k: set(v) for k, v in facts.items()}
        self.instances = instances
        self._rows: dict[tuple[str, str], list[tuple[str, ...]]] = {}
        self._index: dict[tuple[str, str, tuple[int, ...]],
                          dict[tuple[str, ...], list[tuple[str, ...]]]] = {}

    def run(self) -> Derived:
        out = Derived()
        for rule in self.rules:
            try:
                getattr(self, f"_{rule.kind}")(rule, out)
            except (KeyError, ValueError) as e:
                raise ModelError(f"{e}: {rule.text}", f"{self.where}: line {rule.line}") from None
        return out

    # ------------------------------------------------------------------ rule kinds
    def _fact(self, rule: Rule, out: Derived) -> None:
        params = self._predicate(rule).params
        for b in self.solve(rule.body, {}):
            atom = Atom(rule.head, self._ground(rule.args, b))
            if self._typed(atom.args, params) and atom not in self.facts["init"]:
                self.facts["init"].add(atom)
                self._rows.pop(("init", rule.head), None)
                self._drop_index("init", rule.head)
                out.facts.add(atom)
                out.origins.append(Origin(atom.text(), self._said(rule, b)))

    def _count(self, rule: Rule, out: Derived) -> None:
        params = self._function(rule).params
        for head in self._heads(params):
            b = dict(zip(rule.args, head, strict=True))
            seen = {s[rule.value] for s in self.solve(rule.body, b)}
            term = FunctionTerm(rule.head, head)
            out.values[term] = len(seen)
            out.origins.append(Origin(term.equals_text(len(seen)),
                                      f"{self._at(rule)}: counted {len(seen)}: {rule.text}"))

    def _value(self, rule: Rule, out: Derived) -> None:
        params = self._function(rule).params
        found = self.solve(rule.body, {}) if rule.body else iter([{}])
        for b in found:
            args = self._ground(rule.args, b)
            if not self._typed(args, params):
                continue
            text = b[rule.value] if rule.value.startswith("?") else rule.value
            number = self._number(rule, text)
            term = FunctionTerm(rule.head, args)
            out.values[term] = number
            out.origins.append(Origin(term.equals_text(number), self._said(rule, b)))

    def _goal(self, rule: Rule, out: Derived) -> None:
        for b in self.solve(rule.body, {}):
            left = self._ground(rule.args, b)
            if rule.comparator:
                right = self._ground(rule.right_args, b)
                if not (self._typed(left, self.domain.function(rule.head).params)
                        and self._typed(right, self.domain.function(rule.right).params)):
                    continue
                item: Literal | Comparison = Comparison(
                    rule.comparator, FunctionTerm(rule.head, left),
                    FunctionTerm(rule.right, right))
            else:
                if not self._typed(left, self.domain.predicate(rule.head).params):
                    continue
                item = Literal(Atom(rule.head, left))
            if item not in out.goal:
                out.goal.add(item)
                out.origins.append(Origin(f"goal {item.text()}", self._said(rule, b)))

    def _number(self, rule: Rule, text: str) -> Number:
        """The number `text` (read from an instance file or the rule), exactly."""
        try:
            return plannable(text)
        except UnplannableNumber as e:
            said = f"{shown(text)}, which {e.why}" if e.unholdable else f"{text!r}, not a number"
            raise ModelError(f"{rule.value} is {said}: {rule.text}",
                             f"{self.where}: line {rule.line}") from None

    # ------------------------------------------------------------------ solving
    def solve(self, body: tuple[BodyAtom, ...], binding: Binding) -> Iterator[Binding]:
        """Every extension of `binding` under which all atoms of `body` hold."""
        if not body:
            yield binding
            return
        atom, rest = body[0], body[1:]
        for row in self.matching(atom, binding):
            extended = _unify(atom.args, row, binding)
            if extended is not None:
                yield from self.solve(rest, extended)

    def matching(self, atom: BodyAtom, binding: Binding) -> list[tuple[str, ...]]:
        """The rows of `atom` that agree with `binding` on its bound arguments (looked up in an
        index by those positions, built on first use: a join, not a scan, per binding)."""
        bound = tuple(i for i, a in enumerate(atom.args)
                      if not a.startswith("?") or a in binding)
        rows = self.rows(atom)
        if not bound:
            return rows
        key = (atom.source, atom.name, bound)
        index = self._index.get(key)
        if index is None:
            index = {}
            for row in rows:
                if len(row) == len(atom.args):
                    index.setdefault(tuple(row[i] for i in bound), []).append(row)
            self._index[key] = index
        wanted = tuple(binding.get(atom.args[i], atom.args[i]) for i in bound)
        return index.get(wanted, [])

    def rows(self, atom: BodyAtom) -> list[tuple[str, ...]]:
        """The tuples an atom's name stands for in its file."""
        key = (atom.source, atom.name)
        known = self._rows.get(key)
        if known is not None:
            return known
        inst = self.instances[atom.source]
        if self.domain.find_predicate(atom.name) is not None:
            rows = sorted(a.args for a in self.facts[atom.source] if a.predicate == atom.name)
        elif atom.name in self.tree and len(atom.args) == 1:
            rows = [(i,) for i, c in inst.classes if self.tree.is_a(c, atom.name)]
        elif len(atom.args) == 2:
            rows = [(s, o) for p, s, o in inst.links if p == atom.name]
        else:
            raise ValueError(f"{atom.name} is no predicate, no class (one argument) and no "
                             "property (two arguments)")
        self._rows[key] = rows
        return rows

    def _drop_index(self, source: str, name: str) -> None:
        for key in [k for k in self._index if k[:2] == (source, name)]:
            del self._index[key]

    # ------------------------------------------------------------------ lookups
    def _predicate(self, rule: Rule) -> PredicateDef:
        found = self.domain.find_predicate(rule.head)
        if found is None:
            raise ValueError(f"{rule.head} is no predicate of the domain")
        return found

    def _function(self, rule: Rule) -> FunctionDef:
        found = self.domain.find_function(rule.head)
        if found is None:
            raise ValueError(f"{rule.head} is no function of the domain")
        return found

    def _heads(self, params: tuple[str, ...]) -> Iterator[tuple[str, ...]]:
        pools = [sorted(n for n, t in self.types.items() if self.domain.is_subtype(t, p))
                 for p in params]
        return itertools.product(*pools)

    def _typed(self, args: tuple[str, ...], params: tuple[str, ...]) -> bool:
        return len(args) == len(params) and all(
            a in self.types and self.domain.is_subtype(self.types[a], p)
            for a, p in zip(args, params, strict=True))

    @staticmethod
    def _ground(args: tuple[str, ...], b: Binding) -> tuple[str, ...]:
        return tuple(b[a] if a.startswith("?") else a for a in args)

    def _said(self, rule: Rule, b: Binding) -> str:
        shown = ", ".join(f"{k} = {v}" for k, v in sorted(b.items()))
        return f"{self._at(rule)}: {rule.text}" + (f" (with {shown})" if shown else "")

    def _at(self, rule: Rule) -> str:
        return f"rule, {Path(self.where).name} line {rule.line}"


def _unify(args: tuple[str, ...], row: tuple[str, ...], binding: Binding) -> Binding | None:
    if len(args) != len(row):
        return None
    out = dict(binding)
    for arg, value in zip(args, row, strict=True):
        if arg.startswith("?"):
            if out.setdefault(arg, value) != value:
                return None
        elif arg != value:
            return None
    return out
