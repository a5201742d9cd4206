"""Install anywhere: the wheel carries the example, the types marker, the licence and the extras."""

from __future__ import annotations

import os
import re
import shutil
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

#: Its tests share costly module fixtures: they run on one core, so each fixture is made
#: once (make test: --dist loadgroup).
pytestmark = pytest.mark.xdist_group(__name__)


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


def test_wheel_carries_the_crcl_schema_and_the_docs(wheel: Path) -> None:
    """`commands --validate` and the documents the help names work from the wheel alone."""
    names = set(zipfile.ZipFile(wheel).namelist())
    for xsd in ("CRCLProgramInstance.xsd", "CRCLCommands.xsd", "DataPrimitives.xsd",
                "README.md"):
        assert f"kitcomp/data/schemas/crcl/{xsd}" in names, xsd
    for doc in ("json.md", "nist.md", "bad-input.md", "planning.md"):
        assert f"kitcomp/data/docs/{doc}" in names, doc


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


def _user_env() -> dict[str, str]:
    """The environment without what points at this clone's environment (or keeps Python from
    writing the installed modules' bytecode)."""
    return {k: v for k, v in os.environ.items()
            if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONDONTWRITEBYTECODE")}


def _run(exe: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = _user_env()
    return subprocess.run([str(exe), *args], cwd=cwd, capture_output=True, text=True, env=env,
                          timeout=600)


README = (ROOT / "README.md").read_text(encoding="utf-8")
#: What a clone holds that a copy of it for building need not.
NOT_IN_A_CLONE = shutil.ignore_patterns(".git", ".venv", "build", "dist", "__pycache__", ".*_cache")


def _readme_wheel_lines() -> tuple[str, list[str]]:
    """The README's line that builds the wheel, and the block that installs and runs it."""
    said = re.search(r"Anywhere else, from the wheel \(`([^`]+)`.*?\n```\n(.*?)^```", README,
                     re.S | re.M)
    assert said is not None, "the README's wheel section moved"
    lines = [ln.split("#", 1)[0].strip() for ln in said.group(2).splitlines()]
    return said.group(1), [ln for ln in lines if ln]


def _shell(line: str, bin_dir: Path, cwd: Path) -> subprocess.CompletedProcess[str]:
    """`line` as a user pastes it into a shell whose PATH starts with the venv's bin/. pip
    writes no bytecode as it installs (PIP_NO_COMPILE=0 is how pip's environment spells
    --no-compile): Python writes it for what the commands import as they run, instead of pip
    for every module of every dependency (8 s of a 20 s install here)."""
    env = _user_env()
    env["PATH"] = f"{bin_dir}{os.pathsep}{env.get('PATH', '')}"
    env["PIP_NO_COMPILE"] = "0"
    return subprocess.run(["bash", "-c", line], cwd=cwd, capture_output=True, text=True,
                          env=env, timeout=900)


def test_the_readme_builds_one_wheel_and_names_it() -> None:
    build, lines = _readme_wheel_lines()
    assert "--no-deps" in build.split()  # else pip wheel writes every dependency's wheel too
    version = _metadata_version()
    assert lines[0].startswith(f'pip install "dist/kitcomp-{version}-py3-none-any.whl['), lines


def _metadata_version() -> str:
    found = re.search(r'^version = "([^"]+)"', (ROOT / "pyproject.toml").read_text(), re.M)
    assert found is not None
    return found.group(1)


@pytest.mark.slow
def test_the_readme_install_lines_work_as_pasted_in_a_fresh_venv(tmp_path: Path) -> None:
    """The README's wheel lines, pasted: build in a copy of the clone, install into a new venv,
    then run the example, a plan and the checks from a folder outside the repository."""
    build, lines = _readme_wheel_lines()
    clone = tmp_path / "clone"
    shutil.copytree(ROOT, clone, ignore=NOT_IN_A_CLONE)
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    bin_dir = env_dir / "bin"
    built = _shell(build, bin_dir, clone)
    if built.returncode != 0 and "network" in built.stderr.lower():
        pytest.skip(f"cannot fetch the build backend here: {built.stderr[-300:]}")
    assert built.returncode == 0, built.stderr[-2000:]
    assert [p.name for p in (clone / "dist").iterdir()] == [
        f"kitcomp-{_metadata_version()}-py3-none-any.whl"]  # the wheel alone
    install = _shell(lines[0], bin_dir, clone)
    if install.returncode != 0:
        if "No matching distribution" in install.stderr or "network" in install.stderr.lower():
            pytest.skip(f"cannot install the dependencies here: {install.stderr[-300:]}")
        pytest.fail(install.stderr[-2000:])
    work = tmp_path / "work"
    work.mkdir()
    for line in lines[1:]:
        ran = _shell(line, bin_dir, work)
        assert ran.returncode == 0, (line, ran.stderr[-2000:])
    assert "(take-kit robot_1 kit_a2b2c1" in _shell("kitcomp plan cell", bin_dir, work).stdout
    _the_installed_commands_work(bin_dir / "kitcomp", work)


def _the_installed_commands_work(kitcomp: Path, work: Path) -> None:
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
    plan = _run(kitcomp, "plan", "cell", "-o", "p", "-q", cwd=work)
    assert plan.returncode == 0, plan.stderr
    program = _run(kitcomp, "commands", "p/plan.txt", "--cell", "cell",
                   "-o", "program.xml", "--validate", cwd=work)
    assert program.returncode == 0, program.stderr
    assert "valid against the schema" in program.stdout
    docs = _run(kitcomp, "--help", cwd=work).stdout
    folder = Path(docs.rstrip().splitlines()[-1].strip())
    assert (folder / "json.md").is_file() and "site-packages" in str(folder)
