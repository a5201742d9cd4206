"""A scene file's declarations: that object a is In or On object b (a PoseLocationIn, say),
and the spatial relation each stands for in the ontology (model.vocabulary.DECLARED_AS)."""

from __future__ import annotations

from dataclasses import dataclass

from kitcomp.model.knowledge import Knowledge
from kitcomp.model.scene import Scene
from kitcomp.model.vocabulary import DECLARED_AS


@dataclass(frozen=True)
class Declaration:
    """A file's word that object a is In or On object b, and the relation it stands for."""

    kind: str
    a: int
    b: int
    relation: str
    #: The relations that bear the declaration out, when one holds (the first is `relation`).
    relations: tuple[str, ...] = ()


def declarations_of(knowledge: Knowledge, scene: Scene, before: Scene | None,
                     known: list[tuple[Declaration, ...]] | None
                     ) -> list[tuple[Declaration, ...]]:
    """The declarations of each object of `scene`, in order; those of an object declared as in
    `before` (a scene of the same objects) are `known`'s."""
    defined = {r.name for r in knowledge.spatial.relations}
    relations = {kind: tuple(r for r in names if r in defined)
                 for kind, names in DECLARED_AS.items()}
    found: list[tuple[Declaration, ...]] = []
    for a, o in enumerate(scene.objects):
        if before is not None and known is not None and before.objects[a].declared == o.declared:
            found.append(known[a])
            continue
        found.append(tuple(Declaration(kind, a, scene.index(other), rs[0], rs)
                           for kind, other in o.declared if (rs := relations.get(kind, ()))))
    return found


def by_relation(declarations: list[Declaration]) -> dict[str, list[Declaration]]:
    """The declarations of each relation."""
    out: dict[str, list[Declaration]] = {}
    for d in declarations:
        out.setdefault(d.relation, []).append(d)
    return out
