"""Scene snapshots: loading, each kind of bad file rejected with its message, the examples."""

from __future__ import annotations

import copy
import json
import re
from dataclasses import FrozenInstanceError
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from kitcomp.errors import KitcompError, LoadError, ModelError
from kitcomp.geometry import RCC8, Axis, bounds_arrays, gaps, relations
from kitcomp.loaders.scene import parse_scene, read_scene
from kitcomp.model.scene import DEFAULT_TOLERANCE, Scene

from .conftest import EXAMPLE, ONTOLOGIES

SCENES = EXAMPLE / "scenes"

def up() -> list[float]:
    return [0, 0, 1]


def x_axis() -> list[float]:
    return [1, 0, 0]


def kitting_classes() -> set[str]:
    text = (ONTOLOGIES / "kitting.owl").read_text(encoding="utf-8")
    found = set(re.findall(r'owl:Class rdf:about="#(\w+)"', text))
    assert {"Part", "KitTray", "WorkTable"} <= found
    return found


def good() -> dict[str, Any]:
    """A small valid scene: a table, a tray on it (yawed 90 degrees), a part in the tray."""
    return {
        "timestamp": "2024-05-14T09:00:00Z",
        "tolerance": 0.002,
        "objects": [
            {"name": "table", "class": "WorkTable",
             "pose": {"ref": "world", "point": [0, 0, 0], "x_axis": x_axis(), "z_axis": up()},
             "shape": {"box": {"length": 1.0, "width": 0.8, "height": 0.75}}},
            {"name": "tray", "class": "PartsTray",
             "pose": {"ref": "table", "point": [0.1, 0.2, 0.75], "x_axis": [0, 1, 0],
                      "z_axis": up()},
             "shape": {"box": {"length": 0.3, "width": 0.2, "height": 0.05}}},
            {"name": "part", "class": "Part",
             "pose": {"ref": "tray", "point": [0.05, 0, 0], "x_axis": x_axis(), "z_axis": up()},
             "shape": {"cylinder": {"radius": 0.02, "height": 0.03}}},
        ],
    }


def write(tmp_path: Path, doc: dict[str, Any] | str, name: str = "scene.json") -> Path:
    path = tmp_path / name
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc), encoding="utf-8")
    return path


def rejected(tmp_path: Path, doc: dict[str, Any] | str, kind: type[KitcompError],
             *parts: str, **kwargs: Any) -> KitcompError:
    """Load `doc`; it must fail with `kind` and a one-line message holding every part."""
    path = write(tmp_path, doc)
    with pytest.raises(kind) as info:
        read_scene(path, **kwargs)
    message = info.value.message()
    assert "\n" not in message
    assert str(path) in message
    for part in parts:
        assert part in message, (part, message)
    return info.value


# -- a good scene ---------------------------------------------------------------------------------


def test_good_scene_bounds(tmp_path: Path) -> None:
    scene = read_scene(write(tmp_path, good()))
    assert scene.names == ("table", "tray", "part")
    assert scene.tolerance == 0.002 and scene.timestamp == "2024-05-14T09:00:00Z"
    assert scene.source == str(tmp_path / "scene.json")
    table, tray, part = scene.objects
    assert np.allclose(table.lo, (-0.5, -0.4, 0.0)) and np.allclose(table.hi, (0.5, 0.4, 0.75))
    # the tray is yawed 90 degrees: its length runs along world y
    assert np.allclose(tray.lo, (0.0, 0.05, 0.75)) and np.allclose(tray.hi, (0.2, 0.35, 0.8))
    # the part's local x runs along the tray's length, i.e. world y
    assert np.allclose(part.point, (0.1, 0.25, 0.75))
    assert np.allclose(part.lo, (0.08, 0.23, 0.75)) and np.allclose(part.hi, (0.12, 0.27, 0.78))
    assert part.ref == "tray" and part.cls == "Part"
    assert np.allclose(np.array(part.transform)[:3, 0], (0.0, 1.0, 0.0))


def test_scene_values_are_plain_and_frozen(tmp_path: Path) -> None:
    scene = read_scene(write(tmp_path, good()))
    o = scene.objects[1]
    assert all(type(v) is float for v in (*o.lo, *o.hi, *(x for r in o.transform for x in r)))
    with pytest.raises(FrozenInstanceError):
        o.name = "other"  # type: ignore[misc]
    lo, hi = bounds_arrays(scene)
    assert lo.shape == (3, 3) and np.allclose(hi[1], o.hi)
    assert scene.get("part") is scene.objects[2] and scene.index("tray") == 1


def test_defaults_and_string_source() -> None:
    doc = good()
    del doc["tolerance"], doc["timestamp"]
    scene = parse_scene(json.dumps(doc))
    assert scene.tolerance == DEFAULT_TOLERANCE and scene.timestamp is None
    assert isinstance(scene, Scene) and scene.source == "<scene>"


def test_objects_may_come_before_their_reference(tmp_path: Path) -> None:
    doc = good()
    doc["objects"].reverse()
    scene = read_scene(write(tmp_path, doc))
    assert scene.names == ("part", "tray", "table")
    assert np.allclose(scene.get("part").lo, (0.08, 0.23, 0.75))


def test_mesh_scene(tmp_path: Path) -> None:
    import trimesh

    trimesh.creation.box(extents=(0.2, 0.1, 0.4)).export(tmp_path / "block.stl")
    doc = good()
    doc["objects"][2]["shape"] = {"mesh": {"file": "block.stl"}}
    part = read_scene(write(tmp_path, doc)).get("part")
    # box centred on the part's origin: local x (0.2) along world y
    assert np.allclose(part.lo, (0.05, 0.15, 0.55)) and np.allclose(part.hi, (0.15, 0.35, 0.95))


def test_known_classes_accept_the_ontology(tmp_path: Path) -> None:
    scene = read_scene(write(tmp_path, good()), known_classes=kitting_classes())
    assert len(scene.objects) == 3


# -- bad scenes, each with its message ------------------------------------------------------------


def mutate(path: list[str | int], value: Any) -> dict[str, Any]:
    doc = copy.deepcopy(good())
    node: Any = doc
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return doc


def test_invalid_json_names_the_line(tmp_path: Path) -> None:
    text = json.dumps(good(), indent=2).replace('"tray",', '"tray"', 1)
    line = next(i for i, ln in enumerate(text.splitlines(), 1) if '"tray"' in ln) + 1
    rejected(tmp_path, text, LoadError, "invalid JSON", f"line {line}")


def test_duplicate_json_key(tmp_path: Path) -> None:
    text = json.dumps(good()).replace('"tolerance": 0.002', '"tolerance": 0.002, "tolerance": 1')
    rejected(tmp_path, text, LoadError, "duplicate key 'tolerance'")


def test_not_utf8_and_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "latin1.json"
    path.write_bytes('{"description": "caf\xe9", "objects": []}'.encode("latin-1"))
    with pytest.raises(LoadError, match="not UTF-8"):
        read_scene(path)
    with pytest.raises(LoadError, match="no such file"):
        read_scene(tmp_path / "absent.json")


def test_file_over_the_size_limit(tmp_path: Path) -> None:
    rejected(tmp_path, good(), LoadError, "over the limit of 100", max_bytes=100)


@pytest.mark.parametrize(
    ("path", "value", "parts"),
    [
        (["objects", 1, "pose", "point", 1], float("nan"),
         ["$.objects[1].pose.point[1]", "(object tray)", "not a finite number"]),
        (["objects", 2, "pose", "x_axis", 0], float("inf"),
         ["$.objects[2].pose.x_axis[0]", "(object part)", "not a finite number"]),
        (["objects", 1, "pose", "z_axis"], [0, 0, 0],
         ["$.objects[1].pose.z_axis", "(object tray)", "z_axis has zero length"]),
        (["objects", 1, "pose", "x_axis"], [0, 2, 0],
         ["$.objects[1].pose.x_axis", "not a unit vector"]),
        (["objects", 1, "pose", "x_axis"], [0, 0.8, 0.6],
         ["$.objects[1].pose.z_axis", "(object tray)", "not orthogonal"]),
        (["objects", 1, "pose", "ref"], "chair",
         ["$.objects[1].pose.ref", "(object tray)", "unknown reference object 'chair'"]),
    ],
)
def test_bad_poses(tmp_path: Path, path: list[str | int], value: Any, parts: list[str]) -> None:
    rejected(tmp_path, mutate(path, value), ModelError, *parts)


def test_nan_and_huge_numbers_in_the_text(tmp_path: Path) -> None:
    text = json.dumps(good()).replace('"point": [0.05, 0, 0]', '"point": [0.05, NaN, 0]')
    rejected(tmp_path, text, ModelError, "$.objects[2].pose.point[1]", "is nan")
    text = json.dumps(good()).replace('"point": [0.05, 0, 0]', '"point": [1e999, 0, 0]')
    rejected(tmp_path, text, ModelError, "$.objects[2].pose.point[0]", "not a finite number")
    text = json.dumps(good()).replace('"point": [0.05, 0, 0]', '"point": [' + "9" * 400 + ", 0, 0]")
    rejected(tmp_path, text, ModelError, "$.objects[2].pose.point[0]", "not a finite number")


@pytest.mark.parametrize(
    ("path", "value", "parts"),
    [
        (["objects", 0, "shape", "box", "width"], -0.8,
         ["$.objects[0].shape.box.width", "(object table)", "greater than 0, got -0.8"]),
        (["objects", 0, "shape", "box", "height"], 0,
         ["$.objects[0].shape.box.height", "greater than 0, got 0"]),
        (["objects", 2, "shape", "cylinder", "radius"], 0.0,
         ["$.objects[2].shape.cylinder.radius", "(object part)", "greater than 0"]),
    ],
)
def test_bad_sizes(tmp_path: Path, path: list[str | int], value: Any, parts: list[str]) -> None:
    rejected(tmp_path, mutate(path, value), LoadError, *parts)


def test_infinite_size(tmp_path: Path) -> None:
    text = json.dumps(good()).replace('"length": 1.0', '"length": Infinity')
    rejected(tmp_path, text, ModelError, "$.objects[0].shape.box.length", "not a finite number")


def test_duplicate_names(tmp_path: Path) -> None:
    doc = mutate(["objects", 2, "name"], "tray")
    rejected(tmp_path, doc, ModelError, "$.objects[2].name", "(object tray)",
             "duplicate object name 'tray' (first at $.objects[1])")


def test_reference_cycle(tmp_path: Path) -> None:
    doc = mutate(["objects", 0, "pose", "ref"], "part")
    rejected(tmp_path, doc, ModelError, "pose references form a cycle: table -> part -> tray -> "
             "table", "(object table)")
    doc = mutate(["objects", 1, "pose", "ref"], "tray")
    rejected(tmp_path, doc, ModelError, "cycle: tray -> tray")


def test_unknown_class(tmp_path: Path) -> None:
    doc = mutate(["objects", 2, "class"], "Partt")
    rejected(tmp_path, doc, ModelError, "$.objects[2].class", "(object part)",
             "'Partt' is not a class of the Kitting ontology (did you mean 'Part'?)",
             known_classes=kitting_classes())
    assert read_scene(write(tmp_path, doc)).get("part").cls == "Partt"  # unchecked without


def test_missing_and_oversized_mesh(tmp_path: Path) -> None:
    doc = mutate(["objects", 2, "shape"], {"mesh": {"file": "meshes/part.stl"}})
    rejected(tmp_path, doc, LoadError, "$.objects[2].shape.mesh.file", "(object part)",
             "mesh file not found", "part.stl")
    import trimesh

    (tmp_path / "meshes").mkdir()
    trimesh.creation.box().export(tmp_path / "meshes" / "part.stl")
    rejected(tmp_path, doc, LoadError, "$.objects[2].shape.mesh.file", "over the limit of 10",
             max_mesh_bytes=10)
    (tmp_path / "meshes" / "part.stl").write_text("solid nothing\nendsolid\n")
    rejected(tmp_path, doc, ModelError, "$.objects[2].shape.mesh.file", "has no vertices")


@pytest.mark.parametrize(
    ("doc", "parts"),
    [
        ({"objects": {}}, ["$.objects", "is not of type 'array'"]),
        ({"tolerance": 0.1}, ["$", "'objects' is a required property"]),
        ({"objects": [], "tolerance": -1}, ["$.tolerance", "minimum"]),
        ({"objects": [], "colour": "red"}, ["$", "'colour' was unexpected"]),
    ],
)
def test_schema_top_level(tmp_path: Path, doc: dict[str, Any], parts: list[str]) -> None:
    rejected(tmp_path, doc, LoadError, *parts)


@pytest.mark.parametrize(
    ("path", "value", "parts"),
    [
        (["objects", 1, "shape"], {"box": {"length": 1, "width": 1, "height": 1},
                                   "cylinder": {"radius": 1, "height": 1}},
         ["$.objects[1].shape", "(object tray)", "exactly one of box, cylinder or mesh"]),
        (["objects", 1, "shape"], {}, ["exactly one of box, cylinder or mesh"]),
        (["objects", 1, "pose", "point"], [0, 0], ["$.objects[1].pose.point", "too short"]),
        (["objects", 1, "name"], "world", ["$.objects[1].name", "reserved for the world frame"]),
        (["objects", 1, "name"], "9 lives", ["$.objects[1].name", "is not a name"]),
        (["objects", 1, "pose", "point", 0], "0.1", ["$.objects[1].pose.point[0]", "'number'"]),
        (["objects", 1, "pose", "point", 0], True, ["$.objects[1].pose.point[0]", "'number'"]),
    ],
)
def test_schema_objects(tmp_path: Path, path: list[str | int], value: Any,
                        parts: list[str]) -> None:
    rejected(tmp_path, mutate(path, value), LoadError, *parts)


def test_missing_pose_key(tmp_path: Path) -> None:
    doc = good()
    del doc["objects"][2]["pose"]["z_axis"]
    rejected(tmp_path, doc, LoadError, "$.objects[2].pose", "(object part)",
             "'z_axis' is a required property")


# -- the example scenes ---------------------------------------------------------------------------


def init_objects() -> dict[str, str]:
    """name -> Kitting class of the objects examples/a2b2c1/init.owl poses."""
    from kitcomp import load_cell

    scene = load_cell(EXAMPLE).scene
    assert scene is not None
    return {o.name: o.cls for o in scene.objects}


def scene_files() -> list[Path]:
    return sorted(SCENES.glob("*.json"))


def test_the_examples_ship() -> None:
    assert [p.name for p in scene_files()] == [
        "00-initial.json", "01-after-attach-tray-gripper.json", "02-after-take-kit-tray.json",
        "03-after-put-kit-tray.json", "04-after-attach-part-gripper.json",
        "05-after-take-part-b.json", "06-after-put-part-b.json",
        "90-failed-part-dropped.json", "91-failed-kittray-not-on-table.json"]


@pytest.mark.parametrize("path", scene_files(), ids=lambda p: p.stem)
def test_examples_match_the_cell(path: Path) -> None:
    scene = read_scene(path, known_classes=kitting_classes())
    objects = {o.name: o.cls for o in scene.objects}
    assert objects == init_objects()
    assert scene.tolerance == 0.005


class Rel:
    """Relations of one example scene, by name."""

    def __init__(self, name: str) -> None:
        self.scene = read_scene(SCENES / name)
        lo, hi = bounds_arrays(self.scene)
        self.codes = relations(lo, hi, self.scene.tolerance)
        self.gaps = gaps(lo, hi)

    def __call__(self, a: str, b: str) -> tuple[RCC8, RCC8, RCC8]:
        i, j = self.scene.index(a), self.scene.index(b)
        x, y, z = (RCC8(int(c)) for c in self.codes[i, j])
        return x, y, z

    def gap(self, a: str, b: str, axis: Axis) -> float:
        return float(self.gaps[self.scene.index(a), self.scene.index(b), axis])


INSIDE = {RCC8.NTPP, RCC8.TPP}


def test_initial_scene_geometry() -> None:
    r = Rel("00-initial.json")
    for t in "abc":
        x, y, z = r(f"part_{t}_tray", "parts_stand")
        assert x in INSIDE and y in INSIDE and z == RCC8.EC        # trays rest on the stand
        for k in range(1, 5):
            x, y, z = r(f"part_{t}_{k}", f"part_{t}_tray")
            assert x in INSIDE and y in INSIDE and z == RCC8.TPP    # parts on the tray bottoms
    x, y, z = r("kit_tray_1", "empty_kit_tray_supply")
    assert x in INSIDE and y in INSIDE and z == RCC8.TPP
    assert r("kit_a2b2c1", "kit_tray_1") == (RCC8.EQ, RCC8.EQ, RCC8.EQ)
    for g in ("part", "tray"):
        x, y, z = r(f"{g}_gripper", f"{g}_gripper_holder")
        assert x in INSIDE and y in INSIDE and z == RCC8.TPP
        x, y, z = r(f"{g}_gripper_holder", "changing_station_1")
        assert x in INSIDE and y in INSIDE and z == RCC8.EC


def test_kit_tray_on_the_table_and_hanging() -> None:
    on = Rel("03-after-put-kit-tray.json")
    x, y, z = on("kit_tray_1", "work_table_1")
    assert x in INSIDE and y in INSIDE and z == RCC8.EC
    assert on("tray_gripper", "kit_tray_1")[2] == RCC8.DC
    hanging = Rel("91-failed-kittray-not-on-table.json")
    assert hanging("kit_tray_1", "work_table_1")[2] == RCC8.DC
    assert hanging.gap("kit_tray_1", "work_table_1", Axis.Z) == pytest.approx(0.05)
    x, y, z = hanging("kit_tray_1", "tray_gripper")
    assert z == RCC8.EC and RCC8.DC not in (x, y)
    assert hanging.scene.get("kit_tray_1").lo == pytest.approx(on.scene.get("kit_tray_1").lo
                                                               + np.array([0, 0, 0.05]))


def test_part_in_the_kit_and_dropped() -> None:
    put = Rel("06-after-put-part-b.json")
    x, y, z = put("part_b_1", "kit_a2b2c1")
    assert x in INSIDE and y in INSIDE and z == RCC8.TPP
    assert put("part_gripper", "part_b_1")[2] == RCC8.DC               # holding nothing
    dropped = Rel("90-failed-part-dropped.json")
    x, y, z = dropped("part_b_1", "kit_a2b2c1")
    assert x == RCC8.DC and dropped.gap("part_b_1", "kit_a2b2c1", Axis.X) > 0.05
    x, y, z = dropped("part_b_1", "work_table_1")
    assert x in INSIDE and y in INSIDE and z == RCC8.EC
