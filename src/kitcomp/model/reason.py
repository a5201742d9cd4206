"""Why a problem has no plan, as data: found by kitcomp.planning.reasons, shown as one line.

Two kinds, each a proof that no plan exists:

- `Unreachable`: a goal condition that holds in no state any sequence of actions reaches, even
  one that never undoes anything; with the chain of missing supports (each action that would
  make the needed condition hold, and the condition it needs in turn) down to a condition no
  action makes hold and the init does not state.
- `Bound`: a goal comparison whose function term cannot move far enough with the objects and
  actions there are: the value needed, the most (or least) reachable, and what limits it (the
  facts each step uses up, which no action makes hold again).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from kitcomp.model import numbers
from kitcomp.model.numbers import Number, exact
from kitcomp.model.soap import Atom, Comparison, FunctionTerm, Literal

#: A value or a bound of one: an exact number, or a float (infinite bounds among them).
Value = float | Number

#: How a chain of missing supports ends.
ENDS = ("absent", "cycle", "together", "values", "unmoved", "deep")
#: How many objects a line names before it says how many more there are.
SHOWN = 4


def number_text(value: Value) -> str:
    """`4`, `2.5`: a number as messages show it, exactly (kitcomp.model.numbers); an infinite
    bound as `infinity`."""
    if isinstance(value, float) and not math.isfinite(value):
        return "infinity" if value > 0 else "-infinity"
    return numbers.number_text(exact(value))


def magnitude(value: Value) -> Value:
    """|value| (typed: `abs` of a union of number types is an object to mypy)."""
    return -value if value < 0 else value


def _number(value: Value) -> float | int | None:
    if value in (float("inf"), float("-inf")):
        return None
    return int(value) if value == int(value) else float(value)


def _term_words(term: FunctionTerm) -> str:
    return " ".join((term.function, *term.args))


@dataclass(frozen=True)
class Span:
    """The values a function term can take (bounds may be infinite)."""

    term: FunctionTerm
    low: Value
    high: Value

    def text(self) -> str:
        """`(quantity-kit kit_1 part_a_tray) is always 0`, `... is at most 4`."""
        t = self.term.text()
        if self.low == self.high:
            return f"{t} is always {number_text(self.low)}"
        if self.low == float("-inf"):
            return f"{t} is at most {number_text(self.high)}"
        if self.high == float("inf"):
            return f"{t} is at least {number_text(self.low)}"
        return f"{t} stays between {number_text(self.low)} and {number_text(self.high)}"

    def to_json(self) -> dict[str, Any]:
        """`{"term", "min", "max"}`; null for an infinite bound."""
        return {"term": self.term.text(), "min": _number(self.low), "max": _number(self.high)}


@dataclass(frozen=True)
class Need:
    """One link of a chain: `action` would give what the link before needs, but it needs
    `condition`, which cannot hold either (None: its conditions never hold together).
    `others` are the other actions that would give it, none of which can happen."""

    action: str
    condition: Literal | Comparison | None
    others: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        """`{"action", "needs", "others"}`."""
        return {"action": self.action,
                "needs": self.condition.text() if self.condition is not None else None,
                "others": list(self.others)}


@dataclass(frozen=True)
class Unreachable:
    """A goal condition that can never hold, and why (see the module's text)."""

    goal: Literal | Comparison
    chain: tuple[Need, ...]
    end: str
    #: For a comparison: the values its terms can take.
    spans: tuple[Span, ...] = ()
    #: For a comparison: the term the chain's first action would move, and which way.
    moves: FunctionTerm | None = None
    rising: bool = True

    def __post_init__(self) -> None:
        if self.end not in ENDS:
            raise ValueError(f"unknown end of a chain {self.end!r}")

    def text(self) -> str:
        """The reason in one line."""
        said = [f"{self.goal.text()} can never hold"]
        facts = "; ".join(s.text() for s in self.spans)
        links = []
        for k, need in enumerate(self.chain):
            if k == 0 and self.moves is not None:
                gives = f"{'raise' if self.rising else 'lower'} {self.moves.text()}"
            else:
                gives = "make it hold" if k == 0 else "make that hold"
            who = need.action
            if need.others:
                who += f" (or {', '.join(need.others)}, none of which can happen either)"
            if need.condition is None:
                links.append(f"{who} would {gives} but its conditions never hold together")
            else:
                links.append(f"{who} would {gives} but needs {need.condition.text()}")
        tail = {"absent": ", which no action makes hold and the init does not state",
                "cycle": ", which needs one of these first",
                "values": ", which the values can never satisfy",
                "deep": ", which cannot hold either"}.get(self.end, "")
        if self.end == "unmoved" and self.moves is not None:
            links.append(f"no action {'raises' if self.rising else 'lowers'} "
                         f"{self.moves.text()}")
        body = "; ".join(filter(None, (facts, "; ".join(links))))
        return f"{said[0]}: {body}{tail if self.chain else ''}" if body else said[0]

    def to_json(self) -> dict[str, Any]:
        """The reason as data (docs/json.md)."""
        return {"kind": "unreachable", "goal": self.goal.text(),
                "spans": [s.to_json() for s in self.spans],
                "moves": self.moves.text() if self.moves is not None else None,
                "rising": self.rising, "chain": [n.to_json() for n in self.chain],
                "end": self.end, "text": self.text()}


@dataclass(frozen=True)
class Use:
    """One link of what limits a bound: each `action` step uses up one fact like `uses`
    (`?name` where the facts differ), of which the init states `initially`; the next link
    makes them hold again (after the last, nothing does)."""

    action: str
    uses: Atom
    initially: int = 0

    def to_json(self) -> dict[str, Any]:
        """`{"action", "uses", "initially"}`."""
        return {"action": self.action, "uses": self.uses.text(), "initially": self.initially}


@dataclass(frozen=True)
class Bound:
    """Goal comparisons whose terms cannot move far enough (see the module's text).

    One goal: `terms[0]` must get from `starts[0]` to `targets[0]` and can reach at most (at
    least, when not `rising`) `reachable`. Several: their terms share what limits them (the
    facts the steps moving any of them use up), `needed` is how far they must move in all and
    `reachable` how far they can. `target_terms` are the terms the goals compare with (None for
    a number), `over` the type of the objects the terms differ by."""

    goals: tuple[Comparison, ...]
    terms: tuple[FunctionTerm, ...]
    targets: tuple[Value, ...]
    starts: tuple[Value, ...]
    target_terms: tuple[FunctionTerm | None, ...]
    needed: Value
    reachable: Value
    rising: bool
    #: The action that moves the terms, and by how much each time.
    mover: str
    step: Value
    limit: tuple[Use, ...]
    #: The facts at the end of `limit` that the init states, and the objects they differ by.
    supply: int
    objects: tuple[str, ...]
    over: str = ""

    def __post_init__(self) -> None:
        n = len(self.goals)
        if not n or any(len(x) != n for x in (self.terms, self.targets, self.starts,
                                               self.target_terms)):
            raise ValueError("a bound needs a term, a start and a target for each goal")

    def text(self) -> str:
        """The reason in one line."""
        most = "at most" if self.rising else "at least"
        if len(self.goals) == 1:
            target = self.target_terms[0]
            asked = (f"{_term_words(target)} is {number_text(self.targets[0])}"
                     if target is not None else
                     f"the goal {self.goals[0].text()} asks {number_text(self.targets[0])}")
            head = (f"{asked}; {_term_words(self.terms[0])} can reach {most} "
                    f"{number_text(self.reachable)}")
        else:
            asking = (_pattern(self.target_terms, self.over) + " asks"
                      if all(self.target_terms) else "the goals ask")
            over = f"{self.over}s" if self.over else "terms"
            moving = _pattern(self.terms, self.over)
            head = (f"{asking} {number_text(self.needed)} in all over {len(self.goals)} "
                    f"{over} ({_targets(self.terms, self.targets)}); {moving} can "
                    f"{'rise' if self.rising else 'fall'} by {most} "
                    f"{number_text(self.reachable)} in all")
        return f"{head}: {self._limit_text()}"

    def _limit_text(self) -> str:
        if not self.limit:
            return f"no step of {self.mover} can happen"
        way = "adds" if self.step > 0 else "takes"
        said = []
        step = number_text(magnitude(self.step))
        for k, use in enumerate(self.limit):
            what = use.uses.text()
            said.append(f"{self.mover} {way} {step} for each {what} it "
                        "uses up" if k == 0 else
                        f"{use.action} makes that hold once for each {what}")
            if use.initially and k < len(self.limit) - 1:
                said[-1] += f" (the init has {use.initially})"
        names = ", ".join(self.objects[:SHOWN])
        if len(self.objects) > SHOWN:
            names += f" and {len(self.objects) - SHOWN} more"
        names = f" ({names})" if names else ""
        return (", ".join(said) + f", and the init has {self.supply}{names}, which no action "
                "makes hold again")

    def to_json(self) -> dict[str, Any]:
        """The reason as data (docs/json.md)."""
        return {"kind": "bound", "goals": [g.text() for g in self.goals],
                "terms": [t.text() for t in self.terms],
                "targets": [_number(t) for t in self.targets],
                "starts": [_number(s) for s in self.starts],
                "target_terms": [t.text() if t is not None else None
                                 for t in self.target_terms],
                "needed": _number(self.needed), "reachable": _number(self.reachable),
                "rising": self.rising, "mover": self.mover, "step": _number(self.step),
                "limit": [u.to_json() for u in self.limit], "supply": self.supply,
                "objects": list(self.objects), "text": self.text()}


def _pattern(terms: tuple[FunctionTerm | None, ...], over: str) -> str:
    """`quantity-kit ?kit part_a_tray`: the terms, with `?kit` (the type `over`) where they
    differ."""
    given = [t for t in terms if t is not None]
    first = given[0]
    args = [a if all(t.args[i] == a for t in given) else f"?{over.lower()}"
            for i, a in enumerate(first.args)]
    return " ".join((first.function, *args))


def _targets(terms: tuple[FunctionTerm, ...], targets: tuple[Value, ...]) -> str:
    """`5 each, 6 for kit_3`: the values asked, the commonest first."""
    varying = [j for j, a in enumerate(terms[0].args) if any(t.args[j] != a for t in terms)]

    def named(term: FunctionTerm, value: Value) -> str:
        return f"{number_text(value)} for {' '.join(term.args[j] for j in varying)}"

    counts: dict[Value, int] = {}
    for t in targets:
        counts[t] = counts.get(t, 0) + 1
    common = max(sorted(counts), key=lambda v: counts[v])
    if counts[common] == 1:
        said = [named(t, v) for t, v in zip(terms[:SHOWN], targets, strict=False)]
        odd = len(terms) - SHOWN
    else:
        said = [f"{number_text(common)} each"]
        others = [(t, v) for t, v in zip(terms, targets, strict=True) if v != common]
        said += [named(t, v) for t, v in others[:SHOWN]]
        odd = len(others) - SHOWN
    if odd > 0:
        said.append(f"{odd} more")
    return ", ".join(said)


Reason = Unreachable | Bound
