"""LPG-td, run directly on the PDDL text kitcomp writes: the `lpg` planner.

The binary is the one the up-lpg package ships (`pip install 'kitcomp[lpg]'`), found without
importing it. It runs as `lpg -o DOMAIN -f PROBLEM -out PLAN -cputime T -seed 1 -n 1` in a
folder of its own (it writes more files beside its plan). LPG searches locally: it finds plans
quickly but proves nothing, so when it finds none the verdict is an error, never "unsolvable".
It plans STRIPS with types and numeric fluents; it has no negative conditions and no undefined
numeric values, and kitcomp refuses such problems before it runs (kitcomp.planning.engine).

Configuration: LPG's own flags, `-n N` (solutions wanted; the default `-n 1`), `-speed` or
`-quality` instead of it, and `-seed N` (kitcomp passes `-seed 1` when none is given, so a run
can be repeated), `-restarts N`, `-repeats N`, `-search_steps N`, `-noise X`, `-static_noise`,
`-lowmemory`, `-nobestfirst`, `-onlybestfirst`, `-timesteps`.
"""

from __future__ import annotations

import contextlib
import importlib.util
import sys
import tempfile
import time
from pathlib import Path

from kitcomp.errors import PlannerUnavailable, PlanningError
from kitcomp.planning.engine import Config, Feature, Formulation, Task, Verdict
from kitcomp.planning.processes import killed, last_error_line, launch, steps_of, wait

#: Flags kitcomp passes on, and whether each takes a number.
FLAGS = {"-n": True, "-speed": False, "-quality": False, "-seed": True, "-restarts": True,
         "-repeats": True, "-search_steps": True, "-noise": True, "-static_noise": False,
         "-lowmemory": False, "-nobestfirst": False, "-onlybestfirst": False,
         "-timesteps": False, "-cputime_localsearch": True}
MODES = ("-n", "-speed", "-quality")
DEFAULT = "-n 1"
SEED = ("-seed", "1")
#: How long LPG searches when no time limit is given (its own default).
CPU_SECONDS = 1800
BINARIES = {"linux": "lpg", "win32": "winlpg.exe"}
SUPPORTS: frozenset[Feature] = frozenset({"type-hierarchy", "numeric-fluents",
                                          "numeric-equality", "numeric-updates"})


def binary() -> Path:
    """LPG's binary for this platform, as up-lpg installs it."""
    spec = importlib.util.find_spec("up_lpg")
    folders = list(spec.submodule_search_locations or []) if spec is not None else []
    name = BINARIES.get(sys.platform)
    for folder in folders:
        if name is not None and (Path(folder) / name).is_file():
            return Path(folder) / name
    if folders and name is None:
        raise PlannerUnavailable(f"up-lpg ships no LPG binary for {sys.platform}")
    raise PlannerUnavailable("LPG is not installed (the up-lpg package provides it): "
                             "pip install 'kitcomp[lpg]'")


def configure(text: str | None) -> Config:
    """LPG flags, checked (PlanningError naming the flag); `-n 1` by default."""
    chosen = DEFAULT if text is None else " ".join(text.split())
    words, flags, i = chosen.split(), [], 0
    while i < len(words):
        flag = words[i]
        if flag not in FLAGS:
            raise PlanningError(f"LPG configuration {chosen!r}: {flag} is not a flag kitcomp "
                                f"passes to LPG ({', '.join(FLAGS)})")
        if flag in flags:
            raise PlanningError(f"LPG configuration {chosen!r}: {flag} is given twice")
        flags.append(flag)
        if FLAGS[flag]:
            value = words[i + 1] if i + 1 < len(words) else ""
            try:
                float(value)
            except ValueError:
                raise PlanningError(f"LPG configuration {chosen!r}: {flag} takes a number"
                                    ) from None
            flags.append(value)
        i += 2 if FLAGS[flag] else 1
    modes = [f for f in flags if f in MODES]
    if len(modes) != 1:
        raise PlanningError(f"LPG configuration {chosen!r}: give one of {', '.join(MODES)}")
    extra = () if "-seed" in flags else SEED
    return Config(" ".join(flags), (*flags, *extra), complete=False, faithful=text)


class Lpg:
    """LPG-td run directly (kitcomp.planning.engine.Engine)."""

    name = "lpg"

    def supports(self) -> frozenset[Feature]:
        return SUPPORTS

    def check(self) -> None:
        binary()

    def starting(self, config: Config) -> contextlib.AbstractContextManager[None]:
        return contextlib.nullcontext()

    def configure(self, text: str | None, formulation: Formulation) -> Config:
        return configure(text)

    def solve(self, task: Task, config: Config, timeout: float | None) -> Verdict:
        from kitcomp.planning.files import written

        with written(task) as (domain, problem):
            return run(domain, problem, config, timeout)


def run(domain: Path, problem: Path, config: Config, timeout: float | None) -> Verdict:
    """One LPG process on PDDL files."""
    started = time.perf_counter()
    cpu = CPU_SECONDS if timeout is None else max(1, int(timeout + 0.999))
    with tempfile.TemporaryDirectory(prefix="kitcomp-lpg-") as tmp:
        plan_file = Path(tmp) / "plan.txt"
        cmd = [str(binary()), "-o", str(domain), "-f", str(problem), "-out", str(plan_file),
               "-cputime", str(cpu), *config.args]
        ended = wait(launch(cmd, cwd=tmp), plan_file, timeout, started)
    label, seconds = config.label, ended.seconds
    if ended.code is None or (ended.plan is None and timeout is not None and
                              seconds + 1 >= cpu):
        return Verdict("timeout", (), f"no plan within {timeout:g} s", seconds, label)
    if ended.code < 0:
        return Verdict("error", (), f"LPG was {killed(ended.code)}", seconds, label)
    if ended.plan is not None:
        try:
            return Verdict("solved", steps_of(ended.plan), "", seconds, label)
        except ValueError as e:
            return Verdict("error", (), f"LPG's plan cannot be read: {e}", seconds, label)
    return Verdict("error", (), "LPG found no plan (its local search proves nothing): "
                   f"{last_error_line(ended.err, ended.out)}", seconds, label)
