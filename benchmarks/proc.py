"""Timing a command as a new process: wall time, peak memory of its whole process tree, output.

While a command is measured, a terminal's stderr shows what runs and for how long (rich's status
spinner), then one line with the time it took; redirected (`make bench > log`), nothing is added.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

SAMPLE_SECONDS = 0.05


@dataclass(frozen=True)
class Run:
    """One run of a command."""

    seconds: float
    peak_mb: float
    code: int
    stdout: str


def _rss_kb(pid: int) -> int:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        pass
    return 0


def _children(pid: int) -> list[int]:
    """The children of process `pid` now; none when it ended while they were read."""
    found: list[int] = []
    try:
        tasks = list(Path(f"/proc/{pid}/task").glob("*/children"))
    except OSError:  # its /proc folder went while it was listed
        return found
    for task in tasks:
        try:
            found += [int(c) for c in task.read_text().split()]
        except OSError:
            continue
    return found


def _tree_rss_kb(root: int) -> int:
    """Resident memory of `root` and every descendant now (Linux /proc), in KB."""
    total, todo = 0, [root]
    while todo:
        pid = todo.pop()
        total += _rss_kb(pid)
        todo += _children(pid)
    return total


def label(cmd: list[str]) -> str:
    """A short name for a measured command: the program's name and its first words."""
    words = [Path(cmd[0]).name, *(Path(w).name if "/" in w else w for w in cmd[1:6])]
    return " ".join(words) + (" ..." if len(cmd) > 6 else "")


@contextmanager
def showing(what: str) -> Iterator[None]:
    """On a terminal: a spinner with `what` and the time so far, then `what: N.NN s`."""
    if not sys.stderr.isatty():
        yield
        return
    from rich.console import Console

    console = Console(stderr=True)
    started = time.perf_counter()
    with console.status(f"measuring {what}"):
        yield
    console.print(f"[dim]{what}: {time.perf_counter() - started:.2f} s[/dim]", highlight=False)


def run(cmd: list[str], timeout: float = 900.0) -> Run:
    """Run `cmd`: its wall time, the peak resident memory of its process tree (sampled, MB)."""
    with showing(label(cmd)):
        return _run(cmd, timeout)


def _run(cmd: list[str], timeout: float) -> Run:
    started = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    peak = [0]
    done = threading.Event()

    def sample() -> None:
        while not done.is_set():
            peak[0] = max(peak[0], _tree_rss_kb(proc.pid))
            done.wait(SAMPLE_SECONDS)

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, _ = proc.communicate()
    seconds = time.perf_counter() - started
    done.set()
    sampler.join()
    return Run(seconds, peak[0] / 1024.0, proc.returncode, out)


def median(values: list[float]) -> float:
    """The median."""
    return statistics.median(values)


def write_results(path: Path, lines: list[str]) -> None:
    """A results table (markdown lines) written to `path`, and said so on stderr."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines), encoding="utf-8")
    print(f"\nwritten to {path}", file=sys.stderr)
