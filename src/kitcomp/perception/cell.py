"""One way to load a cell, for every command and for the library: its files read (kitcomp.loaders),
then the problem derived from what they hold, as the seed intends.

A cell whose init file has geometry gets its spatial init facts from that geometry, through the
ontology's own spatial definitions; the rest (non-spatial facts, counts, capacities, goal
conditions) comes from the rules of its dialect's rules file (ontologies/kitting.rules,
nist-kitting.rules), run by kitcomp.perception.derive. Facts, values and goal conditions the
files state by hand (kitcomp's dialect) stay; where a stated fact or value disagrees with the
geometry, one warning line says so and `trust` decides which wins ("declared": the statement,
"geometry": the geometry). A cell without geometry is the problem its files state.

The loader lives here, not in kitcomp.loaders, because deriving facts from geometry needs the
truth tables of the spatial formulas (this layer); the files are read by kitcomp.loaders.cell.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

from kitcomp.errors import ModelError, warn
from kitcomp.loaders import DEFAULT_PROBLEM, read_cell_files
from kitcomp.loaders.kitting import check_kitting
from kitcomp.model.cell import Cell, CellFiles, Provenance
from kitcomp.model.derivation import Instances, Origin
from kitcomp.model.kitting import KittingObject
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.numbers import Number
from kitcomp.model.problem import Compiled, Problem
from kitcomp.model.scene import Scene
from kitcomp.model.soap import Atom, Comparison, FunctionTerm, Literal, condition_key
from kitcomp.perception.derive import Derived, Rules

#: At most this many disagreements are named in the warning line.
SHOWN = 3


def load_cell(
    cell: str | Path | None = None,
    ontologies: Sequence[str | Path] = (),
    init: str | Path | None = None,
    goal: str | Path | None = None,
    *,
    trust: str = "declared",
    mesh_outside: bool = False,
) -> Cell:
    """The cell of a folder (`cell`, holding init.* and goal.*) or of the `init` and `goal` files
    named, with the shipped ontologies unless `ontologies` are given (see the module's doc)."""
    files = read_cell_files(cell, ontologies, init, goal, mesh_outside=mesh_outside)
    for scene in (files.init.scene, files.goal.scene):
        if scene is not None:
            check_kitting(files.kitting, scene)
    problem, origins = derive_problem(files, trust)
    provenance = Provenance(files.ontologies, files.init.source, files.goal.source,
                            files.rules_source if origins else "", tuple(origins))
    return Cell(files.knowledge, Compiled(files.knowledge.domain, problem), files.init.scene,
                files.kitting, provenance)


def derive_problem(files: CellFiles, trust: str = "declared") -> tuple[Problem, list[Origin]]:
    """The problem of a cell's files, and where each derived item came from."""
    stated = files.stated
    if stated is None:
        return _from_geometry(files, trust)
    if files.init.scene is None:
        return stated, []
    return _stated_and_derived(files, stated, trust)


def _spatial(knowledge: Knowledge, scene: Scene | None, types: Mapping[str, str],
             trust: str) -> set[Atom]:
    if scene is None:
        return set()
    from kitcomp.perception.evaluate import Evaluator
    from kitcomp.perception.observe import observed_over

    ev = Evaluator(knowledge, scene, trust)
    ev.warn_disagreements()
    return observed_over(types, ev)


def _from_geometry(files: CellFiles, trust: str) -> tuple[Problem, list[Origin]]:
    """NIST's dialect: every fact from the geometry and the rules."""
    knowledge, init, goal = files.knowledge, files.init, files.goal
    if init.scene is None or goal.scene is None:
        missing = init if init.scene is None else goal
        raise ModelError("this file has no geometry (no object with a PrimaryLocation): in "
                         "NIST's SOAP dialect the problem is derived from the init and goal "
                         "files' geometry", missing.source)
    objects = _objects(knowledge, (init.facts, goal.facts))
    types = {o.name: o.type for o in objects}
    spatial = {"init": _spatial(knowledge, init.scene, types, trust),
               "goal": _spatial(knowledge, goal.scene, types, trust)}
    origins = [Origin(a.text(), f"geometry of {init.source}: its spatial definition holds")
               for a in sorted(spatial["init"])]
    derived = _rules(files, types, spatial)
    new = sorted(spatial["goal"] - spatial["init"])
    origins += derived.origins
    origins += [Origin(f"goal {a.text()}", f"geometry of {goal.source}: holds there, not in the "
                                            "init") for a in new]
    conditions = {Literal(a) for a in new} | derived.goal
    if not conditions:
        raise ModelError("the goal file's geometry shows nothing the init's does not, and no "
                         "goal rule applies: nothing to achieve", goal.source)
    problem = Problem(
        name=DEFAULT_PROBLEM, domain_name=knowledge.domain.name, objects=objects,
        init=tuple(sorted(spatial["init"] | derived.facts)),
        values=tuple(sorted(derived.values.items())),
        goal=tuple(sorted(conditions, key=condition_key)))
    return problem, origins


def _rules(files: CellFiles, types: Mapping[str, str],
           facts: Mapping[str, set[Atom]]) -> Derived:
    return Rules(files.rules, files.rules_source, files.knowledge.domain, files.knowledge.tree,
                 types, facts, {"init": files.init.facts, "goal": files.goal.facts}).run()


def _stated_and_derived(files: CellFiles, stated: Problem,
                        trust: str) -> tuple[Problem, list[Origin]]:
    """kitcomp's dialect with geometry: what the files state, and what the geometry and the
    rules add; the disagreements said in one warning line."""
    knowledge, init = files.knowledge, files.init
    assert init.scene is not None
    types = stated.type_map()
    spatial_names = {d.name for d in knowledge.spatial.predicates}
    seen = _spatial(knowledge, init.scene, types, trust)
    stated_spatial = {a for a in stated.init if a.predicate in spatial_names}
    shown = {a for a in stated_spatial if all(init.scene.has(x) for x in a.args)}
    wrong = sorted(shown - seen)
    kept = stated_spatial - (set(wrong) if trust == "geometry" else set())
    others = {a for a in stated.init if a.predicate not in spatial_names}
    goal_facts = {c.atom for c in stated.goal if isinstance(c, Literal) and c.positive}
    goal_facts |= _spatial(knowledge, files.goal.scene, types, trust)
    derived = _rules(files, types, {"init": seen | kept | others, "goal": goal_facts})
    values, wrong_values = _values(dict(stated.values), derived.values, trust)
    _warn(init.source, [a.text() for a in wrong]
          + [t.equals_text(v) for t, v in wrong_values], trust)
    facts = seen | kept | others | derived.facts
    origins = [Origin(a.text(), f"geometry of {init.source}: its spatial definition holds")
               for a in sorted(seen - stated_spatial)]
    said = _said(stated)
    origins += [o for o in derived.origins if o.item not in said]
    goal: set[Literal | Comparison] = set(stated.goal) | derived.goal
    problem = Problem(stated.name, stated.domain_name, stated.objects, tuple(sorted(facts)),
                      tuple(sorted(values.items())), tuple(sorted(goal, key=condition_key)))
    return problem, origins


def _values(stated: dict[FunctionTerm, Number], derived: Mapping[FunctionTerm, Number],
            trust: str) -> tuple[dict[FunctionTerm, Number], list[tuple[FunctionTerm, Number]]]:
    """The values: stated ones and derived ones; where both are given and differ, `trust`
    decides. Also the stated values the derivation contradicts."""
    out = dict(stated)
    wrong = []
    for term, value in derived.items():
        if term in stated and stated[term] != value:
            wrong.append((term, stated[term]))
            if trust == "geometry":
                out[term] = value
        elif term not in stated:
            out[term] = value
    return out, sorted(wrong)


def _said(stated: Problem) -> set[str]:
    """The items the files state, as derived items are written (those need no origin)."""
    return ({a.text() for a in stated.init}
            | {t.equals_text(v) for t, v in stated.values}
            | {f"goal {g.text()}" for g in stated.goal})


def _warn(source: str, wrong: list[str], trust: str) -> None:
    if not wrong:
        return
    named = ", ".join(wrong[:SHOWN]) + (f" and {len(wrong) - SHOWN} more" if len(wrong) > SHOWN
                                        else "")
    wins = ("the statements win (--trust geometry: the geometry)" if trust == "declared"
            else "the geometry wins (--trust declared: the statements)")
    warn(f"{len(wrong)} fact(s) stated by hand disagree with its geometry: {named}; {wins}",
         source)


def _objects(knowledge: Knowledge, files: Iterable[Instances]) -> tuple[KittingObject, ...]:
    """Each individual of a class a parameter names (or below it), typed by the nearest domain
    type; points, poses and other data below DataThing alone are not objects of the problem."""
    domain = knowledge.domain
    domain_types = {t.name for t in domain.types}
    named = domain.named_types()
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
