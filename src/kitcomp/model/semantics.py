"""The one step semantics: whether a ground step applies in a state, why not (as data), and the
state it leads to.

PDDL 2.1's, as unified-planning has it:

* a step is an instance of its action: a known action, as many arguments as it has parameters,
  each an object of the problem of the parameter's type (subtypes allowed);
* its whole precondition is evaluated in the state before it; a comparison on an undefined
  value is false;
* its effects: deletions, then additions (an atom both deleted and added stays true); numeric
  updates are computed from the values before the step, several increases of one term add up,
  an assign together with another update of the same term is a conflict, and increasing or
  decreasing an undefined value is an error.

The execution monitor, the lifted formulation's binder, the per-kit decomposition, the step
explanations, the cell model and the scene checks all decide here. kitcomp's plan validator
(kitcomp.planning.validate) is written apart on purpose, and tests/test_semantics.py runs both on
every example and on random plans, to see them agree.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from enum import Enum

from kitcomp.errors import ModelError
from kitcomp.model import soap
from kitcomp.model.numbers import Number
from kitcomp.model.plan import PlanStep
from kitcomp.model.problem import Compiled
from kitcomp.model.state import State


class Refusal(Enum):
    """Why a step does not apply."""

    UNKNOWN_ACTION = "unknown action"
    ARITY = "wrong number of arguments"
    UNKNOWN_OBJECT = "unknown object"
    WRONG_TYPE = "argument of the wrong type"
    PRECONDITION = "precondition false"
    UNDEFINED_VALUE = "effect on an undefined value"
    CONFLICT = "conflicting effects"


#: The refusals that say a step is no instance of the domain's actions (in no state).
ILL_FORMED = frozenset({Refusal.UNKNOWN_ACTION, Refusal.ARITY, Refusal.UNKNOWN_OBJECT,
                        Refusal.WRONG_TYPE})


@dataclass(frozen=True)
class Inapplicable:
    """Why `step` does not apply: `reason`, and what it concerns.

    PRECONDITION: `conditions`, the ground conditions that are false, and `values`, the values
    their terms had. UNKNOWN_OBJECT, WRONG_TYPE: `argument` (1-based) and its `parameter`, and
    for WRONG_TYPE the object's type `found`. ARITY: the action's `parameters`. UNKNOWN_ACTION:
    the domain's actions, `known`. UNDEFINED_VALUE, CONFLICT: the ground `effect`. `among` names
    the objects for messages ("the cell", "the scene").
    """

    reason: Refusal
    step: PlanStep
    conditions: tuple[soap.Condition, ...] = ()
    values: tuple[tuple[soap.FunctionTerm, Number | None], ...] = ()
    argument: int = 0
    parameter: soap.Parameter | None = None
    found: str = ""
    parameters: tuple[soap.Parameter, ...] = ()
    known: tuple[str, ...] = ()
    effect: soap.NumericEffect | None = None
    among: str = "the problem"

    def text(self) -> str:
        """What is wrong, in words: `precondition (found-part part_a_1 part_a_tray) is false`."""
        step, reason = self.step, self.reason
        if reason is Refusal.UNKNOWN_ACTION:
            return f"no action {step.action!r} in the domain (it has {', '.join(self.known)})"
        if reason is Refusal.ARITY:
            params = " ".join(f"?{p.name}" for p in self.parameters)
            return (f"{step.action} takes {len(self.parameters)} arguments ({params}), "
                    f"not {len(step.args)}")
        if reason in (Refusal.UNKNOWN_OBJECT, Refusal.WRONG_TYPE):
            assert self.parameter is not None
            arg, p = step.args[self.argument - 1], self.parameter
            if reason is Refusal.UNKNOWN_OBJECT:
                return f"{arg} is not in {self.among} (argument {self.argument} of {step.action})"
            return (f"argument {self.argument} of {step.action}, {arg}, is of type {self.found}, "
                    f"not {p.type} (?{p.name})")
        if reason is Refusal.PRECONDITION:
            seen = dict(self.values).get
            return "; ".join(f"precondition {_seen(c, seen)} is false" for c in self.conditions)
        assert self.effect is not None
        if reason is Refusal.UNDEFINED_VALUE:
            return f"{self.effect.text()} changes an undefined value"
        return f"conflicting effects on {self.effect.term.text()}"


def _seen(c: soap.Condition, value: Callable[[soap.FunctionTerm], Number | None]) -> str:
    return c.seen_text(value) if isinstance(c, soap.Comparison) else c.text()


# ------------------------------------------------------------------------------------ grounding


def ground_atom(atom: soap.Atom, binding: Mapping[str, str]) -> soap.Atom:
    """`atom` with its variables replaced by the objects they are bound to."""
    return soap.Atom(atom.predicate, tuple(binding[a] for a in atom.args))


def ground_term(term: soap.FunctionTerm, binding: Mapping[str, str]) -> soap.FunctionTerm:
    """`term` with its variables replaced by the objects they are bound to."""
    return soap.FunctionTerm(term.function, tuple(binding[a] for a in term.args))


def ground_condition(c: soap.Condition, binding: Mapping[str, str]) -> soap.Condition:
    """`c` with its variables replaced by the objects they are bound to."""
    if isinstance(c, soap.Literal):
        return soap.Literal(ground_atom(c.atom, binding), c.positive)
    sides = [ground_term(s, binding) if isinstance(s, soap.FunctionTerm) else s
             for s in (c.left, c.right)]
    return soap.Comparison(c.comparator, sides[0], sides[1])


def ground_effect(e: soap.EffectItem, binding: Mapping[str, str]) -> soap.EffectItem:
    """`e` with its variables replaced by the objects they are bound to."""
    if isinstance(e, soap.Literal):
        return soap.Literal(ground_atom(e.atom, binding), e.positive)
    return ground_update(e, binding)


def ground_update(e: soap.NumericEffect, binding: Mapping[str, str]) -> soap.NumericEffect:
    """A numeric effect with its variables replaced by the objects they are bound to."""
    return soap.NumericEffect(e.update, ground_term(e.term, binding), e.value)


class GroundStep:
    """A plan step as an instance of its action: the binding of its parameters, and its ground
    precondition and effect (computed when first asked for)."""

    __slots__ = ("_effect", "_pre", "action", "binding", "step")

    def __init__(self, step: PlanStep, action: soap.Action) -> None:
        self.step, self.action = step, action
        self.binding = {p.name: a for p, a in zip(action.parameters, step.args, strict=True)}
        self._pre: tuple[soap.Condition, ...] | None = None
        self._effect: tuple[soap.EffectItem, ...] | None = None

    @property
    def precondition(self) -> tuple[soap.Condition, ...]:
        """The ground precondition, in the action's order."""
        if self._pre is None:
            self._pre = tuple(ground_condition(c, self.binding) for c in self.action.precondition)
        return self._pre

    @property
    def effect(self) -> tuple[soap.EffectItem, ...]:
        """The ground effect, in the action's order."""
        if self._effect is None:
            self._effect = tuple(ground_effect(e, self.binding) for e in self.action.effect)
        return self._effect

    def literals(self, phase: str) -> list[tuple[soap.Literal, bool]]:
        """The ground literals of the precondition (phase "pre") or the effect ("post"), each
        with whether the ontology marks it as bookkeeping no snapshot can show."""
        items: tuple[soap.Condition | soap.EffectItem, ...]
        ground: tuple[soap.Condition | soap.EffectItem, ...]
        items, ground = (self.action.precondition, self.precondition) if phase == "pre" else \
            (self.action.effect, self.effect)
        hidden = set(self.action.unobservable)
        return [(g, i in hidden) for i, g in zip(items, ground, strict=True)
                if isinstance(g, soap.Literal)]


# ------------------------------------------------------------------------------------ semantics


class NotAnInstance(ValueError):
    """A written step that is no instance of its action: where it is written and why not."""

    def __init__(self, where: str, refusal: Inapplicable) -> None:
        super().__init__(f"{where}: {refusal.text()}")
        self.where, self.refusal = where, refusal


class Semantics:
    """The steps of `domain` over objects of the types `objects` maps them to (None: any
    names; only the action and the number of arguments are checked)."""

    def __init__(self, domain: soap.Domain, objects: Mapping[str, str] | None = None,
                 among: str = "the problem") -> None:
        self.domain, self.objects, self.among = domain, objects, among

    @classmethod
    def of(cls, model: Compiled) -> Semantics:
        """The steps of a compiled cell over its objects."""
        return cls(model.domain, model.problem.type_map(), "the cell")

    def ground(self, step: PlanStep) -> GroundStep | Inapplicable:
        """`step` as an instance of its action, or why it is none."""
        action = self.domain.find_action(step.action)
        if action is None:
            return Inapplicable(Refusal.UNKNOWN_ACTION, step,
                                known=tuple(a.name for a in self.domain.actions))
        if len(step.args) != len(action.parameters):
            return Inapplicable(Refusal.ARITY, step, parameters=action.parameters)
        if self.objects is not None:
            for position, (arg, p) in enumerate(zip(step.args, action.parameters, strict=True),
                                                start=1):
                found = self.objects.get(arg)
                if found is None:
                    return Inapplicable(Refusal.UNKNOWN_OBJECT, step, argument=position,
                                        parameter=p, among=self.among)
                if not self.domain.is_subtype(found, p.type):
                    return Inapplicable(Refusal.WRONG_TYPE, step, argument=position,
                                        parameter=p, found=found, among=self.among)
        return GroundStep(step, action)

    def instances(self, found: Iterable[tuple[str, PlanStep]]) -> tuple[PlanStep, ...]:
        """The steps of `found` (each with where it is written), every one an instance of its
        action; NotAnInstance at the first that is not (each reader words it for its file)."""
        steps = []
        for where, step in found:
            g = self.ground(step)
            if isinstance(g, Inapplicable):
                raise NotAnInstance(where, g)
            steps.append(step)
        return tuple(steps)

    def applies(self, state: State, g: GroundStep) -> bool:
        """Whether `g` applies in `state` (its precondition holds and its numeric effects can
        be made); stops at the first condition that fails. A search asks this of one ground step
        in many states: its ground precondition is made once (GroundStep keeps it)."""
        for c in g.precondition:
            if isinstance(c, soap.Literal):
                if state.holds(c.atom) != c.positive:
                    return False
            elif not state.satisfies(c):
                return False
        return not isinstance(_updates(state, g), Inapplicable)

    def refusal(self, state: State, g: GroundStep) -> Inapplicable | None:
        """Why `g` does not apply in `state` (every false condition of its precondition, or the
        numeric effect that cannot be made), or None."""
        false = state.unmet(g.precondition)
        if false:
            seen = {t: state.value(t) for c in false if isinstance(c, soap.Comparison)
                    for t in c.terms()}
            return Inapplicable(Refusal.PRECONDITION, g.step, conditions=false,
                                values=tuple(seen.items()), among=self.among)
        updates = _updates(state, g)
        return updates if isinstance(updates, Inapplicable) else None

    def successor(self, state: State, g: GroundStep, *,
                  keep: Callable[[soap.Atom], bool] | None = None, numeric: bool = True) -> State:
        """The state `g`'s effects make of `state`, its precondition not checked: `keep`
        selects the literal effects made (default all); `numeric=False` leaves the values.
        ModelError when a numeric effect cannot be made (see `applies`, `refusal`)."""
        deleted: list[soap.Atom] = []
        added: list[soap.Atom] = []
        for e in g.effect:
            if isinstance(e, soap.Literal) and (keep is None or keep(e.atom)):
                (added if e.positive else deleted).append(e.atom)
        values: dict[soap.FunctionTerm, Number | None] = {}
        if numeric:
            updates = _updates(state, g)
            if isinstance(updates, Inapplicable):
                raise ModelError(f"{g.step.text()}: {updates.text()}")
            values.update(updates)
        return state.child(added, deleted, values)

    def step(self, state: State, step: PlanStep) -> State | Inapplicable:
        """The state after `step`, or why it does not apply."""
        g = self.ground(step)
        if isinstance(g, Inapplicable):
            return g
        why = self.refusal(state, g)
        return why if why is not None else self.successor(state, g)


def _updates(state: State, g: GroundStep) -> dict[soap.FunctionTerm, Number | None] | Inapplicable:
    """The values `g`'s numeric effects give, computed from `state`; or why they cannot."""
    new: dict[soap.FunctionTerm, Number | None] = {}
    assigned: set[soap.FunctionTerm] = set()
    for e in g.effect:
        if not isinstance(e, soap.NumericEffect):
            continue
        term = e.term
        if e.update == "assign":
            if term in new and (term not in assigned or new[term] != e.value):
                return Inapplicable(Refusal.CONFLICT, g.step, effect=e)
            assigned.add(term)
            new[term] = e.value
            continue
        if term in assigned:
            return Inapplicable(Refusal.CONFLICT, g.step, effect=e)
        old = new[term] if term in new else state.value(term)
        if old is None:
            return Inapplicable(Refusal.UNDEFINED_VALUE, g.step, effect=e)
        new[term] = old + e.value if e.update == "increase" else old - e.value
    return new


def ground_step(domain: soap.Domain, step: PlanStep) -> GroundStep:
    """`step` as an instance of its action of `domain` (any objects); ModelError naming what is
    wrong when it is none."""
    g = Semantics(domain).ground(step)
    if isinstance(g, Inapplicable):
        raise ModelError(f"{step.text()}: {g.text()}")
    return g


# ------------------------------------------------------------------------------ following plans


@dataclass(frozen=True)
class Followed:
    """A plan followed from a state: how many steps applied (`done`), the state they reached,
    why the next one does not apply (`refusal`) or, when all did, the goal conditions that do
    not hold after them (`unmet`)."""

    state: State
    done: int
    refusal: Inapplicable | None = None
    unmet: tuple[soap.Condition, ...] = ()

    @property
    def reached(self) -> bool:
        """Whether every step applied and the goal holds after them."""
        return self.refusal is None and not self.unmet


def follow(model: Compiled, steps: Sequence[PlanStep], state: State | None = None,
           goal: Sequence[soap.Condition] | None = None,
           semantics: Semantics | None = None) -> Followed:
    """Follow `steps` from `state` (the problem's init) while each applies; then check `goal`
    (the problem's)."""
    semantics = semantics or Semantics.of(model)
    state = state if state is not None else State.initial(model.problem)
    for done, step in enumerate(steps):
        after = semantics.step(state, step)
        if isinstance(after, Inapplicable):
            return Followed(state, done, after)
        state = after
    return Followed(state, len(steps), None,
                    state.unmet(model.problem.goal if goal is None else goal))
