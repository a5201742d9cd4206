"""A scene file's declarations: that object a is In or On object b (a PoseLocationIn, say),
and the spatial relation each stands for in the ontology (model.vocabulary.DECLARED_AS)."""

from __future__ import annotations

from collections.abc import Sequence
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


def declarations_of(knowledge: Knowledge, scene: Scene,
                    known: list[tuple[Declaration, ...]] | None = None,
                    changed: Sequence[int] = ()) -> list[tuple[Declaration, ...]]:
    """The declarations of each object of `scene`, in order. With `known`, those of a scene of
    the same objects in which only the objects at positions `changed` were not these."""
    defined = {r.name for r in knowledge.spatial.relations}
    relations = {kind: tuple(r for r in names if r in defined)
                 for kind, names in DECLARED_AS.items()}
    found: list[tuple[Declaration, ...]] = (list(known) if known is not None
                                             else [() for _ in scene.objects])
    for a in changed if known is not None else range(len(scene.objects)):
        found[a] = tuple(Declaration(kind, a, scene.index(other), rs[0], rs)
                         for kind, other in scene.objects[a].declared
                         if (rs := relations.get(kind, ())))
    return found


def by_relation(declarations: list[Declaration]) -> dict[str, list[Declaration]]:
    """The declarations of each relation."""
    out: dict[str, list[Declaration]] = {}
    for d in declarations:
        out.setdefault(d.relation, []).append(d)
    return out
