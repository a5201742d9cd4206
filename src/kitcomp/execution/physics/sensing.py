"""Sensing the twin: body poses turned into a snapshot a scene file could hold.

Every object is where its body is, its shape in its own frame (a part that fell on its side is
tilted), with the world bounds that follow. What it is posed relative to is what it rests on, as
the geometry shows it to the checks: the smallest open container whose floor it stands on (its
footprint inside the container's), else the highest object whose top face it stands on (their
footprints overlapping), else the world; the robot, for what it holds or wears. Another name of
a body (a kit and its tray) keeps its reference. A sensor's error (pose noise, metres) can be
added to every position but the robot's own.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from kitcomp.execution.physics.mjcf import frame
from kitcomp.execution.physics.roles import Roles
from kitcomp.execution.physics.snapshot import PHYSICS_SOURCE, Placer
from kitcomp.model.scene import WORLD, Scene, SceneObject, Stamp

Mat = NDArray[np.float64]
Box = tuple[NDArray[np.float64], NDArray[np.float64]]


class Sensor:
    """The snapshots of one cell (the scene it was built from, its roles, its floors)."""

    def __init__(self, scene: Scene, roles: Roles, floor: float, pose_noise: float = 0.0,
                 seed: int = 0) -> None:
        self.scene, self.roles, self.floor, self.pose_noise = scene, roles, floor, pose_noise
        self.rng = np.random.default_rng(seed)
        robot = scene.get(roles.robot or "")
        self.tool_point = np.eye(4)
        self.tool_point[:3, 3] = robot.bottom
        self.robot = Placer(robot, self.tool_point)
        self.placers = {o.name: Placer(o, frame(scene.get(roles.body_of[o.name])))
                        for o in scene.objects if o.name != robot.name}
        groups: dict[str, list[str]] = {}
        for o in scene.objects:
            if o.name in roles.body_of:
                groups.setdefault(roles.body_of[o.name], []).append(o.name)
        self.outer = {b: _outer(scene, members) for b, members in groups.items()}
        self.static = {b: self.placers[b].box(frame(scene.get(b))) for b in groups
                       if roles.static(b)}
        self.static_top = max((float(hi[2]) for _, hi in self.static.values()), default=0.0)
        self._refs: dict[str, tuple[Mat, str]] = {}
        self._sensed: dict[str, tuple[Mat, SceneObject]] = {}

    def boxes(self, poses: Mapping[str, Mat]) -> dict[str, Box]:
        """The world bounds of the free bodies at `poses`."""
        return {b: self.placers[b].box(m) for b, m in poses.items()}

    def snapshot(self, poses: Mapping[str, Mat], robot: Mat, held: set[str],
                 stamp: Stamp | None = None, noise: bool = True) -> Scene:
        """The cell with its free bodies at `poses` and the robot's tool point at `robot`,
        `held` welded to it; with pose noise unless `noise` is False."""
        roles = self.roles
        refs = self.refs(poses, held)
        sigma = self.pose_noise if noise else 0.0
        jitter = {b: self.rng.normal(0.0, sigma, 3) for b in sorted(set(roles.body_of.values()))
                  } if sigma > 0.0 else {}
        objects = []
        for o in self.scene.objects:
            if o.name == roles.robot:
                objects.append(self.robot.at(robot, o.ref))
                continue
            body = roles.body_of[o.name]
            if body not in poses:
                objects.append(o if body not in jitter else self.placers[o.name].at(
                    frame(self.scene.get(body)), o.ref, jitter[body], o.declared))
                continue
            objects.append(self._sense(o, poses[body], refs.get(o.name, o.ref),
                                       jitter.get(body)))
        return Scene(tuple(objects), self.scene.tolerance, source=PHYSICS_SOURCE, stamp=stamp)

    def _sense(self, o: SceneObject, pose: Mat, ref: str,
               noise: NDArray[np.float64] | None) -> SceneObject:
        """`o` with its body at `pose`: the last one sensed, when nothing has changed."""
        last = self._sensed.get(o.name)
        if noise is None and last is not None and last[1].ref == ref and \
                np.array_equal(last[0], pose):
            return last[1]
        sensed = self.placers[o.name].at(pose, ref, noise)
        if noise is None:
            self._sensed[o.name] = (pose.copy(), sensed)
        return sensed

    def refs(self, poses: Mapping[str, Mat], held: set[str]) -> dict[str, str]:
        """What each moving object is posed relative to (see the module docstring); a body at
        rest where it was keeps what it rested on."""
        roles = self.roles
        boxes = {**self.static, **self.boxes(poses)}
        names = sorted(boxes)
        table = (np.array([boxes[n][0] for n in names]), np.array([boxes[n][1] for n in names]),
                 np.array([n in roles.open_top for n in names]), names)
        out: dict[str, str] = {}
        for body, pose in poses.items():
            last = self._refs.get(body)
            if body in held:
                out[body] = roles.robot or WORLD
            elif last is not None and last[1] != roles.robot and np.array_equal(last[0], pose):
                out[body] = last[1]
            else:
                support = self._support(body, boxes[body], table)
                out[body] = WORLD if support is None else self.outer[roles.body_of[support]]
        self._refs = {b: (poses[b].copy(), out[b]) for b in poses}
        for name, body in roles.body_of.items():
            if name != body and body in poses:
                ref = self.scene.get(name).ref
                out[name] = ref if roles.body_of.get(ref) == body else body
        return _without_cycles(out, self.scene)

    def _support(self, body: str, box: Box, table: tuple[Mat, Mat, NDArray[np.bool_],
                                                         list[str]]) -> str | None:
        """What `body` (world bounds `box`) rests on (see the module docstring)."""
        t, (lo, hi), (los, his, opened, names) = self.scene.tolerance, box, table
        others = np.array([n != body for n in names])
        footprint_in = ((los[:, :2] - t <= lo[:2]) & (hi[:2] <= his[:, :2] + t)).all(axis=1)
        on_floor = (los[:, 2] - t <= lo[2]) & (lo[2] <= los[:, 2] + self.floor + 2.0 * t)
        inside = opened & footprint_in & on_floor & others
        if inside.any():
            area = np.where(inside, (his[:, 0] - los[:, 0]) * (his[:, 1] - los[:, 1]), np.inf)
            return names[int(np.argmin(area))]
        overlap = ((los[:, :2] < hi[:2]) & (lo[:2] < his[:, :2])).all(axis=1)
        on = overlap & (np.abs(lo[2] - his[:, 2]) <= 2.0 * t) & others
        if on.any():
            return names[int(np.argmax(np.where(on, his[:, 2], -np.inf)))]
        return None


def _outer(scene: Scene, members: list[str]) -> str:
    """The member of a body that no other member is posed relative to (a kit, not its tray):
    what something resting on the body rests on."""
    refs = {scene.get(m).ref for m in members}
    outer = [m for m in members if m not in refs]
    return outer[0] if outer else members[0]


def _without_cycles(refs: dict[str, str], scene: Scene) -> dict[str, str]:
    """`refs`, an object whose chain of references comes back to it posed in the world."""
    def ref_of(name: str) -> str:
        return refs.get(name, scene.get(name).ref if scene.has(name) else WORLD)

    for name in sorted(refs):
        seen, here = {name}, ref_of(name)
        while here != WORLD:
            if here in seen:
                refs[name] = WORLD
                break
            seen.add(here)
            here = ref_of(here)
    return refs
