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


def _interruptible() -> None:
    """In the child, before it runs: SIGINT as a terminal's Ctrl-C finds it. A runner that
    starts the tests in the background (`make test &` in a script) leaves SIGINT ignored, which
    every child inherits and kitcomp rightly leaves as it is."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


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
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            preexec_fn=_interruptible)
    deadline = time.monotonic() + 120
    while not _java_children(mark, proc.pid) and time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.2)
    assert _java_children(mark, proc.pid), "the planner never started"
    time.sleep(1.0)
    proc.send_signal(stop)
    try:
        proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        for pid in [proc.pid, *_java_children(mark, proc.pid)]:
            os.kill(pid, signal.SIGKILL)
        proc.communicate()
        pytest.fail(f"kitcomp went on for 30 s after {stop.name}")
    assert proc.returncode == 128 + stop, proc.stderr  # 130 for Ctrl-C, 143 for SIGTERM
    deadline = time.monotonic() + 10
    while _java_children(mark, proc.pid) and time.monotonic() < deadline:
        time.sleep(0.2)
    left = _java_children(mark, proc.pid)
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert not left, "the planner outlived kitcomp"


_SWALLOWING = """
import sys, time
from kitcomp.cli.common import stop_on_signals
from kitcomp.planning.processes import launch
stop_on_signals()
planner = launch(["sleep", "60"])
deadline, announced = time.monotonic() + 20, False
while time.monotonic() < deadline and planner.poll() is None:
    try:  # "started" is said inside the loop: the signal comes once it is read
        if not announced:
            announced = True
            print("started", flush=True)
        time.sleep(0.05)
    except BaseException:  # as a library's bare except: the signal's exception is lost
        pass
print("planner", planner.poll(), flush=True)
try:
    launch(["sleep", "60"])
    print("started again")
except (KeyboardInterrupt, SystemExit) as e:
    print("refused", type(e).__name__, getattr(e, "code", ""))
"""


@pytest.mark.parametrize("stop", [signal.SIGTERM, signal.SIGINT])
def test_a_planner_is_killed_even_where_a_library_swallows_the_interrupt(
        stop: signal.Signals) -> None:
    proc = subprocess.Popen([sys.executable, "-c", _SWALLOWING], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=_interruptible)
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "started"
    proc.send_signal(stop)
    out, err = proc.communicate(timeout=30)
    lines = out.splitlines()
    assert len(lines) == 2, err
    assert lines[0] == f"planner {-signal.SIGKILL}"  # killed at once, not after the 20 s
    code = "" if stop == signal.SIGINT else str(128 + stop)
    expected = "KeyboardInterrupt" if stop == signal.SIGINT else "SystemExit"
    assert lines[1].split() == ["refused", expected, *([code] if code else [])]
