"""A kitting workstation in OWL (NIST's kittingInstances*.owl) read as a scene snapshot.

NIST's OWL instance files and its XML instance files are twins (seed 4.1): an individual of class
C is an element of type CType with a Name; a property `hasOwner_Element` is the child element
`Element`; a reference to another object (`hasPhysicalLocation_RefObject`, or an individual met
before) is an `ElementName` child holding its name. So the OWL file is turned into that element
tree and read by the workstation XML reader: one reading of poses, shapes, units and location
types for both.

A file with no KittingWorkstation individual (kitcomp's init files, say) is a workstation too:
its world frame is the world, and every individual with a PrimaryLocation is one of its objects.
"""

from __future__ import annotations

from collections.abc import Set
from pathlib import Path
from typing import Any

from kitcomp.errors import LoadError
from kitcomp.loaders.graph import Graph, Lit, is_blank, local_name
from kitcomp.loaders.scene.json import scene_from_doc
from kitcomp.loaders.scene.mesh import MAX_MESH_BYTES
from kitcomp.loaders.vocab import NAMED_INDIVIDUAL
from kitcomp.loaders.xml import XSI_TYPE
from kitcomp.model.scene import Scene

WORKSTATION = "KittingWorkstation"
#: The property (by its local name) that gives an object its place: an object has geometry.
PRIMARY_LOCATION = "hasSolidObject_PrimaryLocation"
#: Properties that always name their object rather than hold it.
REFERENCES = ("RefObject",)
MAX_DEPTH = 64


def read_owl_scene(
    graph: Graph, path: Path, known_classes: Set[str] | None = None,
    *, max_mesh_bytes: int = MAX_MESH_BYTES, mesh_outside: bool = False,
) -> tuple[Scene, tuple[str, ...]]:
    """The scene of the kitting workstation individual in `graph` (read from `path`); mesh files
    (ExternalShapes) must lie in its folder tree unless `mesh_outside`."""
    from kitcomp.loaders.scene.xml import workstation_document

    _geometry_in(graph, path)
    root = workstation_tree(graph, str(path))
    doc, locate = workstation_document(root, path)
    scene = scene_from_doc(doc, str(path), path.parent, known_classes,
                           max_mesh_bytes=max_mesh_bytes, locate=locate,
                           mesh_outside=mesh_outside)
    return scene, ()


def owl_scene_document(graph: Graph, path: Path,
                       known_classes: Set[str] | None = None) -> dict[str, Any]:
    """The scene.json document of the workstation in `graph` (checked as a scene)."""
    from kitcomp.loaders.scene.xml import workstation_document

    _geometry_in(graph, path)
    doc, locate = workstation_document(workstation_tree(graph, str(path)), path)
    scene_from_doc(doc, str(path), path.parent, known_classes, locate=locate)
    return doc


def _geometry_in(graph: Graph, path: Path) -> None:
    if not located(graph):
        raise LoadError("no object of this file has a PrimaryLocation: it describes no "
                        "geometry", str(path))


def located(graph: Graph) -> list[str]:
    """The individuals of `graph` that have a primary location (its objects with geometry)."""
    ends = ("#" + PRIMARY_LOCATION, "/" + PRIMARY_LOCATION)
    props: dict[str, bool] = {}
    found = []
    for s in graph.iter_subjects():
        for p in graph.predicates(s):
            known = props.get(p)
            if known is None:
                known = props[p] = p.endswith(ends)
            if known and not is_blank(s):
                found.append(s)
                break
    return sorted(found)


def workstation_tree(graph: Graph, source: str) -> Any:
    """The element tree (NIST's XML form) of the KittingWorkstation individual in `graph` (or of
    a nameless one, the world), holding every individual that has a location."""
    roots = sorted({s for s in graph.iter_subjects()
                    if any(local_name(t) == WORKSTATION for t in graph.types(s))})
    if len(roots) > 1:
        raise LoadError(f"an OWL scene holds at most one individual of class {WORKSTATION}; "
                        f"this file holds {len(roots)}", source)
    tree = _Tree(graph)
    root = tree.element(WORKSTATION, roots[0], set(), 0) if roots else \
        tree.etree.Element(WORKSTATION)
    for iri in located(graph):  # objects the workstation does not list as its own
        if iri not in tree.done:
            root.append(tree.element("Object", iri, set(), 0))
    return root


class _Tree:
    def __init__(self, graph: Graph) -> None:
        from lxml import etree

        self.etree = etree
        self.graph = graph
        self.done: set[str] = set()
        self.names: dict[str, str] = {}
        #: Each property's child element name ("" for a property that is no attribute).
        self.tags: dict[str, str] = {}

    def name(self, iri: str) -> str:
        """`iri`'s local name (the same IRIs come back thousands of times)."""
        found = self.names.get(iri)
        if found is None:
            found = self.names[iri] = local_name(iri)
        return found

    def tag(self, prop: str) -> str:
        found = self.tags.get(prop)
        if found is None:
            name = self.name(prop)
            found = name.split("_", 1)[1] if name.startswith("has") and "_" in name else ""
            self.tags[prop] = found
        return found

    def element(self, tag: str, iri: str, path: set[str], depth: int) -> Any:
        e = self.etree.Element(tag)
        classes = [self.name(t) for t in self.graph.types(iri) if t != NAMED_INDIVIDUAL]
        if classes:
            e.set(XSI_TYPE, f"{min(classes)}Type")
        self.etree.SubElement(e, "Name").text = self.name(iri)
        self.done.add(iri)
        inner = path | {iri}
        for prop in sorted(self.graph.predicates(iri), key=lambda p: (self.name(p), p)):
            child = self.tag(prop)
            if child:
                for value in self.graph.objects(iri, prop):
                    self._child(e, child, value, inner, depth)
        return e

    def _child(self, parent: Any, tag: str, value: Any, path: set[str], depth: int) -> None:
        if isinstance(value, Lit):
            self.etree.SubElement(parent, tag).text = _text(value.value)
        elif tag in REFERENCES or value in self.done or value in path or is_blank(value) \
                or depth >= MAX_DEPTH:
            self.etree.SubElement(parent, f"{tag}Name").text = self.name(value)
        else:
            parent.append(self.element(tag, value, path, depth + 1))


def _text(value: str | int | float | bool) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)
