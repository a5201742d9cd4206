"""A cell as a MuJoCo model (MJCF text): static furniture, free bodies, the robot's tool point.

Every object's shape becomes geoms in its own frame: a box, a cylinder or a mesh (its convex
hull, as MuJoCo collides meshes); an open one (roles.py) a floor and walls inside its bounds, so
that things lie in it. The fixed furniture's geoms belong to the world; a free body carries the
geoms of its object, with its mass (the file's, spread by volume) or the density of the settings.
The robot is a mocap body at its tool point (the bottom centre of its tool volume) whose box is
drawn but collides with nothing; each free body has a weld to it, off until a grasp or a tool
change turns it on. Geoms are named `object/k`, so a contact names its objects.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from kitcomp.execution.physics.roles import Roles
from kitcomp.execution.physics.settings import Settings
from kitcomp.model.scene import SceneObject

#: Segments of an open cylinder's wall.
RING = 16
#: The ground under the cell (the world's z = 0): not an object of the scene.
GROUND = "(ground)"
#: Contact bits (MuJoCo's contype and conaffinity): everything touches everything, except that
#: an object held (its geoms switched to HELD) does not touch the end effector holding it, whose
#: conaffinity lacks the HELD bit: the cup and what it holds move as one.
ORDINARY, HELD = 1, 2
#: Colours (RGBA) by role; pictures change them to highlight objects.
COLOURS = {"static": "0.62 0.62 0.66 1", "free": "0.30 0.55 0.85 1",
           "effector": "0.25 0.25 0.28 1", "robot": "0.95 0.65 0.15 0.35",
           "part": "0.85 0.35 0.25 1", "ghost": "0.1 0.8 0.3 0.5"}
#: The largest picture the offscreen renderer draws (width, height; pixels).
OFFSCREEN = (1600, 1200)
#: The prefix of a ghost's geoms (where an object should have been).
GHOST = "ghost_"


@dataclass(frozen=True)
class Geom:
    """One geom in its object's frame: "box" (half sizes), "cylinder" (radius, half height) or
    "mesh" (vertices), placed at `pos` with rotation `rot`."""

    kind: str
    size: tuple[float, ...]
    pos: NDArray[np.float64]
    rot: NDArray[np.float64]
    vertices: tuple[tuple[float, float, float], ...] = ()

    @property
    def volume(self) -> float:
        if self.kind == "box":
            return 8.0 * self.size[0] * self.size[1] * self.size[2]
        if self.kind == "cylinder":
            return 2.0 * math.pi * self.size[0] ** 2 * self.size[1]
        return 0.0


def frame(o: SceneObject) -> NDArray[np.float64]:
    """The frame an object's geoms are given in: its own, or (no shape known) its bounds'
    bottom centre, axis-aligned."""
    if o.size is not None:
        return np.array(o.transform, dtype=np.float64)
    m = np.eye(4)
    m[:3, 3] = o.bottom
    return m


def local_size(o: SceneObject) -> tuple[float, float, float]:
    """The object's size in the frame of `frame(o)`."""
    if o.size is not None:
        return o.size
    return (o.hi[0] - o.lo[0], o.hi[1] - o.lo[1], o.hi[2] - o.lo[2])


def _box(half: Sequence[float], centre: Sequence[float], yaw: float = 0.0) -> Geom:
    c, s = math.cos(yaw), math.sin(yaw)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return Geom("box", tuple(max(h, 1e-5) for h in half), np.array(centre, dtype=np.float64), rot)


def geoms_of(o: SceneObject, open_top: bool, wall: float) -> list[Geom]:
    """The geoms of `o` in the frame `frame(o)`; an open box or cylinder as a floor and walls
    `wall` thick, inside its bounds."""
    if o.shape == "mesh" and o.vertices:
        return [Geom("mesh", (), np.zeros(3), np.eye(3), o.vertices)]
    length, width, height = local_size(o)
    base = o.base if o.size is not None else 0.0
    cylinder = o.shape == "cylinder" and o.size is not None
    if not open_top:
        if cylinder:
            return [Geom("cylinder", (length / 2.0, height / 2.0),
                         np.array([0.0, 0.0, base + height / 2.0]), np.eye(3))]
        return [_box((length / 2.0, width / 2.0, height / 2.0), (0.0, 0.0, base + height / 2.0))]
    w = min(wall, length / 4.0, width / 4.0, height / 2.0)
    floor = _box((length / 2.0, width / 2.0, w / 2.0), (0.0, 0.0, base + w / 2.0))
    z, hz = base + w + (height - w) / 2.0, (height - w) / 2.0
    if cylinder:
        r = length / 2.0
        side = r * math.tan(math.pi / RING)
        walls = [_box((w / 2.0, side, hz), ((r - w / 2.0) * math.cos(a), (r - w / 2.0)
                                             * math.sin(a), z), a)
                 for a in (2.0 * math.pi * k / RING for k in range(RING))]
        return [Geom("cylinder", (r, w / 2.0), np.array([0.0, 0.0, base + w / 2.0]), np.eye(3)),
                *walls]
    hx, hy = length / 2.0, width / 2.0
    return [floor,
            _box((w / 2.0, hy, hz), (-hx + w / 2.0, 0.0, z)),
            _box((w / 2.0, hy, hz), (hx - w / 2.0, 0.0, z)),
            _box((hx - w, w / 2.0, hz), (0.0, -hy + w / 2.0, z)),
            _box((hx - w, w / 2.0, hz), (0.0, hy - w / 2.0, z))]


def _num(values: Sequence[float] | NDArray[np.float64]) -> str:
    return " ".join(f"{float(v):.9g}" for v in values)


def _xyaxes(rot: NDArray[np.float64]) -> str:
    return _num(np.concatenate([rot[:, 0], rot[:, 1]]))


def _colour(o: SceneObject, roles: Roles, is_part: bool) -> str:
    if o.name == roles.robot:
        return COLOURS["robot"]
    if roles.static(o.name):
        return COLOURS["static"]
    if o.name in roles.effectors:
        return COLOURS["effector"]
    return COLOURS["part"] if is_part else COLOURS["free"]


class _Writer:
    """Builds the MJCF document."""

    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        self.root = ET.Element("mujoco", model="kitcomp cell")
        ET.SubElement(self.root, "compiler", angle="radian", autolimits="true")
        option = ET.SubElement(self.root, "option", timestep=f"{settings.timestep:g}",
                               integrator="implicitfast", cone="elliptic",
                               sleep_tolerance=f"{settings.sleep_speed:g}")
        ET.SubElement(option, "flag", sleep="enable")
        visual = ET.SubElement(self.root, "visual")
        ET.SubElement(visual, "global", offwidth=str(OFFSCREEN[0]), offheight=str(OFFSCREEN[1]))
        ET.SubElement(visual, "quality", shadowsize="4096")
        ET.SubElement(visual, "headlight", ambient="0.35 0.35 0.35", diffuse="0.5 0.5 0.5")
        self.asset = ET.SubElement(self.root, "asset")
        ET.SubElement(self.asset, "texture", type="skybox", builtin="gradient",
                      rgb1="0.98 0.98 1", rgb2="0.82 0.85 0.9", width="64", height="64")
        ET.SubElement(self.asset, "texture", name="grid", type="2d", builtin="checker",
                      rgb1="0.78 0.78 0.76", rgb2="0.72 0.72 0.70", width="256", height="256")
        ET.SubElement(self.asset, "material", name="ground", texture="grid", texrepeat="10 10")
        ET.SubElement(self.root, "default").append(
            ET.Element("geom", friction=f"{settings.friction:g} 0.005 0.0001",
                       contype=str(ORDINARY), conaffinity=str(ORDINARY | HELD),
                       solref="0.004 1", solimp="0.95 0.99 0.0005"))
        self.world = ET.SubElement(self.root, "worldbody")
        self.equality = ET.SubElement(self.root, "equality")
        ET.SubElement(self.world, "light", pos="0 0 4", dir="0 0 -1", directional="true",
                      castshadow="true", diffuse="0.6 0.6 0.6")
        ET.SubElement(self.world, "geom", name=GROUND, type="plane", size="5 5 0.1",
                      material="ground")

    def geoms(self, parent: ET.Element, o: SceneObject, place: NDArray[np.float64],
              geoms: list[Geom], rgba: str, mass: float | None, collide: bool = True,
              tool: bool = False) -> None:
        """`geoms` of `o` under `parent`, their frame placed by `place` in the parent's; a
        `tool`'s do not touch what it holds (see HELD)."""
        total = sum(g.volume for g in geoms)
        for k, g in enumerate(geoms):
            rot = place[:3, :3] @ g.rot
            attrs = {"name": f"{o.name}/{k}", "type": g.kind, "rgba": rgba,
                     "pos": _num(place[:3, :3] @ g.pos + place[:3, 3]), "xyaxes": _xyaxes(rot)}
            if g.kind == "mesh":
                ET.SubElement(self.asset, "mesh", name=f"{o.name}/mesh",
                              vertex=" ".join(_num(v) for v in g.vertices))
                attrs["mesh"] = f"{o.name}/mesh"
            else:
                attrs["size"] = _num(g.size)
            if mass is not None:
                share = g.volume / total if total > 0.0 else 1.0 / len(geoms)
                attrs["mass"] = f"{mass * share:.9g}"
            else:
                attrs["density"] = f"{self.settings.density:g}"
            if not collide:
                attrs.update(contype="0", conaffinity="0", group="1")
            elif tool:
                attrs.update(conaffinity=str(ORDINARY))
            ET.SubElement(parent, "geom", attrs)

    def text(self) -> str:
        ET.indent(self.root)
        return ET.tostring(self.root, encoding="unicode")


def cell_mjcf(objects: Sequence[SceneObject], roles: Roles, settings: Settings, floor: float,
              parts: frozenset[str] = frozenset(), fixed: bool = False,
              ghosts: Sequence[SceneObject] = ()) -> str:
    """The MJCF text of a cell whose objects are `objects` (a scene's), their roles `roles`;
    open containers' floors and walls are `floor` thick. `parts` are drawn in the part colour.
    `fixed`: every object is furniture where it stands (a picture of a snapshot); `ghosts` are
    drawn where they are, translucent, touching nothing (named `ghost_NAME/k`)."""
    writer = _Writer(settings)
    for g in ghosts:
        shape = geoms_of(g, g.name in roles.open_top, floor)
        writer.geoms(writer.world, replace(g, name=f"{GHOST}{g.name}"), frame(g), shape,
                     COLOURS["ghost"], None, collide=False)
    by_name = {o.name: o for o in objects}
    for o in objects:
        rgba = _colour(o, roles, o.name in parts)
        geoms = geoms_of(o, o.name in roles.open_top, floor)
        if o.name == roles.robot:
            body = ET.SubElement(writer.world, "body", name=o.name, mocap="true",
                                 pos=_num(o.bottom))
            place = np.linalg.inv(_at(o.bottom)) @ frame(o)
            writer.geoms(body, o, place, geoms, rgba, None, collide=False)
        elif roles.body_of.get(o.name) != o.name:
            continue  # another name of a body another object is
        elif fixed or roles.static(o.name):
            writer.geoms(writer.world, o, frame(o), geoms, rgba, None)
        else:
            start = frame(o)
            start[2, 3] += roles.lift.get(o.name, 0.0)
            body = ET.SubElement(writer.world, "body", name=o.name, pos=_num(start[:3, 3]),
                                 xyaxes=_xyaxes(start[:3, :3]))
            ET.SubElement(body, "freejoint", name=o.name)
            writer.geoms(body, o, np.eye(4), geoms, rgba, o.mass, tool=o.name in roles.effectors)
            if roles.robot is not None and roles.robot in by_name:
                ET.SubElement(writer.equality, "weld", name=f"hold/{o.name}", body1=roles.robot,
                              body2=o.name, active="false", solref="0.01 1")
    return writer.text()


def _at(point: Sequence[float]) -> NDArray[np.float64]:
    m = np.eye(4)
    m[:3, 3] = point
    return m
