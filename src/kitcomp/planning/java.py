"""Java for the planners that run on it (ENHSP): finding it, its version, the JVM's options.

The version is read from the `release` file of the Java installation the `java` on the PATH
belongs to (every JDK and JRE since Java 9 has one), so knowing it costs no JVM start; only
where there is no such file is `java -version` run.
"""

from __future__ import annotations

import functools
import os
import re
import shutil
import subprocess
from pathlib import Path

from kitcomp.errors import PlannerUnavailable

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

_VERSION = re.compile(r'version "(\d+)(?:\.(\d+))?')
_RELEASE = re.compile(r'^JAVA_VERSION="(\d+)(?:\.(\d+))?', re.MULTILINE)


def _major(found: re.Match[str] | None) -> int | None:
    if not found:
        return None
    major = int(found.group(1))
    return int(found.group(2) or 0) if major == 1 else major


def _release_major(java: str) -> int | None:
    """The major version in the `release` file beside the real `java` binary's bin/, if any."""
    home = Path(os.path.realpath(java)).parent.parent
    for release in (home / "release", home.parent / "release"):  # a JDK 8 keeps its JRE inside
        try:
            return _major(_RELEASE.search(release.read_text(encoding="utf-8", errors="replace")))
        except OSError:
            continue
    return None


@functools.lru_cache(maxsize=8)
def java_major(java: str) -> int | None:
    """The major version of `java` (None when it cannot be told): 17 for 17.0.9, 8 for
    1.8.0_392."""
    known = _release_major(java)
    if known is not None:
        return known
    try:
        done = subprocess.run([java, "-version"], capture_output=True, text=True, timeout=30,
                              check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return _major(_VERSION.search(done.stderr + done.stdout))


def check_java() -> str:
    """The path of `java` on the PATH; PlannerUnavailable if it is missing or older than 17."""
    java = shutil.which("java")
    if java is None:
        raise PlannerUnavailable(f"java not found: {JAVA_INSTALL_HINT}")
    major = java_major(java)
    if major is not None and major < JAVA_MIN_VERSION:
        raise PlannerUnavailable(f"{java} is Java {major}: {JAVA_INSTALL_HINT}")
    return java


def jvm_options(problem: Path) -> tuple[str, ...]:
    """The JVM options for a run on `problem` (chosen by the size of its text)."""
    try:
        small = problem.stat().st_size < QUICK_PROBLEM_BYTES
    except OSError:
        small = False
    return (*JVM_OPTIONS, *QUICK_JVM_OPTIONS) if small else JVM_OPTIONS
