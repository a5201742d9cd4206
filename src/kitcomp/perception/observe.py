"""From scenes to facts: the spatial init facts a snapshot shows (re-planning from what the
sensors see), and a whole problem derived from init and goal files that hold only geometry and
data (NIST's), as the seed intends: the spatial facts from the geometry through the ontology's
own spatial definitions, the rest by the derivation rules (kitcomp.perception.derive)."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from kitcomp.errors import ModelError
from kitcomp.loaders import DEFAULT_PROBLEM  # the problem's name when its files give none
from kitcomp.model.derivation import GeometryCell, Instances, Origin
from kitcomp.model.kitting import KittingObject
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.problem import Compiled, Problem
from kitcomp.model.soap import Atom, Literal, condition_key
from kitcomp.perception.derive import Rules

if TYPE_CHECKING:  # the truth tables need numpy: loading a cell whose files state their facts
    from kitcomp.perception.evaluate import Evaluator  # (every cell but NIST's) does not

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
    unseen = unseen_objects(problem, ev)
    atoms, counts = observe(problem, problem.init, ev)
    if not keep_unseen:
        spatial = {d.name for d in ev.knowledge.spatial.predicates}
        gone = {a for a in atoms if a.predicate in spatial and set(a.args) & set(unseen)}
        atoms -= gone
        counts = {**counts, "kept": counts["kept"] - len(gone),
                  "dropped": counts["dropped"] + len(gone)}
    return Compiled(compiled.domain, replace(problem, init=tuple(sorted(atoms)))), counts, unseen


def load_cell(
    cell: str | Path | None,
    ontologies: Sequence[str | Path],
    init: str | Path | None,
    goal: str | Path | None,
    trust: str = "declared",
) -> tuple[Compiled, Knowledge, tuple[Origin, ...]]:
    """The compiled cell, the ontologies' knowledge, and where each derived init fact, value and
    goal condition came from (nothing for a cell whose files state their facts).

    `trust` decides, where a file declares an object in or on another and the geometry
    disagrees, which wins ("declared" or "geometry")."""
    from kitcomp.loaders import load_cell_parts

    knowledge, parts = load_cell_parts(cell, ontologies, init, goal)
    if isinstance(parts, Compiled):
        return parts, knowledge, ()
    problem, origins = problem_from_geometry(knowledge, parts, trust)
    return Compiled(knowledge.domain, problem), knowledge, origins


def problem_from_geometry(knowledge: Knowledge, cell: GeometryCell,
                          trust: str = "declared") -> tuple[Problem, tuple[Origin, ...]]:
    """The problem of a cell whose files hold geometry and data only.

    Objects: the individuals of both files whose class is below a domain type. Init: the spatial
    facts of the init's geometry and what the rules derive. Goal: the spatial facts of the goal's
    geometry that the init's lack, and the rules' goal conditions."""
    from kitcomp.perception.evaluate import Evaluator

    domain = knowledge.domain
    objects = _objects(knowledge, (cell.init_facts, cell.goal_facts))
    types = {o.name: o.type for o in objects}
    spatial = {}
    origins: list[Origin] = []
    for side, scene in (("init", cell.init), ("goal", cell.goal)):
        ev = Evaluator(knowledge, scene, trust)
        ev.warn_disagreements()
        spatial[side] = observed_over(types, ev)
    for atom in sorted(spatial["init"]):
        origins.append(Origin(atom.text(), f"geometry of {cell.init.source}: its spatial "
                                             "definition holds"))
    derived = Rules(cell.rules, cell.rules_source, domain, knowledge.tree, types, spatial,
                    {"init": cell.init_facts, "goal": cell.goal_facts}).run()
    new = sorted(spatial["goal"] - spatial["init"])
    origins += derived.origins
    origins += [Origin(f"goal {a.text()}", f"geometry of {cell.goal.source}: holds there, not in "
                                             "the init") for a in new]
    goal = {Literal(a) for a in new} | derived.goal
    if not goal:
        raise ModelError("the goal file's geometry shows nothing the init's does not, and no "
                         "goal rule applies: nothing to achieve", cell.goal.source)
    problem = Problem(
        name=DEFAULT_PROBLEM, domain_name=domain.name, objects=objects,
        init=tuple(sorted(spatial["init"] | derived.facts)),
        values=tuple(sorted(derived.values.items())),
        goal=tuple(sorted(goal, key=condition_key)))
    return problem, tuple(origins)


def _objects(knowledge: Knowledge, files: Iterable[Instances]) -> tuple[KittingObject, ...]:
    """Each individual of a class a parameter names (or below it), typed by the nearest domain
    type; points, poses and other data below DataThing alone are not objects of the problem."""
    domain = knowledge.domain
    domain_types = {t.name for t in domain.types}
    named = ({p.type for a in domain.actions for p in a.parameters}
             | {t for p in domain.predicates for t in p.params}
             | {t for f in domain.functions for t in f.params})
    found: dict[str, KittingObject] = {}
    for facts in files:
        iris = dict(facts.iris)
        for name, cls in facts.classes:
            chain = knowledge.tree.ancestors(cls) if cls in knowledge.tree else ()
            if name in found or not named.intersection(chain):
                continue
            pddl_type = next(a for a in chain if a in domain_types)
            found[name] = KittingObject(name, pddl_type, iris.get(name, name))
    return tuple(found[n] for n in sorted(found))
