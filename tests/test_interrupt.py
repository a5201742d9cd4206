"""A planner never outlives kitcomp: stopping `kitcomp plan` (SIGTERM, as `timeout` and job
control send it, or SIGINT, Ctrl-C in a terminal) stops the JVM it started."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest

from kitcomp.tools.generate import spec_for, write_cell

from .conftest import needs_java


def _marked(mark: str) -> list[int]:
    """The processes whose environment holds `mark` (kitcomp's children inherit it)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            if mark.encode() in (entry / "environ").read_bytes():
                found.append(int(entry.name))
        except OSError:
            continue
    return found


def _java_children(mark: str, kitcomp: int) -> list[int]:
    return [p for p in _marked(mark) if p != kitcomp]


@needs_java
@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/environ").is_file(), reason="needs Linux's /proc")
@pytest.mark.parametrize("stop", [signal.SIGTERM, signal.SIGINT])
def test_stopping_kitcomp_stops_its_planner(stop: signal.Signals, tmp_path: Path) -> None:
    cell = tmp_path / "big"
    write_cell(spec_for(10, 50, 20), cell)  # 1,000 parts, whole and faithful: minutes of search
    mark = f"KITCOMP_TEST_MARK={uuid.uuid4().hex}"
    env = {**os.environ, mark.split("=")[0]: mark.split("=")[1]}
    kitcomp = Path(sys.executable).with_name("kitcomp")
    proc = subprocess.Popen([str(kitcomp), "plan", str(cell), "--formulation", "faithful",
                             "--strategy", "whole", "-q"], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while not _java_children(mark, proc.pid) and time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.2)
    assert _java_children(mark, proc.pid), "the planner never started"
    time.sleep(1.0)
    proc.send_signal(stop)
    proc.communicate(timeout=30)
    deadline = time.monotonic() + 10
    while _java_children(mark, proc.pid) and time.monotonic() < deadline:
        time.sleep(0.2)
    left = _java_children(mark, proc.pid)
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert not left, "the planner outlived kitcomp"
