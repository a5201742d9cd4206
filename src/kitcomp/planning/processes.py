"""Planner processes: started in a session of their own, waited for within a time limit, killed
with everything they started, and what they left read (the plan file, the line that says what
went wrong). ENHSP and LPG run this way."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import threading
import time
import weakref
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from kitcomp.errors import stopped_by
from kitcomp.model import PlanStep
from kitcomp.pddl.plans import parse_plan_text


@dataclass(frozen=True)
class Ended:
    """How a planner process ended: its exit status (None: killed at the time limit; negative:
    killed by a signal), its output, the seconds it took and its plan file's text, when it
    exited normally and wrote one."""

    code: int | None
    out: str
    err: str
    seconds: float
    plan: str | None


#: The planner processes started and not yet reaped, and the signal kitcomp was told to stop
#: by (SIGINT, SIGTERM), once it has been.
_RUNNING: weakref.WeakSet[subprocess.Popen[str]] = weakref.WeakSet()
_STOPPED_BY: list[int] = []


def stop_all(signum: int) -> None:
    """Kitcomp is being stopped by signal `signum`: every planner it runs is killed now and
    none is started from here on. A signal handler calls it before it raises, so that a planner
    stops even where a library swallows the exception the signal raised (owlready2 has bare
    `except:` clauses) and kitcomp went on."""
    _STOPPED_BY.append(signum)
    for proc in list(_RUNNING):
        if proc.returncode is not None:  # reaped: its number may be another's now
            continue
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except OSError:
            continue


def _refuse_if_stopped() -> None:
    if _STOPPED_BY:
        raise stopped_by(_STOPPED_BY[0])


def launch(cmd: Sequence[str], cwd: str | None = None,
           pass_fds: Sequence[int] = ()) -> subprocess.Popen[str]:
    """Start a planner (OSError when it cannot be; KeyboardInterrupt or SystemExit once kitcomp
    is being stopped, see stop_all)."""
    _refuse_if_stopped()
    proc = subprocess.Popen(list(cmd), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, errors="replace", start_new_session=True, cwd=cwd,
                            pass_fds=tuple(pass_fds))
    _RUNNING.add(proc)
    return proc


def wait(proc: subprocess.Popen[str], plan_file: Path, timeout: float | None, started: float,
         feed: Callable[[], None] | None = None) -> Ended:
    """Wait for a planner (`feed` writing its input meanwhile); kill it at the time limit."""
    writer = threading.Thread(target=feed, name="kitcomp-planner-input", daemon=True) \
        if feed is not None else None
    if writer is not None:
        writer.start()
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        kill(proc)
        return Ended(None, "", "", time.perf_counter() - started, None)
    except BaseException:  # Ctrl-C, SIGTERM (as SystemExit): the planner goes with kitcomp
        kill(proc)
        raise
    finally:
        _RUNNING.discard(proc)
        if writer is not None:
            writer.join(timeout=1)
    seconds = time.perf_counter() - started
    text = None
    if proc.returncode == 0 and plan_file.is_file():
        text = plan_file.read_text(encoding="utf-8-sig", errors="replace")
    return Ended(proc.returncode, out, err, seconds, text)


def kill(proc: subprocess.Popen[str]) -> None:
    """Kill a planner and everything it started; reap it."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except OSError:
        proc.kill()
    proc.communicate()
    _RUNNING.discard(proc)


def killed(returncode: int) -> str:
    """`killed by SIGKILL` for a process's negative return code."""
    try:
        return f"killed by {signal.Signals(-returncode).name}"
    except ValueError:
        return f"killed by signal {-returncode}"


def last_error_line(err: str, out: str) -> str:
    """The line of a planner's output that best says what went wrong."""
    err_lines = [ln.strip() for ln in err.splitlines() if ln.strip()]
    err_lines = [ln for ln in err_lines if not ln.startswith("Picked up ")]
    for line in reversed(err_lines):
        if re.search(r"(Exception|Error|error|rror:)", line) and not line.startswith("at "):
            return line
    if err_lines:
        return err_lines[-1]
    out_lines = [ln.strip() for ln in out.splitlines() if ln.strip()]
    for line in reversed(out_lines):
        if re.search(r"(Exception|Error|rror|failed|Failed)", line):
            return line
    return out_lines[-1] if out_lines else "no output"


def steps_of(text: str) -> tuple[PlanStep, ...]:
    """A planner's plan file as steps (ValueError naming a line that is no step)."""
    return tuple(parse_plan_text(text))
