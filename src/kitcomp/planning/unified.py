"""The bridge to unified-planning: its problem built from the typed model, its PDDL reader, its
validator, and its oneshot engines as kitcomp's `up:NAME` planners (`UnifiedEngine`).

The problem is built from the model directly (types, fluents, actions, init and goal under the
PDDL names of `kitcomp.pddl.names.Names`), so unified-planning sees exactly what `kitcomp compile`
writes without parsing the text back. unified_planning is imported inside functions only.
"""

from __future__ import annotations

import contextlib
import re
import time
from collections import OrderedDict
from collections.abc import Iterator, Sequence
from fractions import Fraction
from typing import Any

from kitcomp.errors import PlanningError
from kitcomp.model import (
    Action,
    Compiled,
    Condition,
    Domain,
    EffectItem,
    FunctionTerm,
    KittingObject,
    Literal,
    Numeric,
    NumericEffect,
    PlanStep,
)
from kitcomp.model.numbers import Number
from kitcomp.pddl.names import Names, safe
from kitcomp.planning.engine import Config, Feature, Formulation, Task, Verdict


def environment() -> Any:
    """unified-planning's global environment (its grounder ignores private ones)."""
    from unified_planning.environment import get_environment

    return get_environment()


@contextlib.contextmanager
def _no_credits() -> Iterator[None]:
    """Keep unified-planning from printing an engine's credits on stdout."""
    env = environment()
    saved = env.credits_stream
    env.credits_stream = None
    try:
        yield
    finally:
        env.credits_stream = saved


def oneshot_planners() -> list[str]:
    """Names of the installed unified-planning oneshot planning engines."""
    factory = environment().factory
    return [n for n in factory.engines if factory.engine(n).is_oneshot_planner()]


# ------------------------------------------------------------------------------ building problems


class _Builder:
    """unified-planning objects for one model, under the model's PDDL names."""

    def __init__(self, domain: Domain, names: Names) -> None:
        from unified_planning.model import Fluent

        env = environment()
        self.env, self.em, self.tm = env, env.expression_manager, env.type_manager
        self.names = names
        self.types: dict[str, Any] = {}
        for t in sorted(domain.types, key=lambda c: len(domain.ancestors(c.name))):
            father = self.types[t.parent] if t.parent is not None else None
            self.types[t.name] = self.tm.UserType(names.types.pddl(t.name), father)
        self.fluents: dict[str, Any] = {}
        for p in domain.predicates:
            self.fluents[p.name] = Fluent(names.predicates.pddl(p.name), self.tm.BoolType(),
                                          self._signature(p.params), env)
        self.functions: dict[str, Any] = {}
        for f in domain.functions:
            self.functions[f.name] = Fluent(names.functions.pddl(f.name), self.tm.RealType(),
                                            self._signature(f.params), env)

    def _signature(self, params: tuple[str, ...]) -> Any:
        from unified_planning.model import Parameter

        return [Parameter(f"x{i}", self.types[t], self.env) for i, t in enumerate(params, 1)]

    def number(self, value: Number) -> Any:
        return self.em.Real(Fraction(value))

    def term(self, term: FunctionTerm, arg: Any) -> Any:
        return self.functions[term.function](*(arg(a) for a in term.args))

    def side(self, side: Numeric, arg: Any) -> Any:
        return self.term(side, arg) if isinstance(side, FunctionTerm) else self.number(side)

    def condition(self, item: Condition, arg: Any) -> Any:
        if isinstance(item, Literal):
            atom = self.fluents[item.atom.predicate](*(arg(a) for a in item.atom.args))
            return atom if item.positive else self.em.Not(atom)
        left, right = self.side(item.left, arg), self.side(item.right, arg)
        em = self.em
        return {"<": em.LT, "<=": em.LE, "=": em.Equals, ">=": em.GE, ">": em.GT}[
            item.comparator](left, right)

    def action(self, action: Action) -> Any:
        from unified_planning.model import InstantaneousAction

        params = OrderedDict((safe(p.name), self.types[p.type]) for p in action.parameters)
        up = InstantaneousAction(self.names.actions.pddl(action.name), params, self.env)

        def arg(name: str) -> Any:
            return up.parameter(safe(name))

        for c in action.precondition:
            up.add_precondition(self.condition(c, arg))
        for e in action.effect:
            self._effect(up, e, arg)
        return up

    def _effect(self, up: Any, item: EffectItem, arg: Any) -> None:
        if isinstance(item, Literal):
            atom = self.fluents[item.atom.predicate](*(arg(a) for a in item.atom.args))
            up.add_effect(atom, item.positive)
            return
        assert isinstance(item, NumericEffect)
        term, value = self.term(item.term, arg), self.number(item.value)
        if item.update == "increase":
            up.add_increase_effect(term, value)
        elif item.update == "decrease":
            up.add_decrease_effect(term, value)
        else:
            up.add_effect(term, value)


def _schema(domain: Domain, objects: Sequence[KittingObject], names: Names,
            name: str) -> tuple[Any, _Builder, dict[str, Any]]:
    from unified_planning.model import Object
    from unified_planning.model import Problem as UPProblem

    b = _Builder(domain, names)
    up = UPProblem(name, b.env)
    for fluent in b.fluents.values():
        up.add_fluent(fluent, default_initial_value=False)
    for fluent in b.functions.values():
        up.add_fluent(fluent)
    for a in domain.actions:
        up.add_action(b.action(a))
    found = {o.name: Object(names.objects.pddl(o.name), b.types[o.type], b.env)
             for o in objects if o.type in b.types}
    up.add_objects(found.values())
    return up, b, found


def build_schema(domain: Domain, objects: Sequence[KittingObject]) -> tuple[Any, Names]:
    """A unified-planning Problem with the domain's fluents and actions and these objects (of
    the domain's types), no init and no goal: what reading a plan needs. And its names."""
    names = Names(domain, objects)
    return _schema(domain, objects, names, "schema")[0], names


def build_problem(compiled: Compiled, names: Names | None = None) -> Any:
    """The unified-planning Problem of a compiled model (PDDL names, as `compile` writes them)."""
    names = names or Names(compiled)
    problem = compiled.problem
    up, b, objects = _schema(compiled.domain, problem.objects, names, names.problem)
    arg = objects.__getitem__
    for atom in problem.init:
        up.set_initial_value(b.fluents[atom.predicate](*(arg(a) for a in atom.args)), True)
    for term, value in problem.values:
        up.set_initial_value(b.term(term, arg), b.number(value))
    for g in problem.goal:
        up.add_goal(b.condition(g, arg))
    return up


def _pddl_message(error: Exception, what: str) -> str:
    """`line L, column C: not a valid PDDL domain: reason` from a parser's error."""
    text = " ".join(str(error).split())
    if isinstance(error, KeyError):  # unified-planning's lookup of a name nothing declares
        text = f"{error.args[0]!r} is not declared" if error.args else "a name is not declared"
    place = re.search(r"\(line:\s*(\d+), col:\s*(\d+)\)", text)
    reason = re.sub(r"\s*\(at char \d+\),?\s*\(line:\s*\d+, col:\s*\d+\)", "", text)
    reason = reason or type(error).__name__
    where = f"line {place.group(1)}, column {place.group(2)}: " if place else ""
    return f"{where}not a valid PDDL {what}: {reason[:1].lower()}{reason[1:300]}"


def read_pddl_texts(domain: str, problem: str, where: tuple[str, str]) -> Any:
    """unified-planning's reading of PDDL texts (the files `where`: domain, problem); an error
    names the file at fault, and the line and column where the parser says."""
    from unified_planning.io import PDDLReader

    try:
        return PDDLReader(environment=environment()).parse_problem_string(domain, problem)
    except Exception as e:  # unified-planning raises many kinds on bad PDDL
        error = e
    try:  # which file is at fault: the domain alone, read again
        PDDLReader(environment=environment()).parse_problem_string(domain)
    except Exception as e:
        raise PlanningError(_pddl_message(e, "domain"), where[0]) from None
    raise PlanningError(_pddl_message(error, "problem"), where[1]) from None


def undefined_numeric(problem: Any) -> list[str]:
    """The numeric fluent instances a unified-planning problem gives no initial value, as PDDL
    terms; [] when its kind has none (unified-planning's validator refuses such a problem)."""
    if not problem.kind.has_undefined_initial_numeric():
        return []
    import itertools

    given = problem.explicit_initial_values
    missing = []
    for fluent in problem.fluents:
        if not fluent.type.is_int_type() and not fluent.type.is_real_type():
            continue
        if problem.fluents_defaults.get(fluent) is not None:
            continue
        pools = [list(problem.objects(p.type)) for p in fluent.signature]
        for objects in itertools.product(*pools):
            term = fluent(*objects)
            if term not in given:
                missing.append(FunctionTerm(fluent.name, tuple(o.name for o in objects)).text())
    return sorted(missing)


# ---------------------------------------------------------------------------------- plans, checks


def up_plan(problem: Any, steps: Sequence[PlanStep]) -> Any:
    """A unified-planning SequentialPlan of steps named as in the PDDL (case-insensitive)."""
    from unified_planning.plans import ActionInstance, SequentialPlan

    env = problem.environment
    actions = {a.name.lower(): a for a in problem.actions}
    objects = {o.name.lower(): o for o in problem.all_objects}
    instances = []
    for i, step in enumerate(steps, start=1):
        name, args, text = step.action, step.args, step.text()
        try:
            action = actions[name.lower()]
            values = [env.expression_manager.ObjectExp(objects[a.lower()]) for a in args]
            instances.append(ActionInstance(action, values))
        except KeyError as e:
            raise PlanningError(f"plan step {i} {text}: unknown name {e}") from e
        except Exception as e:  # wrong number or types of arguments
            raise PlanningError(f"plan step {i} {text}: {e}") from e
    return SequentialPlan(instances, environment=env)


def validation_message(problem: Any, steps: Sequence[PlanStep]) -> str | None:
    """None when the plan is valid for the unified-planning problem, else why not."""
    from unified_planning.engines.plan_validator import SequentialPlanValidator

    plan = up_plan(problem, steps)
    validator = SequentialPlanValidator(environment=problem.environment)
    try:
        result = validator.validate(problem, plan)
    except Exception as e:  # an action instance that does not fit its action, say
        return f"{type(e).__name__}: {e}"
    if result.status.name == "VALID":
        return None
    logs = "; ".join(m.message for m in result.log_messages or ())
    return logs or f"plan is {result.status.name.lower()}"


# ---------------------------------------------------------------------------------- engines

#: What a unified-planning engine must support for each feature kitcomp's problems need:
#: (ProblemKind category, feature) pairs of unified-planning's `supported_kind()`.
KINDS: dict[Feature, tuple[tuple[str, str], ...]] = {
    "type-hierarchy": (("TYPING", "HIERARCHICAL_TYPING"),),
    "negative-conditions": (("CONDITIONS_KIND", "NEGATIVE_CONDITIONS"),),
    "numeric-fluents": (("FLUENTS_TYPE", "REAL_FLUENTS"),
                        ("PROBLEM_TYPE", "SIMPLE_NUMERIC_PLANNING")),
    "numeric-equality": (("CONDITIONS_KIND", "EQUALITIES"),),
    "numeric-updates": (("EFFECTS_KIND", "INCREASE_EFFECTS"),
                        ("EFFECTS_KIND", "DECREASE_EFFECTS")),
    "undefined-values": (("INITIAL_STATE", "UNDEFINED_INITIAL_NUMERIC"),),
}


class UnifiedEngine:
    """A unified-planning oneshot engine, `up:NAME` (kitcomp.planning.engine.Engine).
    Its configuration is key=value parameters, passed to the engine as they are."""

    def __init__(self, engine: str) -> None:
        self.engine = engine
        self.name = f"up:{engine}"

    def check(self) -> None:
        available = oneshot_planners()
        if self.engine not in available:
            raise PlanningError(f"no unified-planning oneshot planner named {self.engine!r}; "
                                f"installed: {', '.join(available) or 'none'}")

    def starting(self, config: Config) -> contextlib.AbstractContextManager[None]:
        return contextlib.nullcontext()

    def supports(self) -> frozenset[Feature]:
        kind = environment().factory.engine(self.engine).supported_kind()
        return frozenset(f for f, wanted in KINDS.items()
                         if all(feature in kind.features for _, feature in wanted))

    def configure(self, text: str | None, formulation: Formulation) -> Config:
        params = parameters(self.name, text)
        return Config(text or "", tuple(f"{k}={v}" for k, v in params.items()), complete=True,
                      faithful=text)

    def solve(self, task: Task, config: Config, timeout: float | None) -> Verdict:
        if task.files is not None and task.texts is not None:
            from kitcomp.planning.files import texts_for_up

            problem = read_pddl_texts(*texts_for_up(*task.texts, str(task.files[0])),
                                      (str(task.files[0]), str(task.files[1])))
        else:
            assert task.model is not None
            problem = build_problem(task.model, task.names)
        params = dict(p.split("=", 1) for p in config.args)
        return solve(problem, self.engine, params, timeout, config.label)


def parameters(planner: str, configuration: str | None) -> dict[str, str]:
    """key=value pairs of a configuration for a unified-planning engine."""
    params: dict[str, str] = {}
    for item in (configuration or "").replace(",", " ").split():
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise PlanningError(f"configuration for planner {planner} must be key=value pairs, "
                                f"not {item!r}")
        params[key] = value
    return params


def solve(problem: Any, planner: str, params: dict[str, str], timeout: float | None,
          label: str = "") -> Verdict:
    """Run a unified-planning oneshot engine on a problem."""
    from unified_planning.engines.results import PlanGenerationResultStatus as S
    from unified_planning.exceptions import UPException

    started = time.perf_counter()
    try:
        with _no_credits(), environment().factory.OneshotPlanner(name=planner,
                                                                 params=params) as engine:
            result = engine.solve(problem, timeout=timeout)
    except UPException as e:
        return Verdict("error", (), f"{planner}: {e}", time.perf_counter() - started, label)
    seconds = time.perf_counter() - started
    if result.status == S.TIMEOUT:
        return Verdict("timeout", (), f"no plan within {timeout:g} s" if timeout else
                       "timed out", seconds, label)
    if result.plan is not None and result.status in (S.SOLVED_SATISFICING, S.SOLVED_OPTIMALLY):
        steps = tuple(PlanStep(ai.action.name, tuple(str(p) for p in ai.actual_parameters))
                      for ai in result.plan.actions)
        return Verdict("solved", steps, "", seconds, label)
    if result.status == S.UNSOLVABLE_PROVEN:
        return Verdict("unsolvable", (), f"{planner}: unsolvable", seconds, label)
    if result.status == S.UNSOLVABLE_INCOMPLETELY:
        return Verdict("error", (), f"{planner}: no plan found by an incomplete search",
                       seconds, label)
    return Verdict("error", (), f"{planner}: {result.status.name}", seconds, label)
