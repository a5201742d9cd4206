"""Text for people: the tables and lines the commands print."""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence
from typing import TYPE_CHECKING, Any

from kitcomp.model.soap import Atom, Literal

if TYPE_CHECKING:
    from kitcomp.execution.fmea import Diagnosis
    from kitcomp.execution.records import Report, StepRecord
    from kitcomp.model.plan import PlanStep
    from kitcomp.perception.checks import Check
    from kitcomp.planning.justify import Link


def literal(predicate: str, args: Sequence[str], expected: bool = True) -> str:
    """A literal as PDDL writes it: `(p a b)` or `(not (p a b))` (kitcomp.model.text)."""
    return Literal(Atom(predicate, tuple(args)), expected).text()


def literal_text(check: Check) -> str:
    """A checked literal as PDDL writes it: `(p a b)` or `(not (p a b))`."""
    return check.literal.text()


def failed_literals(failed: Iterable[Mapping[str, Any]]) -> list[str]:
    """The failed literals of a monitor's phase record (`{"predicate", "args", "expected"}`)."""
    return [literal(f["predicate"], f["args"], f["expected"]) for f in failed]


def check_lines(checks: list[Check], explain: bool) -> Iterator[str]:
    """One line per check (with its explanation when asked), then a count."""
    for c in checks:
        status = "  -  " if c.holds is None else " ok  " if c.ok else "FAIL "
        note = c.explanation.split(":")[0] if c.holds is None else ("" if c.ok else
               f"expected {'true' if c.expected else 'false'}, is {str(c.holds).lower()}")
        yield f"{status}{literal_text(c):<60} {note}".rstrip()
        if explain and c.detail is not None:
            for line in c.detail.text(limit=99 if not c.ok else 1).splitlines():
                yield f"        {line}"
    spatial = [c for c in checks if c.holds is not None]
    failed = [c for c in spatial if not c.ok]
    yield (f"{len(spatial) - len(failed)} of {len(spatial)} spatial checks as expected"
           + (f"; {len(failed)} fail" if failed else ""))


def diagnosis_lines(diagnoses: list[Diagnosis], failed: bool) -> Iterator[str]:
    """The failure modes found, with severity, causes, effects and remedy."""
    if failed and not diagnoses:
        yield "no known failure mode matches; re-plan from the scene"
    for d in diagnoses:
        m = d.mode
        yield f"failure mode {m.name} of {m.action}: {m.description}"
        yield (f"    severity {m.severity}, occurrence {m.occurrence}, detection "
               f"{m.detection}, RPN {m.rpn}")
        if m.causes:
            yield f"    causes: {'; '.join(m.causes)}"
        if m.effects:
            yield f"    effects: {'; '.join(m.effects)}"
        steps = "; ".join(s.text() for s in d.remedy)
        yield f"    remedy: {steps}" if steps else "    remedy: none known; re-plan"


def relation_line(row: dict[str, Any]) -> str:
    """One ordered pair's relations per axis and directions."""
    signs = "".join({"Plus": "+", "Minus": "-", "Same": "="}[row["directions"][ax]]
                    for ax in "xyz")
    return (f"{row['a']:<24} {row['b']:<24} x={row['x']:<5} y={row['y']:<5} z={row['z']:<5} "
            f"{signs}")


def report_table(report: Report) -> str:
    """The monitor's report: each step, where it was checked, failure modes, decisions; the
    columns as wide as their widest entry, so that long actions keep the table aligned."""
    rows = [(f"{r.number}", r.action, _checked_on(r), _result(r)) for r in report.steps]
    head = ("step", "action", "checked on", "result")
    widths = [max([len(head[i]), *(len(row[i]) for row in rows)]) for i in range(3)]
    lines = [_row(head, widths)]
    for r, row in zip(report.steps, rows, strict=True):
        lines.append(_row(row, widths))
        for m in r.failure_modes:
            lines.append(f"{'':>6}failure mode {m['name']}: {m['description']} "
                         f"(S {m['severity']}, O {m['occurrence']}, D {m['detection']}, "
                         f"RPN {m['rpn']})")
        if r.decision != "done":
            steps = "; ".join(s.text() for s in r.remedy)
            lines.append(f"{'':>6}decision: {r.decision}: {r.message}"
                         + (f": {steps}" if steps else ""))
    lines.append(f"status: {report.status} ({report.message})")
    for g in report.goal:
        lines.append(f"  {'ok ' if g['holds'] else 'NO '} {g['condition']}")
    return "\n".join(lines) + "\n"


def _row(cells: Sequence[str], widths: Sequence[int]) -> str:
    number, action, on, result = cells
    return (f"{number:>{widths[0]}}  {action:<{widths[1]}}  {on:<{widths[2]}}  "
            f"{result}").rstrip()


def _checked_on(r: StepRecord) -> str:
    phases = [p for p in (r.pre, r.post) if p is not None]
    return "/".join(dict.fromkeys(p.checked_on for p in phases))


def _result(r: StepRecord) -> str:
    if r.pre is not None and r.pre.failed:
        return "PRE FAILED: " + ", ".join(failed_literals(r.pre.failed))
    if r.post is not None and r.post.failed:
        return "FAILED: " + ", ".join(failed_literals(r.post.failed))
    return "ok" if r.post is not None else "not run"


def _given(steps: Sequence[PlanStep], found: Sequence[Link]
           ) -> list[tuple[int, PlanStep, list[tuple[str, list[int]]]]]:
    from kitcomp.planning.justify import gives

    per = gives(found)
    return [(n, step, per.get(n, [])) for n, step in enumerate(steps, start=1)]


def _for(takers: list[int]) -> str:
    return ", ".join("the goal" if t == 0 else str(t) for t in takers)


def why_lines(steps: Sequence[PlanStep], found: Sequence[Link]) -> Iterator[str]:
    """Why each step is there, as PDDL comment lines (the output stays a plan kitcomp reads):
    `; 3 put-kit-tray: (robot-empty robot_1) for 5, 7`."""
    if not steps:
        return
    yield "; why each step: what it makes hold, and for which later steps (or the goal)"
    for n, step, given in _given(steps, found):
        said = "; ".join(f"{c} for {_for(t)}" for c, t in given) if given else \
            "nothing a later step or the goal needs"
        yield f"; {n} {step.action}: {said}"


def why_json(steps: Sequence[PlanStep], found: Sequence[Link]) -> list[dict[str, Any]]:
    """`[{"step": 1, "action": ..., "gives": [{"condition": ..., "for": [2, "goal"]}]}]`."""
    return [{"step": n, "action": step.action,
             "gives": [{"condition": c, "for": ["goal" if t == 0 else t for t in takers]}
                       for c, takers in given]}
            for n, step, given in _given(steps, found)]

