"""NIST's SOAP dialect read into the planning domain, as NIST's own generator reads it.

- An action is an individual of a class below ActionBase (take-part ∈ TakePart ⊑ RobotActionBase).
  Its ActionParameterSet individuals give each parameter's class by name and its position; the
  variable is the class name in lower case (?partstray), as in NIST's domain files.
- Its Precondition / Effect individual links to the members, classified by their class:
  a PositivePredicate (the literal), a NegativePredicate (the negation of the positive predicate
  it links to), a FunctionToFunction* or FunctionToDecimal* comparison (comparator from the class
  above, functions `_F1` and `_F2`, or `_F1` and a DecimalNumber), a FunctionOperation (increase /
  decrease of the function it links to by its Value).
- Predicates and functions are shared individuals whose Reference and Target parameters name
  classes; in an action they bind to the parameter of that class.
"""

from __future__ import annotations

from kitcomp.errors import ModelError
from kitcomp.loaders.graph import local_name
from kitcomp.loaders.nist import vocab as n
from kitcomp.loaders.nist.individuals import Individuals
from kitcomp.loaders.schema import Schema
from kitcomp.loaders.vocab import NAMED_INDIVIDUAL
from kitcomp.model import soap
from kitcomp.model.numbers import Number, number_text

DEFAULT_NAME = "kitting-domain"


def read_domain(schema: Schema) -> soap.Domain:
    """The domain of NIST's SOAP individuals in `schema`'s graph."""
    ind = Individuals(schema)
    actions = [_Action(ind, iri).read() for iri in ind.of_class(n.ACTION)]
    if not actions:
        raise ModelError("no individual of a class below ActionBase; nothing to plan with",
                         schema.graph.source)
    predicates = [predicate_def(ind, p) for p in ind.of_class(n.POSITIVE)]
    functions = [function_def(ind, f) for f in ind.of_class(n.FUNCTION)]
    _unique([a.name for a in actions], "action", schema)
    _unique([p.name for p in predicates], "predicate", schema)
    _unique([f.name for f in functions], "function", schema)
    used = {t for p in predicates for t in p.params} | {t for f in functions for t in f.params}
    used |= {p.type for a in actions for p in a.parameters}
    iris = {ind.kitting[t] for t in used}
    types = {a for t in iris for a in schema.ancestors(t)}
    domains = ind.of_class(n.DOMAIN)
    return soap.Domain(
        name=local_name(domains[0]) if len(domains) == 1 else DEFAULT_NAME,
        types=tuple(sorted((schema.kitting_class(t) for t in types), key=lambda c: c.name)),
        predicates=tuple(sorted(predicates, key=lambda p: p.name)),
        functions=tuple(sorted(functions, key=lambda f: f.name)),
        actions=tuple(sorted(actions, key=lambda a: a.name)),
    )


def _unique(names: list[str], what: str, schema: Schema) -> None:
    repeated = sorted({x for x in names if names.count(x) > 1})
    if repeated:
        raise ModelError(f"two {what}s are named {repeated[0]}", schema.graph.source)


def parameter_types(ind: Individuals, iri: str, reference: str, target: str,
                    what: str) -> tuple[str, ...]:
    """The class names of a predicate's or function's Reference (1st) and Target (2nd)."""
    names = []
    for prop in (reference, target):
        values = ind.texts(iri, prop)
        if len(values) > 1:
            raise ModelError(f"{what}: {len(values)} {local_name(prop)} values; at most 1",
                             ind.where(iri))
        names += values
    if ind.texts(iri, target) and not ind.texts(iri, reference):
        raise ModelError(f"{what}: a TargetParameter without a ReferenceParameter",
                         ind.where(iri))
    for name in names:
        ind.kitting_class(name, iri, what)
    return tuple(names)


def predicate_def(ind: Individuals, iri: str) -> soap.PredicateDef:
    """A PositivePredicate individual as a predicate kind."""
    name = local_name(iri)
    params = parameter_types(ind, iri, n.PREDICATE_REFERENCE, n.PREDICATE_TARGET,
                             f"predicate {name}")
    return soap.PredicateDef(name, params, iri, ind.description(iri, n.PREDICATE_DESCRIPTION))


def function_def(ind: Individuals, iri: str) -> soap.FunctionDef:
    """A Function individual as a function kind (NIST's part-found-flag has no parameter)."""
    name = local_name(iri)
    params = parameter_types(ind, iri, n.FUNCTION_REFERENCE, n.FUNCTION_TARGET,
                             f"function {name}")
    return soap.FunctionDef(name, params, iri, ind.description(iri, n.FUNCTION_DESCRIPTION))


class _Action:
    """One action individual, read."""

    def __init__(self, ind: Individuals, iri: str) -> None:
        self.ind = ind
        self.iri = iri
        self.name = local_name(iri)
        self.what = f"action {self.name}"

    def read(self) -> soap.Action:
        params = self.parameters()
        self.variables = {p.type: p.name for p in params}
        pre = self.ind.one_linked(self.iri, n.PRECONDITION, self.what)
        eff = self.ind.one_linked(self.iri, n.EFFECT, self.what)
        conditions = [self.condition(m) for _, m in self.ind.links(pre)]
        effects = [self.effect(m) for _, m in self.ind.links(eff)]
        try:
            return soap.Action(self.name, params,
                               tuple(sorted(set(conditions), key=soap.condition_key)),
                               tuple(sorted(set(effects), key=soap.effect_key)),
                               iri=self.iri, comment=self.ind.description(self.iri))
        except ValueError as e:
            raise ModelError(str(e), self.ind.where(self.iri)) from None

    def parameters(self) -> tuple[soap.Parameter, ...]:
        sets = self.ind.linked(self.iri, n.PARAMETER_SET)
        if not sets:
            raise ModelError(f"{self.what} has no ActionParameterSet; its parameters are "
                             "needed", self.ind.where(self.iri))
        placed: dict[int, str] = {}
        for s in sets:
            cls = self.ind.text(s, n.PARAMETER_CLASS, "ActionParameterSet")
            self.ind.kitting_class(cls, s, f"parameter of {self.what}")
            position = self.ind.number(s, n.PARAMETER_POSITION, "ActionParameterSet")
            if position != int(position) or position < 1 or int(position) in placed:
                raise ModelError(f"ActionParameterPosition {number_text(position)} is not a new "
                                 "whole number ≥ 1", self.ind.where(s))
            placed[int(position)] = cls
        types = [placed[k] for k in sorted(placed)]
        repeated = sorted({t for t in types if types.count(t) > 1})
        if repeated:
            raise ModelError(f"{self.what} has two parameters of class {repeated[0]}; NIST's "
                             "dialect binds predicates to parameters by class, so each class "
                             "may appear once", self.ind.where(self.iri))
        return tuple(soap.Parameter(t.lower(), t) for t in types)

    def bind(self, types: tuple[str, ...], iri: str) -> tuple[str, ...]:
        """The action's variables for the classes a predicate or function names."""
        args = []
        for t in types:
            var = self.variables.get(t)
            if var is None:
                below = [v for c, v in self.variables.items()
                         if self.ind.schema.is_subclass(self.ind.kitting[c], self.ind.kitting[t])]
                if len(below) != 1:
                    raise ModelError(f"{self.what} uses {local_name(iri)}, which needs a {t}; "
                                     f"the action has {len(below) or 'no'} parameter(s) of that "
                                     "class", self.ind.where(self.iri))
                var = below[0]
            args.append(var)
        return tuple(args)

    def atom(self, predicate: str) -> soap.Atom:
        params = parameter_types(self.ind, predicate, n.PREDICATE_REFERENCE, n.PREDICATE_TARGET,
                                 f"predicate {local_name(predicate)}")
        return soap.Atom(local_name(predicate), self.bind(params, predicate))

    def term(self, function: str) -> soap.FunctionTerm:
        params = parameter_types(self.ind, function, n.FUNCTION_REFERENCE, n.FUNCTION_TARGET,
                                 f"function {local_name(function)}")
        return soap.FunctionTerm(local_name(function), self.bind(params, function))

    def literal(self, member: str) -> soap.Literal | None:
        if self.ind.is_a(member, n.POSITIVE):
            return soap.Literal(self.atom(member), True)
        if self.ind.is_a(member, n.NEGATIVE):
            positive = self.ind.one_linked(member, n.POSITIVE, "NegativePredicate")
            return soap.Literal(self.atom(positive), False)
        return None

    def condition(self, member: str) -> soap.Condition:
        found = self.literal(member)
        if found is not None:
            return found
        if self.ind.is_a(member, n.TO_FUNCTION) or self.ind.is_a(member, n.TO_DECIMAL):
            return self.comparison(member)
        raise self._unknown(member, "a Precondition holds predicates and FunctionBool "
                                    "comparisons")

    def effect(self, member: str) -> soap.EffectItem:
        found = self.literal(member)
        if found is not None:
            return found
        if self.ind.is_a(member, n.OPERATION):
            update = self.ind.text(member, n.OPERATION_EXPRESSION, "FunctionOperation")
            if update not in soap.UPDATES:
                raise ModelError(f"FunctionOperation Expression {update!r} is not one of "
                                 f"{', '.join(soap.UPDATES)}", self.ind.where(member))
            value = self.ind.number(member, n.OPERATION_VALUE, "FunctionOperation")
            function = self.ind.one_linked(member, n.FUNCTION, "FunctionOperation")
            return soap.NumericEffect(update, self.term(function), value)
        raise self._unknown(member, "an Effect holds predicates and FunctionOperations")

    def comparison(self, member: str) -> soap.Comparison:
        comparator = self._comparator(member)
        sides = {local_name(p)[-3:]: o for p, o in self.ind.links(member)
                 if self.ind.is_a(o, n.FUNCTION)}
        first = sides.get(n.FIRST_FUNCTION)
        if first is None:
            raise ModelError("comparison has no function F1", self.ind.where(member))
        if self.ind.is_a(member, n.TO_DECIMAL):
            right: soap.FunctionTerm | Number = self.ind.number(member, n.DECIMAL, "comparison")
        else:
            second = sides.get(n.SECOND_FUNCTION)
            if second is None:
                raise ModelError("FunctionToFunction comparison has no function F2",
                                 self.ind.where(member))
            right = self.term(second)
        return soap.Comparison(comparator, self.term(first), right)

    def _comparator(self, member: str) -> str:
        found = {op for t in self.ind.graph.types(member)
                 for c in self.ind.schema.ancestors(t) for iri, op in n.COMPARATORS.items()
                 if c == iri}
        if len(found) != 1:
            raise ModelError(f"comparison's class tells {len(found)} comparators; it must be "
                             "below one FunctionToFunction*/FunctionToDecimal* class (Less, "
                             "Equal, ...)", self.ind.where(member))
        return found.pop()

    def _unknown(self, member: str, rule: str) -> ModelError:
        classes = ", ".join(local_name(t) for t in sorted(self.ind.graph.types(member))
                            if t != NAMED_INDIVIDUAL) or "no class"
        return ModelError(f"{self.what} links to <{member}> ({classes}); {rule}",
                          self.ind.where(self.iri))
