"""ENHSP, the bundled numeric planner: Java, presets and flags, a run on PDDL files, its verdict.

ENHSP is run as `java -jar enhsp.jar -o DOMAIN -f PROBLEM -sp PLAN -npm FLAGS`, with the jar that
the up-enhsp distribution ships (found without importing it, so no planning library is loaded).
Statuses come from ENHSP's own output, never from a guess:

* solved: ENHSP exited normally and wrote a plan file;
* unsolvable: ENHSP exited normally with ``Problem unsolvable`` (search space exhausted; from a
  configuration that prunes, such as helpful actions, a complete search confirms it), or with
  ``Problem Detected as Unsolvable by AIBR during preprocessing`` and ``Unsolvable Problem``
  (a reachability relaxation proved the goal unreachable);
* timeout: the time limit passed and the planner was killed;
* error: anything else, with ENHSP's last error line in the message.

The presets were chosen on measurements (docs/planning.md).
"""

from __future__ import annotations

import functools
import importlib.util
import os
import re
import shutil
import signal
import subprocess
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from kitcomp.errors import PlanningError
from kitcomp.model.plan import PlanStep, Status
from kitcomp.pddl.plans import parse_plan_text

# ENHSP's preconfigured planners (`-planner NAME`). An unknown name makes ENHSP warn and fall back
# to gbfs/hadd, so kitcomp refuses it instead. (There is no `sat-hmax`.)
ENHSP_PRESETS = (
    "sat-hmrp",     # gbfs, hmrp
    "sat-hmrph",    # gbfs, hmrp, helpful actions
    "sat-hmrphj",   # gbfs, hmrp, helpful actions and helpful transitions (macro actions)
    "sat-hmrpff",   # gbfs, hmrp, brute-force redundant constraints
    "sat-hadd",     # gbfs, hadd, ties to smaller g
    "sat-aibr",     # WA*, aibr
    "sat-hradd",    # gbfs, hadd with redundant constraints
    "opt-hmax",     # A*, hmax
    "opt-hlm",      # A*, LM-cut (LP)
    "opt-hlmrd",    # A*, LM-cut (LP) with redundant constraints
    "opt-hrmax",    # A*, hmax with redundant constraints
    "opt-blind",    # A*, blind
)
#: Greedy best-first search on h_add: up-enhsp's own default.
GBFS_HADD = "-h hadd -s gbfs"
#: The faithful (per-part) problem's default: 2-2.5x faster than gbfs/hadd from 100 parts on.
ENHSP_DEFAULT = "sat-hmrphj"
#: The lifted (counted) problem's default: fastest or close on every cell, complete, shortest.
ENHSP_LIFTED_DEFAULT = GBFS_HADD
#: A complete configuration, to confirm a pruning search's "Problem unsolvable".
ENHSP_COMPLETE = GBFS_HADD
#: Presets whose search prunes (helpful actions / transitions): exhausting it proves nothing.
INCOMPLETE_PRESETS = frozenset({"sat-hmrph", "sat-hmrphj"})
#: ENHSP planner names kitcomp runs itself: configurable ones, and ones with fixed flags.
CONFIGURABLE = ("enhsp", "enhsp-any")
FIXED = {"enhsp-opt": "-s WAStar -h hrmax"}
ENGINES = (*CONFIGURABLE, *FIXED)

UNSOLVABLE_LINE = "Problem unsolvable"
AIBR_UNSOLVABLE_LINE = "Problem Detected as Unsolvable by AIBR during preprocessing"
PREPROCESSING_UNSOLVABLE_LINE = "Unsolvable Problem"
JAVA_MIN_VERSION = 17
JAVA_INSTALL_HINT = (
    "the ENHSP planner needs Java 17 or newer on the PATH; install it, e.g. "
    "`apt-get install openjdk-17-jre-headless` (Debian/Ubuntu), `dnf install "
    "java-17-openjdk-headless` (Fedora) or `brew install openjdk@17` (macOS)"
)
#: JVM options for every planner run: a single-threaded collector (the planner is a short-lived
#: single-threaded process; the parallel collector's threads only compete for the cores).
JVM_OPTIONS = ("-XX:+UseSerialGC",)
#: For a small problem, the JVM's first-tier compiler only: a search of a second or less spends
#: most of its time before the optimising compiler pays off (0.58x and 0.60x the CPU time on
#: the 100- and 300-part lifted problems, 9 and 16 kB; 1.2x on the 1,000-part one, 42 kB;
#: docs/planning.md).
QUICK_JVM_OPTIONS = ("-XX:TieredStopAtLevel=1",)
QUICK_PROBLEM_BYTES = 24_000


def jvm_options(problem: Path) -> tuple[str, ...]:
    """The JVM options for a run on `problem` (chosen by the size of its text)."""
    try:
        small = problem.stat().st_size < QUICK_PROBLEM_BYTES
    except OSError:
        small = False
    return (*JVM_OPTIONS, *QUICK_JVM_OPTIONS) if small else JVM_OPTIONS


@dataclass(frozen=True)
class EngineConfig:
    """What the planner is run with, and how the run is described."""

    flags: tuple[str, ...]
    label: str
    complete: bool


@dataclass(frozen=True)
class Verdict:
    """One planner run: the status read from it, its plan (PDDL names) and a message."""

    status: Status
    plan: tuple[PlanStep, ...] | None
    message: str
    seconds: float
    proof: str = ""     # for "unsolvable": "search" (exhausted) or "preprocessing" (relaxation)


# ------------------------------------------------------------------------------------------ Java


@functools.lru_cache(maxsize=8)
def _java_major(java: str) -> int | None:
    try:
        done = subprocess.run([java, "-version"], capture_output=True, text=True, timeout=30,
                              check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    found = re.search(r'version "(\d+)(?:\.(\d+))?', done.stderr + done.stdout)
    if not found:
        return None
    major = int(found.group(1))
    return int(found.group(2) or 0) if major == 1 else major


def check_java() -> str:
    """The path of `java` on the PATH; PlanningError if it is missing or older than Java 17."""
    java = shutil.which("java")
    if java is None:
        raise PlanningError(f"java not found: {JAVA_INSTALL_HINT}")
    major = _java_major(java)
    if major is not None and major < JAVA_MIN_VERSION:
        raise PlanningError(f"{java} is Java {major}: {JAVA_INSTALL_HINT}")
    return java


def jar() -> Path:
    """ENHSP's jar, as the up-enhsp distribution installs it."""
    spec = importlib.util.find_spec("up_enhsp")
    folders = list(spec.submodule_search_locations or []) if spec is not None else []
    for folder in folders:
        candidate = Path(folder) / "ENHSP" / "enhsp.jar"
        if candidate.is_file():
            return candidate
    raise PlanningError("ENHSP's jar is not installed (the up-enhsp package provides it): "
                        "pip install up-enhsp")


# --------------------------------------------------------------------------------- configuration


def flags_prune(flags: Sequence[str]) -> bool:
    """Whether ENHSP flags ask for a pruning search (helpful actions or transitions)."""
    pairs = dict(zip(flags, [*flags[1:], ""], strict=True))
    if pairs.get("-planner", "") in INCOMPLETE_PRESETS:
        return True
    return any(pairs.get(f, "").lower() == "true" for f in ("-ha", "-ht", "--helpful-actions",
                                                           "--helpful-transitions"))


def configure(planner: str, configuration: str | None, default: str = ENHSP_DEFAULT
              ) -> EngineConfig:
    """The configuration of an ENHSP planner: a preset name or flags (`default` when None)."""
    if planner in FIXED:
        if configuration is not None:
            raise PlanningError(f"planner {planner} has a fixed configuration "
                                f"({FIXED[planner]}); give none, or use planner enhsp")
        return EngineConfig(tuple(FIXED[planner].split()), FIXED[planner], complete=True)
    chosen = default if configuration is None else configuration.strip()
    if chosen in ENHSP_PRESETS:
        return EngineConfig(("-planner", chosen), chosen,
                            complete=chosen not in INCOMPLETE_PRESETS)
    if chosen.startswith("-"):
        flags = tuple(chosen.split())
        return EngineConfig(flags, chosen, complete=not flags_prune(flags))
    raise PlanningError(f"unknown ENHSP configuration {chosen!r}: give a preset "
                        f"({', '.join(ENHSP_PRESETS)}) or ENHSP flags such as {GBFS_HADD!r}")


COMPLETE_CONFIG = EngineConfig(tuple(ENHSP_COMPLETE.split()), ENHSP_COMPLETE, complete=True)


# ----------------------------------------------------------------------------------------- verdicts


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


def read_verdict(exited_normally: bool, out: str, err: str, seconds: float) -> Verdict:
    """Read ENHSP's output when it wrote no plan: unsolvable only when ENHSP says so."""
    lines = {ln.strip() for ln in out.splitlines()}
    crashed = not exited_normally or any(
        marker in err for marker in ("SEVERE", "Exception", "Error:"))
    if not crashed and UNSOLVABLE_LINE in lines:
        return Verdict("unsolvable", None, f"ENHSP: {UNSOLVABLE_LINE}", seconds, "search")
    if not crashed and AIBR_UNSOLVABLE_LINE in lines and PREPROCESSING_UNSOLVABLE_LINE in lines:
        return Verdict("unsolvable", None, f"ENHSP: {AIBR_UNSOLVABLE_LINE}", seconds,
                       "preprocessing")
    return Verdict("error", None, f"ENHSP: {last_error_line(err, out)}", seconds)


def _killed(returncode: int) -> str:
    try:
        return f"killed by {signal.Signals(-returncode).name}"
    except ValueError:
        return f"killed by signal {-returncode}"


# -------------------------------------------------------------------------------------------- runs


def run(domain: Path, problem: Path, config: EngineConfig, timeout: float | None) -> Verdict:
    """One ENHSP run on PDDL files."""
    java = check_java()
    started = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="kitcomp-enhsp-") as tmp:
        plan_file = Path(tmp) / "plan.txt"
        cmd = [java, *jvm_options(problem), "-jar", str(jar()), "-o", str(domain),
               "-f", str(problem), "-sp", str(plan_file), "-npm", *config.flags]
        try:
            proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                    text=True, errors="replace", start_new_session=True)
        except OSError as e:
            raise PlanningError(f"cannot run ENHSP: {e}; {JAVA_INSTALL_HINT}") from e
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            _kill(proc)
            seconds = time.perf_counter() - started
            return Verdict("timeout", None, f"no plan within {timeout:g} s", seconds)
        seconds = time.perf_counter() - started
        if proc.returncode < 0:
            return Verdict("error", None, f"ENHSP was {_killed(proc.returncode)}: "
                           f"{last_error_line(err, out)}", seconds)
        if proc.returncode == 0 and plan_file.is_file():
            text = plan_file.read_text(encoding="utf-8-sig", errors="replace")
            try:
                steps = parse_plan_text(text)
            except ValueError as e:
                return Verdict("error", None, f"ENHSP's plan cannot be read: {e}", seconds)
            return Verdict("solved", tuple(steps), "", seconds)
        return read_verdict(proc.returncode == 0, out, err, seconds)


def _kill(proc: subprocess.Popen[str]) -> None:
    """Kill the planner and everything it started; reap it."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except OSError:
        proc.kill()
    proc.communicate()


def solve(domain: Path, problem: Path, config: EngineConfig,
          timeout: float | None) -> tuple[Verdict, str]:
    """Run ENHSP; confirm a pruned search's "unsolvable" with a complete one.

    Returns the verdict and a label of what was run.
    """
    first = run(domain, problem, config, timeout)
    if first.status != "unsolvable" or first.proof != "search" or config.complete:
        return first, config.label
    left = None if timeout is None else timeout - first.seconds
    label = f"{config.label}, then {ENHSP_COMPLETE}"
    if left is not None and left <= 0:
        return Verdict("timeout", None, "the pruned search found no plan; no time was left "
                       "to prove the problem unsolvable", first.seconds), label
    second = run(domain, problem, COMPLETE_CONFIG, left)
    return Verdict(second.status, second.plan, second.message,
                   first.seconds + second.seconds), label
