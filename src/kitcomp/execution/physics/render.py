"""3-D pictures of a cell: a snapshot drawn by MuJoCo's offscreen renderer.

Every object is drawn where the snapshot has it (its open containers as floors and walls, the
robot's tool volume translucent); chosen objects are drawn in a highlight colour, and ghosts
(where an object should have been) translucent green. The picture comes with the pixel where
each labelled object is (its top), for the labels `picture.py` writes beside it.

Rendering needs OpenGL: without a display MuJoCo is told to use EGL (MUJOCO_GL=egl; osmesa
works too, where installed). Where no renderer can be had, NoRenderer says so in one line, and
callers draw the 2-D views instead.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from kitcomp.errors import KitcompError
from kitcomp.execution.physics.engine import load_mujoco
from kitcomp.execution.physics.mjcf import GHOST, OFFSCREEN, cell_mjcf
from kitcomp.execution.physics.roles import find_roles, floor_thickness
from kitcomp.execution.physics.settings import Settings
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.scene import Scene, SceneObject
from kitcomp.model.vocabulary import PART

#: The colour (RGBA) of highlighted objects.
HIGHLIGHT = (0.9, 0.1, 0.5, 1.0)


class NoRenderer(KitcompError):
    """No OpenGL renderer could be had for a 3-D picture."""


@dataclass(frozen=True)
class View:
    """Where the camera looks from: azimuth and elevation (degrees), and how far out (a
    multiple of the cell's size); `focus` names objects to look at (the whole cell if empty)."""

    azimuth: float = 135.0
    elevation: float = -32.0
    distance: float = 1.05
    focus: tuple[str, ...] = ()


@dataclass(frozen=True)
class Picture:
    """An image (height x width x 3, uint8) and the pixel (x, y) of each labelled object."""

    image: NDArray[np.uint8] = field(repr=False)
    anchors: dict[str, tuple[float, float]]


def _extent(objects: Sequence[SceneObject]) -> tuple[NDArray[np.float64], float]:
    lo = np.min([o.lo for o in objects], axis=0)
    hi = np.max([o.hi for o in objects], axis=0)
    return (lo + hi) / 2.0, float(np.linalg.norm(hi - lo))


def render(scene: Scene, knowledge: Knowledge, *, highlight: Sequence[str] = (),
           ghosts: Sequence[SceneObject] = (), labels: Sequence[str] = (),
           view: View | None = None, size: tuple[int, int] = (1200, 800)) -> Picture:
    """A picture of `scene` (see the module docstring); `labels` (default: the highlighted
    objects and the ghosts) get anchors. NoRenderer where OpenGL cannot be had."""
    width, height = size
    if not (0 < width <= OFFSCREEN[0] and 0 < height <= OFFSCREEN[1]):
        raise ValueError(f"a picture is at most {OFFSCREEN[0]} x {OFFSCREEN[1]} pixels")
    mj = load_mujoco("a 3-D picture")
    view = view or View()
    settings = Settings()
    floor = floor_thickness(scene, settings.wall)
    roles = find_roles(scene, knowledge, floor)
    parts = frozenset(o.name for o in scene.objects if knowledge.tree.is_a(o.cls, PART))
    model = mj.MjModel.from_xml_string(cell_mjcf(scene.objects, roles, settings, floor, parts,
                                                 fixed=True, ghosts=ghosts))
    bodies = {roles.body_of.get(n, n) for n in highlight}
    for g in range(model.ngeom):
        if str(mj.mj_id2name(model, mj.mjtObj.mjOBJ_GEOM, g)).split("/")[0] in bodies:
            model.geom_rgba[g] = HIGHLIGHT
    data = mj.MjData(model)
    mj.mj_forward(model, data)
    focus = [scene.get(n) for n in view.focus if scene.has(n)] or list(scene.objects)
    centre, span = _extent(focus)
    _, whole = _extent(scene.objects)
    camera = mj.MjvCamera()
    camera.lookat[:] = centre
    camera.distance = view.distance * max(span, 0.25 * whole, 0.3)
    camera.azimuth, camera.elevation = view.azimuth, view.elevation
    try:
        renderer = mj.Renderer(model, height, width)
    except Exception as e:  # each OpenGL back end fails in its own way
        reason = " ".join(str(e).split())[:160] or type(e).__name__
        raise NoRenderer(f"no OpenGL renderer for 3-D pictures ({reason}); set MUJOCO_GL=egl "
                         "or osmesa where one is installed") from None
    try:
        renderer.update_scene(data, camera=camera)
        image = renderer.render().copy()
        anchors = {n: _pixel(renderer.scene.camera[0], _anchor(scene, ghosts, n), size)
                   for n in (labels or (*highlight, *(f"{GHOST}{g.name}" for g in ghosts)))
                   if scene.has(n) or n.startswith(GHOST)}
    finally:
        renderer.close()
    return Picture(image, anchors)


def _anchor(scene: Scene, ghosts: Sequence[SceneObject], name: str) -> NDArray[np.float64]:
    if name.startswith(GHOST):
        o = next(g for g in ghosts if f"{GHOST}{g.name}" == name)
    else:
        o = scene.get(name)
    return np.array(o.top, dtype=np.float64)


def _pixel(camera: object, point: NDArray[np.float64],
           size: tuple[int, int]) -> tuple[float, float]:
    """Where `point` (world) lands in the picture, through MuJoCo's OpenGL camera: its forward
    and up axes and its frustum at the near plane, as wide as the picture's aspect makes it."""
    pos = np.array(camera.pos)  # type: ignore[attr-defined]
    forward = np.array(camera.forward)  # type: ignore[attr-defined]
    up = np.array(camera.up)  # type: ignore[attr-defined]
    near = float(camera.frustum_near)  # type: ignore[attr-defined]
    top, bottom = float(camera.frustum_top), float(camera.frustum_bottom)  # type: ignore[attr-defined]
    width, height = size
    d = point - pos
    depth = max(float(np.dot(d, forward)), 1e-9)
    x = near * float(np.dot(d, np.cross(forward, up))) / depth
    y = near * float(np.dot(d, up)) / depth
    half_width = (top - bottom) / 2.0 * width / height
    return (x / half_width + 1.0) / 2.0 * width, (top - y) / (top - bottom) * height
