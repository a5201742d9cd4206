"""Scene snapshots: a scene.json file, a kitting workstation XML file or a workstation in OWL,
told by content.

    >>> from kitcomp.loaders.scene import read_any_scene
    >>> scene, warnings = read_any_scene("examples/a2b2c1/scenes/00-initial.json")
"""

from __future__ import annotations

import re
from collections.abc import Set
from pathlib import Path
from typing import Any

from kitcomp.errors import LoadError
from kitcomp.loaders.scene.json import (
    MAX_SCENE_BYTES,
    parse_scene,
    read_scene,
    scene_from_doc,
)
from kitcomp.loaders.scene.mesh import MAX_MESH_BYTES
from kitcomp.loaders.sniff import read_text, utf8_text
from kitcomp.model.scene import Scene

__all__ = ["MAX_MESH_BYTES", "MAX_SCENE_BYTES", "foreign_workstation", "parse_scene",
           "read_any_scene", "read_scene", "scene_document", "scene_from_doc"]


def _workstation_xml(head: bytes) -> bool:
    """Whether an XML file is a workstation file rather than an ontology (RDF/XML, OWL/XML)."""
    from kitcomp.loaders.sniff import detect

    try:
        return detect(head, Path("scene.xml")) not in ("rdfxml", "owlxml")
    except LoadError:
        return True  # not an ontology either: the workstation reader says what is wrong


def foreign_workstation(path: Path) -> bool:
    """Whether `path` is a kitting workstation XML file outside kitcomp's namespace (NIST's)."""
    from kitcomp.loaders.xsd import KITTING_NS

    head = read_text(path)[:65536].lstrip(b"\xef\xbb\xbf \t\r\n")
    body = re.sub(rb"<!--.*?-->|<\?.*?\?>|<!DOCTYPE[^>]*>", b"", head, flags=re.S)
    root = re.search(rb"<([\w.-]+:)?([\w.-]+)\b([^>]*)>", body)
    return (root is not None and root.group(2) == b"KittingWorkstation"
            and KITTING_NS.encode() not in root.group(3))


def scene_document(path: str | Path, known_classes: Set[str] | None = None,
                   ) -> tuple[dict[str, Any], tuple[str, ...]]:
    """The scene.json document of the workstation a cell file describes (a workstation XML file,
    an init file in any OWL syntax or kitcomp's XML), checked as a scene; and warnings."""
    p = Path(path)
    data = read_text(p)
    head = data.lstrip(b"\xef\xbb\xbf \t\r\n")
    if head.startswith(b"<") and foreign_workstation(p):
        from kitcomp.loaders.scene.xml import xml_scene_document

        return xml_scene_document(p, known_classes)
    from kitcomp.loaders.registry import read_graph
    from kitcomp.loaders.scene.owl import owl_scene_document

    return owl_scene_document(read_graph(p), p, known_classes), ()


def read_any_scene(
    path: str | Path,
    known_classes: Set[str] | None = None,
    *,
    max_bytes: int = MAX_SCENE_BYTES,
    max_mesh_bytes: int = MAX_MESH_BYTES,
    mesh_outside: bool = False,
) -> tuple[Scene, tuple[str, ...]]:
    """The scene in `path`: a scene.json, a kitting workstation XML file, or a kitting
    workstation in OWL (NIST's kittingInstances*.owl), told by content. Mesh files must lie in
    the scene file's folder tree unless `mesh_outside`.

    Returns the scene and the warnings to show the user (one line each): an XML file outside the
    kitcomp namespace is read by element names without being validated, and says so.
    """
    p = Path(path)
    data = read_text(p, max_bytes)
    head = data.lstrip(b" \t\r\n")
    if head.startswith(b"<") and _workstation_xml(head):
        from kitcomp.loaders.scene.xml import read_xml_scene

        return read_xml_scene(data, p, known_classes, max_mesh_bytes=max_mesh_bytes,
                              mesh_outside=mesh_outside)
    if not head.startswith((b"{", b"[")) and p.suffix.lower() != ".json":  # .json: JSON
        from kitcomp.loaders.registry import read_graph
        from kitcomp.loaders.scene.owl import read_owl_scene

        return read_owl_scene(read_graph(p), p, known_classes, max_mesh_bytes=max_mesh_bytes,
                              mesh_outside=mesh_outside)
    return parse_scene(utf8_text(data, str(p)), str(p), p.parent, known_classes,
                       max_mesh_bytes=max_mesh_bytes, mesh_outside=mesh_outside), ()
