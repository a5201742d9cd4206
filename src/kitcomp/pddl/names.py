"""PDDL-safe names for ontology names, and the way back.

A PDDL name starts with a letter and holds ASCII letters, digits, '-' and '_'; names are
case-insensitive. kitcomp's PDDL names are also distinct across all of a model's namespaces
(types, predicates, functions, actions, objects: unified-planning refuses an object named like a
type) and none is a word PDDL reserves (`not`, `and`, `either`, `object`, ...: ENHSP's parser
reads them as keywords). Ontology names that are already safe and distinct stay as they are;
any other is renamed (`kit_ä` -> `kit__`, `not` -> `not-2`, an object `KitTray` -> `KitTray-2`),
in every file kitcomp writes, and mapped back when a plan comes back.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from kitcomp.model import Compiled, Domain, KittingObject

_UNSAFE = re.compile(r"[^A-Za-z0-9_-]")
#: Words PDDL reserves (ENHSP's parser, kitcomp's reader and unified-planning's refuse them as
#: names): its logical and numeric operators, the types object and number, the temporal and
#: constraint words.
RESERVED = frozenset({
    "define", "domain", "problem", "and", "or", "not", "imply", "exists", "forall", "when",
    "either", "object", "number", "increase", "decrease", "assign", "scale-up", "scale-down",
    "minimize", "maximize", "start", "end", "over", "all", "preference", "always", "sometime",
    "within", "at-most-once", "sometime-after", "sometime-before", "always-within",
    "hold-during", "hold-after", "is-violated",
})


def safe(name: str) -> str:
    """`name` with every character PDDL does not allow replaced, starting with a letter."""
    cleaned = _UNSAFE.sub("_", name)
    return cleaned if cleaned[:1].isalpha() else f"x{cleaned}"


class NameMap:
    """Ontology name <-> PDDL name, for one namespace (objects, or types, or predicates...).
    `taken` holds the (lower-case) PDDL names of the namespaces mapped before; it grows."""

    def __init__(self, names: Iterable[str], taken: set[str] | None = None) -> None:
        self._to_pddl: dict[str, str] = {}
        self._from_pddl: dict[str, str] = {}
        taken = set() if taken is None else taken
        for name in sorted(set(names)):
            base = safe(name)
            candidate, n = base, 1
            while candidate.lower() in taken or candidate.lower() in RESERVED:
                n += 1
                candidate = f"{base}-{n}"
            taken.add(candidate.lower())
            self._to_pddl[name] = candidate
            self._from_pddl[candidate.lower()] = name

    def pddl(self, name: str) -> str:
        """The PDDL name of ontology name `name` (itself when it is not mapped)."""
        return self._to_pddl.get(name, name)

    def original(self, pddl_name: str) -> str:
        """The ontology name behind `pddl_name` (case-insensitive)."""
        return self._from_pddl.get(pddl_name.lower(), pddl_name)

    def renamed(self) -> list[tuple[str, str]]:
        """(ontology name, PDDL name) of each name that is renamed, sorted."""
        return [(o, p) for o, p in sorted(self._to_pddl.items()) if o != p]


class Names:
    """The name maps of a compiled model (or of a domain alone), one per PDDL namespace, every
    PDDL name distinct from every other (domain names first: they keep theirs)."""

    def __init__(self, compiled: Compiled | Domain,
                 objects: Iterable[KittingObject] | None = None) -> None:
        """The names of a compiled model; of a domain and `objects` (none by default)."""
        domain = compiled if isinstance(compiled, Domain) else compiled.domain
        if objects is None:
            objects = () if isinstance(compiled, Domain) else compiled.problem.objects
        objects = tuple(objects)
        taken: set[str] = set()
        self.types = NameMap((t.name for t in domain.types), taken)
        self.predicates = NameMap((p.name for p in domain.predicates), taken)
        self.functions = NameMap((f.name for f in domain.functions), taken)
        self.actions = NameMap((a.name for a in domain.actions), taken)
        self.objects = NameMap((o.name for o in objects), taken)
        self.iris = {o.name: o.iri for o in objects}
        self.domain = NameMap([domain.name]).pddl(domain.name)
        problem = None if isinstance(compiled, Domain) else compiled.problem
        self.problem = NameMap([problem.name]).pddl(problem.name) if problem else ""
        self.problem_domain = NameMap([problem.domain_name]).pddl(problem.domain_name) \
            if problem else ""

    def object_iri(self, pddl_name: str) -> str:
        """The IRI of the object a plan names."""
        return self.iris[self.objects.original(pddl_name)]
