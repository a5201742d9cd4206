"""Truth tables of the ontology's spatial formulas over a scene snapshot (seed 4.2.2).

A formula is evaluated on a rectangle of ordered pairs (rows a, columns b) of scene objects: an
axis test compares per-axis RCC8 or direction codes of the rectangle, And / Or / Not combine
tables, `converse` evaluates the swapped rectangle and transposes it, and the quantifiers count
over the other objects (a rectangle of every object against the rows or columns).

A small scene (up to `FULL_TABLE_OBJECTS` objects) keeps the N-by-N table of every (sub)formula
once computed, so a relation shared by many predicates, or a predicate asked of many bindings,
costs one table. A larger scene is evaluated in row blocks of the rectangles a question needs
(the candidates of a predicate's parameter classes, say), so memory stays bounded.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np
from numpy.typing import NDArray

from kitcomp.errors import ModelError, warn
from kitcomp.geometry import RCC8, Axis, Direction, bounds_arrays, directions_between
from kitcomp.geometry import relations_between as rcc8_between
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.scene import Scene
from kitcomp.model.soap import Atom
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
from kitcomp.perception.declarations import Declaration, by_relation, declarations_of

#: What decides when a file's declaration and the geometry disagree.
TRUST = ("declared", "geometry")

Table = NDArray[np.bool_]
Index = NDArray[np.intp]
AXIS = {"x": Axis.X, "y": Axis.Y, "z": Axis.Z}
#: Up to this many objects every table is computed whole and kept (N * N booleans each).
FULL_TABLE_OBJECTS = 2500
#: Pair entries (rows * columns) of one block of a large scene's evaluation.
BLOCK_ENTRIES = 1 << 22
#: Table entries kept of the questions asked on a few pairs, at most (then they start again).
ASKED_ENTRIES = 1 << 23
#: A scene takes over the whole tables of the one before while at most 1 / MOVED_SHARE of its
#: objects moved (updating k rows and columns costs 2 k N pairs, the whole table N * N).
MOVED_SHARE = 4


class Evaluator:
    """The spatial formulas of `knowledge`, evaluated on `scene`.

    `before`: the evaluator of an earlier scene of the same objects (the scene before a step of
    a run). What did not change is taken over from it: the whole RCC8 and direction tables,
    recomputed in the rows and columns of the objects whose bounds changed (it gives them up),
    the declarations of objects declared as before, the class masks. A scene after a step
    costs what the step moved, the same answers as a scene evaluated afresh.
    """

    def __init__(self, knowledge: Knowledge, scene: Scene, trust: str = "declared",
                 before: Evaluator | None = None) -> None:
        if trust not in TRUST:
            raise ModelError(f"trust {trust!r}: one of {', '.join(TRUST)}")
        self.knowledge = knowledge
        self.scene = scene
        self.trust = trust
        self.names = scene.names
        same = before if before is not None and _same_objects(before, self) else None
        #: The positions of objects not `before`'s (the others are as they were).
        changed = [] if same is None else [i for i, (o, p) in enumerate(
            zip(scene.objects, same.scene.objects, strict=True)) if o is not p]
        if same is None:
            self.lo, self.hi = bounds_arrays(scene)
        else:
            self.lo, self.hi = same.lo.copy(), same.hi.copy()
            for i in changed:
                self.lo[i], self.hi[i] = scene.objects[i].lo, scene.objects[i].hi
        self.count = len(self.names)
        self.every: Index = np.arange(self.count, dtype=np.intp)
        self.full = self.count <= FULL_TABLE_OBJECTS
        self._kept = _Pass(self)
        self._asked = _Pass(self)  # the tables of questions on a few pairs
        self._ones: dict[int, Index] = {}
        self._whole: dict[str, NDArray[np.int8]] = {}  # "rcc8", "directions": N-by-N tables
        self._classes: dict[str, NDArray[np.bool_]] = {}
        self._depths: dict[Formula, int] = same._depths if same is not None else {}
        moved = [] if same is None else [i for i in changed if (
            scene.objects[i].lo != same.scene.objects[i].lo
            or scene.objects[i].hi != same.scene.objects[i].hi)]
        #: Whole code tables are made on first use, for a following scene to take over (when
        #: a step moves a few objects; after a step that moves many, rectangles are cheaper).
        self.tracking = same is not None and self.full and MOVED_SHARE * len(moved) <= self.count
        self._of: list[tuple[Declaration, ...]] = declarations_of(
            knowledge, scene, same._of if same is not None else None, changed)
        self.declarations = [d for ds in self._of for d in ds]
        self._declared = {name: (np.array([d.a for d in ds], dtype=np.intp),
                                 np.array([d.b for d in ds], dtype=np.intp))
                          for name, ds in by_relation(self.declarations).items()}
        if same is not None:
            self._take_over(same, changed, np.array(moved, dtype=np.intp))

    def _take_over(self, before: Evaluator, changed: list[int], moved: Index) -> None:
        """`before`'s class masks and whole code tables, updated where objects moved."""
        objects, earlier = self.scene.objects, before.scene.objects
        if all(objects[i].cls == earlier[i].cls for i in changed):
            self._classes = before._classes
        if not self.tracking or not before._whole:
            return
        tol = self.scene.tolerance
        for kind, codes in before._whole.items():
            compute = rcc8_between if kind == "rcc8" else directions_between
            if len(moved):
                lo, hi = self.lo[moved], self.hi[moved]
                codes[moved, :, :] = compute(lo, hi, self.lo, self.hi, tol)
                codes[:, moved, :] = compute(self.lo, self.hi, lo, hi, tol)
            self._whole[kind] = codes
        # the tables are this scene's now: `before` makes its own again if asked
        before._whole, before._kept, before._asked = {}, _Pass(before), _Pass(before)

    # ------------------------------------------------------------------ raw codes
    def codes_between(self, rows: Index, cols: Index) -> NDArray[np.int8]:
        """RCC8 codes (rows, cols, 3) of a rectangle of pairs."""
        return self._table("rcc8", rows, cols)

    def directions_between(self, rows: Index, cols: Index) -> NDArray[np.int8]:
        """Direction codes (rows, cols, 3) of a rectangle of pairs."""
        return self._table("directions", rows, cols)

    def _table(self, kind: str, rows: Index, cols: Index) -> NDArray[np.int8]:
        """RCC8 or direction codes of a rectangle of pairs: from the whole N-by-N table when
        the scene keeps it (made on first use), else computed for the rectangle alone."""
        compute = rcc8_between if kind == "rcc8" else directions_between
        kept = self._whole.get(kind)
        whole = rows is self.every and cols is self.every
        if kept is not None or (self.full and (whole or self.tracking)):
            if kept is None:
                kept = self._whole[kind] = compute(self.lo, self.hi, self.lo, self.hi,
                                                   self.scene.tolerance)
            return self._pick(kept, rows, cols)
        return compute(self.lo[rows], self.hi[rows], self.lo[cols], self.hi[cols],
                       self.scene.tolerance)

    def _pick(self, codes: NDArray[np.int8], rows: Index, cols: Index) -> NDArray[np.int8]:
        if rows is self.every and cols is self.every:
            return codes
        return codes[np.ix_(rows, cols)]

    # ------------------------------------------------------------------ tables
    def table(self, formula: Formula) -> Table:
        """The N-by-N truth table of `formula` (kept for small scenes)."""
        return self.block(formula, self.every, self.every)

    def block(self, formula: Formula, rows: Index, cols: Index) -> Table:
        """The truth table of `formula` on the pairs rows x cols.

        In a small scene a whole table, once computed, answers every later question on it; a
        question on a few pairs is otherwise answered on those pairs alone.
        """
        whole = rows is self.every and cols is self.every
        if self.full and (whole or self._kept.has(formula)):
            table = self._kept.table(formula, self.every, self.every)
            return table if whole else np.asarray(table[np.ix_(rows, cols)])
        if self._asked.entries > ASKED_ENTRIES:
            self._asked = _Pass(self)
        return self._asked.table(formula, rows, cols)

    def one(self, a: int) -> Index:
        """Position `a` as an index array, the same one each time: the questions on an object
        share the tables of their subformulas (the checks of a step, and the next step's)."""
        found = self._ones.get(a)
        if found is None:
            found = self._ones[a] = np.array([a], dtype=np.intp)
        return found

    def value(self, formula: Formula, a: int, b: int) -> bool:
        """Whether `formula` holds on the pair (a, b) of object positions."""
        return bool(self.block(formula, self.one(a), self.one(b))[0, 0])

    def depth(self, f: Formula) -> int:
        """`quantifier_depth` of `f`, computed once."""
        known = self._depths.get(f)
        if known is None:
            known = self._depths[f] = quantifier_depth(f, self.knowledge)
        return known

    def of_class(self, cls: str) -> NDArray[np.bool_]:
        """Which scene objects are of Kitting class `cls` (or below it)."""
        known = self._classes.get(cls)
        if known is None:
            tree = self.knowledge.tree
            known = np.array([tree.is_a(o.cls, cls) for o in self.scene.objects], dtype=bool)
            known.setflags(write=False)
            self._classes[cls] = known
        return known

    def declared(self, name: str, a: int, b: int) -> Declaration | None:
        """The declaration the file makes for relation `name` on (a, b), if any."""
        return next((d for d in self.declarations
                     if d.relation == name and d.a == a and d.b == b), None)

    def geometric(self, formula: Formula, a: int, b: int) -> bool:
        """`formula` on (a, b) from the geometry alone, declarations aside."""
        if self.trust == "geometry" or not self.declarations:
            return self.value(formula, a, b)
        one_a, one_b = np.array([a], dtype=np.intp), np.array([b], dtype=np.intp)
        return bool(_Pass(self, patched=False).table(formula, one_a, one_b)[0, 0])

    def disagreements(self) -> list[Declaration]:
        """The declarations the geometry does not bear out."""
        spatial = self.knowledge.spatial
        return [d for d in self.declarations
                if not any(self.geometric(spatial.relation(r).formula, d.a, d.b)
                           for r in d.relations)]

    def warn_disagreements(self) -> None:
        """One warning line per declaration the geometry does not bear out, saying which wins."""
        wins = "the declaration" if self.trust == "declared" else "the geometry"
        for d in self.disagreements():
            holds = " nor ".join(d.relations)
            warn(f"{self.names[d.a]} is declared {d.kind.lower()} {self.names[d.b]} by its "
                 f"location, but its geometry is not ({holds} holds); {wins} wins",
                 self.scene.source)

    def patch(self, name: str, table: Table, rows: Index, cols: Index) -> Table:
        """`table` of relation `name` with the declared pairs set, when declarations win."""
        pairs = self._declared.get(name)
        if pairs is None or self.trust != "declared":
            return table
        at_row = np.full(self.count, -1, dtype=np.intp)
        at_col = np.full(self.count, -1, dtype=np.intp)
        at_row[rows], at_col[cols] = np.arange(len(rows)), np.arange(len(cols))
        i, j = at_row[pairs[0]], at_col[pairs[1]]
        keep = (i >= 0) & (j >= 0)
        if not keep.any():
            return table
        out = table.copy()
        out[i[keep], j[keep]] = True
        return out

    # ------------------------------------------------------------------ predicates
    def index_of(self, names: tuple[str, ...]) -> list[int]:
        """Positions of `names` in the scene; ModelError naming the first missing one."""
        try:
            return [self.scene.index(n) for n in names]
        except KeyError as e:
            raise ModelError(f"{e.args[0]} is not in the scene", self.scene.source) from None

    def holds(self, predicate: str, args: tuple[str, ...]) -> bool | None:
        """Whether spatial predicate `predicate` holds of `args` (None: not spatial)."""
        definition = self.knowledge.spatial.predicate(predicate)
        if definition is None or not args:
            return None
        index = self.index_of(args)
        if len(index) == 2:
            return self.value(definition.formula, index[0], index[1])
        if starts_with_quantifier(definition.formula):
            return self.value(definition.formula, index[0], index[0])
        row = self.block(definition.formula, self.one(index[0]), self.every)[0]
        return bool(np.any(np.delete(row, index[0])))

    def true_atoms(self, requests: Sequence[tuple[str, list[Index]]]) -> Iterator[Atom]:
        """The atoms that hold, for each (spatial predicate, candidate positions per parameter).

        Read from the truth tables, not one question per binding; two-parameter atoms never bind
        one object twice. In a large scene, predicates whose first candidates are the same array
        are evaluated together, row block by row block, sharing their relations' tables.
        """
        groups: dict[int, list[tuple[str, Formula, list[Index]]]] = {}
        for predicate, candidates in requests:
            definition = self.knowledge.spatial.predicate(predicate)
            if definition is not None and 1 <= len(candidates) <= 2:
                groups.setdefault(id(candidates[0]), []).append(
                    (predicate, definition.formula, candidates))
        for group in groups.values():
            first = group[0][2][0]
            for rows in self._row_blocks(first, self.count):
                shared = self._kept if self.full else _Pass(self)
                for predicate, f, candidates in group:
                    yield from self._atoms(shared, predicate, f, rows, candidates)

    def _atoms(self, shared: _Pass, predicate: str, f: Formula, rows: Index,
               candidates: list[Index]) -> Iterator[Atom]:
        names = self.names
        if len(candidates) == 2:
            cols = candidates[1]
            table = self._on(shared, f, rows, cols) & (rows[:, None] != cols[None, :])
            for i, j in zip(*np.nonzero(table), strict=True):
                yield Atom(predicate, (names[rows[i]], names[cols[j]]))
            return
        if starts_with_quantifier(f):  # the formula on (x, x)
            held = np.diagonal(self._on(shared, f, rows, rows))
        else:
            table = self._on(shared, f, rows, self.every) & (rows[:, None] != self.every[None, :])
            held = table.any(axis=1)
        for r in rows[np.asarray(held)]:
            yield Atom(predicate, (names[r],))

    def _on(self, shared: _Pass, f: Formula, rows: Index, cols: Index) -> Table:
        if self.full:  # many predicates asked of many pairs: whole tables, kept
            table = self._kept.table(f, self.every, self.every)
            return np.asarray(table[np.ix_(rows, cols)])
        return shared.table(f, rows, cols)

    def _row_blocks(self, rows: Index, width: int) -> Iterator[Index]:
        if self.full:
            yield rows
            return
        yield from self.row_blocks(rows, width)

    def row_blocks(self, rows: Index, width: int = 0) -> Iterator[Index]:
        """`rows` in blocks of at most BLOCK_ENTRIES pairs against `width` (or every) object."""
        step = max(1, BLOCK_ENTRIES // max(width, self.count, 1))
        for start in range(0, len(rows), step):
            yield rows[start:start + step]


class _Pass:
    """One evaluation of a large-scene rectangle: shares subformula tables within it."""

    def __init__(self, ev: Evaluator, patched: bool = True) -> None:
        self.ev = ev
        self.patched = patched
        self.memo: dict[tuple[Formula, int, int], Table] = {}
        self.codes: dict[tuple[bool, int, int], NDArray[np.int8]] = {}
        self.alive: dict[int, Index] = {}  # the index arrays whose ids are memo keys
        self.entries = 0  # of the tables kept

    def has(self, f: Formula) -> bool:
        """Whether the whole table of `f` is known."""
        return (f, id(self.ev.every), id(self.ev.every)) in self.memo

    def table(self, f: Formula, rows: Index, cols: Index) -> Table:
        key = (f, id(rows), id(cols))
        known = self.memo.get(key)
        if known is None:
            self.alive[id(rows)], self.alive[id(cols)] = rows, cols
            known = self._compute(f, rows, cols)
            known.setflags(write=False)
            self.memo[key] = known
            self.entries += known.size
        return known

    def _compute(self, f: Formula, rows: Index, cols: Index) -> Table:
        if isinstance(f, AxisTest):
            return self._axis(f, rows, cols)
        if isinstance(f, RelationUse):
            table = self.table(self.ev.knowledge.spatial.relation(f.name).formula, rows, cols)
            return self.ev.patch(f.name, table, rows, cols) if self.patched else table
        if isinstance(f, AllOf):
            if rows is not self.ev.every or cols is not self.ev.every:
                return self._all_of(f, rows, cols)
            return np.asarray(np.logical_and.reduce([self.table(i, rows, cols)
                                                     for i in f.items]))
        if isinstance(f, AnyOf):
            return np.asarray(np.logical_or.reduce([self.table(i, rows, cols) for i in f.items]))
        if isinstance(f, Negation):
            return ~self.table(f.item, rows, cols)
        assert isinstance(f, Shift)
        return self._shift(f, rows, cols)

    def _all_of(self, f: AllOf, rows: Index, cols: Index) -> Table:
        """A conjunction in a large scene: the cheap conjuncts first, then each further one only
        on the rows and columns where the conjunction can still hold (a quantifier over every
        object is then asked of a few pairs, not of all)."""
        items = sorted(f.items, key=self.ev.depth)
        result = np.array(self.table(items[0], rows, cols))
        for item in items[1:]:
            live_rows, live_cols = result.any(axis=1), result.any(axis=0)
            if not live_rows.any():
                break
            if live_rows.all() and live_cols.all():
                result &= self.table(item, rows, cols)
                continue
            sub = self.table(item, rows[live_rows], cols[live_cols])
            result[np.ix_(live_rows, live_cols)] &= sub
        return result

    def _codes(self, direction: bool, rows: Index, cols: Index) -> NDArray[np.int8]:
        """RCC8 (or direction) codes of a rectangle, computed once per pass."""
        key = (direction, id(rows), id(cols))
        known = self.codes.get(key)
        if known is None:
            self.alive[id(rows)], self.alive[id(cols)] = rows, cols
            known = (self.ev.directions_between(rows, cols) if direction
                     else self.ev.codes_between(rows, cols))
            self.codes[key] = known
        return known

    def _axis(self, test: AxisTest, rows: Index, cols: Index) -> Table:
        axis = AXIS[test.axis]
        if test.relation in ("Plus", "Minus"):
            wanted = Direction.PLUS if test.relation == "Plus" else Direction.MINUS
            return np.asarray(self._codes(True, rows, cols)[:, :, axis] == wanted)
        return np.asarray(self._codes(False, rows, cols)[:, :, axis] == RCC8[test.relation])

    def _shift(self, shift: Shift, rows: Index, cols: Index) -> Table:
        if shift.kind == "converse":
            return np.ascontiguousarray(self.table(shift.body, cols, rows).T)
        ev = self.ev
        whole = ev.full and rows is ev.every
        if not whole and len(rows) > 1 and len(rows) * ev.count > BLOCK_ENTRIES:
            # the body over every other object for so many rows: a fresh pass per row block,
            # so memory stays bounded (a quantifier inside a quantifier's body, say)
            return np.concatenate([_Pass(ev).table(shift, chunk, cols)
                                   for chunk in ev.row_blocks(rows)])
        every = ev.every
        # per_a[i, s]: the body on (s, rows[i]) for "...AsFirst", on (rows[i], s) for "AsSecond"
        if shift.kind.endswith("AsFirst"):
            per_a = self.table(shift.body, every, rows).T
        else:
            per_a = self.table(shift.body, rows, every)
        all_of = shift.kind.startswith("every")
        counted = ~per_a if all_of else per_a.copy()
        if shift.of:                                         # s is of the class named
            counted &= self.ev.of_class(shift.of)[None, :]
        counted[np.arange(len(rows)), rows] = False          # s is not a
        total = counted.sum(axis=1)
        # s is not b either: take b's own entry off where b is not a
        own = counted[:, cols]
        left = total[:, None] - own
        return np.asarray(left == 0) if all_of else np.asarray(left > 0)


def quantifier_depth(f: Formula, knowledge: Knowledge) -> int:
    """How deeply quantifiers over the other objects nest in `f` (what its table costs)."""
    if isinstance(f, Shift):
        return (f.kind != "converse") + quantifier_depth(f.body, knowledge)
    if isinstance(f, AllOf | AnyOf):
        return max(quantifier_depth(i, knowledge) for i in f.items)
    if isinstance(f, Negation):
        return quantifier_depth(f.item, knowledge)
    if isinstance(f, RelationUse):
        return quantifier_depth(knowledge.spatial.relation(f.name).formula, knowledge)
    return 0


def _same_objects(before: Evaluator, ev: Evaluator) -> bool:
    """Whether `ev`'s scene has `before`'s objects in the same order, judged alike."""
    return (before.names == ev.names and before.knowledge is ev.knowledge
            and before.trust == ev.trust and before.scene.tolerance == ev.scene.tolerance)
