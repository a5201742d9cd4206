"""Checking literals on a scene: a ground action's preconditions or effects, or named predicates.

A literal whose predicate has a spatial definition in the ontology is decided by the scene;
predicates the scene cannot show (flags, counts, capabilities) and literals the ontology marks as
bookkeeping are reported as such, never guessed.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from kitcomp.errors import ModelError
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.plan import PlanStep
from kitcomp.model.semantics import ground_step
from kitcomp.model.soap import Atom, Literal
from kitcomp.perception.evaluate import Evaluator, Index
from kitcomp.perception.explain import Explanation, explain

NOT_SPATIAL = "not spatial: the scene cannot show it"
BOOKKEEPING = "bookkeeping of the plan: no snapshot can show it"


@dataclass(frozen=True)
class Check:
    """One checked literal: whether it holds in the scene, and why."""

    predicate: str
    args: tuple[str, ...]
    expected: bool
    holds: bool | None
    spatial: bool
    explanation: str = ""
    detail: Explanation | None = None

    @property
    def ok(self) -> bool:
        """True when the scene shows what was expected (non-spatial checks count as ok)."""
        return self.holds is None or self.holds == self.expected

    @property
    def atom(self) -> Atom:
        """The checked atom."""
        return Atom(self.predicate, self.args)

    @property
    def literal(self) -> Literal:
        """The checked literal: the atom, negated when it was expected false."""
        return Literal(self.atom, self.expected)

    def to_json(self) -> dict[str, Any]:
        """The JSON form used by `kitcomp check-predicates --json` (schemas/check-predicates).

        `explanation` is the tree of relations the check was decided by (with `--explain`),
        `{"relation", "holds", "detail", "children"}`, else null; `note` says why a check was
        not decided by the scene (not spatial, bookkeeping), else is empty.
        """
        return {
            "predicate": self.predicate, "args": list(self.args), "expected": self.expected,
            "holds": self.holds, "spatial": self.spatial, "ok": self.ok,
            "note": self.explanation if self.holds is None else "",
            "explanation": self.detail.to_json() if self.detail is not None else None,
        }


@dataclass(frozen=True, order=True)
class Unobservable(Literal):
    """A literal the ontology marks as bookkeeping: reported, never evaluated on a scene."""


def check_literal(ev: Evaluator, lit: Literal, explain_it: bool) -> Check:
    """Evaluate one literal of a precondition, effect or query."""
    atom = lit.atom
    if ev.knowledge.spatial.predicate(atom.predicate) is None:  # a flag, a SKU's gripper, ...
        return Check(atom.predicate, atom.args, lit.positive, None, False, NOT_SPATIAL)
    require_objects(ev, atom)
    if isinstance(lit, Unobservable):
        return Check(atom.predicate, atom.args, lit.positive, None, False, BOOKKEEPING)
    value = ev.holds(atom.predicate, atom.args)
    if value is None:
        return Check(atom.predicate, atom.args, lit.positive, None, False, NOT_SPATIAL)
    tree = explain(ev, atom.predicate, atom.args) if explain_it else None
    return Check(atom.predicate, atom.args, lit.positive, value, True,
                 tree.text() if tree is not None else "", tree)


def require_objects(ev: Evaluator, atom: Atom) -> None:
    """ModelError unless every argument of `atom` is an object of the scene."""
    missing = [a for a in atom.args if not ev.scene.has(a)]
    if missing:
        raise ModelError(f"{', '.join(missing)} not in the scene, needed by {atom.text()}",
                         ev.scene.source)


def candidates(ev: Evaluator, params: tuple[str, ...],
               known: dict[str, Index] | None = None) -> list[Index]:
    """Scene positions of the objects of each parameter class (subclasses included); `known`
    keeps one array per class, so that predicates over the same class share it."""
    tree = ev.knowledge.tree
    known = {} if known is None else known
    for t in params:
        if t not in known:
            known[t] = np.array([i for i, o in enumerate(ev.scene.objects)
                                 if tree.is_a(o.cls, t)], dtype=np.intp)
    return [known[t] for t in params]


def _spatial_signatures(ev: Evaluator) -> Iterator[tuple[str, tuple[str, ...]]]:
    domain = ev.knowledge.domain
    for definition in ev.knowledge.spatial.predicates:
        pred = domain.find_predicate(definition.name)
        if pred is not None and 1 <= len(pred.params) <= 2:
            yield pred.name, pred.params


def all_bindings(ev: Evaluator) -> list[Literal]:
    """Every spatial predicate applied to every scene object of the right classes."""
    out: list[Literal] = []
    for name, params in _spatial_signatures(ev):
        cands = [[ev.names[i] for i in c] for c in candidates(ev, params)]
        if len(cands) == 1:
            out += [Literal(Atom(name, (x,))) for x in cands[0]]
        else:
            out += [Literal(Atom(name, (x, y))) for x in cands[0] for y in cands[1] if x != y]
    return out


def spatial_facts(ev: Evaluator) -> tuple[list[Atom], int]:
    """The spatial atoms that hold in the scene (sorted), and how many bindings were looked at.

    Read straight from the truth tables, one table per predicate, not one question per binding.
    """
    known: dict[str, Index] = {}
    requests = [(name, candidates(ev, params, known)) for name, params in _spatial_signatures(ev)]
    looked = 0
    for _, cands in requests:
        if len(cands) == 1:
            looked += len(cands[0])
        else:
            # positions are unique: those in both are the bindings of an object to itself
            # (isin, not intersect1d, which imports numpy.ma: 10 ms of a small cell's plan)
            looked += len(cands[0]) * len(cands[1]) - int(np.isin(cands[0], cands[1]).sum())
    return sorted(ev.true_atoms(requests)), looked


def action_literals(knowledge: Knowledge, step: PlanStep, phase: str) -> list[Literal]:
    """The precondition (phase "pre") or effect ("post") literals of a ground action.

    Literals the ontology marks as not observable (bookkeeping) come back as `Unobservable`.
    ModelError when the step is no step of the domain (kitcomp.model.semantics).
    """
    return [Unobservable(lit.atom, lit.positive) if hidden else lit
            for lit, hidden in ground_step(knowledge.domain, step).literals(phase)]


def check_types(ev: Evaluator, literals: list[Literal]) -> None:
    """Every argument of a spatial predicate is a scene object of a class the predicate accepts
    (a predicate the scene cannot show may name a SKU, say, which is no object of a scene)."""
    k = ev.knowledge
    for lit in literals:
        declared = k.domain.find_predicate(lit.atom.predicate)
        if declared is None:
            raise ModelError(f"unknown predicate {lit.atom.predicate!r}")
        params = declared.params
        if len(params) != len(lit.atom.args):
            raise ModelError(f"{lit.atom.predicate} takes {len(params)} arguments, "
                             f"not {len(lit.atom.args)}")
        if k.spatial.predicate(lit.atom.predicate) is None:
            continue
        require_objects(ev, lit.atom)
        for arg, wanted in zip(lit.atom.args, params, strict=True):
            cls = ev.scene.get(arg).cls
            if not k.tree.is_a(cls, wanted):
                raise ModelError(f"{arg} is a {cls} in the scene, not a {wanted} as "
                                 f"{lit.atom.predicate} needs", ev.scene.source)


def run_checks(ev: Evaluator, literals: list[Literal], explain_it: bool) -> list[Check]:
    """Check every literal (after checking names and classes)."""
    check_types(ev, literals)
    return [check_literal(ev, lit, explain_it) for lit in literals]


def fact_checks(ev: Evaluator, facts: list[Atom], explain_it: bool) -> list[Check]:
    """Checks of spatial facts read from the truth tables (they hold), explained if asked."""
    if explain_it:
        return run_checks(ev, [Literal(a) for a in facts], True)
    return [Check(a.predicate, a.args, True, True, True) for a in facts]
