"""Install anywhere: the wheel carries the example, the types marker, the licence and the extras."""

from __future__ import annotations

import os
import subprocess
import sys
import venv
import zipfile
from email.parser import Parser
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

from kitcomp.cli import main

from .conftest import EXAMPLE, ROOT


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
         "-w", str(out), str(ROOT)],
        check=True, capture_output=True,
    )
    (found,) = out.glob("kitcomp-*.whl")
    return found


def _metadata(wheel: Path) -> Any:
    with zipfile.ZipFile(wheel) as z:
        name = next(n for n in z.namelist() if n.endswith(".dist-info/METADATA"))
        return Parser().parsestr(z.read(name).decode())


def test_wheel_carries_example_types_marker_and_licence(wheel: Path) -> None:
    names = set(zipfile.ZipFile(wheel).namelist())
    assert "kitcomp/py.typed" in names
    for ontology in ("kitting.owl", "soap.owl", "fmea.owl", "catalog-v001.xml"):
        assert f"kitcomp/data/ontologies/{ontology}" in names
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    for rel in ("init.owl", "goal.owl", "catalog-v001.xml", "scenes/00-initial.json",
                "runs/part-dropped/plan.txt"):
        assert f"kitcomp/data/examples/a2b2c1/{rel}" in names, rel


def test_metadata_names_licence_urls_classifiers_and_extras(wheel: Path) -> None:
    meta = _metadata(wheel)
    assert "License :: OSI Approved :: MIT License" in meta.get_all("Classifier")
    assert "Typing :: Typed" in meta.get_all("Classifier")
    assert {u.split(",")[0] for u in meta.get_all("Project-URL")} >= {"Homepage", "Source"}
    assert {"plot", "mesh"} <= set(meta.get_all("Provides-Extra"))
    requires = meta.get_all("Requires-Dist")
    plain = [r for r in requires if "extra ==" not in r]
    assert not [r for r in plain if r.startswith(("matplotlib", "trimesh"))], plain
    extras = {(r.split("<")[0].split(">")[0], r.split("extra ==")[1].strip(" '\""))
              for r in requires if "extra ==" in r}
    assert {("matplotlib", "plot"), ("trimesh", "mesh")} <= extras


def test_example_is_copied_with_a_catalog_for_its_new_place(runner: CliRunner,
                                                            tmp_path: Path) -> None:
    cell = tmp_path / "cell"
    result = runner.invoke(main, ["example", "a2b2c1", "-o", str(cell)])
    assert result.exit_code == 0, result.output
    shipped = sorted(p.relative_to(EXAMPLE) for p in EXAMPLE.rglob("*") if p.is_file())
    assert sorted(p.relative_to(cell) for p in cell.rglob("*") if p.is_file()) == shipped
    assert (cell / "init.owl").read_bytes() == (EXAMPLE / "init.owl").read_bytes()
    catalog = (cell / "catalog-v001.xml").read_text()
    assert "../../ontologies" not in catalog  # rewritten for the new folder
    compiled = runner.invoke(main, ["compile", str(cell), "-o", str(tmp_path / "out")])
    assert compiled.exit_code == 0, compiled.output


def test_example_refuses_a_folder_in_use(runner: CliRunner, tmp_path: Path) -> None:
    (tmp_path / "notes.txt").write_text("mine")
    result = runner.invoke(main, ["example", "a2b2c1", "-o", str(tmp_path)])
    assert result.exit_code == 2
    assert "not an empty folder" in result.stderr
    assert [p.name for p in tmp_path.iterdir()] == ["notes.txt"]
    unknown = runner.invoke(main, ["example", "nope", "-o", str(tmp_path / "x")])
    assert unknown.exit_code == 2
    assert "a2b2c1" in unknown.stderr


def _hide(monkeypatch: pytest.MonkeyPatch, package: str) -> None:
    """Make `package` look not installed: importing it raises ImportError."""
    for mod in [m for m in sys.modules if m.split(".")[0] == package]:
        monkeypatch.delitem(sys.modules, mod)
    monkeypatch.setitem(sys.modules, package, None)


@pytest.fixture
def no_matplotlib(monkeypatch: pytest.MonkeyPatch) -> None:
    _hide(monkeypatch, "matplotlib")


def test_a_mesh_without_trimesh_says_which_extra(runner: CliRunner, tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    import json

    (tmp_path / "part.stl").write_text("solid p\nendsolid p\n")
    pose = {"ref": "world", "point": [0, 0, 0], "x_axis": [1, 0, 0], "z_axis": [0, 0, 1]}
    scene = {"objects": [{"name": "p", "class": "Part", "pose": pose,
                          "shape": {"mesh": {"file": "part.stl"}}}]}
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene))
    _hide(monkeypatch, "trimesh")
    result = runner.invoke(main, ["relations", str(path)])
    assert result.exit_code == 2
    (line,) = result.stderr.strip().splitlines()
    assert line.endswith("needs trimesh, which is not installed: pip install 'kitcomp[mesh]'")


def test_a_missing_extra_is_one_clear_line(runner: CliRunner, tmp_path: Path,
                                           no_matplotlib: None) -> None:
    png = tmp_path / "scene.png"
    result = runner.invoke(main, ["check-predicates", str(EXAMPLE / "scenes" / "00-initial.json"),
                                  "--predicate", "worktable-empty work_table_1",
                                  "--plot", str(png)])
    assert result.exit_code == 2
    assert result.stderr.strip().splitlines() == [
        "kitcomp: --plot needs matplotlib, which is not installed: pip install 'kitcomp[plot]'"]
    assert not png.exists()


def _run(exe: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    return subprocess.run([str(exe), *args], cwd=cwd, capture_output=True, text=True, env=env,
                          timeout=600)


@pytest.mark.slow
def test_the_wheel_works_in_a_fresh_venv_outside_the_repository(wheel: Path,
                                                                 tmp_path: Path) -> None:
    """pip install kitcomp.whl into a new venv; example, plan and check-predicates there."""
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    bin_dir = env_dir / "bin"
    install = _run(bin_dir / "python", "-m", "pip", "install", "--quiet", f"{wheel}[plot]",
                   cwd=tmp_path)
    if install.returncode != 0:
        if "No matching distribution" in install.stderr or "network" in install.stderr.lower():
            pytest.skip(f"cannot install the dependencies here: {install.stderr[-300:]}")
        pytest.fail(install.stderr[-2000:])
    work = tmp_path / "work"
    work.mkdir()
    kitcomp = bin_dir / "kitcomp"
    example = _run(kitcomp, "example", "a2b2c1", "-o", "cell", cwd=work)
    assert example.returncode == 0, example.stderr
    plan = _run(kitcomp, "plan", "cell", cwd=work)
    assert plan.returncode == 0, plan.stderr
    assert "(take-kit robot_1 kit_a2b2c1" in plan.stdout
    put_b = "put-part robot_1 part_b_1 kit_a2b2c1 work_table_1 part_b_tray"
    good = _run(kitcomp, "check-predicates", "cell/scenes/06-after-put-part-b.json",
                "--action", put_b, "--phase", "post", cwd=work)
    assert good.returncode == 0, good.stdout + good.stderr
    bad = _run(kitcomp, "check-predicates", "cell/scenes/90-failed-part-dropped.json",
               "--action", put_b, "--phase", "post", "--plot", "failed.png", cwd=work)
    assert bad.returncode == 1, bad.stdout + bad.stderr
    assert "part-dropped" in bad.stdout
    assert (work / "failed.png").stat().st_size > 10_000
    for scene in sorted((work / "cell" / "scenes").glob("*.json")):
        listed = _run(kitcomp, "check-predicates", str(scene), cwd=work)
        assert listed.returncode == 0, (scene, listed.stderr)
