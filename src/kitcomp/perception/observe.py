"""From scenes to facts: the spatial facts a snapshot shows, over a problem's objects (a cell's
initial geometry, kitcomp.perception.cell), and the init re-planned from what the sensors see."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import replace
from typing import TYPE_CHECKING

from kitcomp.errors import ModelError
from kitcomp.model.problem import Compiled, Problem
from kitcomp.model.soap import Atom

if TYPE_CHECKING:  # the truth tables need numpy: loading a cell without geometry does not
    from kitcomp.perception.evaluate import Evaluator

Counts = dict[str, int]


def observed(problem: Problem, ev: Evaluator) -> set[Atom]:
    """The spatial facts that hold in the scene over objects of `problem`, with the classes its
    predicates need in the problem's own typing."""
    return observed_over(problem.type_map(), ev)


def observed_over(types: Mapping[str, str], ev: Evaluator) -> set[Atom]:
    """The spatial facts that hold in the scene over objects typed as `types` says."""
    from kitcomp.perception.checks import spatial_facts

    domain = ev.knowledge.domain
    derived: set[Atom] = set()
    facts, _ = spatial_facts(ev)
    for atom in facts:
        if not all(a in types for a in atom.args):
            continue
        pred = domain.predicate(atom.predicate)
        if all(domain.is_subtype(types[a], t) for a, t in zip(atom.args, pred.params,
                                                               strict=True)):
            derived.add(atom)
    return derived


def observe(problem: Problem, atoms: Iterable[Atom], ev: Evaluator) -> tuple[set[Atom], Counts]:
    """`atoms` with their spatial facts replaced by what holds in the scene.

    Non-spatial facts stay, and so do spatial facts about objects the scene does not show.
    """
    atoms = set(atoms)
    spatial = {d.name for d in ev.knowledge.spatial.predicates}
    derived = observed(problem, ev)
    kept = {a for a in atoms if a.predicate not in spatial
            or not all(ev.scene.has(x) for x in a.args)}
    counts = {"from_scene": len(derived), "kept": len(kept),
              "dropped": len({a for a in atoms if a not in kept} - derived),
              "added": len(derived - atoms)}
    return kept | derived, counts


def unseen_objects(problem: Problem, ev: Evaluator) -> tuple[str, ...]:
    """The objects of the init's spatial facts that the scene does not show, sorted."""
    spatial = {d.name for d in ev.knowledge.spatial.predicates}
    return tuple(sorted({x for a in problem.init if a.predicate in spatial for x in a.args
                         if not ev.scene.has(x)}))


def init_from_scene(compiled: Compiled, ev: Evaluator, keep_unseen: bool = False
                    ) -> tuple[Compiled, Counts, tuple[str, ...]]:
    """The problem with its spatial init facts derived from the scene (seed: re-plan from what
    the sensors see), the counts, and the init's objects that the scene does not show.

    Non-spatial facts and numeric values stay as the init file gives them. The spatial facts of
    an object the scene does not show are dropped (where it is is not known), or kept as the
    init file says with `keep_unseen`."""
    problem = compiled.problem
    _same_classes(problem, ev)
    unseen = unseen_objects(problem, ev)
    atoms, counts = observe(problem, problem.init, ev)
    if not keep_unseen:
        spatial = {d.name for d in ev.knowledge.spatial.predicates}
        gone = {a for a in atoms if a.predicate in spatial and set(a.args) & set(unseen)}
        atoms -= gone
        counts = {**counts, "kept": counts["kept"] - len(gone),
                  "dropped": counts["dropped"] + len(gone)}
    return Compiled(compiled.domain, replace(problem, init=tuple(sorted(atoms)))), counts, unseen


def _same_classes(problem: Problem, ev: Evaluator) -> None:
    """Every object the scene shows is of the class the problem types it as, or below it: a
    scene that says part_a_1 is a KitTray describes another cell (ModelError, naming both)."""
    tree = ev.knowledge.tree
    for o in problem.objects:
        if ev.scene.has(o.name):
            cls = ev.scene.get(o.name).cls
            if not tree.is_a(cls, o.type):
                raise ModelError(f"object {o.name} is of class {cls} in the scene, but a "
                                 f"{o.type} in the init file: the scene describes another cell",
                                 ev.scene.source or None)
