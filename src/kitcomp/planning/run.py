"""Run a unified-planning oneshot engine (ENHSP by default) on a compiled model; check its plan.

The model's PDDL text (exactly what `kitcomp compile` writes) is read by unified-planning's
PDDLReader. ENHSP runs on that text: up-enhsp's own command line (`_get_cmd`, with our
parameters) through unified-planning's `run_command`, and unified-planning parses the plan file.
Every plan then goes through unified-planning's SequentialPlanValidator against the same problem
before it is returned; an invalid plan is an "error", never "solved". Step names are mapped back
to the ontology's through `kitcomp.pddl.names.Names`.

Statuses come from ENHSP's own output, not from up-enhsp's guess (it reports UNSOLVABLE_PROVEN
whenever no plan file appears, even after a crash):

* solved: ENHSP wrote a plan and it validates;
* unsolvable: ENHSP exited normally with ``Problem unsolvable`` (search space exhausted; from a
  configuration that prunes, such as helpful actions, a complete search is run to confirm it), or
  with ``Problem Detected as Unsolvable by AIBR during preprocessing`` and ``Unsolvable Problem``
  (a reachability relaxation proved the goal unreachable);
* timeout: the time limit passed and the planner was killed;
* error: anything else, with ENHSP's last error line in the message.

unified_planning and up_enhsp are imported inside functions only, so `kitcomp --help` stays fast.
"""

from __future__ import annotations

import contextlib
import functools
import os
import re
import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from kitcomp.errors import PlanningError
from kitcomp.model import Compiled, PlanResult, PlanStep, Status

Formulation = Literal["faithful", "lifted"]

# ENHSP's fast preconfigured planners (`-planner NAME`, read from planners/ENHSP.class in
# up-enhsp 0.1.1's enhsp.jar). An unknown name makes ENHSP print a warning and fall back to
# gbfs/hadd, so kitcomp refuses it instead. (There is no `sat-hmax`.)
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
# up-enhsp's own default when no parameters are given (`-h hadd -s gbfs`).
UP_ENHSP_DEFAULT = "-h hadd -s gbfs"

# The default, chosen on measurements: ENHSP alone on kitcomp's PDDL, wall time in seconds with
# the JVM start (~0.3 s), median of 3 runs, 2-core x86_64, timeout 60 s; (n) = plan length,
# U = proved unsolvable. Cells from `kitcomp generate` as types/parts per kit/kits.
#
#   configuration        a2b2c1   a2b2c1,     3/6/2      5/50/2      5/10/10
#                        (12)     C cap. 9    (12 parts) (100 parts) (100 parts)
#   -h hadd -s gbfs      0.37     0.96 U      0.37 (55)  3.99 (319)  34.3 (391)  up-enhsp's
#   sat-hadd             0.37     1.13 U      0.36 (55)  3.91 (319)  30.6 (391)
#   sat-hmrp             0.39     1.26 U      0.42 (57)  2.68 (319)  timeout
#   sat-hmrph            0.31     0.55 U*     0.36 (57)  1.58 (319)  14.9 (393)
#   sat-hmrphj           0.32     0.51 U*     0.39 (57)  1.53 (319)  17.6 (393)  <- default
#   sat-hmrpff           0.36     1.95 U      0.43 (57)  3.60 (319)  timeout
#   sat-hradd            0.35     1.16 U      2.32 (55)  timeout     timeout
#   sat-aibr             0.54     18.4 U      0.84 (57)  timeout     timeout
#   opt-hmax             0.61     1.05 U      7.94 (55)  timeout     timeout
#   opt-hrmax            0.76     1.20 U      11.8 (55)  timeout     timeout
#   -h hadd -ha true     0.37     0.56 U*     0.41 (55)  2.72 (319)  18.1 (391)
#
# All plans on a2b2c1 have 25 steps (sat-aibr 26). sat-hmrph and sat-hmrphj expand the same
# nodes on these cells (differences between them are timing noise, up to 2x between
# sessions); both are 2-2.5x faster than up-enhsp's default on 100 parts. (* helpful actions
# prune the search, so their "Problem unsolvable" proves nothing by itself: kitcomp confirms it
# with a complete search, ENHSP_COMPLETE, which the 0.5 s does not include.) There is no preset
# `sat-hmax`; ENHSP would warn and run gbfs/hadd.
ENHSP_DEFAULT = "sat-hmrphj"
# The default for the lifted formulation (kitcomp.planning.lifted), measured the same way on the
# lifted (counted) problems:
#
#   configuration        a2b2c1   5/50/2      5/10/10     5/50/6       5/50/20
#                        (12)     (100 parts) (100 parts) (300 parts)  (1,000 parts)
#   -h hadd -s gbfs      0.32     0.50 (319)  1.09 (391)  1.63 (955)   5.78 (3181)  <- default
#   sat-hadd             0.32     0.56 (319)  0.98 (391)  1.69 (955)   5.84 (3181)
#   sat-hmrp             0.30     0.55 (321)  1.05 (393)  1.81 (957)   7.77 (3183)
#   sat-hmrph            0.30     0.57 (321)  1.04 (393)  1.14 (957)   7.84 (3183)
#   sat-hmrphj           0.32     0.54 (321)  1.14 (393)  1.17 (957)   9.57 (3183)
#   sat-hmrpff           0.37     0.84 (321)  13.6 (393)  11.6 (957)   timeout
#   -h hadd -ha true     0.35     0.55 (319)  2.60 (391)  2.32 (955)   8.61 (3181)
#
# sat-hradd, sat-aibr and opt-hmax time out (60 s) from 100 parts on. hadd is fastest or close
# on every cell, complete (no pruning), and its plans are the shortest.
ENHSP_LIFTED_DEFAULT = UP_ENHSP_DEFAULT
# A complete configuration: used to confirm "Problem unsolvable" from a pruning one.
ENHSP_COMPLETE = UP_ENHSP_DEFAULT
# Configurations whose search prunes (helpful actions / helpful transitions): exhausting their
# search space does not prove that no plan exists.
_INCOMPLETE_PRESETS = frozenset({"sat-hmrph", "sat-hmrphj"})
# up-enhsp engines whose command line takes our parameters (enhsp-opt has a fixed one).
_CONFIGURABLE_ENHSP = ("enhsp", "enhsp-any")
_FIXED_ENHSP = {"enhsp-opt": "-s WAStar -h hrmax"}
_ENHSP_ENGINES = (*_CONFIGURABLE_ENHSP, *_FIXED_ENHSP)

# ENHSP's own verdicts (stdout; exit status 0). "Problem unsolvable": the search space is
# exhausted (a proof unless the search prunes). The other two come together when the AIBR
# reachability analysis (a relaxation, so a proof) finds the goal unreachable before search.
# ENHSP also prints "Unsolvable Problem" alone when parsing or grounding throws (logged SEVERE on
# stderr): that is an error.
UNSOLVABLE_LINE = "Problem unsolvable"
AIBR_UNSOLVABLE_LINE = "Problem Detected as Unsolvable by AIBR during preprocessing"
PREPROCESSING_UNSOLVABLE_LINE = "Unsolvable Problem"
SOLVED_LINE = "Problem Solved"
JAVA_MIN_VERSION = 17
JAVA_INSTALL_HINT = (
    "the ENHSP planner needs Java 17 or newer on the PATH; install it, e.g. "
    "`apt-get install openjdk-17-jre-headless` (Debian/Ubuntu), `dnf install "
    "java-17-openjdk-headless` (Fedora) or `brew install openjdk@17` (macOS)"
)


# ---------------------------------------------------------------------------------------------
# Java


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


# ---------------------------------------------------------------------------------------------
# unified-planning plumbing


def _environment() -> Any:
    """unified-planning's global environment (its grounder ignores private ones)."""
    from unified_planning.environment import get_environment

    return get_environment()


@contextlib.contextmanager
def _no_credits() -> Iterator[None]:
    """Keep unified-planning from printing the engine's credits on stdout."""
    env = _environment()
    saved = env.credits_stream
    env.credits_stream = None
    try:
        yield
    finally:
        env.credits_stream = saved


def oneshot_planners() -> list[str]:
    """Names of the installed unified-planning oneshot planning engines."""
    factory = _environment().factory
    return [n for n in factory.engines if factory.engine(n).is_oneshot_planner()]


def _is_enhsp(planner: str) -> bool:
    return "enhsp" in planner.lower()


@dataclass(frozen=True)
class _Config:
    """What is passed to the engine, and how the run is described."""

    params: dict[str, Any]
    label: str
    complete: bool


def _flags_prune(flags: Sequence[str]) -> bool:
    """Whether ENHSP flags ask for a pruning search (helpful actions or transitions)."""
    pairs = dict(zip(flags, [*flags[1:], ""], strict=True))
    if pairs.get("-planner", "") in _INCOMPLETE_PRESETS:
        return True
    return any(pairs.get(f, "").lower() == "true" for f in ("-ha", "-ht", "--helpful-actions",
                                                           "--helpful-transitions"))


def _configure(planner: str, configuration: str | None) -> _Config:
    if planner in _FIXED_ENHSP:
        if configuration is not None:
            raise PlanningError(f"planner {planner} has a fixed configuration "
                                f"({_FIXED_ENHSP[planner]}); give none, or use planner enhsp")
        return _Config({}, _FIXED_ENHSP[planner], complete=True)
    if planner in _CONFIGURABLE_ENHSP:
        chosen = ENHSP_DEFAULT if configuration is None else configuration.strip()
        if chosen in ENHSP_PRESETS:
            return _Config({"params": f"-planner {chosen}"}, chosen,
                           complete=chosen not in _INCOMPLETE_PRESETS)
        if chosen.startswith("-"):
            flags = chosen.split()
            return _Config({"params": chosen}, chosen, complete=not _flags_prune(flags))
        raise PlanningError(f"unknown ENHSP configuration {chosen!r}: give a preset "
                            f"({', '.join(ENHSP_PRESETS)}) or ENHSP flags such as "
                            f"{UP_ENHSP_DEFAULT!r}")
    if configuration is None or not configuration.strip():
        return _Config({}, "", complete=True)
    params: dict[str, Any] = {}
    for item in re.split(r"[,\s]+", configuration.strip()):
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise PlanningError(f"configuration for planner {planner} must be key=value pairs, "
                                f"not {item!r}")
        params[key] = value
    return _Config(params, configuration.strip(), complete=True)


def _last_error_line(err: str, out: str) -> str:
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


def _logs(result: Any) -> tuple[str, str]:
    from unified_planning.engines.results import LogLevel

    out: list[str] = []
    err: list[str] = []
    for msg in result.log_messages or ():
        (err if msg.level == LogLevel.ERROR else out).append(msg.message)
    return "".join(out), "".join(err)


@dataclass(frozen=True)
class _Outcome:
    """One engine run: the status we read, the unified-planning plan if any, and a message."""

    status: Status
    plan: Any
    message: str
    seconds: float
    proof: str = ""     # for "unsolvable": "search" (exhausted) or "preprocessing" (relaxation)


def _enhsp_outcome(exited_normally: bool, out: str, err: str, seconds: float) -> _Outcome:
    """Read ENHSP's output when it wrote no plan: unsolvable only when ENHSP says so."""
    lines = {ln.strip() for ln in out.splitlines()}
    crashed = not exited_normally or any(
        marker in err for marker in ("SEVERE", "Exception", "Error:"))
    if not crashed and UNSOLVABLE_LINE in lines:
        return _Outcome("unsolvable", None, f"ENHSP: {UNSOLVABLE_LINE}", seconds, "search")
    if not crashed and AIBR_UNSOLVABLE_LINE in lines and PREPROCESSING_UNSOLVABLE_LINE in lines:
        return _Outcome("unsolvable", None, f"ENHSP: {AIBR_UNSOLVABLE_LINE}", seconds,
                        "preprocessing")
    return _Outcome("error", None, f"ENHSP: {_last_error_line(err, out)}", seconds)


def _item_lookup(problem: Any) -> Callable[[str], Any]:
    """Actions and objects of a unified-planning problem by (case-insensitive) name."""
    items = {a.name.lower(): a for a in problem.actions}
    items.update({o.name.lower(): o for o in problem.all_objects})

    def item_named(name: str) -> Any:
        try:
            return items[name.lower()]
        except KeyError:
            raise PlanningError(f"the planner's plan names {name!r}, which the problem does "
                                "not have") from None

    return item_named


def _run_enhsp(engine: Any, problem: Any, files: tuple[str, str], timeout: float | None,
               seconds_from: float) -> _Outcome:
    """Run a up-enhsp engine's command on kitcomp's own PDDL files.

    up-enhsp would first rewrite the problem with unified-planning's PDDLWriter (reordered and
    lower-cased: seconds for 1,000 parts, outside the time limit) and ENHSP's tie-breaking follows
    the order of the text. Running the engine's own command line (`_get_cmd`) through
    unified-planning's `run_command` on the files kitcomp writes makes `plan()` find the plan that
    `java -jar enhsp.jar` finds on `kitcomp compile`'s output; unified-planning parses it.
    """
    from unified_planning.engines.pddl_planner import run_command
    from unified_planning.io import PDDLReader

    with tempfile.TemporaryDirectory(prefix="kitcomp-enhsp-") as tmp:
        plan_file = os.path.join(tmp, "plan.txt")
        cmd = engine._get_cmd(files[0], files[1], plan_file)
        timed_out, (out_lines, err_lines), retval = run_command(engine, cmd, timeout=timeout)
        seconds = time.perf_counter() - seconds_from
        out, err = "".join(out_lines), "".join(err_lines)
        if timed_out and retval != 0:
            return _Outcome("timeout", None, f"no plan within {timeout:g} s" if timeout else
                            "timed out", seconds)
        if retval == 0 and os.path.isfile(plan_file):
            text = Path(plan_file).read_text(encoding="utf-8-sig")
            try:
                up_plan = PDDLReader(environment=_environment()).parse_plan_string(
                    problem, text, _item_lookup(problem))
            except Exception as e:  # a plan file unified-planning cannot read
                return _Outcome("error", None, f"ENHSP's plan cannot be read: {e}", seconds)
            return _Outcome("solved", up_plan, "", seconds)
        return _enhsp_outcome(retval == 0, out, err, seconds)


def _solve_once(problem: Any, planner: str, config: _Config, timeout: float | None,
                files: tuple[str, str] | None) -> _Outcome:
    from unified_planning.engines.results import PlanGenerationResultStatus as S
    from unified_planning.exceptions import UPException

    factory = _environment().factory
    started = time.perf_counter()
    try:
        with _no_credits(), factory.OneshotPlanner(name=planner, params=config.params) as engine:
            if files is not None and planner in _ENHSP_ENGINES:
                return _run_enhsp(engine, problem, files, timeout, started)
            result = engine.solve(problem, timeout=timeout)
    except FileNotFoundError as e:  # the planner's executable (java) vanished
        raise PlanningError(f"cannot run planner {planner}: {e}; {JAVA_INSTALL_HINT}") from e
    except (UPException, PlanningError) as e:
        return _Outcome("error", None, f"{planner}: {e}", time.perf_counter() - started)
    seconds = time.perf_counter() - started
    out, err = _logs(result)
    up_status = result.status
    if up_status == S.TIMEOUT:
        return _Outcome("timeout", None, f"no plan within {timeout:g} s" if timeout else
                        "timed out", seconds)
    if result.plan is not None and up_status in (S.SOLVED_SATISFICING, S.SOLVED_OPTIMALLY):
        return _Outcome("solved", result.plan, "", seconds)
    if _is_enhsp(planner):  # up-enhsp says UNSOLVABLE_PROVEN whenever no plan file appears
        return _enhsp_outcome(up_status == S.UNSOLVABLE_PROVEN, out, err, seconds)
    if up_status == S.UNSOLVABLE_PROVEN:
        return _Outcome("unsolvable", None, f"{planner}: unsolvable", seconds, "search")
    if up_status == S.UNSOLVABLE_INCOMPLETELY:
        return _Outcome("error", None, f"{planner}: no plan found by an incomplete search",
                        seconds)
    return _Outcome("error", None, f"{planner}: {up_status.name}: "
                    f"{_last_error_line(err, out)}", seconds)


def _solve(problem: Any, planner: str, config: _Config, timeout: float | None,
           files: tuple[str, str] | None = None) -> tuple[_Outcome, str]:
    """Run the engine; confirm a pruned search's "unsolvable" with a complete one."""
    first = _solve_once(problem, planner, config, timeout, files)
    if first.status != "unsolvable" or first.proof != "search" or config.complete:
        return first, config.label
    left = None if timeout is None else timeout - first.seconds
    label = f"{config.label}, then {ENHSP_COMPLETE}"
    if left is not None and left <= 0:
        return _Outcome("timeout", None, "the pruned search found no plan; no time was left "
                        "to prove the problem unsolvable", first.seconds), label
    complete = _Config({"params": ENHSP_COMPLETE}, ENHSP_COMPLETE, complete=True)
    second = _solve_once(problem, planner, complete, left, files)
    return _Outcome(second.status, second.plan, second.message,
                    first.seconds + second.seconds), label


# ---------------------------------------------------------------------------------------------
# problems, plans and validation


@dataclass(frozen=True)
class _Prepared:
    """A problem as PDDL text and as unified-planning reads it, and the way back to ontology names.

    `files` names PDDL files holding `texts` already (plan_pddl); otherwise they are written to a
    temporary folder for the planner.
    """

    texts: tuple[str, str]
    problem: Any
    action_name: Callable[[str], str] = str
    object_name: Callable[[str], str] = str
    action_pddl: Callable[[str], str] = str
    object_pddl: Callable[[str], str] = str
    files: tuple[str, str] | None = None


def _read_pddl(domain: str, problem: str) -> Any:
    from unified_planning.io import PDDLReader

    try:
        return PDDLReader(environment=_environment()).parse_problem_string(domain, problem)
    except Exception as e:  # unified-planning raises many kinds on bad PDDL
        raise PlanningError(f"unified-planning cannot read the PDDL: {type(e).__name__}: {e}"
                            ) from e


def prepare_model(model: Compiled) -> _Prepared:
    """The model's PDDL texts, read back by unified-planning, with its name maps."""
    from kitcomp.pddl.emit import domain_text, problem_text
    from kitcomp.pddl.names import Names

    names = Names(model)
    texts = (domain_text(model, names), problem_text(model, names))
    return _Prepared(texts, _read_pddl(*texts), names.actions.original, names.objects.original,
                     names.actions.pddl, names.objects.pddl)


def _steps(up_plan: Any, prepared: _Prepared) -> tuple[PlanStep, ...]:
    steps = []
    for ai in up_plan.actions:
        args = tuple(prepared.object_name(p.object().name) if p.is_object_exp() else str(p)
                     for p in ai.actual_parameters)
        steps.append(PlanStep(prepared.action_name(ai.action.name), args))
    return tuple(steps)


def _up_plan(steps: Sequence[PlanStep], prepared: _Prepared) -> Any:
    from unified_planning.plans import ActionInstance, SequentialPlan

    problem = prepared.problem
    env = problem.environment
    actions = {a.name.lower(): a for a in problem.actions}
    objects = {o.name.lower(): o for o in problem.all_objects}
    instances = []
    for i, step in enumerate(steps, start=1):
        try:
            action = actions[prepared.action_pddl(step.action).lower()]
            args = [env.expression_manager.ObjectExp(objects[prepared.object_pddl(a).lower()])
                    for a in step.args]
            instances.append(ActionInstance(action, args))
        except KeyError as e:
            raise PlanningError(f"plan step {i} {step.text()}: unknown name {e}") from e
        except Exception as e:  # wrong number or types of arguments
            raise PlanningError(f"plan step {i} {step.text()}: {e}") from e
    return SequentialPlan(instances, environment=env)


def _validation_message(up_problem: Any, up_plan: Any) -> str | None:
    """None when the plan is valid for the problem, else why not."""
    from unified_planning.engines.plan_validator import SequentialPlanValidator

    validator = SequentialPlanValidator(environment=_environment())
    try:
        result = validator.validate(up_problem, up_plan)
    except Exception as e:  # an action instance that does not fit its action, say
        return f"{type(e).__name__}: {e}"
    if result.status.name == "VALID":
        return None
    logs = "; ".join(m.message for m in result.log_messages or ())
    return logs or f"plan is {result.status.name.lower()}"


def validate(model: Compiled, steps: Sequence[PlanStep]) -> str | None:
    """Check a plan (steps named as the ontology names them) with unified-planning's sequential
    plan validator against the model's PDDL problem.

    Returns None when the plan is valid, else the validator's reason. PlanningError when a step
    names an unknown action or object.
    """
    prepared = prepare_model(model)
    return _validation_message(prepared.problem, _up_plan(steps, prepared))


# ---------------------------------------------------------------------------------------------
# the entry points


def check_planner(planner: str) -> None:
    """PlanningError unless `planner` is an installed oneshot engine that can run here."""
    if _is_enhsp(planner):
        check_java()
    available = oneshot_planners()
    if planner not in available:
        raise PlanningError(f"no unified-planning oneshot planner named {planner!r}; "
                            f"installed: {', '.join(available) or 'none'}")


def solve(prepared: _Prepared, planner: str, config: _Config,
          timeout: float | None) -> tuple[_Outcome, str]:
    """Run the planner on a prepared problem (no validation)."""
    if prepared.files is not None:
        return _solve(prepared.problem, planner, config, timeout, prepared.files)
    with tempfile.TemporaryDirectory(prefix="kitcomp-plan-") as tmp:
        files = (os.path.join(tmp, "domain.pddl"), os.path.join(tmp, "problem.pddl"))
        for path, text in zip(files, prepared.texts, strict=True):
            Path(path).write_text(text, encoding="utf-8")
        return _solve(prepared.problem, planner, config, timeout, files)


def _run(prepared: _Prepared, compile_seconds: float, planner: str, config: _Config,
         timeout: float | None) -> PlanResult:
    outcome, label = solve(prepared, planner, config, timeout)
    times = {"compile": compile_seconds, "plan": outcome.seconds, "validate": 0.0}
    if outcome.status != "solved":
        return PlanResult(outcome.status, (), planner, label, times, outcome.message)
    started = time.perf_counter()
    problem_msg = _validation_message(prepared.problem, outcome.plan)
    times["validate"] = time.perf_counter() - started
    if problem_msg is not None:
        return PlanResult("error", (), planner, label, times,
                          f"the planner's plan does not validate: {problem_msg}")
    return PlanResult("solved", _steps(outcome.plan, prepared), planner, label, times,
                      f"{len(outcome.plan.actions)} steps, validated")


def plan(
    model: Compiled,
    planner: str = "enhsp",
    configuration: str | None = None,
    timeout: float | None = None,
    *,
    formulation: Formulation = "faithful",
) -> PlanResult:
    """Plan for a compiled model and validate the plan against the model's PDDL problem.

    `planner` is any installed unified-planning oneshot engine (`oneshot_planners()`).
    For ENHSP, `configuration` is a preset (`ENHSP_PRESETS`; default `ENHSP_DEFAULT`) or ENHSP
    command-line flags such as "-h hadd -s gbfs"; for other engines, key=value parameters.
    `timeout` is in seconds for the planner run. Step names are the ontology's.

    `formulation="lifted"` plans on a smaller problem in which the interchangeable parts of each
    parts tray are counted rather than named (ENHSP default `ENHSP_LIFTED_DEFAULT`), binds
    concrete parts into the plan afterwards and validates that plan against the faithful
    (per-part) problem; when the lifted problem has no plan or its plan cannot be bound, the
    faithful problem is planned with the time left (see `kitcomp.planning.lifted`).

    Raises PlanningError when the planner cannot run at all (no Java 17+, unknown planner or
    configuration); every planner outcome is a PlanResult.
    """
    if formulation not in ("faithful", "lifted"):
        raise PlanningError(f"unknown formulation {formulation!r}: faithful or lifted")
    check_planner(planner)
    if formulation == "lifted" and configuration is None and planner in _CONFIGURABLE_ENHSP:
        configuration = ENHSP_LIFTED_DEFAULT
    config = _configure(planner, configuration)
    if formulation == "lifted":
        from kitcomp.planning.lifted import plan_lifted

        return plan_lifted(model, planner, config, timeout)
    started = time.perf_counter()
    prepared = prepare_model(model)
    return _run(prepared, time.perf_counter() - started, planner, config, timeout)


def plan_pddl(
    domain_path: str | os.PathLike[str],
    problem_path: str | os.PathLike[str],
    planner: str = "enhsp",
    configuration: str | None = None,
    timeout: float | None = None,
) -> PlanResult:
    """Plan for PDDL files and validate the plan against them.

    Step names are the files' names as unified-planning reads them (lower case).
    """
    check_planner(planner)
    config = _configure(planner, configuration)
    started = time.perf_counter()
    texts = []
    for path in (domain_path, problem_path):
        try:
            texts.append(Path(path).read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError) as e:
            raise PlanningError(f"cannot read PDDL file: {e}", str(path)) from e
    files = (str(Path(domain_path).resolve()), str(Path(problem_path).resolve()))
    prepared = _Prepared((texts[0], texts[1]), _read_pddl(texts[0], texts[1]), files=files)
    return _run(prepared, time.perf_counter() - started, planner, config, timeout)
