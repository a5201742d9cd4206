"""`python -m kitcomp` is the kitcomp command (where the scripts folder is not on the PATH)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from .conftest import EXAMPLE


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "kitcomp", *args], capture_output=True,
                          text=True, timeout=120)


def test_python_m_kitcomp_is_the_command(tmp_path: Path) -> None:
    shown = _run("--help")
    assert shown.returncode == 0 and shown.stdout.startswith("Usage: kitcomp ")
    compiled = _run("compile", str(EXAMPLE), "-o", str(tmp_path / "out"), "-q")
    assert compiled.returncode == 0, compiled.stderr
    assert (tmp_path / "out" / "domain.pddl").is_file()
    refused = _run("compile", str(EXAMPLE / "no-such-file.owl"))
    assert refused.returncode == 2 and refused.stderr.count("\n") == 1
    assert "Traceback" not in refused.stderr
