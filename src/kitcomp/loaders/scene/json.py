"""Scene snapshots in JSON -> `kitcomp.model.scene.Scene`.

The file is checked against schemas/scene.schema.json (JSON Schema draft 2020-12), then
semantically: finite numbers, unit orthogonal axes, positive sizes, unique names, known classes
(when the Kitting classes are given), references that exist and do not form a cycle, mesh files
that exist and are not too large. Every error is one LoadError (the file cannot be read as a scene)
or ModelError (it reads, but describes an impossible scene) whose `where` names the file, the JSON
path and, inside an object, the object's name. An XML workstation file is turned into the same
document by kitcomp.loaders.scene.xml and checked by the same code (`scene_from_doc`), its errors
naming lines of the XML file instead of JSON paths.
"""

from __future__ import annotations

import functools
import importlib
import importlib.util
import json
import marshal
import math
import types
from collections.abc import Callable, Iterator, Set
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from kitcomp import kept
from kitcomp.errors import LoadError, ModelError
from kitcomp.geometry.pose import GeometryError, Pose, matrix_to_tuple
from kitcomp.geometry.shapes import Box, Cylinder, Mesh, Shape
from kitcomp.loaders.scene.mesh import MAX_EXTENT, MAX_MESH_BYTES, MeshLimits, mesh_vertices
from kitcomp.loaders.sniff import read_text, utf8_text
from kitcomp.model.scene import (
    DEFAULT_TOLERANCE,
    TOLERANCE_SHARE,
    WORLD,
    Scene,
    SceneObject,
    Stamp,
)
from kitcomp.resources import data_dir

#: Scene files larger than this are refused before being read (bytes).
MAX_SCENE_BYTES = 64 * 1024 * 1024
SCHEMA_FILE = "scene.schema.json"


@dataclass(frozen=True)
class _Spec:
    """One object as read, before its pose is chained to the world."""

    index: int
    name: str
    cls: str
    ref: str
    pose: Pose
    shape: Shape
    declared: tuple[tuple[str, str], ...] = ()
    has_top: bool | None = None
    mass: float | None = None


#: Where a JSON path of a scene document lies in its file: (path, object name) -> location.
Locator = Callable[[str, str | None], str]


@dataclass(frozen=True)
class _Ctx:
    """What every check needs to say where it failed."""

    source: str
    base_dir: Path
    known_classes: Set[str] | None
    max_mesh_bytes: int
    locate: Locator | None = None
    mesh_outside: bool = False

    def where(self, path: str, name: str | None = None) -> str:
        if self.locate is not None:
            return self.locate(path, name)
        return f"{self.source} {path}" + (f" (object {name})" if name else "")


def read_scene(
    path: str | Path,
    known_classes: Set[str] | None = None,
    *,
    max_bytes: int = MAX_SCENE_BYTES,
    max_mesh_bytes: int = MAX_MESH_BYTES,
    mesh_outside: bool = False,
) -> Scene:
    """The scene in JSON file `path`; mesh files are found relative to its folder, and must lie
    in its folder tree unless `mesh_outside`.

    When `known_classes` (the Kitting class names) is given, an object of another class is an
    error.
    """
    p = Path(path)
    text = utf8_text(read_text(p, max_bytes), str(p))
    return parse_scene(text, str(p), p.parent, known_classes, max_mesh_bytes=max_mesh_bytes,
                       mesh_outside=mesh_outside)


def parse_scene(
    text: str,
    source: str = "<scene>",
    base_dir: Path | None = None,
    known_classes: Set[str] | None = None,
    *,
    max_mesh_bytes: int = MAX_MESH_BYTES,
    mesh_outside: bool = False,
) -> Scene:
    """The scene in JSON `text`; `source` names it in errors, `base_dir` anchors mesh files."""
    doc = _parse_json(text, source)
    return scene_from_doc(doc, source, base_dir, known_classes, max_mesh_bytes=max_mesh_bytes,
                          mesh_outside=mesh_outside)


def scene_from_doc(
    doc: Any,
    source: str,
    base_dir: Path | None = None,
    known_classes: Set[str] | None = None,
    *,
    max_mesh_bytes: int = MAX_MESH_BYTES,
    locate: Locator | None = None,
    mesh_outside: bool = False,
) -> Scene:
    """The scene in a parsed scene document (the form of scene.json), checked as a file is.

    `locate` says where a JSON path of `doc` lies in the file it came from (for documents built
    from another format, such as an XML workstation file); by default errors name the JSON path.
    """
    ctx = _Ctx(source, base_dir or Path.cwd(), known_classes, max_mesh_bytes, locate,
               mesh_outside)
    _validate_schema(doc, ctx)
    specs = _read_objects(doc["objects"], ctx)
    order = _chain_order(specs, ctx)
    _check_declared(specs, ctx)  # before _place: a SceneObject refuses what it finds
    objects = _place(specs, order, ctx)
    return Scene(
        objects=objects,
        tolerance=_tolerance(doc, objects, ctx),
        timestamp=doc.get("timestamp"),
        source=source,
        stamp=Stamp(str(doc["stamp"]["plan"]), int(doc["stamp"]["step"])) if "stamp" in doc
        else None,
    )


# -- JSON and schema ------------------------------------------------------------------------------

def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"duplicate key {key!r} in one JSON object")
        out[key] = value
    return out


def _parse_json(text: str, source: str) -> Any:
    try:
        return json.loads(text, object_pairs_hook=_unique_keys)
    except json.JSONDecodeError as e:
        where = f"{source}, line {e.lineno}, column {e.colno}"
        raise LoadError(f"invalid JSON: {e.msg}", where) from None
    except ValueError as e:
        raise LoadError(f"invalid JSON: {e}", source) from None
    except RecursionError:
        raise LoadError("invalid JSON: nested too deeply", source) from None


@functools.cache
def _schema() -> Any:
    path = data_dir("schemas") / SCHEMA_FILE
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise LoadError(f"cannot read the scene schema: {e}", str(path)) from None


@functools.cache
def _fast_check() -> Callable[[Any], Any]:
    """The schema compiled to Python (fastjsonschema): about 50 times faster than jsonschema on
    a 10,000-object scene, so a valid scene is checked by it alone. The compiled code is kept
    (kitcomp.kept, under the schema, fastjsonschema's files and Python's bytecode version):
    making it takes 50 ms of a small cell's plan, running what was kept half a millisecond."""
    key = kept.key_of(kept.code_of((), ("fastjsonschema",)), importlib.util.MAGIC_NUMBER,
                      (data_dir("schemas") / SCHEMA_FILE).read_bytes())
    name, code = _kept_code(kept.kept("schema-code", key))
    if code is None:
        text = importlib.import_module("fastjsonschema").compile_to_code(_schema())
        name = text.split("\ndef ", 1)[1].split("(", 1)[0]  # the root's function comes first
        code = compile(text, f"<{SCHEMA_FILE}, compiled by fastjsonschema>", "exec")
        kept.keep("schema-code", key, marshal.dumps((name, code)))
    scope: dict[str, Any] = {}
    exec(code, scope)  # the validator's functions (it imports fastjsonschema's exceptions)
    check: Callable[[Any], Any] = scope[name]
    return check


def _kept_code(found: bytes | None) -> tuple[str, types.CodeType | None]:
    """The validator's name and code kept, or ("", None) when none is (or it is damaged)."""
    try:
        name, code = marshal.loads(found)  # type: ignore[arg-type]
    except (EOFError, ValueError, TypeError):
        return "", None
    return (name, code) if isinstance(name, str) and isinstance(code, types.CodeType) else \
        ("", None)


@functools.cache
def _validator() -> Any:
    jsonschema = importlib.import_module("jsonschema")  # imported on first use, untyped
    return jsonschema.Draft202012Validator(_schema())


def _validate_schema(doc: Any, ctx: _Ctx) -> None:
    try:
        _fast_check()(doc)
        return
    except importlib.import_module("fastjsonschema").JsonSchemaValueException:
        pass  # jsonschema says where and why, in the words users read
    best_match = importlib.import_module("jsonschema.exceptions").best_match
    error = best_match(_validator().iter_errors(doc))
    if error is None:
        return
    path = list(error.absolute_path)
    raise LoadError(_schema_message(error), ctx.where(_json_path(path), _name_at(doc, path)))


def _schema_message(error: Any) -> str:
    """jsonschema's message, said more plainly for the common cases."""
    kind, value = error.validator, error.validator_value
    if kind == "exclusiveMinimum":
        return f"must be greater than {value}, got {error.instance!r}"
    if kind in ("minProperties", "maxProperties") and error.absolute_path and \
            error.absolute_path[-1] == "shape":
        return "a shape is exactly one of box, cylinder or mesh"
    if kind == "not":
        return f"{error.instance!r} is reserved for the world frame"
    if kind == "pattern":
        return (f"{error.instance!r} is not a name (letters of any script, digits, _ . -; not "
                "starting with a digit)")
    return str(error.message)


def _json_path(parts: list[str | int]) -> str:
    return "$" + "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in parts)


def _name_at(doc: Any, parts: list[str | int]) -> str | None:
    """The name of the object a JSON path lies in, if it lies in one."""
    if len(parts) >= 2 and parts[0] == "objects" and isinstance(parts[1], int):
        obj = doc["objects"][parts[1]]
        if isinstance(obj, dict) and isinstance(obj.get("name"), str):
            return str(obj["name"])
    return None


def _tolerance(doc: dict[str, Any], objects: tuple[SceneObject, ...], ctx: _Ctx) -> float:
    """The scene's tolerance; when it sets none, DEFAULT_TOLERANCE, or less for thin objects:
    TOLERANCE_SHARE of the smallest extent of any object."""
    if "tolerance" not in doc:
        return default_tolerance(objects)
    value = _float(doc["tolerance"])
    if not math.isfinite(value):
        raise ModelError(f"tolerance {value} is not a finite number", ctx.where("$.tolerance"))
    return value


def default_tolerance(objects: tuple[SceneObject, ...]) -> float:
    """The tolerance of a scene that sets none: DEFAULT_TOLERANCE, or TOLERANCE_SHARE of the
    smallest extent of its thinnest object when that is less."""
    extents = [h - lo for o in objects for lo, h in zip(o.lo, o.hi, strict=True) if h > lo]
    return min([DEFAULT_TOLERANCE] + [TOLERANCE_SHARE * e for e in extents])


# -- objects --------------------------------------------------------------------------------------

def _read_objects(items: list[dict[str, Any]], ctx: _Ctx) -> list[_Spec]:
    first: dict[str, int] = {}
    specs = []
    for i, item in enumerate(items):
        name = str(item["name"])
        if name in first:
            raise ModelError(f"duplicate object name {name!r} (first at $.objects[{first[name]}])",
                             ctx.where(f"$.objects[{i}].name", name))
        first[name] = i
        _check_class(str(item["class"]), i, name, ctx)
        declared = tuple((str(d["relation"]), str(d["ref"])) for d in item.get("declared", ()))
        mass = _float(item["mass"]) if "mass" in item else None
        if mass is not None and not math.isfinite(mass):
            where = ctx.where(f"$.objects[{i}].mass", name)
            raise ModelError(f"mass {mass} is not a finite number", where)
        specs.append(_Spec(i, name, str(item["class"]), str(item["pose"]["ref"]),
                           _read_pose(item["pose"], i, name, ctx),
                           _read_shape(item["shape"], i, name, ctx), declared,
                           next(iter(item["shape"].values())).get("has_top"), mass))
    return specs


def _check_class(cls: str, i: int, name: str, ctx: _Ctx) -> None:
    known = ctx.known_classes
    if known is None or cls in known:
        return
    import difflib  # for the message only

    close = difflib.get_close_matches(cls, sorted(known), n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    raise ModelError(f"{cls!r} is not a class of the Kitting ontology{hint}",
                     ctx.where(f"$.objects[{i}].class", name))


def _float(v: Any) -> float:
    """A JSON number as a float; an integer too large for a float becomes +-inf."""
    try:
        return float(v)
    except OverflowError:
        return math.inf if v > 0 else -math.inf


def _vec(values: list[Any]) -> tuple[float, float, float]:
    return (_float(values[0]), _float(values[1]), _float(values[2]))


def _read_pose(pose: dict[str, Any], i: int, name: str, ctx: _Ctx) -> Pose:
    for key in ("point", "x_axis", "z_axis"):
        for k, v in enumerate(pose[key]):
            if not math.isfinite(_float(v)):
                raise ModelError(f"{key}[{k}] is {v}, not a finite number",
                                 ctx.where(f"$.objects[{i}].pose.{key}[{k}]", name))
    try:
        return Pose(_vec(pose["point"]), _vec(pose["x_axis"]), _vec(pose["z_axis"]))
    except GeometryError as e:
        raise ModelError(e.reason, ctx.where(f"$.objects[{i}].pose.{e.field}", name)) from None


def _read_shape(shape: dict[str, Any], i: int, name: str, ctx: _Ctx) -> Shape:
    kind, params = next(iter(shape.items()))
    path = f"$.objects[{i}].shape.{kind}"
    try:
        base = _float(params.get("base", 0.0))
        if kind == "box":
            return Box(_float(params["length"]), _float(params["width"]),
                       _float(params["height"]), base)
        if kind == "cylinder":
            return Cylinder(_float(params["radius"]), _float(params["height"]), base)
        scale = _float(params.get("scale", 1.0))
        where = ctx.where(f"{path}.file", name)
        return Mesh(mesh_vertices(ctx.base_dir / str(params["file"]), scale, where,
                                  MeshLimits(ctx.base_dir, ctx.max_mesh_bytes, ctx.mesh_outside)))
    except GeometryError as e:
        raise ModelError(e.reason, ctx.where(f"{path}.{e.field}", name)) from None


# -- references -----------------------------------------------------------------------------------

def _chain_order(specs: list[_Spec], ctx: _Ctx) -> list[int]:
    """Indices of specs so that every object comes after its reference object."""
    by_name = {s.name: s for s in specs}
    for s in specs:
        if s.ref != WORLD and s.ref not in by_name:
            raise ModelError(f"unknown reference object {s.ref!r} (neither {WORLD!r} nor an "
                             "object of this scene)",
                             ctx.where(f"$.objects[{s.index}].pose.ref", s.name))
    placed: set[str] = set()
    order: list[int] = []
    for s in specs:
        chain = list(_chain(s, by_name, placed, ctx))
        for link in reversed(chain):
            placed.add(link.name)
            order.append(link.index)
    return order


def _chain(start: _Spec, by_name: dict[str, _Spec], placed: set[str],
           ctx: _Ctx) -> Iterator[_Spec]:
    """`start` and its unplaced references, nearest first; a cycle is an error."""
    seen: list[str] = []
    s: _Spec | None = start
    while s is not None and s.name not in placed:
        if s.name in seen:
            cycle = " -> ".join([*seen[seen.index(s.name):], s.name])
            raise ModelError(f"pose references form a cycle: {cycle}",
                             ctx.where(f"$.objects[{s.index}].pose.ref", s.name))
        seen.append(s.name)
        yield s
        s = by_name.get(s.ref)


def _place(specs: list[_Spec], order: list[int], ctx: _Ctx) -> tuple[SceneObject, ...]:
    """World transforms and bounds, chaining each pose to its reference's world transform."""
    world: dict[str, NDArray[np.float64]] = {}
    for i in order:
        s = specs[i]
        local = s.pose.matrix()
        world[s.name] = local if s.ref == WORLD else world[s.ref] @ local
    objects = []
    for i, s in enumerate(specs):
        m = world[s.name]
        lo, hi = s.shape.world_bounds(m)
        _check_extent(float(np.abs(np.concatenate([lo, hi])).max()), i, s.name, ctx)
        objects.append(SceneObject(s.name, s.cls, s.ref, matrix_to_tuple(m), _vec(list(lo)),
                                   _vec(list(hi)), s.declared, type(s.shape).__name__.lower(),
                                   *_local(s.shape), has_top=s.has_top, mass=s.mass))
    return tuple(objects)


def _local(shape: Shape) -> tuple[tuple[float, float, float], float, tuple[Any, ...]]:
    """A shape in its own frame, as a SceneObject keeps it: size, base, vertices."""
    if isinstance(shape, Box):
        return (shape.length, shape.width, shape.height), shape.base, ()
    if isinstance(shape, Cylinder):
        d = 2.0 * shape.radius
        return (d, d, shape.height), shape.base, ()
    v = shape.vertices
    return _vec(list(v.max(axis=0) - v.min(axis=0))), float(v[:, 2].min()), tuple(map(_vec, v))


def _check_extent(far: float, i: int, name: str, ctx: _Ctx) -> None:
    """An object within MAX_EXTENT metres of the world origin (its pose and shape chained)."""
    if not far <= MAX_EXTENT:
        raise ModelError(f"the object reaches {far:.3g} m from the world origin; a scene lies "
                         f"within {MAX_EXTENT:.0e} m of it (a unit mix-up, or a wrong pose?)",
                         ctx.where(f"$.objects[{i}]", name))


def _check_declared(specs: list[_Spec], ctx: _Ctx) -> None:
    names = {s.name for s in specs}
    for s in specs:
        for k, (_, other) in enumerate(s.declared):
            if other == s.name or other not in names:
                why = ("itself" if other == s.name else
                       f"the {WORLD!r} frame (only an object holds another)" if other == WORLD
                       else f"unknown object {other!r}")
                raise ModelError(f"declared in or on {why}",
                                 ctx.where(f"$.objects[{s.index}].declared[{k}].ref", s.name))
