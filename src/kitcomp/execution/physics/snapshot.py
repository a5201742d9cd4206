"""Snapshots of the twin: objects where their bodies are, as a Scene and as scene.json.

An object's shape is kept in its own frame (SceneObject.size, base, vertices), so a snapshot says
where each object is and how it is turned (a part that fell on its side is tilted), and its world
bounds follow from that, as a scene file's do. `scene_document` writes the scene.json form:
every pose relative to the object the snapshot says it rests on or hangs from.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from kitcomp.execution.physics.mjcf import frame, local_size
from kitcomp.geometry.shapes import Box, Cylinder, Mesh, Shape
from kitcomp.model.scene import WORLD, Matrix4, Scene, SceneObject

#: The `source` of a snapshot the physics twin took.
PHYSICS_SOURCE = "(physics twin)"
#: Decimal places of lengths in scene.json (micrometres).
DIGITS = 6


def shape_of(o: SceneObject) -> Shape:
    """The object's shape in the frame `mjcf.frame(o)`."""
    if o.shape == "mesh" and o.vertices:
        return Mesh(np.array(o.vertices, dtype=np.float64))
    length, width, height = local_size(o)
    base = o.base if o.size is not None else 0.0
    if o.shape == "cylinder" and o.size is not None:
        return Cylinder(length / 2.0, height, base)
    return Box(max(length, 1e-9), max(width, 1e-9), max(height, 1e-9), base)


def _tuple(m: NDArray[np.float64]) -> Matrix4:
    r = [tuple(float(v) for v in row) for row in m]
    return (r[0], r[1], r[2], r[3])  # type: ignore[return-value]


class Placer:
    """Where an object is when the body it belongs to is somewhere else: its transform and its
    shape's frame, relative to the body's frame as the scene had it."""

    def __init__(self, o: SceneObject, body_frame: NDArray[np.float64]) -> None:
        self.object = o
        inverse = np.linalg.inv(body_frame)
        self.transform = inverse @ np.array(o.transform, dtype=np.float64)
        self.frame = inverse @ frame(o)
        self.shape = shape_of(o)

    def box(self, body: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The object's world bounds (lo, hi) with its body at world transform `body`."""
        return self.shape.world_bounds(body @ self.frame)

    def at(self, body: NDArray[np.float64], ref: str, noise: NDArray[np.float64] | None = None,
           declared: tuple[tuple[str, str], ...] = ()) -> SceneObject:
        """The object with its body at world transform `body`, posed relative to `ref`, its
        position off by `noise` (a sensor's error), if given, declared in or on nothing more
        than `declared`."""
        transform, shape_frame = body @ self.transform, body @ self.frame
        if noise is not None:
            transform[:3, 3] += noise
            shape_frame[:3, 3] += noise
        lo, hi = self.shape.world_bounds(shape_frame)
        return replace(self.object, ref=ref, transform=_tuple(transform), declared=declared,
                       lo=(float(lo[0]), float(lo[1]), float(lo[2])),
                       hi=(float(hi[0]), float(hi[1]), float(hi[2])))


def _round(values: Sequence[float] | NDArray[np.float64]) -> list[float]:
    return [round(float(v), DIGITS) + 0.0 for v in values]


def _shape_doc(o: SceneObject) -> dict[str, Any]:
    length, width, height = local_size(o)
    extra: dict[str, Any] = {}
    if o.size is not None and o.base and o.shape != "mesh":
        extra["base"] = round(o.base, DIGITS)
    if o.has_top is not None:
        extra["has_top"] = o.has_top
    if o.shape == "cylinder" and o.size is not None:
        return {"cylinder": {"radius": round(length / 2.0, DIGITS),
                             "height": round(height, DIGITS), **extra}}
    return {"box": {"length": round(length, DIGITS), "width": round(width, DIGITS),
                    "height": round(height, DIGITS), **extra}}


def _doc_frame(o: SceneObject) -> NDArray[np.float64]:
    """The frame scene.json poses `o` by: its own; a mesh's, moved to the bottom centre of its
    vertices' box; an object of unknown shape, its bounds' bottom centre."""
    if o.size is None:
        return frame(o)
    transform = np.array(o.transform, dtype=np.float64)
    if o.shape != "mesh":
        return transform
    vertices = np.array(o.vertices, dtype=np.float64)
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    local = np.eye(4)
    local[:3, 3] = ((lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0, lo[2])
    return transform @ local


def scene_document(scene: Scene, description: str = "") -> dict[str, Any]:
    """The scene.json form of a snapshot (schemas/scene.schema.json), its stamp included.

    A box or cylinder is written as it is; a mesh (whose vertices a scene.json cannot hold) as
    the box of its vertices in its own frame; an object of unknown shape as the box of its
    bounds. Poses are relative to each object's `ref`.
    """
    frames = {o.name: _doc_frame(o) for o in scene.objects}
    objects = []
    for o in scene.objects:
        m = frames[o.name] if o.ref == WORLD else np.linalg.inv(frames[o.ref]) @ frames[o.name]
        item: dict[str, Any] = {
            "name": o.name, "class": o.cls,
            "pose": {"ref": o.ref, "point": _round(m[:3, 3]), "x_axis": _round(m[:3, 0]),
                     "z_axis": _round(m[:3, 2])},
            "shape": _shape_doc(o)}
        if o.mass is not None:
            item["mass"] = o.mass
        objects.append(item)
    doc: dict[str, Any] = {"tolerance": scene.tolerance, "objects": objects}
    if description:
        doc["description"] = description
    if scene.timestamp:
        doc["timestamp"] = scene.timestamp
    if scene.stamp is not None:
        doc["stamp"] = {"plan": scene.stamp.plan, "step": scene.stamp.step}
    return doc
