"""The spatial meaning of NIST's predicates (seed 4.2.2), as the same formulas kitcomp's own
ontology gives.

- A state relation is an individual of a PositiveStateRelation class with an RCC8Set text
  formula, or of a NegativeStateRelation class linking to the positive relation it negates.
- A predicate links to groups, all of which must hold (Group_1 AND Group_2 ...). A group of a
  PredicateGroupElementOR class links to subgroups, one of which must hold; a PredicateGroupElement
  links to one state relation, applied to its GroupReferenceParameter and GroupTargetParameter.
- Those two parameters name classes: the predicate's first parameter (its Reference), its second
  (its Target), or `SolidObject`, every other object; for a one-parameter predicate, any other
  class names every other object of that class (robot-has-no-endEffector: no EndEffector in
  contact with the robot).

NIST's files name, in some groups, a class that is not a parameter of a two-parameter predicate
(KitTray in endEffector-has-heldObject-kit, copied from the kit tray's predicate; EndEffector in
endEffectorChangingStation-has-endEffectorHolder). Such a class is read as the predicate's other
parameter, with one warning line per group.
"""

from __future__ import annotations

from kitcomp.errors import ModelError, warn
from kitcomp.loaders.graph import local_name
from kitcomp.loaders.nist import vocab as n
from kitcomp.loaders.nist.individuals import Individuals
from kitcomp.loaders.nist.rcc8set import FormulaError, parse_rcc8_set
from kitcomp.loaders.schema import Schema
from kitcomp.model import Domain
from kitcomp.model.spatial import (
    AllOf,
    AnyOf,
    Formula,
    Negation,
    RelationUse,
    Shift,
    SpatialDef,
    SpatialModel,
)

MAX_GROUP_DEPTH = 16


def read_spatial(schema: Schema, domain: Domain) -> SpatialModel:
    """The state relations and the spatial definitions of the domain's predicates."""
    ind = Individuals(schema)
    relations = {iri: _relation(ind, iri) for iri in ind.of_class(n.RELATION)}
    reader = _Groups(ind, relations)
    predicates = []
    for pred in domain.predicates:
        formula = reader.predicate(pred.iri, pred.params)
        if formula is not None:
            predicates.append(SpatialDef(pred.name, formula, pred.comment))
    try:
        return SpatialModel(tuple(sorted(relations.values(), key=lambda d: d.name)),
                            tuple(sorted(predicates, key=lambda d: d.name)))
    except ValueError as e:
        raise ModelError(str(e), schema.graph.source) from None


def _relation(ind: Individuals, iri: str) -> SpatialDef:
    name = local_name(iri)
    if ind.is_a(iri, n.NEGATIVE_RELATION):
        negated = ind.one_linked(iri, n.RELATION, f"state relation {name}")
        return SpatialDef(name, Negation(RelationUse(local_name(negated))))
    text = ind.text(iri, n.RCC8_SET, f"state relation {name}")
    try:
        return SpatialDef(name, parse_rcc8_set(text), text)
    except FormulaError as e:
        raise ModelError(f"state relation {name}: RCC8Set {text!r} cannot be read: {e}",
                         ind.where(iri)) from None


class _Groups:
    """Predicate groups as formulas over the predicate's pair of objects."""

    def __init__(self, ind: Individuals, relations: dict[str, SpatialDef]) -> None:
        self.ind = ind
        self.relations = relations
        self.renames: dict[str, str] = {}

    def predicate(self, iri: str, params: tuple[str, ...]) -> Formula | None:
        groups = self._groups(iri)
        if not groups or not params:
            return None
        self.renames = self._renames(iri, params)
        items = [self.group(g, params, iri, 0) for g in groups]
        return items[0] if len(items) == 1 else AllOf(tuple(items))

    def _groups(self, iri: str) -> list[str]:
        return [o for _, o in self.ind.links(iri)
                if self.ind.is_a(o, n.GROUP) or self.ind.is_a(o, n.GROUP_OR)]

    def group(self, iri: str, params: tuple[str, ...], predicate: str, depth: int) -> Formula:
        if depth > MAX_GROUP_DEPTH:
            raise ModelError("predicate groups nested too deeply (a cycle?)", self.ind.where(iri))
        if self.ind.is_a(iri, n.GROUP_OR):
            subgroups = self._groups(iri)
            if not subgroups:
                raise ModelError("PredicateGroupElementOR has no subgroup", self.ind.where(iri))
            items = [self.group(s, params, predicate, depth + 1) for s in subgroups]
            return items[0] if len(items) == 1 else AnyOf(tuple(items))
        relation = self._relation_of(iri)
        roles = [self._role(iri, prop, params, predicate)
                 for prop in (n.GROUP_REFERENCE, n.GROUP_TARGET)]
        if roles == ["1", "1"] and len(params) == 2:  # both parameters of the same class
            roles = ["1", "2"]
        return _oriented(RelationUse(relation), roles[0], roles[1], self.ind.where(iri))

    def _relation_of(self, iri: str) -> str:
        linked = [o for _, o in self.ind.links(iri) if not self.ind.is_a(o, n.GROUP)
                  and not self.ind.is_a(o, n.GROUP_OR)]
        known = [o for o in linked if o in self.relations]
        if len(known) != 1:
            dangling = [o for o in linked if o not in self.relations]
            detail = f" (<{dangling[0]}> is no state relation)" if dangling else ""
            raise ModelError(f"predicate group links to {len(known)} state relations{detail}; "
                             "exactly 1 is needed", self.ind.where(iri))
        return self.relations[known[0]].name

    def _role(self, iri: str, prop: str, params: tuple[str, ...], predicate: str) -> str:
        """"1" or "2" (the predicate's parameter), or "*Class" (every other object of it)."""
        name = self.ind.text(iri, prop, f"predicate group {local_name(iri)}")
        known = self._known(name, params, iri)
        if known is not None:
            return known
        renamed = self.renames.get(name)
        if renamed is None:
            raise ModelError(f"predicate group names {name}, which is no parameter of "
                             f"{local_name(predicate)} ({', '.join(params)})", self.ind.where(iri))
        warn(f"predicate group names {name}, which is no parameter of {local_name(predicate)} "
             f"({', '.join(params)}); read as {params[int(renamed) - 1]}, the parameter its "
             "groups do not name", self.ind.where(iri))
        return renamed

    def _known(self, name: str, params: tuple[str, ...], iri: str) -> str | None:
        """The role of a class a group names, when it is the predicate's (or every object)."""
        cls = self.ind.kitting_class(name, iri, f"predicate group {local_name(iri)}")
        for i, p in enumerate(params, start=1):
            if name == p:
                return str(i)
        if name == n.ANY_OBJECT or len(params) == 1:
            return f"*{name}"
        schema = self.ind.schema
        related = [str(i) for i, p in enumerate(params, start=1)
                   if schema.is_subclass(cls, self.ind.kitting[p])
                   or schema.is_subclass(self.ind.kitting[p], cls)]
        return related[0] if len(related) == 1 else None

    def _renames(self, iri: str, params: tuple[str, ...]) -> dict[str, str]:
        """Classes a predicate's groups name that are none of its parameters, each read as the
        parameter named beside it in some group is not (NIST's copied groups)."""
        found: dict[str, str] = {}
        for group in self._elements(iri, 0):
            names = [self.ind.text(group, p, f"predicate group {local_name(group)}")
                     for p in (n.GROUP_REFERENCE, n.GROUP_TARGET)]
            roles = [self._known(x, params, group) for x in names]
            if roles.count(None) == 1 and {"1", "2"} & set(roles):
                other = "2" if "1" in roles else "1"
                found.setdefault(names[roles.index(None)], other)
        return found

    def _elements(self, iri: str, depth: int) -> list[str]:
        if depth > MAX_GROUP_DEPTH:
            raise ModelError("predicate groups nested too deeply (a cycle?)", self.ind.where(iri))
        out = []
        for g in self._groups(iri):
            out += self._elements(g, depth + 1) if self.ind.is_a(g, n.GROUP_OR) else [g]
        return out


def _oriented(relation: Formula, first: str, second: str, where: str) -> Formula:
    """`relation` applied to (first, second), as a formula on the predicate's pair (a, b)."""
    if first.startswith("*") and second.startswith("*"):
        raise ModelError("predicate group quantifies both parameters; one must be the "
                         "predicate's", where)
    if first.startswith("*"):
        body = Shift("everyOtherAsFirst", relation, _class(first))
        return body if second == "1" else Shift("converse", body)
    if second.startswith("*"):
        body = Shift("everyOtherAsSecond", relation, _class(second))
        return body if first == "1" else Shift("converse", body)
    if (first, second) == ("2", "1"):
        return Shift("converse", relation)
    return relation


def _class(role: str) -> str:
    """The class a quantifier counts ('' for every object)."""
    name = role[1:]
    return "" if name == n.ANY_OBJECT else name
