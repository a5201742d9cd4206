"""ENHSP's processes: the jar, one run on PDDL files, a run started before its problem is
written (`started_early`), and what ENHSP's output says (kitcomp.planning.enhsp runs them)."""

from __future__ import annotations

import contextlib
import contextvars
import importlib.util
import os
import shutil
import signal
import subprocess
import tempfile
import time
import weakref
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from kitcomp.errors import KitcompError, PlannerUnavailable
from kitcomp.model import PlanStep, Status
from kitcomp.planning.engine import Config
from kitcomp.planning.java import (
    JAVA_INSTALL_HINT,
    JVM_OPTIONS,
    QUICK_JVM_OPTIONS,
    ClassArchive,
    check_java,
    class_archive,
    jvm_options,
)
from kitcomp.planning.processes import Ended, kill, killed, last_error_line, launch, steps_of, wait

UNSOLVABLE_LINE = "Problem unsolvable"
AIBR_UNSOLVABLE_LINE = "Problem Detected as Unsolvable by AIBR during preprocessing"
PREPROCESSING_UNSOLVABLE_LINE = "Unsolvable Problem"


def jar() -> Path:
    """ENHSP's jar, as the up-enhsp distribution installs it."""
    spec = importlib.util.find_spec("up_enhsp")
    folders = list(spec.submodule_search_locations or []) if spec is not None else []
    for folder in folders:
        candidate = Path(folder) / "ENHSP" / "enhsp.jar"
        if candidate.is_file():
            return candidate
    raise PlannerUnavailable("ENHSP's jar is not installed (the up-enhsp package provides it):"
                             " pip install up-enhsp")


# ----------------------------------------------------------------------------------- verdicts


@dataclass(frozen=True)
class Run:
    """One ENHSP process: the status read from it, its plan, a message and, for "unsolvable",
    what proved it: "search" (exhausted) or "preprocessing" (a relaxation)."""

    status: Status
    steps: tuple[PlanStep, ...]
    message: str
    seconds: float
    proof: str = ""


def read_verdict(exited_normally: bool, out: str, err: str, seconds: float) -> Run:
    """Read ENHSP's output when it wrote no plan: unsolvable only when ENHSP says so."""
    lines = {ln.strip() for ln in out.splitlines()}
    crashed = not exited_normally or any(
        marker in err for marker in ("SEVERE", "Exception", "Error:"))
    if not crashed and UNSOLVABLE_LINE in lines:
        return Run("unsolvable", (), f"ENHSP: {UNSOLVABLE_LINE}", seconds, "search")
    if not crashed and AIBR_UNSOLVABLE_LINE in lines and PREPROCESSING_UNSOLVABLE_LINE in lines:
        return Run("unsolvable", (), f"ENHSP: {AIBR_UNSOLVABLE_LINE}", seconds, "preprocessing")
    return Run("error", (), f"ENHSP: {last_error_line(err, out)}", seconds)


def _verdict(ended: Ended, timeout: float | None) -> Run:
    """What an ENHSP process that ended says."""
    if ended.code is None:
        return Run("timeout", (), f"no plan within {timeout:g} s", ended.seconds)
    if ended.code < 0:
        return Run("error", (), f"ENHSP was {killed(ended.code)}: "
                   f"{last_error_line(ended.err, ended.out)}", ended.seconds)
    if ended.plan is not None:
        try:
            return Run("solved", steps_of(ended.plan), "", ended.seconds)
        except ValueError as e:
            return Run("error", (), f"ENHSP's plan cannot be read: {e}", ended.seconds)
    return read_verdict(ended.code == 0, ended.out, ended.err, ended.seconds)


# --------------------------------------------------------------------------------------- runs


def _command(java: str, options: tuple[str, ...], archive: ClassArchive, inputs: tuple[str, str],
             plan_file: Path, flags: tuple[str, ...]) -> list[str]:
    return [java, *options, *archive.options, "-jar", str(jar()), "-o", inputs[0],
            "-f", inputs[1], "-sp", str(plan_file), "-npm", *flags]


def _launch(cmd: list[str], pass_fds: tuple[int, ...] = ()) -> subprocess.Popen[str]:
    try:
        return launch(cmd, pass_fds=pass_fds)
    except OSError as e:
        raise PlannerUnavailable(f"cannot run ENHSP: {e}; {JAVA_INSTALL_HINT}") from e


def run(domain: Path, problem: Path, flags: tuple[str, ...], timeout: float | None) -> Run:
    """One ENHSP process on PDDL files."""
    java = check_java()
    started = time.perf_counter()
    options = jvm_options(problem)
    archive = class_archive(java, jar(), options)
    with tempfile.TemporaryDirectory(prefix="kitcomp-enhsp-") as tmp:
        plan_file = Path(tmp) / "plan.txt"
        proc = _launch(_command(java, options, archive, (str(domain), str(problem)), plan_file,
                                flags))
        ended = wait(proc, plan_file, timeout, started)
    archive.keep(ended.code is not None and ended.code >= 0)
    return _verdict(ended, timeout)


class Early:
    """An ENHSP process started before its problem is written: the JVM starts (and loads
    ENHSP) while the caller still reads and compiles its model, and the PDDL text is given to
    it through pipes (`-o /dev/fd/N`) when the problem is there. For a small problem only: the
    JVM's options are the small problem's (kitcomp.planning.java.jvm_options)."""

    def __init__(self, flags: tuple[str, ...]) -> None:
        java = check_java()
        self.flags, self.used, self.stopped = flags, False, False
        self.tmp = tempfile.mkdtemp(prefix="kitcomp-enhsp-")
        self.plan_file = Path(self.tmp) / "plan.txt"
        options = (*JVM_OPTIONS, *QUICK_JVM_OPTIONS)
        self.archive = class_archive(java, jar(), options)
        (r1, w1), (r2, w2) = os.pipe(), os.pipe()
        self.writes = [w1, w2]
        # left running at exit (a block never ended): the JVM and its folder go then
        self._at_exit = weakref.finalize(self, shutil.rmtree, self.tmp, True)
        try:
            self.proc = _launch(_command(java, options, self.archive,
                                         (f"/dev/fd/{r1}", f"/dev/fd/{r2}"), self.plan_file,
                                         flags), (r1, r2))
        except PlannerUnavailable:
            self.stop()
            raise
        finally:
            os.close(r1)
            os.close(r2)
        weakref.finalize(self, _end, self.proc)

    def fits(self, flags: tuple[str, ...], problem: Path) -> bool:
        """Whether this process can plan `problem` with `flags` (once)."""
        return not self.used and not self.stopped and flags == self.flags and \
            self.proc.poll() is None and \
            jvm_options(problem) == (*JVM_OPTIONS, *QUICK_JVM_OPTIONS)

    def run(self, domain: Path, problem: Path, timeout: float | None) -> Run:
        """Plan the files' texts within `timeout` seconds from now."""
        self.used, started = True, time.perf_counter()

        def feed() -> None:
            for fd, path in zip(self.writes, (domain, problem), strict=True):
                try:
                    with os.fdopen(fd, "wb") as pipe:
                        pipe.write(path.read_bytes())
                except OSError:  # ENHSP ended before reading it all: its output says why
                    pass
            self.writes = []

        ended = wait(self.proc, self.plan_file, timeout, started, feed)
        self.archive.keep(ended.code is not None and ended.code >= 0)
        return _verdict(ended, timeout)

    def stop(self) -> None:
        """Kill the process if it still runs; remove what it left (once)."""
        if self.stopped:
            return
        self.stopped = True
        for fd in self.writes:
            with contextlib.suppress(OSError):
                os.close(fd)
        self.writes = []
        proc = getattr(self, "proc", None)
        if proc is not None and proc.poll() is None:
            kill(proc)
        if not self.used:
            self.archive.keep(False)
        self._at_exit()


def _end(proc: subprocess.Popen[str]) -> None:
    """At exit, an early process no request took: killed (it would end by itself once its
    pipes close, with an error about its input)."""
    if proc.poll() is None:
        with contextlib.suppress(OSError):
            os.killpg(proc.pid, signal.SIGKILL)


_EARLY: contextvars.ContextVar[Early | None] = contextvars.ContextVar("kitcomp_enhsp_early",
                                                                     default=None)


@contextlib.contextmanager
def started_early(config: Config) -> Iterator[None]:
    """ENHSP started now for the first run with `config` inside the block; killed at its end
    if no run took it. Nothing is started where processes cannot be given pipes as files."""
    if os.name != "posix" or not Path("/dev/fd").is_dir():
        yield
        return
    try:
        early = Early(config.args)
    except (KitcompError, OSError):
        yield
        return
    token = _EARLY.set(early)
    try:
        yield
    finally:
        with contextlib.suppress(ValueError):  # a block left in another context (at exit)
            _EARLY.reset(token)
        early.stop()


def first_run(domain: Path, problem: Path, flags: tuple[str, ...],
               timeout: float | None) -> Run:
    """A run on the files: by the process started early when it fits, else a new one."""
    early = _EARLY.get()
    if early is not None and early.fits(flags, problem):
        return early.run(domain, problem, timeout)
    if early is not None:  # it fits no run of this request: it holds memory for nothing
        early.stop()
    return run(domain, problem, flags, timeout)
