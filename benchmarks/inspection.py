"""The inspection variant of the kitting domain: inspect-part makes `part-inspected ?part` true
and put-part requires it (a per-part flag set by one action and needed by another).

`with_inspection(model)` adds the predicate and the action to a compiled kitting cell and the
condition to put-part; the benchmark (`python -m benchmarks.counting`) and the tests plan it.
"""

from __future__ import annotations

from dataclasses import replace

from kitcomp.model import Action, Atom, Compiled, Literal, Parameter, PredicateDef
from kitcomp.model.soap import condition_key

INSPECTED = "part-inspected"
INSPECT = "inspect-part"


def with_inspection(model: Compiled) -> Compiled:
    """`model` with parts to be inspected, in their parts tray, before they are put in a kit."""
    domain = model.domain
    flag = Literal(Atom(INSPECTED, ("part",)))
    inspect = Action(
        INSPECT, (Parameter("robot", "Robot"), Parameter("part", "Part"),
                  Parameter("partstray", "PartsTray")),
        (Literal(Atom("part-location-partstray", ("part", "partstray"))),
         Literal(Atom("robot-empty", ("robot",)))),
        (flag,), comment="The Robot inspects the Part in the PartsTray.")
    actions = [replace(a, precondition=tuple(sorted((*a.precondition, flag), key=condition_key)))
               if a.name == "put-part" else a for a in domain.actions]
    predicates = (*domain.predicates,
                  PredicateDef(INSPECTED, ("Part",), comment="The Part has been inspected."))
    return Compiled(replace(domain, predicates=tuple(sorted(predicates, key=lambda p: p.name)),
                            actions=tuple(sorted((*actions, inspect), key=lambda a: a.name))),
                    model.problem)
