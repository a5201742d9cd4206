"""Java for the planners that run on it (ENHSP): finding it, its version, the JVM's options.

The version is read from the `release` file of the Java installation the `java` on the PATH
belongs to (every JDK and JRE since Java 9 has one), so knowing it costs no JVM start; only
where there is no such file is `java -version` run.

A planner's classes are loaded from a class-data archive (the JVM's application class-data
sharing) made by the first run for a Java, a jar and a set of options and kept in kitcomp's
cache folder: ENHSP then starts in about 0.1 s less (docs/planning.md). `KITCOMP_CACHE` names
another folder, or `off` for none; without a writable folder nothing is kept.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import os
import re
import shutil
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

from kitcomp.errors import PlannerUnavailable
from kitcomp.resources import cache_folder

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
#: Class archives kept (each about 3 MB; every installation of a Java or of ENHSP's jar, a new
#: virtual environment for one, makes its own): beyond this many the oldest made go.
MAX_ARCHIVES = 8
#: An archive still being written after this long (s) was left by a JVM that was killed.
STALE_SECONDS = 24 * 3600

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


# ---------------------------------------------------------------------------- class archives


@dataclass(frozen=True)
class ClassArchive:
    """The JVM options that use a class-data archive (`use`), or that make one as the JVM exits
    (`make`: the file it is written to, moved into place by `keep`)."""

    options: tuple[str, ...]
    made: Path | None = None
    final: Path | None = None

    def keep(self, exited: bool) -> None:
        """After the run: the archive made moved into place; when the JVM `exited` (was not
        killed) and made none, a note that none can be made, so no later run tries again."""
        if self.made is None or self.final is None:
            return
        try:
            if self.made.is_file() and self.made.stat().st_size > 0:
                os.replace(self.made, self.final)
                prune_archives(self.final.parent)
            elif exited:
                self.final.with_suffix(".none").touch()
        except OSError:
            pass
        finally:
            with contextlib.suppress(OSError):
                self.made.unlink(missing_ok=True)


def prune_archives(folder: Path) -> None:
    """Beyond MAX_ARCHIVES class archives in `folder` the oldest made are removed, and so are
    archives left half written a day ago."""
    from kitcomp.kept import prune

    prune(folder.glob("classes-*.jsa"), MAX_ARCHIVES)
    stale = time.time() - STALE_SECONDS
    for path in folder.glob("classes-*.tmp"):
        with contextlib.suppress(OSError):
            if path.stat().st_mtime < stale:
                path.unlink()


def class_archive(java: str, jar: Path, options: tuple[str, ...]) -> ClassArchive:
    """How a run of `jar` with `options` uses or makes its class-data archive."""
    folder = cache_folder()
    if folder is None:
        return ClassArchive(())
    try:
        stat, real = jar.stat(), os.path.realpath(java)
        release = Path(real).parent.parent / "release"
        java_id = release.read_bytes() if release.is_file() else real.encode()
    except OSError:
        return ClassArchive(())
    key = hashlib.sha256(repr((real, java_id, str(jar), stat.st_size, stat.st_mtime_ns,
                               options)).encode()).hexdigest()[:20]
    final = folder / f"classes-{jar.stem}-{key}.jsa"
    quiet = ("-Xlog:cds=off", "-Xlog:cds+dynamic=off")
    if final.is_file():
        return ClassArchive((f"-XX:SharedArchiveFile={final}", *quiet))
    if final.with_suffix(".none").exists():
        return ClassArchive(())
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return ClassArchive(())
    made = folder / f"{final.stem}.{os.getpid()}.tmp"
    return ClassArchive((f"-XX:ArchiveClassesAtExit={made}", *quiet), made, final)
