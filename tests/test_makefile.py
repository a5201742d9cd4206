"""The Makefile a fresh clone starts with: its Java check and its demo fail when they should."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

from .conftest import ROOT

pytestmark = pytest.mark.skipif(shutil.which("make") is None, reason="needs make")


def _script(path: Path, body: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"#!/bin/sh\n{body}\n", encoding="utf-8")
    path.chmod(0o755)


def _make(target: str, where: Path, *, path: str, venv: Path | None = None
          ) -> subprocess.CompletedProcess[str]:
    args = ["make", "-s", "-C", str(where), target]
    if venv is not None:
        args.append(f"VENV={venv}")
    return subprocess.run(args, capture_output=True, text=True, check=False,
                          env={**os.environ, "PATH": path}, timeout=120)


@pytest.mark.parametrize(("version", "major"), [('"11.0.2" 2019-01-15', "11"),
                                                ('"1.8.0_392"', "8")])
def test_check_java_refuses_java_older_than_17(tmp_path: Path, version: str, major: str) -> None:
    _script(tmp_path / "bin" / "java", f"echo 'openjdk version {version}' >&2")
    done = _make("check-java", ROOT, path=f"{tmp_path / 'bin'}:{os.environ['PATH']}")
    assert done.returncode != 0
    assert f"is Java {major}: the ENHSP planner needs Java 17 or newer" in done.stdout
    assert "apt-get install openjdk-17-jre-headless" in done.stdout


def test_check_java_accepts_java_17(tmp_path: Path) -> None:
    _script(tmp_path / "bin" / "java", "echo 'openjdk version \"17.0.9\" 2023-10-17' >&2")
    done = _make("check-java", ROOT, path=f"{tmp_path / 'bin'}:{os.environ['PATH']}")
    assert done.returncode == 0, done.stdout + done.stderr


def test_demo_fails_when_its_last_command_fails(tmp_path: Path) -> None:
    """`kitcomp commands` failing must fail `make demo`, not vanish into a pipe."""
    clone = tmp_path / "clone"  # the Makefile alone: the demo's files go to clone/build
    clone.mkdir()
    for name in ("Makefile", "pyproject.toml"):
        shutil.copy(ROOT / name, clone / name)
    venv = tmp_path / "venv"
    _script(venv / "bin" / "java", "echo 'openjdk version \"17.0.9\"' >&2")
    _script(venv / "bin" / "kitcomp", 'case "$1" in\n'
            "  compile) mkdir -p build/a2b2c1;;\n"
            "  commands) echo 'kitcomp: broken' >&2; exit 2;;\n"
            "  check-predicates) case \"$*\" in *90-failed*) exit 1;; esac;;\n"
            "esac\nexit 0")
    (venv / ".installed").touch()  # newer than pyproject.toml: nothing to install
    done = _make("demo", clone, path=f"{venv / 'bin'}:{os.environ['PATH']}", venv=venv)
    assert done.returncode != 0, done.stdout
    assert "kitcomp: broken" in done.stderr
