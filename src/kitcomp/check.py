"""Predicate evaluation on a scene snapshot (seed 4.2.2), with explanations.

RCC8 relations and directions are computed once for every pair of objects (kitcomp.geometry);
each formula of the ontology then becomes an N-by-N truth table: an axis test compares codes, And /
Or / Not combine tables, `converse` transposes, and the quantifiers count over the other objects.
Intermediate relations are computed once per scene and shared by every predicate that uses them.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from kitcomp.errors import ModelError
from kitcomp.geometry import (
    RCC8,
    Axis,
    Direction,
    bounds_arrays,
    describe,
    directions,
    gap_1d,
    gaps_between,
)
from kitcomp.geometry import relations as rcc8_relations
from kitcomp.model.fmea import FailureMode
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.problem import Compiled, Problem
from kitcomp.model.scene import Scene
from kitcomp.model.soap import Atom, Literal
from kitcomp.model.spatial import (
    AllOf,
    AnyOf,
    AxisTest,
    Formula,
    Negation,
    RelationUse,
    Shift,
    starts_with_quantifier,
)

Table = NDArray[np.bool_]
Counts = dict[str, int]
_AXIS = {"x": Axis.X, "y": Axis.Y, "z": Axis.Z}


@dataclass(frozen=True)
class Check:
    """One checked literal: whether it holds in the scene, and why."""

    predicate: str
    args: tuple[str, ...]
    expected: bool
    holds: bool | None
    spatial: bool
    explanation: str = ""
    detail: dict[str, Any] = field(default_factory=dict, compare=False)

    @property
    def ok(self) -> bool:
        """True when the scene shows what was expected (non-spatial checks count as ok)."""
        return self.holds is None or self.holds == self.expected

    def to_json(self) -> dict[str, Any]:
        """The JSON form used by `kitcomp check-predicates --json`."""
        out: dict[str, Any] = {
            "predicate": self.predicate, "args": list(self.args), "holds": self.holds,
            "expected": self.expected, "spatial": self.spatial, "ok": self.ok,
            "explanation": self.explanation,
        }
        if self.detail:
            out["detail"] = self.detail
        return out


class Evaluator:
    """Truth tables of the spatial formulas over one scene."""

    def __init__(self, knowledge: Knowledge, scene: Scene) -> None:
        self.knowledge = knowledge
        self.scene = scene
        self.names = scene.names
        lo, hi = bounds_arrays(scene)
        self.codes = rcc8_relations(lo, hi, scene.tolerance)
        self.dirs = directions(lo, hi, scene.tolerance)
        self._lo, self._hi = lo, hi
        self._tables: dict[Formula, Table] = {}
        self._off_diagonal = ~np.eye(len(self.names), dtype=bool)

    # --------------------------------------------------------------- tables
    def table(self, formula: Formula) -> Table:
        """The N-by-N truth table of `formula` over every ordered pair of objects.

        Computed once per scene for each (sub)formula, so a relation shared by many predicates,
        or a predicate asked of many bindings, costs one table.
        """
        known = self._tables.get(formula)
        if known is None:
            known = self._compute(formula)
            known.setflags(write=False)
            self._tables[formula] = known
        return known

    def _compute(self, formula: Formula) -> Table:
        if isinstance(formula, AxisTest):
            return self._axis_table(formula)
        if isinstance(formula, RelationUse):
            return self.relation_table(formula.name)
        if isinstance(formula, AllOf):
            return np.asarray(np.logical_and.reduce([self.table(i) for i in formula.items]))
        if isinstance(formula, AnyOf):
            return np.asarray(np.logical_or.reduce([self.table(i) for i in formula.items]))
        if isinstance(formula, Negation):
            return ~self.table(formula.item)
        return self._shift_table(formula)

    def relation_table(self, name: str) -> Table:
        """The truth table of intermediate relation `name`."""
        return self.table(self.knowledge.spatial.relation(name).formula)

    def _axis_table(self, test: AxisTest) -> Table:
        axis = _AXIS[test.axis]
        if test.relation in ("Plus", "Minus"):
            wanted = Direction.PLUS if test.relation == "Plus" else Direction.MINUS
            return np.asarray(self.dirs[:, :, axis] == wanted)
        return np.asarray(self.codes[:, :, axis] == RCC8[test.relation])

    def _shift_table(self, shift: Shift) -> Table:
        body = self.table(shift.body)
        if shift.kind == "converse":
            return np.ascontiguousarray(body.T)
        # F evaluated on (s, a) for every other s: column a of `body`; on (a, s): row a.
        per_a = body.T if shift.kind.endswith("AsFirst") else body  # per_a[a, s] = F(.., ..)
        every = shift.kind.startswith("every")
        counted = (~per_a if every else per_a) & self._off_diagonal  # excludes s == a
        total = counted.sum(axis=1)  # over s != a
        # exclude s == b as well: subtract per_a[a, b] where b != a
        result_count = total[:, None] - counted
        return np.asarray(result_count == 0) if every else np.asarray(result_count > 0)

    # --------------------------------------------------------------- predicates
    def holds(self, predicate: str, args: tuple[str, ...]) -> bool | None:
        """Whether spatial predicate `predicate` holds of `args` (None: not spatial)."""
        definition = self.knowledge.spatial.predicate(predicate)
        if definition is None or not args:
            return None
        table = self.table(definition.formula)
        index = [self.scene.index(a) for a in args]
        if len(index) == 2:
            return bool(table[index[0], index[1]])
        if starts_with_quantifier(definition.formula):
            return bool(table[index[0], index[0]])
        return bool(np.any(table[index[0]] & self._off_diagonal[index[0]]))

    # --------------------------------------------------------------- explanations
    def explain(self, predicate: str, args: tuple[str, ...]) -> tuple[str, dict[str, Any]]:
        """Text and a JSON tree saying which relations held or failed, with gaps."""
        definition = self.knowledge.spatial.predicate(predicate)
        if definition is None or not args:
            return "not spatial: the scene cannot show it", {}
        a = self.scene.index(args[0])
        if len(args) == 2:
            pairs = [(a, self.scene.index(args[1]))]
        elif starts_with_quantifier(definition.formula):
            pairs = [(a, a)]
        else:
            table = self.table(definition.formula)
            witnesses = [b for b in range(len(self.names)) if b != a and table[a, b]]
            if witnesses:
                pairs = [(a, witnesses[0])]
            else:
                text = (f"no other object y makes it hold (checked {len(self.names) - 1}); "
                        "closest: " + self._closest(definition.formula, a))
                return text, {"holds": False, "witness": None}
        tree = self._explain(definition.formula, *pairs[0], depth=0)
        tree["name"] = f"{predicate}: {tree['name']}" if tree["name"] else predicate
        return _render(tree), tree

    def _closest(self, formula: Formula, a: int) -> str:
        others = [b for b in range(len(self.names)) if b != a]
        if not others:
            return "(no other object)"
        row = slice(a, a + 1)
        gaps_a = np.abs(gaps_between(self._lo[row], self._hi[row], self._lo, self._hi)[0]).sum(
            axis=1)
        b = min(others, key=lambda o: gaps_a[o])
        return _render(self._explain(formula, a, b, depth=0))

    def _explain(self, f: Formula, a: int, b: int, depth: int) -> dict[str, Any]:
        value = bool(self.table(f)[a, b])
        node: dict[str, Any] = {"holds": value, "pair": [self.names[a], self.names[b]]}
        if isinstance(f, AxisTest):
            node.update(self._axis_node(f, a, b))
        elif depth > 8:
            node["name"] = _label(f)
        elif isinstance(f, RelationUse):
            inner = self._explain(self.knowledge.spatial.relation(f.name).formula, a, b,
                                  depth + 1)
            node.update(_named(f.name, inner))
        elif isinstance(f, AllOf | AnyOf):
            node["name"] = "all of" if isinstance(f, AllOf) else "any of"
            node["because"] = [self._explain(i, a, b, depth + 1) for i in f.items]
            _collapse_axis_tests(node)
        elif isinstance(f, Negation):
            inner = self._explain(f.item, a, b, depth + 1)
            if "actual" in inner:
                node.update({k: inner[k] for k in ("actual", "direction", "gap")})
                node["name"] = f"not {inner['name']}"
            else:
                node["name"] = "not"
                node["because"] = [inner]
        else:
            node.update(self._shift_node(f, a, b, depth))
        return node

    def _axis_node(self, f: AxisTest, a: int, b: int) -> dict[str, Any]:
        axis = _AXIS[f.axis]
        gap = gap_1d(float(self._lo[a, axis]), float(self._hi[a, axis]),
                     float(self._lo[b, axis]), float(self._hi[b, axis]))
        actual = describe(axis, RCC8(int(self.codes[a, b, axis])), gap)
        direction = Direction(int(self.dirs[a, b, axis])).name.title()
        return {"name": f.name, "actual": actual, "direction": direction, "gap": round(gap, 6)}

    def _shift_node(self, f: Shift, a: int, b: int, depth: int) -> dict[str, Any]:
        node: dict[str, Any] = {"name": f.kind}
        body = self.table(f.body)
        if f.kind == "converse":
            node["because"] = [self._explain(f.body, b, a, depth + 1)]
            return node
        first = f.kind.endswith("AsFirst")
        others = [s for s in range(len(self.names)) if s not in (a, b)]
        values = {s: bool(body[s, a] if first else body[a, s]) for s in others}
        every = f.kind.startswith("every")
        deciding = [s for s, ok in values.items() if ok != every]
        node["others"] = len(others)
        if deciding:
            s = deciding[0]
            pair = (s, a) if first else (a, s)
            node["decided_by"] = self.names[s]
            node["because"] = [self._explain(f.body, *pair, depth + 1)]
        return node


def _named(name: str, inner: dict[str, Any]) -> dict[str, Any]:
    """A relation's node: its name, with its formula's operator and children folded in."""
    folded = {k: v for k, v in inner.items() if k not in ("holds", "pair", "name")}
    if "actual" in inner or inner.get("name") in ("all of", "any of", "not"):
        folded["name"] = name
        folded["formula"] = inner["name"]
        return folded
    return {"name": name, "because": [inner]}


def _collapse_axis_tests(node: dict[str, Any]) -> None:
    """`X-TPP | X-NTPP: x: DC, gap ...`: one line for a choice among tests of one axis."""
    children = node["because"]
    if len(children) > 1 and all("actual" in c and c["pair"] == node["pair"] for c in children):
        axes = {c["name"].split("-", 1)[0] for c in children}
        if len(axes) == 1:
            join = " | " if node["name"] == "any of" else " & "
            node["name"] = join.join(c["name"] for c in children)
            node.update({k: children[0][k] for k in ("actual", "direction", "gap")})
            del node["because"]


def _label(f: Formula) -> str:
    if isinstance(f, AxisTest | RelationUse):
        return f.name
    return type(f).__name__


def _render(node: dict[str, Any], indent: int = 0, parent_pair: list[str] | None = None,
            limit: int = 99) -> str:
    mark = "yes" if node["holds"] else "NO "
    text = f"{'  ' * indent}{mark} {node['name']}"
    if "formula" in node and "actual" in node:
        text += f" ({node['formula']})"
    if node["pair"] != parent_pair:
        text += f"({', '.join(node['pair'])})"
    if "actual" in node:
        text += f": {node['actual']}"
        if node["name"].split("-", 1)[-1] in ("Plus", "Minus"):
            text += f", {node['direction']}"
    if "decided_by" in node:
        text += f", decided by {node['decided_by']}"
    elif "others" in node:
        text += f", over all {node['others']} other objects"
    lines = [text]
    if limit > 0:
        for child in node.get("because", []):
            conjunction = node.get("formula", node["name"]) == "all of"
            if not node["holds"] and child["holds"] and conjunction:
                continue  # for a failed conjunction, show only what failed
            if node["holds"] and not child["holds"] and not conjunction:
                continue  # for a held disjunction, show only what held
            lines.append(_render(child, indent + 1, node["pair"], limit - 1))
    return "\n".join(lines)


def explanation_text(tree: dict[str, Any], limit: int = 99) -> str:
    """The text form of an explanation tree, `limit` levels deep."""
    return _render(tree, limit=limit)


def check_literal(ev: Evaluator, lit: Literal, explain: bool) -> Check:
    """Evaluate one literal of a precondition, effect or query."""
    atom = lit.atom
    _require_objects(ev, atom)
    if isinstance(lit, Unobservable):
        return Check(atom.predicate, atom.args, lit.positive, None, False,
                     "bookkeeping of the plan: no snapshot can show it")
    value = ev.holds(atom.predicate, atom.args)
    if value is None:
        return Check(atom.predicate, atom.args, lit.positive, None, False,
                     "not spatial: the scene cannot show it")
    text, tree = ev.explain(atom.predicate, atom.args) if explain else ("", {})
    return Check(atom.predicate, atom.args, lit.positive, value, True, text, tree)


def _require_objects(ev: Evaluator, atom: Atom) -> None:
    known = set(ev.names)
    missing = [a for a in atom.args if a not in known]
    if missing:
        raise ModelError(f"{', '.join(missing)} not in the scene, needed by ({atom.predicate} "
                         f"{' '.join(atom.args)})", ev.scene.source)


def all_bindings(ev: Evaluator) -> list[Literal]:
    """Every spatial predicate applied to every scene object of the right classes."""
    k = ev.knowledge
    out: list[Literal] = []
    for definition in k.spatial.predicates:
        pred = k.domain.predicate(definition.name) if _declared(k, definition.name) else None
        if pred is None or not pred.params:
            continue
        candidates = [[o.name for o in ev.scene.objects if k.is_subclass(o.cls, t)]
                      for t in pred.params]
        if len(candidates) == 1:
            out += [Literal(Atom(pred.name, (x,))) for x in candidates[0]]
        else:
            out += [Literal(Atom(pred.name, (x, y)))
                    for x in candidates[0] for y in candidates[1] if x != y]
    return out


def _declared(k: Knowledge, name: str) -> bool:
    return any(p.name == name for p in k.domain.predicates)


def parse_atom(text: str) -> Atom:
    """`name arg ...` or `(name arg ...)` as an atom."""
    words = text.replace("(", " ").replace(")", " ").split()
    if not words:
        raise ModelError(f"empty predicate or action: {text!r}")
    return Atom(words[0], tuple(words[1:]))


def action_literals(knowledge: Knowledge, text: str, phase: str) -> list[Literal]:
    """The precondition (phase "pre") or effect ("post") literals of a ground action.

    Literals the ontology marks as not observable (bookkeeping) come back as `Unobservable`.
    """
    call = parse_atom(text)
    names = [a.name for a in knowledge.domain.actions]
    if call.predicate not in names:
        raise ModelError(f"unknown action {call.predicate!r}; the domain has {', '.join(names)}")
    action = knowledge.domain.action(call.predicate)
    if len(call.args) != len(action.parameters):
        params = " ".join(f"?{p.name}" for p in action.parameters)
        raise ModelError(f"{action.name} takes {len(action.parameters)} arguments "
                         f"({params}), not {len(call.args)}")
    binding = {p.name: a for p, a in zip(action.parameters, call.args, strict=True)}
    items = action.precondition if phase == "pre" else action.effect
    hidden = set(action.unobservable)
    return [(Unobservable if i in hidden else Literal)(
                Atom(i.atom.predicate, tuple(binding[v] for v in i.atom.args)), i.positive)
            for i in items if isinstance(i, Literal)]


@dataclass(frozen=True, order=True)
class Unobservable(Literal):
    """A literal the ontology marks as bookkeeping: reported, never evaluated on a scene."""


def check_types(ev: Evaluator, literals: list[Literal]) -> None:
    """Every argument is a scene object of a class the predicate accepts."""
    k = ev.knowledge
    for lit in literals:
        _require_objects(ev, lit.atom)
        declared = [p for p in k.domain.predicates if p.name == lit.atom.predicate]
        if not declared:
            raise ModelError(f"unknown predicate {lit.atom.predicate!r}")
        params = declared[0].params
        if len(params) != len(lit.atom.args):
            raise ModelError(f"{lit.atom.predicate} takes {len(params)} arguments, "
                             f"not {len(lit.atom.args)}")
        for arg, wanted in zip(lit.atom.args, params, strict=True):
            cls = ev.scene.get(arg).cls
            if not k.is_subclass(cls, wanted):
                raise ModelError(f"{arg} is a {cls} in the scene, not a {wanted} as "
                                 f"{lit.atom.predicate} needs", ev.scene.source)


def run_checks(ev: Evaluator, literals: list[Literal], explain: bool) -> list[Check]:
    """Check every literal (after checking names and classes)."""
    check_types(ev, literals)
    return [check_literal(ev, lit, explain) for lit in literals]


def observe(problem: Problem, atoms: Iterable[Atom], ev: Evaluator) -> tuple[set[Atom], Counts]:
    """`atoms` with their spatial facts replaced by what holds in the scene.

    Non-spatial facts stay, and so do spatial facts about objects the scene does not show.
    """
    atoms = set(atoms)
    spatial = {d.name for d in ev.knowledge.spatial.predicates}
    in_scene = set(ev.names)
    types = {o.name: o.type for o in problem.objects}
    derived: set[Atom] = set()
    for lit in all_bindings(ev):
        atom = lit.atom
        if not all(a in types for a in atom.args):
            continue
        pred = ev.knowledge.domain.predicate(atom.predicate)
        if all(ev.knowledge.domain.is_subtype(types[a], t)
               for a, t in zip(atom.args, pred.params, strict=True)) and ev.holds(
                   atom.predicate, atom.args):
            derived.add(atom)
    kept = {a for a in atoms if a.predicate not in spatial or not set(a.args) <= in_scene}
    counts = {"from_scene": len(derived), "kept": len(kept),
              "dropped": len({a for a in atoms if a not in kept} - derived),
              "added": len(derived - atoms)}
    return kept | derived, counts


def init_from_scene(compiled: Compiled, ev: Evaluator) -> tuple[Compiled, Counts]:
    """The problem with its spatial init facts derived from the scene (seed: re-plan from what
    the sensors see). Non-spatial facts and numeric values stay as the init file gives them, and
    so do spatial facts about objects the scene does not show."""
    problem = compiled.problem
    atoms, counts = observe(problem, problem.init, ev)
    return Compiled(compiled.domain, replace(problem, init=tuple(sorted(atoms)))), counts


@dataclass(frozen=True)
class Diagnosis:
    """A failure mode that the failed checks reveal, with its remedy bound to the action."""

    mode: FailureMode
    remedy: tuple[Atom, ...]

    def to_json(self) -> dict[str, Any]:
        """The JSON form used by `kitcomp check-predicates --json`."""
        m = self.mode
        return {
            "name": m.name, "function": m.action, "phase": m.phase,
            "description": m.description, "causes": list(m.causes), "effects": list(m.effects),
            "severity": m.severity, "occurrence": m.occurrence, "detection": m.detection,
            "rpn": m.rpn,
            "remedy": [" ".join((s.predicate, *s.args)) for s in self.remedy] or None,
        }


def diagnose(knowledge: Knowledge, action_text: str, phase: str,
             checks: list[Check]) -> list[Diagnosis]:
    """The failure modes of the action whose revealing literals all failed.

    When one revealed mode's literals include another's, only the more specific one is kept
    (a tray still held explains "not on the table" better than "dropped" does).
    """
    call = parse_atom(action_text)
    action = knowledge.domain.action(call.predicate)
    binding = {p.name: a for p, a in zip(action.parameters, call.args, strict=True)}
    failed = {(c.predicate, c.args, c.expected) for c in checks if not c.ok}
    matched: list[tuple[FailureMode, frozenset[tuple[str, tuple[str, ...], bool]]]] = []
    for mode in knowledge.failure_modes_of(action.name, phase):
        ground = frozenset(
            (lit.atom.predicate, tuple(binding[a] for a in lit.atom.args), lit.positive)
            for lit in mode.revealed_by)
        if ground and ground <= failed:
            matched.append((mode, ground))
    kept = [m for m, g in matched if not any(g < other for _, other in matched)]
    kept.sort(key=lambda m: (-m.rpn, m.name))
    return [Diagnosis(m, m.bound_remedy(binding)) for m in kept]
