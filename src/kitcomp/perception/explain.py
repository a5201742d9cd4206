"""Why a spatial predicate holds or not: a tree of the relations it was decided by, with gaps.

Each node is a typed `Explanation`: the relation (a predicate, an intermediate relation, an axis
test, a connective or a quantifier), whether it held on its pair of objects, the measured detail
of an axis test ("x: DC, gap 0.073 m"), and the nodes it was decided by.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from kitcomp.geometry import RCC8, Direction, describe, gap_1d, gaps_between
from kitcomp.model import spatial
from kitcomp.perception.evaluate import AXIS, Evaluator

MAX_DEPTH = 8


@dataclass(frozen=True)
class Explanation:
    """One node of an explanation tree."""

    relation: str
    holds: bool
    pair: tuple[str, str]
    #: For a named relation: the operator of its formula ("all of", "any of", "not", a test).
    formula: str = ""
    #: For an axis test: the measured relation and gap, e.g. "x: DC, gap 0.073 m".
    actual: str = ""
    direction: str = ""
    gap: float | None = None
    #: For a quantifier: the object that decided it, and how many others were looked at.
    decided_by: str = ""
    others: int | None = None
    note: str = ""
    children: tuple[Explanation, ...] = ()

    def to_json(self) -> dict[str, Any]:
        """`{"relation", "holds", "detail", "children"}`; detail holds the measured values."""
        detail: dict[str, Any] = {"pair": list(self.pair)}
        for key in ("formula", "actual", "direction", "decided_by", "note"):
            if getattr(self, key):
                detail[key] = getattr(self, key)
        if self.gap is not None:
            detail["gap"] = self.gap
        if self.others is not None:
            detail["others"] = self.others
        return {"relation": self.relation, "holds": self.holds, "detail": detail,
                "children": [c.to_json() for c in self.children]}

    def text(self, limit: int = 99) -> str:
        """The tree as indented lines, `limit` levels deep; only what decided each node."""
        return _render(self, 0, None, limit)


def explain(ev: Evaluator, predicate: str, args: tuple[str, ...]) -> Explanation | None:
    """Why spatial `predicate` holds of `args` or not; None when it is not spatial."""
    definition = ev.knowledge.spatial.predicate(predicate)
    if definition is None or not args:
        return None
    f = definition.formula
    a = ev.index_of(args[:1])[0]
    if len(args) == 2:
        b = ev.index_of(args[1:])[0]
    elif spatial.starts_with_quantifier(f):
        b = a
    else:
        row = ev.block(f, np.array([a], dtype=np.intp), ev.every)[0].copy()
        row[a] = False
        witnesses = np.flatnonzero(row)
        if not len(witnesses):
            return _no_witness(ev, predicate, f, a)
        b = int(witnesses[0])
    node = _node(ev, f, a, b, 0)
    name = f"{predicate}: {node.relation}" if node.relation else predicate
    return replace(node, relation=name)


def _no_witness(ev: Evaluator, predicate: str, f: spatial.Formula, a: int) -> Explanation:
    others = [b for b in range(ev.count) if b != a]
    note = f"no other object y makes it hold (checked {len(others)})"
    closest: tuple[Explanation, ...] = ()
    if others:
        row = slice(a, a + 1)
        size = np.abs(gaps_between(ev.lo[row], ev.hi[row], ev.lo, ev.hi)[0]).sum(axis=1)
        b = min(others, key=lambda o: float(size[o]))
        note += f"; closest: {ev.names[b]}"
        closest = (_node(ev, f, a, b, 0),)
    return Explanation(predicate, False, (ev.names[a], ev.names[a]), note=note,
                       children=closest)


def _node(ev: Evaluator, f: spatial.Formula, a: int, b: int, depth: int) -> Explanation:
    base = Explanation(_label(f), ev.value(f, a, b), (ev.names[a], ev.names[b]))
    if isinstance(f, spatial.AxisTest):
        return _axis_node(ev, base, f, a, b)
    if depth > MAX_DEPTH:
        return base
    if isinstance(f, spatial.RelationUse):
        formula = ev.knowledge.spatial.relation(f.name).formula
        node = _named(base, f.name, _node(ev, formula, a, b, depth + 1))
        declared = ev.declared(f.name, a, b)
        if declared is None or ev.geometric(formula, a, b):
            return node
        wins = "the file" if ev.trust == "declared" else "the geometry"
        return replace(node, note=f"declared {declared.kind} {ev.names[b]} by the file; the "
                                  f"geometry says no; {wins} wins")
    if isinstance(f, spatial.AllOf | spatial.AnyOf):
        children = tuple(_node(ev, i, a, b, depth + 1) for i in f.items)
        return _collapse(replace(base, children=children))
    if isinstance(f, spatial.Negation):
        inner = _node(ev, f.item, a, b, depth + 1)
        if inner.actual:
            return replace(inner, relation=f"not {inner.relation}", holds=base.holds)
        return replace(base, children=(inner,))
    assert isinstance(f, spatial.Shift)
    return _shift_node(ev, base, f, a, b, depth)


def _label(f: spatial.Formula) -> str:
    if isinstance(f, spatial.AxisTest | spatial.RelationUse):
        return f.name
    if isinstance(f, spatial.AllOf):
        return "all of"
    if isinstance(f, spatial.AnyOf):
        return "any of"
    if isinstance(f, spatial.Negation):
        return "not"
    assert isinstance(f, spatial.Shift)
    return f"{f.kind} {f.of}" if f.of else f.kind


def _axis_node(ev: Evaluator, base: Explanation, f: spatial.AxisTest, a: int,
               b: int) -> Explanation:
    axis = AXIS[f.axis]
    gap = gap_1d(float(ev.lo[a, axis]), float(ev.hi[a, axis]),
                 float(ev.lo[b, axis]), float(ev.hi[b, axis]))
    one_a, one_b = np.array([a], dtype=np.intp), np.array([b], dtype=np.intp)
    code = RCC8(int(ev.codes_between(one_a, one_b)[0, 0, axis]))
    way = Direction(int(ev.directions_between(one_a, one_b)[0, 0, axis])).name.title()
    return replace(base, actual=describe(axis, code, gap), direction=way, gap=round(gap, 6))


def _named(base: Explanation, name: str, inner: Explanation) -> Explanation:
    """A relation's node: its name, with its formula's operator and children folded in."""
    if inner.actual or inner.relation in ("all of", "any of", "not"):
        return replace(inner, relation=name, formula=inner.relation, holds=base.holds)
    return replace(base, children=(inner,))


def _collapse(node: Explanation) -> Explanation:
    """`X-TPP | X-NTPP: x: DC, gap ...`: one line for a choice among tests of one axis."""
    kids = node.children
    one_axis = len({c.relation.split("-", 1)[0] for c in kids}) == 1
    if len(kids) > 1 and one_axis and all(c.actual and c.pair == node.pair for c in kids):
        join = " | " if node.relation == "any of" else " & "
        first = kids[0]
        return replace(node, relation=join.join(c.relation for c in kids),
                       actual=first.actual, direction=first.direction, gap=first.gap,
                       children=())
    return node


def _shift_node(ev: Evaluator, base: Explanation, f: spatial.Shift, a: int, b: int,
                depth: int) -> Explanation:
    if f.kind == "converse":
        return replace(base, children=(_node(ev, f.body, b, a, depth + 1),))
    first = f.kind.endswith("AsFirst")
    one = np.array([a], dtype=np.intp)
    body = (ev.block(f.body, ev.every, one)[:, 0] if first
            else ev.block(f.body, one, ev.every)[0])
    every = f.kind.startswith("every")
    members = ev.of_class(f.of) if f.of else None
    others = [s for s in range(ev.count) if s not in (a, b)
              and (members is None or bool(members[s]))]
    deciding = [s for s in others if bool(body[s]) != every]
    if not deciding:
        return replace(base, others=len(others))
    s = deciding[0]
    pair = (s, a) if first else (a, s)
    return replace(base, decided_by=ev.names[s], others=len(others),
                   children=(_node(ev, f.body, *pair, depth + 1),))


def _render(node: Explanation, indent: int, parent: tuple[str, str] | None, limit: int) -> str:
    mark = "yes" if node.holds else "NO "
    text = f"{'  ' * indent}{mark} {node.relation}"
    if node.formula and node.actual:
        text += f" ({node.formula})"
    if node.pair != parent:
        text += f"({', '.join(node.pair)})"
    if node.actual:
        text += f": {node.actual}"
        if node.relation.split("-", 1)[-1] in ("Plus", "Minus"):
            text += f", {node.direction}"
    if node.decided_by:
        text += f", decided by {node.decided_by}"
    elif node.others is not None:
        text += f", over all {node.others} other objects"
    if node.note:
        text += f": {node.note}"
    lines = [text]
    if limit > 0:
        conjunction = (node.formula or node.relation) == "all of"
        for child in node.children:
            if not node.holds and child.holds and conjunction:
                continue  # for a failed conjunction, show only what failed
            if node.holds and not child.holds and not conjunction:
                continue  # for a held disjunction, show only what held
            lines.append(_render(child, indent + 1, node.pair, limit - 1))
    return "\n".join(lines)
