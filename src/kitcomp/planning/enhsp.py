"""ENHSP, the bundled numeric planner, run directly: presets and flags, a run, its verdict.

ENHSP is run as `java -jar enhsp.jar -o DOMAIN -f PROBLEM -sp PLAN -npm FLAGS`, with the jar that
the up-enhsp distribution ships (found without importing it, so no planning library is loaded).
Statuses come from ENHSP's own output, never from a guess:

* solved: ENHSP exited normally and wrote a plan file;
* unsolvable: ENHSP exited normally with ``Problem unsolvable`` (search space exhausted) from a
  configuration that proves it, or with ``Problem Detected as Unsolvable by AIBR during
  preprocessing`` and ``Unsolvable Problem`` (a reachability relaxation proved the goal
  unreachable). A search that prunes or bounds (helpful actions or transitions, a cost bound,
  enforced hill-climbing, ...; `proves_unsolvable`) proves nothing: a complete search
  (`ENHSP_COMPLETE`) confirms its "unsolvable" first;
* timeout: the time limit passed and the planner was killed;
* error: anything else, with ENHSP's last error line in the message.

Configurations are checked before ENHSP runs (`configure`): ENHSP itself runs its defaults for a
name or value it does not know. The presets were chosen on measurements (docs/planning.md).
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from kitcomp.errors import PlanningError
from kitcomp.planning.engine import ALL_FEATURES, Config, Feature, Formulation, Task, Verdict
from kitcomp.planning.enhsp_process import first_run, jar, run, started_early
from kitcomp.planning.java import check_java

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
#: The default for a kit's counted sub-problem: gbfs/hadd with helpful actions. As fast as
#: gbfs/hadd on plain kitting per kit, and it solves the sub-problems of a flag that must be set
#: before a step (inspection) in about a second where gbfs/hadd takes minutes
#: (benchmarks/counting.py); it prunes, so its "unsolvable" is confirmed by a complete search.
ENHSP_PER_KIT_LIFTED = "-h hadd -s gbfs -ha true"
#: A complete configuration, to confirm a pruning search's "Problem unsolvable".
ENHSP_COMPLETE = GBFS_HADD
#: Presets whose search prunes (helpful actions / transitions): exhausting it proves nothing.
INCOMPLETE_PRESETS = frozenset({"sat-hmrph", "sat-hmrphj"})
#: enhsp-opt's fixed configuration.
OPTIMAL = "-s WAStar -h hrmax"



# --------------------------------------------------------------------------------------- flags


@dataclass(frozen=True)
class Flag:
    """An ENHSP flag kitcomp passes on: the values it takes (None: a number; (): none) and
    whether a search run with a value still proves a problem unsolvable when it is exhausted."""

    values: tuple[str, ...] | None
    proves: Callable[[str], bool] = lambda value: True


def _never(value: str) -> bool:
    return False


#: Searches ENHSP has (it lower-cases the name; anything else silently runs its default);
#: enforced hill-climbing (ehs) and IDA* (ida) do not prove a problem unsolvable.
SEARCHES = ("gbfs", "lazygbfs", "wastar", "lazywastar", "ehs", "ida")
COMPLETE_SEARCHES = frozenset({"gbfs", "lazygbfs", "wastar", "lazywastar"})
#: Heuristics ENHSP has under these names (another name silently becomes a 0/1 heuristic).
HEURISTICS = ("aibr", "blcost", "blind", "hadd", "hlm-lp", "hmax", "hmrp", "hradd", "hrmax")
_NUMBER = None
FLAGS: dict[str, Flag] = {
    "-s": Flag(SEARCHES, lambda v: v.lower() in COMPLETE_SEARCHES),
    "-h": Flag(HEURISTICS),
    "-ha": Flag(("true", "false"), lambda v: v != "true"),      # helpful actions prune
    "-ht": Flag(("true", "false"), lambda v: v != "true"),      # helpful transitions prune
    "-planner": Flag(ENHSP_PRESETS, lambda v: v not in INCOMPLETE_PRESETS),
    "-dl": Flag(_NUMBER, _never),                                # a bound on the plan's cost
    "-wh": Flag(_NUMBER),
    "-ties": Flag(("larger_g", "smaller_g", "arbitrary")),
    "-red": Flag(("no", "brute", "smart")),
    "-gro": Flag(("internal", "fd", "metricff", "naive"), lambda v: v == "internal"),
    "-dap": Flag(()),
    "-uch": Flag(()),
    "-tolerance": Flag(_NUMBER, _never),                         # numeric semantics change
    "-epsilon": Flag(_NUMBER, _never),
    "-delta": Flag(_NUMBER, _never),
    "-dp": Flag(_NUMBER, _never),
    "-dh": Flag(_NUMBER, _never),
    "-de": Flag(_NUMBER, _never),
    "-dv": Flag(_NUMBER, _never),
}
LONG_FLAGS = {"--helpful-actions": "-ha", "--helpful-transitions": "-ht", "-d": "-delta",
              "--redundant_constraints": "-red", "--grounding": "-gro", "--delta": "-delta",
              "--delta_planning": "-dp", "--delta_heuristic": "-dh",
              "--delta_execution": "-de", "--delta_validation": "-dv"}
#: Flags kitcomp does not pass on, and why.
REFUSED = {
    **dict.fromkeys(("-o", "--domain", "-f", "--problem", "-sp", "-npm"),
                    "kitcomp gives ENHSP its files and plan output itself"),
    **dict.fromkeys(("-anytime", "-autoanytime", "-timeout"),
                    "an anytime search does not end by itself; --timeout bounds a run"),
    **dict.fromkeys(("-stopgro", "-ival", "-inputplan"), "it makes ENHSP not plan"),
    **dict.fromkeys(("-silent", "-onlyplan", "-pt", "-pe", "--print-events-plan", "-pai",
                     "-print_actions", "-sjr"), "it changes the output kitcomp reads"),
    "-s wa_star_4": "ENHSP has no such search (it would run its default); use -s WAStar -wh 4",
}


def _bad(text: str, why: str) -> PlanningError:
    return PlanningError(f"ENHSP configuration {text!r}: {why}")


def _value(text: str, flag: str, value: str | None) -> str:
    """The value of `flag`, checked; PlanningError naming what is wrong."""
    spec = FLAGS[flag]
    if spec.values == ():
        return ""
    if value is None or (value.startswith("-") and spec.values is not None):
        wanted = "a number" if spec.values is None else " or ".join(spec.values)
        raise _bad(text, f"{flag} needs a value ({wanted})")
    if spec.values is None:
        try:
            number = float(value)
        except ValueError:
            number = float("nan")
        if number != number or number in (float("inf"), float("-inf")):
            raise _bad(text, f"{flag} takes a finite number, not {value!r}")
        return value
    if f"{flag} {value}" in REFUSED:
        raise _bad(text, f"{flag} {value}: {REFUSED[f'{flag} {value}']}")
    known = value.lower() if flag == "-s" else value
    if known not in spec.values:
        raise _bad(text, f"{flag} takes {', '.join(spec.values)}; not {value!r}")
    return value


def parse_flags(text: str) -> list[tuple[str, str]]:
    """ENHSP flags as (flag, value) pairs, each flag once, every name and value checked."""
    words = text.split()
    pairs: list[tuple[str, str]] = []
    i = 0
    while i < len(words):
        given = words[i]
        flag = LONG_FLAGS.get(given, given)
        if given in REFUSED or flag in REFUSED:
            raise _bad(text, f"{given}: {REFUSED.get(given) or REFUSED[flag]}")
        if flag not in FLAGS:
            what = "not a flag" if not given.startswith("-") else "not an ENHSP flag kitcomp " \
                "passes on"
            raise _bad(text, f"{given}: {what} (it passes {', '.join(FLAGS)})")
        if any(f == flag for f, _ in pairs):
            raise _bad(text, f"{given} is given twice")
        takes = FLAGS[flag].values != ()
        value = _value(text, flag, words[i + 1] if takes and i + 1 < len(words) else None)
        pairs.append((flag, value))
        i += 2 if takes else 1
    if len(pairs) > 1 and any(f == "-planner" for f, _ in pairs):
        raise _bad(text, "-planner sets every other flag itself; give the preset alone")
    return pairs


def proves_unsolvable(pairs: list[tuple[str, str]]) -> bool:
    """Whether an exhausted search with these flags proves the problem unsolvable: only when
    every flag says so (anything that prunes or bounds the search does not)."""
    return all(FLAGS[flag].proves(value) for flag, value in pairs)


def configure(text: str | None, default: str = ENHSP_DEFAULT) -> Config:
    """The configuration of a preset name or of ENHSP flags (`default` when None)."""
    chosen = default if text is None else " ".join(text.split())
    if chosen in ENHSP_PRESETS:
        chosen = f"-planner {chosen}"
    if not chosen.startswith("-"):
        raise PlanningError(f"unknown ENHSP configuration {chosen!r}: give a preset "
                            f"({', '.join(ENHSP_PRESETS)}) or ENHSP flags such as {GBFS_HADD!r}")
    pairs = parse_flags(chosen)
    flags = tuple(w for pair in pairs for w in pair if w)
    label = pairs[0][1] if pairs[0][0] == "-planner" else " ".join(flags)
    return Config(label, flags, complete=proves_unsolvable(pairs))


COMPLETE_CONFIG = configure(ENHSP_COMPLETE)


def solve_files(domain: Path, problem: Path, config: Config, timeout: float | None) -> Verdict:
    """Run ENHSP; confirm a pruned search's "unsolvable" with a complete one."""
    first = first_run(domain, problem, config.args, timeout)
    if first.status != "unsolvable" or first.proof != "search" or config.complete:
        return Verdict(first.status, first.steps, first.message, first.seconds, config.label)
    left = None if timeout is None else timeout - first.seconds
    label = f"{config.label}, then {ENHSP_COMPLETE}"
    if left is not None and left <= 0:
        return Verdict("timeout", (), "the pruned search found no plan; no time was left "
                       "to prove the problem unsolvable", first.seconds, label)
    second = run(domain, problem, COMPLETE_CONFIG.args, left)
    return Verdict(second.status, second.steps, second.message,
                   first.seconds + second.seconds, label)


# ------------------------------------------------------------------------------------- engine


class Enhsp:
    """ENHSP run directly (kitcomp.planning.engine.Engine): configurable, or with `fixed`
    flags."""

    def __init__(self, name: str, fixed: str | None = None) -> None:
        self.name, self.fixed = name, fixed

    def supports(self) -> frozenset[Feature]:
        return ALL_FEATURES

    def check(self) -> None:
        check_java()
        jar()

    def starting(self, config: Config) -> contextlib.AbstractContextManager[None]:
        return started_early(config)

    def configure(self, text: str | None, formulation: Formulation) -> Config:
        if self.fixed is None:
            default = ENHSP_LIFTED_DEFAULT if formulation == "lifted" else ENHSP_DEFAULT
            return configure(text, default)
        if text is not None:
            raise PlanningError(f"planner {self.name} has a fixed configuration "
                                f"({self.fixed}); give none, or use planner enhsp")
        return Config(self.fixed, tuple(self.fixed.split()))

    def solve(self, task: Task, config: Config, timeout: float | None) -> Verdict:
        from kitcomp.planning.files import written

        with written(task) as (domain, problem):
            return solve_files(domain, problem, config, timeout)
