"""A symbolic planning state: the atoms that are true and the values of numeric terms.

A state is a value: it never changes. `child` makes the state a step leads to, and shares its
parent's facts instead of copying them, so following a plan of 30,000 steps costs what its
steps change, not 30,000 copies of the state. The family of states made from one another keeps
one set of atoms and one dict of values, holding the facts of the state last looked at; every
other state of the family keeps only how it differs from a neighbour one step nearer to that one.
Looking at another state first moves the facts to it, undoing and redoing the differences on the
way (Baker's "rerooting" of persistent arrays). Following a plan, each state is looked at right
after its parent, so every look is a dict lookup and every step costs only its own changes; going
back to an earlier state (a trial that did not work) costs the changes made since.

States of one family are not to be used from two threads at once.

The step semantics over states (which steps apply, and what they do) is kitcomp.model.semantics.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from kitcomp.model.numbers import Number, exact, number_text
from kitcomp.model.problem import Problem
from kitcomp.model.soap import Atom, Comparison, Condition, FunctionTerm, Literal, Numeric


def compare(comparator: str, left: Number | float, right: Number | float) -> bool:
    """`left comparator right` for the PDDL comparators, exactly (a float compares with a
    fraction exactly too)."""
    if comparator == "<":
        return left < right
    if comparator == "<=":
        return left <= right
    if comparator == "=":
        return left == right
    if comparator == ">=":
        return left >= right
    return left > right


class _Facts:
    """The one mutable set of atoms and dict of values of a family of states."""

    __slots__ = ("atoms", "values")

    def __init__(self, atoms: set[Atom], values: dict[FunctionTerm, Number]) -> None:
        self.atoms, self.values = atoms, values

    def change(self, atoms: Mapping[Atom, bool], values: Mapping[FunctionTerm, Number | None]
               ) -> tuple[dict[Atom, bool], dict[FunctionTerm, Number | None]]:
        """Make the changes (an atom true or false, a value set or undefined: None); what undoes
        them."""
        have, known = self.atoms, self.values
        undo_atoms: dict[Atom, bool] = {}
        for atom, true in atoms.items():  # each atom once: its old truth, then the new one
            undo_atoms[atom] = atom in have
            if true:
                have.add(atom)
            else:
                have.discard(atom)
        undo_values: dict[FunctionTerm, Number | None] = {}
        for term, value in values.items():
            undo_values[term] = known.get(term)
            if value is None:
                known.pop(term, None)
            else:
                known[term] = value
        return undo_atoms, undo_values


class State:
    """True atoms and the values of numeric terms (a value not there is undefined)."""

    __slots__ = ("_atoms", "_facts", "_toward", "_values")

    def __init__(self, atoms: Iterable[Atom] = (),
                 values: Mapping[FunctionTerm, Number] | None = None) -> None:
        self._facts: _Facts | None = _Facts(
            set(atoms), {t: exact(v) for t, v in (values or {}).items()})
        self._toward: State | None = None
        self._atoms: dict[Atom, bool] = {}
        self._values: dict[FunctionTerm, Number | None] = {}

    @classmethod
    def initial(cls, problem: Problem) -> State:
        """The init of `problem`."""
        return cls(problem.init, dict(problem.values))

    # ------------------------------------------------------------------ the facts
    def _here(self) -> _Facts:
        """The family's facts, moved to this state (see the module's docstring)."""
        if self._facts is not None:
            return self._facts
        path: list[State] = []
        node = self
        while node._facts is None:
            path.append(node)
            assert node._toward is not None
            node = node._toward
        facts = node._facts
        for child in reversed(path):  # move the facts from `node` to its neighbour `child`
            undo_atoms, undo_values = facts.change(child._atoms, child._values)
            node._facts, node._toward = None, child
            node._atoms, node._values = undo_atoms, undo_values
            child._facts, child._toward, child._atoms, child._values = facts, None, {}, {}
            node = child
        return facts

    def child(self, added: Iterable[Atom] = (), deleted: Iterable[Atom] = (),
              values: Mapping[FunctionTerm, Number | None] | None = None) -> State:
        """This state with `deleted` false, then `added` true (an atom in both is true), and
        `values` set (None: undefined). It shares this state's facts."""
        self._here()
        changes = dict.fromkeys(deleted, False)
        changes.update(dict.fromkeys(added, True))
        new = State.__new__(State)
        new._facts, new._toward = None, self
        new._atoms, new._values = changes, dict(values or {})
        new._here()
        return new

    def holds(self, atom: Atom) -> bool:
        """Whether `atom` is true."""
        return atom in self._here().atoms

    def value(self, term: FunctionTerm) -> Number | None:
        """The value of `term`, None when it is undefined."""
        return self._here().values.get(term)

    def side(self, side: Numeric) -> Number | None:
        """The value of a comparison side: a constant, or a term's value."""
        return self.value(side) if isinstance(side, FunctionTerm) else side

    def satisfies(self, c: Condition) -> bool:
        """Whether the ground condition holds; a comparison on an undefined value does not."""
        if isinstance(c, Literal):
            return (c.atom in self._here().atoms) == c.positive
        left, right = self.side(c.left), self.side(c.right)
        return left is not None and right is not None and compare(c.comparator, left, right)

    def unmet(self, conditions: Iterable[Condition]) -> tuple[Condition, ...]:
        """The ground conditions that do not hold, in order."""
        return tuple(c for c in conditions if not self.satisfies(c))

    def seen(self, c: Condition) -> str:
        """A ground condition as text; a comparison with the values its terms have."""
        return c.seen_text(self.value) if isinstance(c, Comparison) else c.text()

    @property
    def atoms(self) -> frozenset[Atom]:
        """The true atoms (a copy: it takes time in the size of the state)."""
        return frozenset(self._here().atoms)

    @property
    def values(self) -> dict[FunctionTerm, Number]:
        """The defined values (a copy: it takes time in the size of the state)."""
        return dict(self._here().values)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, State):
            return NotImplemented
        return self.atoms == other.atoms and self.values == other.values

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        facts = self._here()
        return f"State({len(facts.atoms)} atoms, {len(facts.values)} values)"

    # ------------------------------------------------------------------ JSON
    def to_json(self) -> dict[str, Any]:
        """Sorted lists: atoms as [predicate, args...], values as [function, args..., value]; a
        value is a JSON number when whole, else its exact decimal as a string ("0.3")."""
        return {"atoms": sorted([a.predicate, *a.args] for a in self._here().atoms),
                "values": self.values_json()}

    def values_json(self) -> list[list[Any]]:
        """The values as `to_json` writes them: sorted [function, args..., value] lists."""
        return [[t.function, *t.args, v if isinstance(v, int) else number_text(v)]
                for t, v in sorted(self._here().values.items())]

    @classmethod
    def from_json(cls, doc: dict[str, Any]) -> State:
        """The state `to_json` wrote; ValueError or TypeError when `doc` is not one."""
        return cls({Atom(a[0], tuple(a[1:])) for a in doc["atoms"]},
                   {FunctionTerm(v[0], tuple(v[1:-1])): exact(v[-1]) for v in doc["values"]})
