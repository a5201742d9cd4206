"""A digital twin for dry runs: the kinematic model of the cell (kitcomp.execution.kinematics)
driven by a plan without a robot, from the cell's own geometry, each step's scene a prediction;
failures injected on demand. `Twin` is the same model as a source of scenes for the monitor
(`kitcomp monitor --twin`): it carries out each step as the monitor reaches it."""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import replace
from typing import Any

from kitcomp.errors import ModelError
from kitcomp.execution.kinematics import Kinematics, sub
from kitcomp.model.cell import Cell
from kitcomp.model.plan import PlanStep
from kitcomp.model.scene import Scene, SceneObject
from kitcomp.model.soap import Atom, Literal
from kitcomp.model.state import State
from kitcomp.model.vocabulary import END_EFFECTOR, ROBOT

#: The `source` of a scene the digital twin predicted (no snapshot was there).
TWIN_SOURCE = "(digital twin)"


def start_scene(cell: Cell) -> Scene:
    """The cell's initial geometry, with each kit its files name but do not place (NIST's kits
    exist in the goal file only) posed on its kit tray, as kitcomp's own files place a kit."""
    if cell.scene is None:
        raise ModelError("the cell has no geometry (its init file poses and shapes no object): "
                         "give it one, or a scene with --scene", cell.provenance.init)
    scene = cell.scene
    added = []
    types = cell.problem.type_map()
    for order in cell.kitting.kits:
        if scene.has(order.kit) or not scene.has(order.tray) or order.kit not in types:
            continue
        tray = scene.get(order.tray)
        added.append(SceneObject(order.kit, types[order.kit], tray.name, tray.transform,
                                 tray.lo, tray.hi, (), tray.shape))
    return replace(scene, objects=scene.objects + tuple(added)) if added else scene


def scene_json(scene: Scene, description: str = "") -> dict[str, Any]:
    """A snapshot as scene.json: each object an axis-aligned box of its bounds (a prediction),
    posed relative to the same reference object as before, so what rests on what is kept, and
    declared in or on what the robot put it in or on."""
    objects = []
    for o in scene.objects:
        size = sub(o.hi, o.lo)
        ref = o.ref if o.ref in scene.names else "world"
        origin = scene.get(ref).bottom if ref != "world" else (0.0, 0.0, 0.0)
        item: dict[str, Any] = {
            "name": o.name, "class": o.cls,
            "pose": {"ref": ref, "point": [round(v, 6) for v in sub(o.bottom, origin)],
                     "x_axis": [1, 0, 0], "z_axis": [0, 0, 1]},
            "shape": {"box": {"length": round(size[0], 6), "width": round(size[1], 6),
                              "height": round(size[2], 6)}},
        }
        if o.declared:
            item["declared"] = [{"relation": r, "ref": other} for r, other in o.declared]
        objects.append(item)
    doc: dict[str, Any] = {"tolerance": scene.tolerance, "objects": objects}
    if description:
        doc["description"] = description
    return doc


def carried_by(cell: Cell, atoms: Iterable[Atom]) -> tuple[str | None, str | None]:
    """The end effector the robot wears and the object it holds, as the symbolic state says.

    Read through the ontology: an action whose primitive grasps adds atoms that relate the
    robot to the grasped object; one whose primitive attaches a tool adds atoms that relate the
    robot to the end effector. Those atoms in the state name the held object and the tool.
    """
    domain = cell.knowledge.domain
    held_at: dict[str, int] = {}
    tool_at: dict[str, int] = {}
    for action in domain.actions:
        operation = cell.knowledge.repertoire.operation(action.primitive)
        if operation not in ("grasp", "attach"):
            continue
        types = {p.name: p.type for p in action.parameters}
        robots = {n for n, t in types.items() if domain.is_subtype(t, ROBOT)}
        if operation == "grasp":
            objects, table = {action.primitive.parameter}, held_at
        else:
            objects = {n for n, t in types.items() if domain.is_subtype(t, END_EFFECTOR)}
            table = tool_at
        for e in action.effect:
            if isinstance(e, Literal) and e.positive and robots & set(e.atom.args):
                for i, arg in enumerate(e.atom.args):
                    if arg in objects:
                        table[e.atom.predicate] = i
    held = sorted(a.args[held_at[a.predicate]] for a in atoms if a.predicate in held_at)
    tools = sorted(a.args[tool_at[a.predicate]] for a in atoms if a.predicate in tool_at)
    return (tools[0] if tools else None), (held[0] if held else None)


def twin_for(cell: Cell, scene: Scene, atoms: Iterable[Atom]) -> Kinematics:
    """A twin of `scene` carrying what the symbolic state says the robot carries."""
    tool, held = carried_by(cell, atoms)
    return Kinematics(cell, scene, tool=tool, held=held)


def simulate(twin: Kinematics, steps: Sequence[PlanStep], fail_step: int = 0,
             failure: str = "") -> Iterator[tuple[int, PlanStep, Scene]]:
    """Each step carried out on the twin (step `fail_step` with `failure`), and the scene after."""
    for number, step in enumerate(steps, start=1):
        twin.step(step, failure if number == fail_step else "", number)
        yield number, step, twin.scene


class Twin:
    """The kinematic twin as the monitor's source of scenes: the cell's geometry first, then,
    for each step the monitor reaches, the scene the model predicts after it. A scene it did not
    predict (a snapshot, say) is taken up with what the symbolic state says the robot carries."""

    def __init__(self, cell: Cell, scene: Scene | None = None) -> None:
        self.cell = cell
        self.start = replace(scene if scene is not None else start_scene(cell),
                             source=TWIN_SOURCE)
        self.model: Kinematics | None = None
        self.last: Scene | None = None
        self.steps = 0

    def first(self, k: int = 0) -> Scene:
        """The scene the run starts from (`k`: a resumed run's count of scenes so far; the
        model's last prediction when it has one)."""
        return self.last if self.last is not None and k > 0 else self.start

    def __call__(self, k: int, current: Scene, step: PlanStep, state: State) -> Scene:
        if self.model is None or current is not self.last:
            self.model = twin_for(self.cell, replace(current, source=self.start.source),
                                  state.atoms)
        self.steps += 1
        self.model.step(step, number=self.steps)
        scene = self.model.scene  # posed from `current`, whose source it keeps: the twin's
        self.last = scene if scene.source == TWIN_SOURCE else replace(scene, source=TWIN_SOURCE)
        return self.last
