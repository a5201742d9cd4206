"""`make bench` shows what it measures on a terminal, and adds nothing to a redirected log."""

from __future__ import annotations

import os
import pty
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MEASURE = "from benchmarks.proc import run; r = run(['sleep', '0.3']); print('took', r.seconds)"


def _on_terminal(code: str) -> str:
    """Run `code` with stderr on a pseudo-terminal; what the terminal showed."""
    leader, follower = pty.openpty()
    proc = subprocess.Popen([sys.executable, "-c", code], cwd=ROOT, stderr=follower,
                            stdout=subprocess.DEVNULL)
    os.close(follower)
    shown = b""
    while True:
        try:
            chunk = os.read(leader, 4096)
        except OSError:
            break
        if not chunk:
            break
        shown += chunk
    proc.wait(timeout=60)
    os.close(leader)
    assert proc.returncode == 0
    return shown.decode("utf-8", "replace")


def test_a_measured_command_is_shown_with_its_time_on_a_terminal() -> None:
    shown = _on_terminal(MEASURE)
    assert "measuring sleep 0.3" in shown
    assert re.search(r"sleep 0\.3: \d+\.\d\d s", shown)


def test_a_redirected_run_prints_only_its_results() -> None:
    done = subprocess.run([sys.executable, "-c", MEASURE], cwd=ROOT, capture_output=True,
                          text=True, check=True)
    assert done.stderr == ""
    assert done.stdout.startswith("took ")


def test_a_process_that_ends_while_it_is_sampled_has_no_children(monkeypatch) -> None:
    """The memory sampler reads /proc/PID/task/*/children; a process that ends in the middle
    of it (its folder gone while listed) has none, and the sampler goes on (it used to die with
    FileNotFoundError, and the peak memory of the command was what it had seen so far)."""
    from benchmarks import proc

    def gone(self: Path, pattern: str) -> list[Path]:
        raise FileNotFoundError(2, "No such file or directory", str(self))

    monkeypatch.setattr(Path, "glob", gone)
    assert proc._children(os.getpid()) == []
    assert proc._tree_rss_kb(os.getpid()) > 0
