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
