"""kitcomp check-models: do the Kitting ontology (OWL) and its XML Schema twin agree?

Seed section 4.1: the two models are conceptually identical, with systematic differences that
this check maps mechanically:

* OWL class C is complexType CType; C's parent P is the base type PType (xs:extension).
* OWL property has<C>_<A> (domain C) is element A of CType, without the prefix; a reference to an
  individual with an identity of its own is element <A>Name, whose appinfo <k:refersTo> names the
  type it refers to. An object property's range R is the element's type RType; a data property's
  XSD datatype is the element's built-in type.
* A functional property, or a restriction to at most n, is maxOccurs 1 (n); any other property
  is unbounded. A restriction to exactly or at least n values is minOccurs n; none is minOccurs 0.
* Every root complexType declares a Name element, which OWL does not have.
* The XML model's list of Object elements (KittingWorkstationType) needs no OWL counterpart,
  though the shipped ontology has one (hasKittingWorkstation_Object).

Everything else is a difference: a class or attribute in one model and not the other, another
parent, another kind (object or data), type or cardinality.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from kitcomp.loaders.graph import OWL, RDFS, Graph, Lit, is_blank, local_name
from kitcomp.loaders.xsd import UNBOUNDED, read_schema_model
from kitcomp.resources import data_dir

_PROPERTY = re.compile(r"^has([A-Za-z0-9]+)_(\w+)$")
_SUBCLASS_OF = RDFS + "subClassOf"
_EXACT = ("qualifiedCardinality", "cardinality")
_AT_LEAST = ("minQualifiedCardinality", "minCardinality")
_AT_MOST = ("maxQualifiedCardinality", "maxCardinality")
_FILLERS = ("onClass", "onDataRange", "someValuesFrom")


@dataclass(frozen=True)
class Attribute:
    """One attribute of a class in either model: object or data, its type, how many values."""

    kind: str  # "object" or "data"
    type: str  # a class name, an XSD built-in type name, or "" when the model does not say
    min_occurs: int
    max_occurs: int  # UNBOUNDED (-1) for no limit
    where: str


@dataclass(frozen=True)
class ClassInfo:
    """A class in either model: its parent and its own attributes."""

    parent: str | None
    attributes: dict[str, Attribute]
    where: str


@dataclass(frozen=True)
class Report:
    """What check-models found."""

    owl: str
    xsd: str
    classes: int
    attributes: int
    differences: tuple[str, ...]

    def summary(self) -> str:
        """The last line of the report."""
        if not self.differences:
            return (f"{self.owl} and {self.xsd} agree: {self.classes} classes, "
                    f"{self.attributes} attributes")
        count = len(self.differences)
        return f"{count} difference{'s' if count != 1 else ''} between {self.owl} and {self.xsd}"


def _count(n: int) -> str:
    return "unbounded" if n == UNBOUNDED else str(n)


# -- OWL ------------------------------------------------------------------------------------------

def _int(graph: Graph, node: str, name: str) -> int | None:
    for value in graph.objects(node, OWL + name):
        if isinstance(value, Lit):
            try:
                return int(str(value.value))
            except ValueError:
                return None
    return None


def _restrictions(graph: Graph, cls: str) -> dict[str, list[str]]:
    """Property → the blank restriction nodes on it among `cls`'s superclasses."""
    found: dict[str, list[str]] = {}
    for node in graph.objects(cls, _SUBCLASS_OF):
        if isinstance(node, str) and is_blank(node):
            for prop in graph.objects(node, OWL + "onProperty"):
                found.setdefault(str(prop), []).append(node)
    return found


def _bounds(graph: Graph, nodes: list[str], functional: bool) -> tuple[int, int, list[str]]:
    """minOccurs, maxOccurs and the restriction fillers named by `nodes`."""
    low, high = 0, 1 if functional else UNBOUNDED
    fillers: list[str] = []
    for node in nodes:
        exact = next((n for n in (_int(graph, node, k) for k in _EXACT) if n is not None), None)
        least = next((n for n in (_int(graph, node, k) for k in _AT_LEAST) if n is not None), None)
        most = next((n for n in (_int(graph, node, k) for k in _AT_MOST) if n is not None), None)
        if graph.objects(node, OWL + "someValuesFrom"):
            least = max(least or 0, 1)
        if exact is not None:
            least = most = exact
        if least is not None:
            low = max(low, least)
        if most is not None:
            high = most if high == UNBOUNDED else min(high, most)
        fillers += [local_name(str(f)) for k in _FILLERS for f in graph.objects(node, OWL + k)]
    return low, high, sorted(set(fillers))


def owl_classes(graph: Graph) -> tuple[dict[str, ClassInfo], list[str]]:
    """The classes of an ontology graph with their attributes, and what cannot be mapped."""
    problems: list[str] = []
    names = sorted({c for c in graph.instances(OWL + "Class") if not is_blank(c)} |
                   {s for s in graph.iter_subjects() if not is_blank(s) and
                    any(isinstance(p, str) and not is_blank(p)
                        for p in graph.objects(s, _SUBCLASS_OF))})
    by_local = {local_name(c): c for c in names}
    attributes: dict[str, dict[str, Attribute]] = {local_name(c): {} for c in names}
    restrictions = {local_name(c): _restrictions(graph, c) for c in names}
    props = [(p, "object") for p in graph.instances(OWL + "ObjectProperty")] + \
        [(p, "data") for p in graph.instances(OWL + "DatatypeProperty")]
    for prop, kind in sorted(set(props)):
        name = local_name(prop)
        match = _PROPERTY.match(name)
        domains = sorted(local_name(str(d)) for d in graph.objects(prop, RDFS + "domain"))
        if match is None:
            problems.append(f"property {name}: not named has<Class>_<Attribute>; it cannot be "
                            "mapped to an XML element")
            continue
        cls, attribute = match.group(1), match.group(2)
        if domains and domains != [cls]:
            problems.append(f"property {name}: its prefix says class {cls}, its rdfs:domain "
                            f"{', '.join(domains)}")
        if cls not in attributes:
            problems.append(f"property {name}: no class {cls} in the ontology")
            continue
        ranges = sorted(local_name(str(r)) for r in graph.objects(prop, RDFS + "range"))
        functional = OWL + "FunctionalProperty" in graph.types(prop)
        low, high, fillers = _bounds(graph, restrictions[cls].pop(prop, []), functional)
        for filler in fillers:
            if ranges and filler not in ranges:
                problems.append(f"property {name}: a restriction on {cls} says {filler}, its "
                                f"rdfs:range {ranges[0]}")
        attributes[cls][attribute] = Attribute(kind, ranges[0] if ranges else "", low, high,
                                               f"<{prop}>")
    for cls, left in sorted(restrictions.items()):
        for prop in sorted(left):
            problems.append(f"class {cls}: restricts {local_name(prop)}, a property of another "
                            "class (the XML Schema cannot restrict an inherited element)")
    classes = {}
    for cls, iri in sorted(by_local.items()):
        parents = sorted(local_name(str(p)) for p in graph.objects(iri, _SUBCLASS_OF)
                         if isinstance(p, str) and not is_blank(p))
        if len(parents) > 1:
            problems.append(f"class {cls}: {len(parents)} parents ({', '.join(parents)}); the "
                            "XML Schema has one base type")
        classes[cls] = ClassInfo(parents[0] if parents else None, attributes[cls], f"<{iri}>")
    return classes, problems


# -- XSD ------------------------------------------------------------------------------------------

def xsd_classes(path: Path) -> tuple[dict[str, ClassInfo], list[str]]:
    """The complexTypes of a schema file as classes with attributes, and what cannot be mapped."""
    model = read_schema_model([path])
    problems: list[str] = []
    classes: dict[str, ClassInfo] = {}
    for decl in model.types.values():
        where = f"{path.name} line {decl.line}"
        if not decl.name.endswith("Type"):
            problems.append(f"complexType {decl.name} ({where}): its name does not end in "
                            "\"Type\"; it cannot be mapped to an OWL class")
            continue
        own = list(decl.own)
        if decl.base is None:
            if not own or own[0].name != "Name" or own[0].kind != "name":
                problems.append(f"complexType {decl.name} ({where}): a root type without a Name "
                                "element first")
            own = [e for e in own if not (e.name == "Name" and e.kind == "name")]
        attributes: dict[str, Attribute] = {}
        for element in own:
            at = f"{path.name} line {element.line}"
            if element.name == "Name":
                problems.append(f"{decl.class_name}.Name ({at}): a Name element below a root "
                                "type (every type inherits its Name)")
                continue
            if element.kind in ("ref", "contained"):
                target = element.type[: -len("Type")] if element.type.endswith("Type") else \
                    element.type
                attribute = Attribute("object", target, element.min_occurs, element.max_occurs,
                                      at)
            else:
                attribute = Attribute("data", element.type, element.min_occurs,
                                      element.max_occurs, at)
            attributes[element.attribute] = attribute
        parent = decl.base[: -len("Type")] if decl.base and decl.base.endswith("Type") else \
            decl.base
        classes[decl.class_name] = ClassInfo(parent, attributes, where)
    return classes, problems


# -- comparison -----------------------------------------------------------------------------------

def _systematic(cls: str, attribute: str, xsd: Attribute) -> bool:
    """The XML model's Object list, which OWL need not have (seed 4.1)."""
    return cls == "KittingWorkstation" and attribute == "Object" and xsd.kind == "object"


def _compare_attribute(cls: str, name: str, owl: Attribute, xsd: Attribute) -> list[str]:
    label = f"attribute {cls}.{name}"
    found = []
    if owl.kind != xsd.kind:
        found.append(f"{label}: {owl.kind} property in OWL (has{cls}_{name}), {xsd.kind} element "
                     f"in XSD ({xsd.where})")
    elif owl.type != xsd.type:
        shown = "class" if owl.kind == "object" else "datatype"
        found.append(f"{label}: {shown} {owl.type or '(none)'} in OWL, "
                     f"{xsd.type or '(none)'}{'Type' if owl.kind == 'object' else ''} in XSD "
                     f"({xsd.where})")
    if owl.min_occurs != xsd.min_occurs:
        found.append(f"{label}: at least {owl.min_occurs} in OWL (cardinality restriction), "
                     f"minOccurs {xsd.min_occurs} in XSD ({xsd.where})")
    if owl.max_occurs != xsd.max_occurs:
        found.append(f"{label}: at most {_count(owl.max_occurs)} in OWL (functional property or "
                     f"restriction), maxOccurs {_count(xsd.max_occurs)} in XSD ({xsd.where})")
    return found


def _compare_class(cls: str, owl: ClassInfo, xsd: ClassInfo) -> list[str]:
    found = []
    if owl.parent != xsd.parent:
        base = f"{xsd.parent}Type" if xsd.parent else "(nothing)"
        found.append(f"class {cls}: subclass of {owl.parent or '(nothing)'} in OWL, "
                     f"{cls}Type extends {base} in XSD ({xsd.where})")
    for name in sorted(set(owl.attributes) | set(xsd.attributes)):
        o, x = owl.attributes.get(name), xsd.attributes.get(name)
        if o is None and x is not None:
            if not _systematic(cls, name, x):
                found.append(f"attribute {cls}.{name}: element of {cls}Type in XSD ({x.where}), "
                             f"no property has{cls}_{name} in OWL")
        elif x is None and o is not None:
            found.append(f"attribute {cls}.{name}: property has{cls}_{name} in OWL, no element "
                         f"{name} or {name}Name in {cls}Type in XSD")
        elif o is not None and x is not None:
            found += _compare_attribute(cls, name, o, x)
    return found


def compare_models(owl: Path | None = None, xsd: Path | None = None) -> Report:
    """Compare an ontology (default: the shipped kitting.owl) with a schema (kitting.xsd)."""
    from kitcomp.loaders.registry import read_graph

    owl_path = owl or data_dir("ontologies") / "kitting.owl"
    xsd_path = xsd or data_dir("schemas") / "kitting.xsd"
    owl_model, owl_problems = owl_classes(read_graph(owl_path, "m."))
    xsd_model, xsd_problems = xsd_classes(xsd_path)
    found = [f"{owl_path.name}: {p}" for p in owl_problems] + \
        [f"{xsd_path.name}: {p}" for p in xsd_problems]
    for cls in sorted(set(owl_model) | set(xsd_model)):
        o, x = owl_model.get(cls), xsd_model.get(cls)
        if x is None and o is not None:
            found.append(f"class {cls}: in OWL ({o.where}), no complexType {cls}Type in XSD")
        elif o is None and x is not None:
            found.append(f"class {cls}: complexType {cls}Type in XSD ({x.where}), no class {cls} "
                         "in OWL")
        elif o is not None and x is not None:
            found += _compare_class(cls, o, x)
    attributes = sum(len(c.attributes) for c in owl_model.values())
    return Report(str(owl_path), str(xsd_path), len(owl_model), attributes, tuple(found))
