"""Scenes that are not what they should be: unseen objects, far-away poses, huge scenes, meshes.

Each case builds a snapshot from the shipped 00-initial.json with one change.
"""

from __future__ import annotations

import copy
import json
import os
from pathlib import Path
from typing import Any

import pytest

from .conftest import EXAMPLE, ROOT
from .refusals import invoke, nothing_in, refused, run

SCENE = EXAMPLE / "scenes" / "00-initial.json"
TETRAHEDRON = "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n"


def _doc() -> dict[str, Any]:
    return json.loads(SCENE.read_text(encoding="utf-8"))


def _write(doc: dict[str, Any], path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc), encoding="utf-8")
    return path


# ------------------------------------------------------------ compile --init-from-scene


def _without(tmp_path: Path, *names: str) -> Path:
    doc = _doc()
    doc["objects"] = [o for o in doc["objects"] if o["name"] not in names]
    return _write(doc, tmp_path / "partial.json")


def test_objects_the_snapshot_does_not_show_are_named_and_dropped(tmp_path: Path) -> None:
    scene = _without(tmp_path, "part_a_1", "part_c_2")
    out = tmp_path / "out"
    result = invoke(["compile", EXAMPLE, "--init-from-scene", scene, "-o", out])
    assert result.exit_code == 0, result.stderr
    (warning,) = result.stderr.splitlines()
    assert warning == (f"kitcomp: warning: {scene}: the snapshot does not show 2 object(s) of the "
                       "init file: part_a_1, part_c_2; their spatial facts are dropped "
                       "(--keep-unseen keeps them)")
    problem = (out / "problem.pddl").read_text(encoding="utf-8")
    assert "(part-location-partstray part_a_1 part_a_tray)" not in problem
    assert "(part-location-partstray part_a_2 part_a_tray)" in problem
    assert "(origin-part part_a_1 part_a_tray)" in problem  # not spatial: kept


def test_keep_unseen_keeps_their_facts(tmp_path: Path) -> None:
    scene = _without(tmp_path, "part_a_1")
    out = tmp_path / "out"
    result = invoke(["compile", EXAMPLE, "--init-from-scene", scene, "--keep-unseen",
                     "-o", out, "--json"])
    assert result.exit_code == 0, result.stderr
    assert "kept as the init file says" in result.stderr
    assert json.loads(result.stdout)["from_scene"]["unseen"] == ["part_a_1"]
    problem = (out / "problem.pddl").read_text(encoding="utf-8")
    assert "(part-location-partstray part_a_1 part_a_tray)" in problem


def test_keep_unseen_without_a_scene_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = invoke(["compile", EXAMPLE, "--keep-unseen", "-o", out])
    assert result.exit_code == 2
    assert result.stderr == ("kitcomp: --keep-unseen goes with --init-from-scene: it keeps the "
                             "init file's facts about objects the snapshot does not show\n")
    nothing_in(out)


def test_a_complete_snapshot_warns_of_nothing(tmp_path: Path) -> None:
    result = invoke(["compile", EXAMPLE, "--init-from-scene", SCENE, "-o", tmp_path / "out"])
    assert result.exit_code == 0 and result.stderr == ""


# ------------------------------------------------------------ far away, and many objects


@pytest.mark.parametrize("point", [[1.7e308, 0, 0], [0, 2e6, 0]])
def test_a_pose_far_from_the_world_is_refused(point: list[float], tmp_path: Path) -> None:
    doc = _doc()
    doc["objects"][0]["pose"]["point"] = point
    scene = _write(doc, tmp_path / "far.json")
    picture = tmp_path / "far.png"
    result = invoke(["check-predicates", scene, "--plot", picture])
    refused(result, scene, "$.objects[0]", ("work_table_1", "from the world origin"))
    assert not picture.exists()


@pytest.mark.parametrize(("ref", "why"), [("parts_stand", "itself"), ("world", "'world' frame")])
def test_an_object_declared_in_itself_or_the_world_is_refused(ref: str, why: str,
                                                              tmp_path: Path) -> None:
    doc = _doc()
    assert doc["objects"][1]["name"] == "parts_stand"
    doc["objects"][1]["declared"] = [{"relation": "On", "ref": "work_table_1"},
                                     {"relation": "In", "ref": ref}]
    scene = _write(doc, tmp_path / "declared.json")
    picture = tmp_path / "declared.png"
    result = invoke(["check-predicates", scene, "--plot", picture])
    refused(result, scene, "$.objects[1].declared[1].ref", ("parts_stand", why))
    assert not picture.exists()


def _crowded(tmp_path: Path, extra: int) -> Path:
    doc = _doc()
    part = next(o for o in doc["objects"] if o["class"] == "Part")
    for i in range(extra):
        o = copy.deepcopy(part)
        o["name"] = f"extra_{i}"
        o["pose"] = {"ref": "world", "point": [(i % 100) * 0.1, 5 + (i // 100) * 0.1, 0],
                     "x_axis": [1, 0, 0], "z_axis": [0, 0, 1]}
        doc["objects"].append(o)
    return _write(doc, tmp_path / "crowded.json")


@pytest.mark.slow
def test_a_12000_object_scene_is_checked_or_refused_never_exhausts_memory(tmp_path: Path) -> None:
    scene = _crowded(tmp_path, 12_000)
    listed = run(["check-predicates", scene], timeout=300)
    assert listed.returncode == 0, listed.stderr
    assert "spatial predicate bindings hold" in listed.stdout.splitlines()[-1]
    refused(invoke(["relations", scene]), scene, None, ("144,", "ordered pairs", "--object"))


# ------------------------------------------------------------ meshes


def _with_mesh(tmp_path: Path, file: str) -> Path:
    doc = _doc()
    doc["objects"][-1]["shape"] = {"mesh": {"file": file}}
    return _write(doc, tmp_path / "cell" / "scenes" / "scene.json")


@pytest.mark.parametrize("file", ["/etc/passwd", "../outside.obj", "../../outside.obj"])
def test_a_mesh_outside_the_scenes_folder_is_refused(file: str, tmp_path: Path) -> None:
    (tmp_path / "cell").mkdir()
    for folder in (tmp_path, tmp_path / "cell"):
        (folder / "outside.obj").write_text(TETRAHEDRON, encoding="utf-8")
    scene = _with_mesh(tmp_path, file)
    refused(invoke(["check-predicates", scene]), scene, "$.objects[26].shape.mesh.file",
            ("lies outside the scene's folder", "--allow-mesh-outside"))


def test_allow_mesh_outside_reads_it(tmp_path: Path) -> None:
    (tmp_path / "cell").mkdir()
    (tmp_path / "cell" / "outside.obj").write_text(TETRAHEDRON, encoding="utf-8")
    scene = _with_mesh(tmp_path, "../outside.obj")
    for command in (["check-predicates", scene], ["relations", scene, "--object", "part_c_4"]):
        result = invoke([*command, "--allow-mesh-outside"])
        assert result.exit_code == 0, result.stderr


def test_a_mesh_in_the_scenes_folder_tree_is_read(tmp_path: Path) -> None:
    scene = _with_mesh(tmp_path, "meshes/part.obj")
    (scene.parent / "meshes").mkdir()
    (scene.parent / "meshes" / "part.obj").write_text(TETRAHEDRON, encoding="utf-8")
    assert invoke(["check-predicates", scene]).exit_code == 0


def test_a_link_out_of_the_folder_is_outside(tmp_path: Path) -> None:
    scene = _with_mesh(tmp_path, "part.obj")
    os.symlink("/etc/passwd", scene.parent / "part.obj")
    refused(invoke(["check-predicates", scene]), scene, None, ("lies outside",))


def _owl_with_mesh(tmp_path: Path, file: str) -> Path:
    """NIST's init workstation in OWL, the changing station's shape an ExternalShape (mesh)."""
    import re

    text = (ROOT / "tests" / "data" / "nist" / "kittingInstancesInit1.owl").read_text(
        encoding="utf-8")
    boxy = re.compile(r"ClassAssertion\(ktw:BoxyShape :shape_changing_station_base\).*?"
                      r"// 4 end ktw:BoxyShape", re.S)
    text, n = boxy.subn(
        "ClassAssertion(ktw:ExternalShape :shape_changing_station_base)\n"
        "DataPropertyAssertion(ktw:hasExternalShape_ModelFileName "
        f":shape_changing_station_base \"{file}\"^^xsd:string)", text)
    assert n == 1
    scene = tmp_path / "cell" / "init.owl"
    scene.parent.mkdir(parents=True, exist_ok=True)
    scene.write_text(text, encoding="utf-8")
    return scene


def test_allow_mesh_outside_reads_it_for_a_workstation_in_owl_too(tmp_path: Path) -> None:
    (tmp_path / "station.obj").write_text(TETRAHEDRON, encoding="utf-8")
    scene = _owl_with_mesh(tmp_path, "../station.obj")
    result = invoke(["check-predicates", scene])
    errors = [ln for ln in result.stderr.splitlines() if not ln.startswith("kitcomp: warning:")]
    assert result.exit_code == 2
    assert len(errors) == 1 and "lies outside the scene's folder" in errors[0], errors
    result = invoke(["check-predicates", scene, "--allow-mesh-outside"])
    assert result.exit_code == 0, result.stderr
    assert "spatial predicate bindings hold" in result.stdout.splitlines()[-1]


@pytest.mark.parametrize("device", ["/dev/zero", "fifo"])
def test_a_device_is_no_mesh(device: str, tmp_path: Path) -> None:
    if device == "fifo":
        scene = _with_mesh(tmp_path, "fifo.obj")
        os.mkfifo(scene.parent / "fifo.obj")
    else:
        scene = _with_mesh(tmp_path, device)
    result = run(["check-predicates", scene, "--allow-mesh-outside"], timeout=60)
    refused(result, scene, None, ("not a regular file",))


def test_simulate_refuses_a_mesh_outside_too(tmp_path: Path) -> None:
    scene = _with_mesh(tmp_path, "/etc/passwd")
    out = tmp_path / "out"
    refused(invoke(["simulate", EXAMPLE, "--scene", scene, "--steps", "1", "-o", out]), scene,
            None, ("lies outside",))
    nothing_in(out)


def test_a_json_file_that_is_not_json_is_called_invalid_json(tmp_path: Path) -> None:
    scene = tmp_path / "bad.json"
    scene.write_text("objects: none\n", encoding="utf-8")
    result = invoke(["relations", scene])
    assert result.exit_code == 2
    assert result.stderr.startswith(f"kitcomp: {scene}, line 1, column 1: invalid JSON")
    assert "Turtle" not in result.stderr
