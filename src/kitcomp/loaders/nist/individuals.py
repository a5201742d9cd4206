"""NIST's SOAP individuals, told apart by their classes (NIST's property names are per class)."""

from __future__ import annotations

from kitcomp.errors import ModelError
from kitcomp.loaders.graph import Lit, is_blank, local_name
from kitcomp.loaders.nist import vocab as n
from kitcomp.loaders.occurrences import checked_number
from kitcomp.loaders.schema import Schema
from kitcomp.model.numbers import Number


class Individuals:
    """Questions about the individuals of a NIST SOAP graph: their class, links and values."""

    def __init__(self, schema: Schema) -> None:
        self.schema = schema
        self.graph = schema.graph
        self.kitting = {local_name(c): c for c in schema.kitting}

    def where(self, iri: str) -> str:
        """`file: <iri>`, for an error or a warning."""
        return self.schema.where(iri)

    def is_a(self, iri: str, cls: str) -> bool:
        """Whether individual `iri` has `cls` or a class below it."""
        return any(self.schema.is_subclass(t, cls) for t in self.graph.types(iri))

    def of_class(self, cls: str) -> list[str]:
        """Every named individual of `cls` (or below), sorted."""
        below = {c for c in self.schema.parents if self.schema.is_subclass(c, cls)}
        return sorted({s for c in below for s in self.graph.instances(c) if not is_blank(s)})

    def links(self, iri: str) -> list[tuple[str, str]]:
        """(property, individual) of every SOAP object property of `iri`, by property name."""
        found = [(p, str(o)) for p in self.graph.predicates(iri) if p.startswith(n.SOAP)
                 for o in self.graph.objects(iri, p) if isinstance(o, str)]
        return sorted(found, key=lambda link: (local_name(link[0]), link[1]))

    def linked(self, iri: str, cls: str) -> list[str]:
        """The individuals of class `cls` that `iri` links to."""
        return [o for _, o in self.links(iri) if self.is_a(o, cls)]

    def one_linked(self, iri: str, cls: str, what: str) -> str:
        """The one individual of class `cls` that `iri` links to; ModelError otherwise."""
        found = self.linked(iri, cls)
        if len(found) != 1:
            raise ModelError(f"{what}: links to {len(found)} {local_name(cls)} individuals; "
                             "exactly 1 is needed", self.where(iri))
        return found[0]

    def texts(self, iri: str, prop: str) -> list[str]:
        """The literal values of `prop` on `iri`, as text, in file order."""
        return [" ".join((o.lexical or str(o.value)).split())
                for o in self.graph.objects(iri, prop) if isinstance(o, Lit)]

    def text(self, iri: str, prop: str, what: str, required: bool = True) -> str:
        """The one literal of `prop` on `iri` ('' when optional and absent)."""
        values = self.texts(iri, prop)
        if len(values) > 1 or (required and not values):
            raise ModelError(f"{what}: {len(values)} {local_name(prop)} values; exactly 1 is "
                             "needed", self.where(iri))
        return values[0] if values else ""

    def number(self, iri: str, prop: str, what: str) -> Number:
        """The one numeric literal of `prop` on `iri`, exactly as written: a finite number a
        planner holds (NaN, infinity, 1e400 and digits beyond a double's are refused)."""
        text = self.text(iri, prop, what)
        return checked_number(text, f"{what}: {local_name(prop)}", self.where(iri))

    def description(self, iri: str, prop: str | None = None) -> str:
        """An individual's description (NIST's start with ';', a PDDL comment mark), or ''."""
        props = [prop] if prop else [p for p in sorted(self.graph.predicates(iri))
                                     if p.startswith(n.SOAP) and p.endswith(n.DESCRIPTION)]
        for p in props:
            for text in self.texts(iri, p):
                return text.lstrip(";").strip()
        return ""

    def kitting_class(self, name: str, iri: str, what: str) -> str:
        """The IRI of the Kitting class NIST names by `name` (a type name, not an IRI)."""
        found = self.kitting.get(name)
        if found is None:
            raise ModelError(f"{what}: {name!r} is no class of the Kitting ontology",
                             self.where(iri))
        return found
