"""What a scene file says for a physics model: shapes in their own frame, open tops, masses, and
the stamp of a run's snapshot (the plan and the step it was taken after)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from kitcomp.errors import LoadError, ModelError
from kitcomp.loaders.scene import parse_scene, read_scene
from kitcomp.model.scene import Scene, SceneObject, Stamp

ROOT = Path(__file__).resolve().parents[1]
INITIAL = ROOT / "examples" / "a2b2c1" / "scenes" / "00-initial.json"


def _doc() -> dict[str, Any]:
    """A table, an open tray on it (a kilogram), a cylinder in the tray, stamped."""
    def pose(ref: str, point: list[float], x_axis: tuple[int, ...] = (1, 0, 0)) -> dict[str, Any]:
        return {"ref": ref, "point": point, "x_axis": list(x_axis), "z_axis": [0, 0, 1]}

    return {
        "tolerance": 0.004,
        "stamp": {"plan": "sha256:0123456789abcdef", "step": 7},
        "objects": [
            {"name": "table", "class": "WorkTable", "pose": pose("world", [0, 0, 0]),
             "shape": {"box": {"length": 1.0, "width": 0.8, "height": 0.75}}},
            {"name": "tray", "class": "KitTray", "pose": pose("table", [0, 0, 0.75], (0, 1, 0)),
             "mass": 1.0, "shape": {"box": {"length": 0.3, "width": 0.2, "height": 0.05,
                                            "has_top": False}}},
            {"name": "part", "class": "Part", "pose": pose("tray", [0.05, 0, 0]),
             "shape": {"cylinder": {"radius": 0.02, "height": 0.03, "base": -0.01}}},
        ],
    }


def test_shapes_are_kept_in_their_own_frame_with_open_tops_and_masses() -> None:
    scene = parse_scene(json.dumps(_doc()), "cell.json")
    table, tray, part = scene.objects
    assert table.size == (1.0, 0.8, 0.75) and table.has_top is None and table.mass is None
    assert tray.size == (0.3, 0.2, 0.05) and tray.has_top is False and tray.mass == 1.0
    assert part.size == (0.04, 0.04, 0.03) and part.base == -0.01 and part.shape == "cylinder"
    # the tray is turned a quarter about z: its length lies along the world's y
    assert tray.hi[1] - tray.lo[1] == pytest.approx(0.3)
    assert part.lo[2] == pytest.approx(0.74)


def test_a_snapshot_says_which_plan_and_step_it_follows() -> None:
    scene = parse_scene(json.dumps(_doc()), "cell.json")
    assert scene.stamp == Stamp("sha256:0123456789abcdef", 7)
    doc = _doc()
    del doc["stamp"]
    assert parse_scene(json.dumps(doc), "cell.json").stamp is None


def test_the_shipped_scenes_read_as_before() -> None:
    scene = read_scene(INITIAL)
    assert scene.stamp is None
    assert all(o.has_top is None and o.mass is None and o.size is not None
               for o in scene.objects)
    assert scene.get("part_c_1").size == pytest.approx((0.04, 0.04, 0.03))


def test_a_mesh_keeps_its_vertices(tmp_path: Path) -> None:
    import trimesh

    trimesh.creation.box(extents=(0.2, 0.1, 0.4)).export(tmp_path / "block.stl")
    doc = _doc()
    doc["objects"][2]["shape"] = {"mesh": {"file": "block.stl"}}
    (tmp_path / "cell.json").write_text(json.dumps(doc))
    part = read_scene(tmp_path / "cell.json").get("part")
    assert len(part.vertices) == 8
    assert part.size == pytest.approx((0.2, 0.1, 0.4)) and part.base == pytest.approx(-0.2)


@pytest.mark.parametrize(("path", "value", "words"), [
    (("stamp", "step"), -1, "$.stamp.step"),
    (("stamp", "step"), 1.5, "$.stamp.step"),
    (("stamp", "plan"), "", "$.stamp.plan"),
    (("objects", 1, "mass"), 0, "must be greater than 0"),
    (("objects", 1, "shape", "box", "has_top"), "no", "$.objects[1].shape.box.has_top"),
])
def test_bad_physical_fields_are_refused_with_where(path: tuple[Any, ...], value: Any,
                                                   words: str) -> None:
    doc = _doc()
    target = doc
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    with pytest.raises(LoadError) as caught:
        parse_scene(json.dumps(doc), "cell.json")
    assert words in caught.value.message()
    assert "\n" not in caught.value.message()


def test_a_mass_too_large_for_a_float_is_refused() -> None:
    text = json.dumps(_doc()).replace('"mass": 1.0', '"mass": 1' + "0" * 400)
    with pytest.raises(ModelError, match="not a finite number"):
        parse_scene(text, "cell.json")


def test_scene_values_refuse_impossible_physics() -> None:
    box = SceneObject("a", "Part", "world", ((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0),
                                             (0.0, 0.0, 1.0, 0.0), (0.0, 0.0, 0.0, 1.0)),
                      (0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
    from dataclasses import replace

    for bad in ({"mass": 0.0}, {"mass": float("nan")}, {"size": (1.0, -1.0, 1.0)},
                {"base": float("inf")}):
        with pytest.raises(ValueError):
            replace(box, **bad)
    for stamp in (("", 1), ("p", -1), ("p", True)):
        with pytest.raises(ValueError):
            Stamp(*stamp)  # type: ignore[arg-type]
    assert Scene((box,), stamp=Stamp("p", 0)).stamp == Stamp("p", 0)
