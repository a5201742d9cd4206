"""A kitting workstation XML file read as a scene snapshot.

A workstation file describes every object with a Name, a PrimaryLocation (a pose location: a
Point with X/Y/Z, an XAxis and a ZAxis with I/J/K, relative to the object named by RefObjectName)
and a shape. A file in kitcomp's namespace is validated against schemas/kitting.xsd first; a file
in no namespace (NIST's kitting workstation files) is read by the same element names without
validation, as the docs say; one in another namespace too, and the reader says so in a warning.

The file becomes the document a scene.json would hold, which loaders/scene.py then checks and
places exactly as it does a JSON scene (`scene_from_doc`): the same pose chaining, the same
checks, with errors naming lines of the XML file.

Which object is which: every element with a Name and a PrimaryLocation is an object, of the class
its xsi:type names (BoxyShapeType → BoxyShape), or else of the class its element name stands for
in the kitcomp schema (ChangingStation → EndEffectorChangingStation). The root workstation is the
world frame: a pose relative to it is a pose in the world.

Where an object's shape comes from, first found first: its own InternalShape, ExternalShape or
Shape element (BoxyShapeType, CylindricalShapeType, ExternalShapeType); its own Length, Width and
Height (a BoxyObject such as a WorkTable); the Shape of the stock-keeping unit its SkuName names;
for a composite object, the shape of its part that gives it its frame (a Kit's tray, a large box's
LargeContainer, a parts tray with parts' PartsTray, a changing station's Base). With both an
external shape and another (an object's or its SKU's), the mesh is used when its file is there,
else the other with one warning naming the missing file, whatever their order in the file; a
mesh's coordinates are in the file's LengthUnit, scaled to metres.
"""

from __future__ import annotations

import re
from collections.abc import Set
from pathlib import Path
from typing import Any

from kitcomp.errors import LoadError, ModelError, warn
from kitcomp.loaders.scene.conventions import DECLARING, tool_volume, vacuum_cup
from kitcomp.loaders.scene.json import MAX_SCENE_BYTES, Locator, scene_from_doc
from kitcomp.loaders.scene.mesh import MAX_MESH_BYTES
from kitcomp.loaders.sniff import read_bytes
from kitcomp.loaders.units import LENGTH_UNITS
from kitcomp.loaders.xml import (
    XSI_TYPE,
    children,
    is_nil,
    is_ours,
    local_name,
    namespace_of,
    parse_xml,
    text_of,
    validate,
)
from kitcomp.loaders.xsd import KITTING_NS, SchemaModel, shipped_model
from kitcomp.model.scene import WORLD, Scene
from kitcomp.model.vocabulary import ROBOT

ROOT = "KittingWorkstation"
SHAPE_ELEMENTS = ("InternalShape", "ExternalShape", "Shape")
LOCATION_ELEMENTS = ("PrimaryLocation", "SecondaryLocation")
#: Composite objects take the shape of the part that gives them their frame.
COMPONENTS = {
    "Kit": ("Tray", "KitTray"),
    "LargeBoxWithEmptyKitTrays": ("LargeContainer",),
    "LargeBoxWithKits": ("LargeContainer",),
    "PartsTrayWithParts": ("PartsTray",),
    "EndEffectorChangingStation": ("Base",),
}


def read_xml_scene(
    data: bytes,
    path: Path,
    known_classes: Set[str] | None = None,
    *,
    max_mesh_bytes: int = MAX_MESH_BYTES,
    mesh_outside: bool = False,
) -> tuple[Scene, tuple[str, ...]]:
    """The scene in workstation file `data` (read from `path`) and the warnings about it."""
    doc, locate, warnings = _document(data, path)
    scene = scene_from_doc(doc, str(path), path.parent, known_classes,
                           max_mesh_bytes=max_mesh_bytes, locate=locate,
                           mesh_outside=mesh_outside)
    return scene, warnings


def xml_scene_document(
    path: Path, known_classes: Set[str] | None = None
) -> tuple[dict[str, Any], tuple[str, ...]]:
    """The scene.json document of workstation file `path` (checked as a scene), and warnings."""
    data = read_bytes(path, MAX_SCENE_BYTES)
    doc, locate, warnings = _document(data, path)
    scene_from_doc(doc, str(path), path.parent, known_classes, locate=locate)
    return doc, warnings


def _line(number: int | None) -> str:
    """`: line N`, or nothing for an element built in memory (an OWL scene's)."""
    return f": line {number}" if number else ""


def workstation_document(root: Any, path: Path) -> tuple[dict[str, Any], Locator]:
    """The scene.json document of a workstation element tree (not validated), and its locator."""
    reader = _SceneReader(root, path, shipped_model())
    return reader.document(), reader.locate


def _document(data: bytes, path: Path) -> tuple[dict[str, Any], Locator, tuple[str, ...]]:
    root = parse_xml(data, path)
    if local_name(root) != ROOT:
        raise LoadError(f"line {root.sourceline}: root element <{local_name(root)}>: a scene in "
                        f"XML is a kitting workstation file (root element {ROOT})", str(path))
    warnings: tuple[str, ...] = ()
    if is_ours(root):
        validate(root, path)
    elif namespace_of(root):  # no namespace is NIST's own workstation format: said in the docs
        warnings = (f"{path}: root element <{ROOT}> is in namespace {namespace_of(root)}, not "
                    f"kitcomp's ({KITTING_NS}) nor none (NIST's): read for its objects, poses "
                    "and shapes by element name, not validated",)
    reader = _SceneReader(root, path, shipped_model())
    return reader.document(), reader.locate, warnings


def _class_table(model: SchemaModel) -> dict[str, str]:
    """Element name → the Kitting class an element of that name is, by the kitcomp schema."""
    found: dict[str, set[str]] = {}
    for type_decl in model.types.values():
        if model.is_a(type_decl.name, "SolidObjectType"):
            found.setdefault(type_decl.class_name, set()).add(type_decl.name)
        for decl in type_decl.own:
            target = decl.type
            if decl.kind in ("contained", "ref") and target in model.types and \
                    model.is_a(target, "SolidObjectType"):
                found.setdefault(decl.attribute, set()).add(target)
    table = {}
    for name, targets in found.items():
        chains = [[t.name for t in model.chain(x)] for x in sorted(targets)]
        common = [t for t in chains[0] if all(t in c for c in chains)]
        table[name] = model.types[common[-1]].class_name
    return table


class _SceneReader:
    """The objects of one workstation element tree as scene.json objects, with their lines."""

    def __init__(self, root: Any, path: Path, model: SchemaModel) -> None:
        self.root = root
        self.path = path
        self.classes = _class_table(model)
        #: Each element's first child of each name, found when first asked for.
        self.kids: dict[Any, dict[str, Any]] = {}
        self.by_name: dict[str, Any] = {}
        for element in root.iter():
            if isinstance(element.tag, str):
                name = self._child(element, "Name")
                if name is not None and text_of(name) not in self.by_name:
                    self.by_name[text_of(name)] = element
        root_name = self._child(root, "Name")
        self.world = {WORLD} | ({text_of(root_name)} if root_name is not None else set())
        self.scale = self._length_unit()
        self.lines: list[dict[str, int]] = []
        self.names: list[str] = []
        #: The shape owners whose missing mesh file was warned of.
        self.warned: set[str] = set()

    # -- element access

    def _child(self, element: Any, name: str) -> Any:
        """`element`'s first child element called `name`, whatever its namespace (a schema's
        local elements may be unqualified); each element's children are looked at once."""
        kids = self.kids.get(element)
        if kids is None:
            kids = {}
            for c in element:
                tag = c.tag
                if isinstance(tag, str):
                    kids.setdefault(tag.rsplit("}", 1)[-1] if "}" in tag else tag, c)
            self.kids[element] = kids
        return kids.get(name)

    def _where(self, element: Any, name: str = "") -> str:
        return f"{self.path}{_line(element.sourceline)}" + (f" (object {name})" if name else "")

    def number(self, element: Any, child: str, owner: str) -> float:
        """The number in `element`'s child `child`, in the file's units (not scaled)."""
        return self._number(element, child, owner)

    def child(self, element: Any, name: str) -> Any:
        """`element`'s child called `name`, or None."""
        return self._child(element, name)

    def referenced(self, element: Any, attribute: str) -> Any:
        """The element nested as `attribute`, or named by `attribute`Name (None if neither)."""
        return self._referenced(element, attribute)

    def _number(self, element: Any, child: str, owner: str) -> float:
        found = self._child(element, child)
        if found is None or is_nil(found):
            raise LoadError(f"<{local_name(element)}> has no {child}",
                            self._where(element, owner))
        try:
            return float(text_of(found))
        except ValueError:
            raise LoadError(f"<{child}> is {text_of(found)!r}, not a number",
                            self._where(found, owner)) from None

    def _length_unit(self) -> float:
        unit = self._child(self.root, "LengthUnit")
        if unit is None or is_nil(unit):
            return 1.0
        scale = LENGTH_UNITS.get(text_of(unit).lower())
        if scale is None:
            raise ModelError(f"LengthUnit {text_of(unit)!r} is not one of "
                             f"{', '.join(sorted(LENGTH_UNITS))}", self._where(unit))
        return scale

    # -- the document

    def document(self) -> dict[str, Any]:
        objects = []
        for element in self.root.iter():
            if element is self.root or not isinstance(element.tag, str):
                continue
            if self._child(element, "PrimaryLocation") is not None:
                objects.append(self._object(element))
        return {"objects": objects}

    def locate(self, json_path: str, name: str | None) -> str:
        """Where a JSON path of the document lies in the XML file."""
        match = re.match(r"^\$\.objects\[(\d+)\]\.?(.*)$", json_path)
        if match is None or int(match.group(1)) >= len(self.lines):
            return str(self.path)
        lines = self.lines[int(match.group(1))]
        rest = re.sub(r"\[\d+\]", "", match.group(2))
        key = max((k for k in lines if rest == k or rest.startswith(k + ".") or not k),
                  key=len)
        who = name or self.names[int(match.group(1))]
        return f"{self.path}{_line(lines[key])} (object {who})"

    def _object(self, element: Any) -> dict[str, Any]:
        name_element = self._child(element, "Name")
        if name_element is None or not text_of(name_element):
            raise LoadError(f"<{local_name(element)}> has a PrimaryLocation but no Name",
                            self._where(element))
        name = text_of(name_element)
        cls = self._class(element)
        lines = {"": element.sourceline, "name": name_element.sourceline}
        pose = self._pose(element, name, lines)
        shape = self._shape(element, name, cls, lines, set())
        if shape is None and cls == ROBOT:
            shape = tool_volume(self, element, name)
        if shape is None:
            raise ModelError(
                f"object of class {cls} has no shape: give it an InternalShape or ExternalShape, "
                "its Length, Width and Height, or a SkuName whose stock-keeping unit has a "
                "Shape", self._where(element, name))
        self.lines.append(lines)
        self.names.append(name)
        found: dict[str, Any] = {"name": name, "class": cls, "pose": pose, "shape": shape}
        declared = self._declared(element, name)
        if declared:
            found["declared"] = declared
        return found

    def _declared(self, element: Any, name: str) -> list[dict[str, str]]:
        """What the file's location types say: the object is In or On its reference object."""
        found = []
        for location in children(element):
            if local_name(location) not in LOCATION_ELEMENTS or is_nil(location):
                continue
            kind = str(location.get(XSI_TYPE, "")).rpartition(":")[2].removesuffix("Type")
            relation = DECLARING.get(kind)
            ref = self._child(location, "RefObjectName")
            other = text_of(ref) if ref is not None else ""
            if relation and other and other not in self.world and other != name:
                found.append({"relation": relation, "ref": other})
        return found

    def _class(self, element: Any) -> str:
        written = str(element.get(XSI_TYPE, "")).strip()
        if written:
            local = written.rpartition(":")[2]
            return local[: -len("Type")] if local.endswith("Type") else local
        tag = local_name(element)
        return self.classes.get(tag, tag)

    def _pose(self, element: Any, name: str, lines: dict[str, int]) -> dict[str, Any]:
        for location in children(element):
            if local_name(location) not in LOCATION_ELEMENTS or is_nil(location):
                continue
            parts = {p: self._referenced(location, p) for p in ("Point", "XAxis", "ZAxis")}
            if any(p is None for p in parts.values()):
                continue
            ref = self._child(location, "RefObjectName")
            if ref is None or not text_of(ref):
                raise LoadError(f"<{local_name(location)}> has no RefObjectName",
                                self._where(location, name))
            lines.update({"pose": location.sourceline, "pose.ref": ref.sourceline,
                          "pose.point": parts["Point"].sourceline,
                          "pose.x_axis": parts["XAxis"].sourceline,
                          "pose.z_axis": parts["ZAxis"].sourceline})
            point = [self._number(parts["Point"], c, name) * self.scale for c in "XYZ"]
            return {"ref": WORLD if text_of(ref) in self.world else text_of(ref),
                    "point": point,
                    "x_axis": [self._number(parts["XAxis"], c, name) for c in "IJK"],
                    "z_axis": [self._number(parts["ZAxis"], c, name) for c in "IJK"]}
        primary = self._child(element, "PrimaryLocation")
        kind = "unknown (xsi:nil)" if is_nil(primary) else \
            str(primary.get(XSI_TYPE, "")).rpartition(":")[2] or "without a Point"
        raise ModelError(f"no pose: its PrimaryLocation is {kind}; a scene needs a pose "
                         "location (Point, XAxis, ZAxis)", self._where(element, name))

    def _shape(self, element: Any, name: str, cls: str, lines: dict[str, int],
               seen: set[str]) -> dict[str, Any] | None:
        own = self._chosen(element, name, lines)
        if own is not None:
            return own
        if all(self._child(element, d) is not None for d in ("Length", "Width", "Height")):
            return self._box(element, name, lines)
        if all(self._child(element, d) is not None for d in ("CupDiameter", "Length")):
            return vacuum_cup(self, element, name)
        sku = self._referenced(element, "Sku")
        if sku is not None:
            found = self._chosen(sku, name, lines)
            if found is not None:
                return found
        for attribute in COMPONENTS.get(cls, ()):
            part = self._referenced(element, attribute)
            part_name = text_of(self._child(part, "Name")) if part is not None else ""
            if part is not None and part_name not in seen:
                shape = self._shape(part, name, self._class(part), lines, seen | {part_name})
                if shape is not None:
                    return shape
        return None

    def _chosen(self, owner: Any, name: str, lines: dict[str, int]) -> dict[str, Any] | None:
        """The shape `owner` (an object or its SKU) gives, whatever the order of its shape
        elements: its external shape (a mesh) when the mesh file is there, else its first other
        shape, with one warning naming the missing file; None when it gives none."""
        shapes = [c for c in children(owner) if local_name(c) in SHAPE_ELEMENTS and not is_nil(c)]
        meshes = [c for c in shapes if self._kind(c) == "ExternalShapeType"]
        others = [c for c in shapes if self._kind(c) != "ExternalShapeType"]
        for mesh in meshes:
            file = self._model_file(mesh)
            if not others or (file and (self.path.parent / file).is_file()):
                return self._shape_of(mesh, name, lines)
        if meshes and others:
            self._missing(owner, self._model_file(meshes[0]))
        return self._shape_of(others[0], name, lines) if others else None

    def _model_file(self, shape: Any) -> str:
        found = self._child(shape, "ModelFileName")
        return text_of(found) if found is not None and not is_nil(found) else ""

    def _missing(self, owner: Any, file: str) -> None:
        """One warning per owner whose mesh file is not there."""
        key = text_of(self._child(owner, "Name")) if self._child(owner, "Name") is not None \
            else str(owner.sourceline)
        if key in self.warned:
            return
        self.warned.add(key)
        warn(f"{key}: mesh file {self.path.parent / file} not found; its InternalShape is used",
             self._where(owner))

    def _kind(self, shape: Any) -> str:
        """A shape element's type: its xsi:type, else told by the children it has."""
        kind = str(shape.get(XSI_TYPE, "")).rpartition(":")[2]
        if kind:
            return kind
        return "BoxyShapeType" if self._child(shape, "Length") is not None else \
            "CylindricalShapeType" if self._child(shape, "Diameter") is not None else \
            "ExternalShapeType" if self._child(shape, "ModelFileName") is not None else ""

    def _referenced(self, element: Any, attribute: str) -> Any:
        """The element nested as `attribute`, or named by `attribute`Name."""
        nested = self._child(element, attribute)
        if nested is not None and not is_nil(nested) and self._child(nested, "Name") is not None:
            return nested
        ref = self._child(element, attribute + "Name")
        if ref is None or is_nil(ref):
            return None
        return self.by_name.get(text_of(ref))

    def _box(self, element: Any, owner: str, lines: dict[str, int]) -> dict[str, Any]:
        lines.setdefault("shape", element.sourceline)
        box = {}
        for d in ("Length", "Width", "Height"):
            box[d.lower()] = self._number(element, d, owner) * self.scale
            lines[f"shape.box.{d.lower()}"] = self._child(element, d).sourceline
        return {"box": box}

    def _shape_of(self, shape: Any, owner: str, lines: dict[str, int]) -> dict[str, Any]:
        kind = self._kind(shape)
        s = self.scale
        lines.setdefault("shape", shape.sourceline)
        if kind == "BoxyShapeType":
            return self._box(shape, owner, lines)
        if kind == "CylindricalShapeType":
            for key, child in (("radius", "Diameter"), ("height", "Height")):
                found = self._child(shape, child)
                if found is not None:
                    lines[f"shape.cylinder.{key}"] = found.sourceline
            return {"cylinder": {"radius": self._number(shape, "Diameter", owner) * s / 2.0,
                                 "height": self._number(shape, "Height", owner) * s}}
        if kind == "ExternalShapeType":  # the mesh's coordinates are in the file's LengthUnit
            mesh: dict[str, Any] = {"file": self._model_file(shape)}
            return {"mesh": mesh if s == 1.0 else {**mesh, "scale": s}}
        raise ModelError(f"<{local_name(shape)}> is neither a BoxyShapeType, a "
                         "CylindricalShapeType nor an ExternalShapeType",
                         self._where(shape, owner))
