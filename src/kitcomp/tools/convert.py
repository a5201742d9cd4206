"""kitcomp convert: an instance file written again in the other format.

* OWL (any syntax) → XML: an init or goal file as a KittingInit or KittingGoal file of the kitcomp
  schemas. Values OWL leaves unknown but the schema requires are written xsi:nil; a property the
  schema has no element for is an error, so nothing is dropped silently. The output is validated
  before it is returned.
* XML → OWL: a kitcomp XML init, goal or workstation file, or a workstation file of NIST's (as
  kittingInstancesInitGearBox.xml), as OWL/XML (the syntax of examples/a2b2c1), with the triples
  the XML loader reads from it.
* any cell file → scene.json: the workstation it describes (a kitting workstation XML file,
  kitcomp's or NIST-style, or an init file with geometry in OWL or kitcomp XML) as a scene
  snapshot.

rdfs:comment annotations become XML comments on the way to XML; XML comments are not read back.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from decimal import Decimal
from pathlib import Path
from typing import Any

from kitcomp.errors import KitcompError, LoadError, ModelError
from kitcomp.loaders import vocab as v
from kitcomp.loaders.graph import (
    OWL,
    RDF_TYPE,
    RDFS,
    XSD,
    Graph,
    Lit,
    Term,
    is_blank,
    local_name,
    merge,
)
from kitcomp.loaders.registry import read_graph, syntax_of
from kitcomp.loaders.schema import Schema, read_schema
from kitcomp.loaders.xsd import KITTING_NS, SOAP_NS, XSI, ElementDecl, SchemaModel, shipped_model
from kitcomp.resources import default_ontologies
from kitcomp.tools.formats import BY_SUFFIX, FORMATS

_IGNORED = {RDF_TYPE, v.COMMENT, v.LABEL}


def source_format(path: Path) -> str:
    """"xml" for a kitcomp XML instance file, "owl" for an ontology file in any syntax."""
    head = b""
    if path.is_file():
        with path.open("rb") as f:
            head = f.read(4096).lstrip(b"\xef\xbb\xbf \t\r\n")
    if head.startswith(b"{"):
        raise LoadError("is a scene snapshot (JSON); convert reads OWL or XML instance files",
                        str(path))
    syntax = syntax_of(path)
    if syntax == "nistsoap":
        raise LoadError("is NIST's SOAP XML (the XML twin of soapInstances.owl): a domain, not an "
                        "instance file; convert writes init and goal files (OWL <-> kitcomp XML) "
                        "and workstation scenes (--to scene); compile and plan read this file "
                        "as it is", str(path))
    return "xml" if syntax == "kitxml" else "owl"


def target_format(source: Path, out: Path, to: str | None) -> str:
    """The format to write: `to`, else the output's suffix, else the other one of OWL and XML."""
    if to is not None:
        return to
    by_suffix = BY_SUFFIX.get(out.suffix.lower())
    if by_suffix is not None:
        return by_suffix
    return "owl" if source_format(source) == "xml" else "xml"


def convert(source: Path, to: str, ontologies: Sequence[Path] = ()) -> tuple[str, tuple[str, ...]]:
    """The text of `source` in format `to` (one of FORMATS), and any warnings about it."""
    if to not in FORMATS:
        raise KitcompError(f"cannot convert to {to!r}: the formats are {', '.join(FORMATS)}")
    kind = source_format(source)
    if to == "scene":
        from kitcomp.loaders.scene import scene_document

        doc, warnings = scene_document(source)
        return json.dumps(doc, indent=2) + "\n", warnings
    if kind == to:
        raise KitcompError(f"is already {'XML' if to == 'xml' else 'OWL'}; convert writes the "
                           "other format (--to xml, owl or scene)", str(source))
    if to == "xml":
        return owl_to_xml(source, ontologies), ()
    return xml_to_owl(source), ()


# -- OWL → XML ------------------------------------------------------------------------------------

def _read_schema(ontologies: Sequence[Path]) -> Schema:
    paths = [Path(p) for p in ontologies] or default_ontologies()
    graphs = [read_graph(p, f"o{i}.") for i, p in enumerate(paths)]
    return read_schema(merge(graphs, ", ".join(str(p) for p in paths)))


def owl_to_xml(path: Path, ontologies: Sequence[Path] = ()) -> str:
    """An OWL init or goal file as the text of a kitcomp XML instance file (validated)."""
    return _XmlWriter(read_graph(path, "c."), _read_schema(ontologies), shipped_model()).text()


@dataclass(frozen=True)
class _Individual:
    iri: str
    type_name: str  # its XSD complexType
    top: str  # the element it is written as at the top of the file ("" when nested)


class _XmlWriter:
    """Writes the individuals of an OWL instance graph as one XML instance document."""

    def __init__(self, graph: Graph, schema: Schema, model: SchemaModel) -> None:
        self.graph = graph
        self.schema = schema
        self.model = model
        self.individuals = self._classify()
        self.nested = self._nested()
        self.base = self._base()

    def _where(self, iri: str) -> str:
        return f"{self.graph.source_of(iri)}: <{iri}>"

    def _kitting_type(self, iri: str, classes: list[str]) -> str:
        deepest = max(classes, key=lambda c: len(self.schema.ancestors(c)))
        type_name = local_name(deepest) + "Type"
        if deepest.startswith(v.KIT) and type_name in self.model.types:
            return type_name
        raise ModelError(f"its class {local_name(deepest)} has no complexType in the kitcomp XML "
                         "schema", self._where(iri))

    def _classify(self) -> dict[str, _Individual]:
        found: dict[str, _Individual] = {}
        for iri in self.graph.iter_subjects():
            if is_blank(iri) or OWL + "Ontology" in self.graph.types(iri):
                continue
            types = self.graph.types(iri)
            kitting = [t for t in types if t in self.schema.kitting]
            if kitting:
                type_name = self._kitting_type(iri, kitting)
                top = "Object" if self.model.is_a(type_name, "SolidObjectType") else "DataThing"
                found[iri] = _Individual(iri, type_name, top)
            elif any(t in self.schema.predicates for t in types):
                found[iri] = _Individual(iri, "PredicateType", "Predicate")
            elif any(t in self.schema.functions for t in types):
                found[iri] = _Individual(iri, "FunctionType", "Function")
            elif v.FUNCTION_BOOL in types:
                found[iri] = _Individual(iri, "FunctionBoolType", "FunctionBool")
            elif self.graph.predicates(iri) - {RDF_TYPE}:
                shown = ", ".join(local_name(t) for t in types if t != v.NAMED_INDIVIDUAL)
                raise ModelError(f"individual of {shown or 'no class'}: not a Kitting object, "
                                 "a predicate, a function or a FunctionBool; it has no place in "
                                 "an XML init or goal file", self._where(iri))
        return found

    def _nested(self) -> dict[str, str]:
        """Individuals written inside another: child → parent."""
        parent_of: dict[str, str] = {}
        for iri, ind in self.individuals.items():
            for decl in self.model.elements(ind.type_name):
                if decl.kind != "contained":
                    continue
                for child in self.graph.objects(iri, self._property(decl)):
                    child_iri = str(child)
                    if child_iri in parent_of and parent_of[child_iri] != iri:
                        raise ModelError(f"is the value of {local_name(self._property(decl))} of "
                                         f"two individuals (<{parent_of[child_iri]}>, <{iri}>); in "
                                         "XML it is written inside its one owner",
                                         self._where(child_iri))
                    parent_of[child_iri] = iri
        return parent_of

    def _base(self) -> str:
        spaces = {iri[: len(iri) - len(local_name(iri))] for iri in self.individuals}
        if len(spaces) > 1:
            raise ModelError("individuals in more than one namespace (" + ", ".join(sorted(
                spaces)[:3]) + "); an XML file has one base for all its names", self.graph.source)
        space = next(iter(spaces), "https://kitcomp.org/cell#")
        return space[:-1] if space.endswith("#") else space

    def _property(self, decl: ElementDecl) -> str:
        owner = self.model.types[decl.owner]
        ns = v.KIT if owner.namespace == KITTING_NS else v.SOAP
        return f"{ns}has{owner.class_name}_{decl.attribute}"

    def _name(self, iri: str) -> str:
        name = local_name(iri)
        if iri[: len(iri) - len(name)].rstrip("#/") != self.base.rstrip("#/"):
            raise ModelError(f"is not in the file's namespace {self.base}; an XML file names "
                             "individuals by Name under one base", f"{self.graph.source}: <{iri}>")
        return name

    def text(self) -> str:
        from lxml import etree

        init = any(ind.top in ("Object", "DataThing") for ind in self.individuals.values())
        root_name = "KittingInit" if init else "KittingGoal"
        root = etree.Element(f"{{{SOAP_NS}}}{root_name}",
                             nsmap={"s": SOAP_NS, "k": KITTING_NS, "xsi": XSI})
        root.set("{http://www.w3.org/XML/1998/namespace}base", self.base)
        etree.SubElement(root, "Name").text = self._label("kitting-problem" if init
                                                          else "kitting-goal")
        allowed = {d.name for d in self.model.elements(f"{root_name}Type")}
        order = {"Object": 0, "DataThing": 1, "Predicate": 2, "Function": 3, "FunctionBool": 4}
        tops = sorted((ind for iri, ind in self.individuals.items() if iri not in self.nested),
                      key=lambda ind: (order[ind.top], local_name(ind.iri)))
        for ind in tops:
            iri = ind.iri
            if ind.top not in allowed:
                raise ModelError(f"a {ind.top} cannot stand alone in a {root_name} file",
                                 self._where(iri))
            declared = self.model.element(f"{root_name}Type", ind.top)
            self._element(root, ind.top, iri, declared.type if declared else ind.type_name)
        _validated(root, self.graph.source)
        etree.indent(root, space="  ")
        body = str(etree.tostring(root, encoding="unicode"))
        note = (f"<!-- Written by kitcomp convert from {Path(self.graph.source).name}. xsi:nil "
                "marks a value the\n     Kitting ontology requires but the OWL file leaves "
                "unknown. -->\n")
        return '<?xml version="1.0" encoding="UTF-8"?>\n' + note + body + "\n"

    def _label(self, default: str) -> str:
        for onto in self.graph.instances(OWL + "Ontology"):
            for label in self.graph.objects(onto, v.LABEL):
                if isinstance(label, Lit) and str(label.value).strip():
                    return str(label.value).strip()
        return default

    def _element(self, parent: Any, tag: str, iri: str, declared: str) -> None:
        from lxml import etree

        ind = self.individuals.get(iri)
        if ind is None:
            raise ModelError(f"is the value of {tag} but has no class the XML schema knows",
                             self._where(iri))
        for comment in self.graph.objects(iri, v.COMMENT):
            if isinstance(comment, Lit) and str(comment.value).strip():
                text = " ".join(str(comment.value).split()).replace("--", "- -")
                parent.append(etree.Comment(f" {text} "))
        element = etree.SubElement(parent, tag)
        if ind.type_name != declared:
            element.set(f"{{{XSI}}}type", f"k:{ind.type_name}")
        used = set(_IGNORED)
        for decl in self.model.elements(ind.type_name):
            used.add(self._property(decl))
            self._children(element, iri, decl)
        left = sorted(self.graph.predicates(iri) - used)
        if left:
            raise ModelError(f"property {local_name(left[0])} has no element in the XML schema's "
                             f"{ind.type_name}; convert would lose it", self._where(iri))

    def _values(self, iri: str, decl: ElementDecl) -> list[Term]:
        if decl.kind == "name":
            return [self._name(iri)]
        if decl.kind == "class":
            kinds = self.schema.predicates if decl.owner == "PredicateType" \
                else self.schema.functions
            found = [t for t in self.graph.types(iri) if t in kinds]
            return [local_name(t) if t.startswith(v.SOAP) else t for t in found]
        return list(self.graph.objects(iri, self._property(decl)))

    def _children(self, element: Any, iri: str, decl: ElementDecl) -> None:
        from lxml import etree

        values = self._values(iri, decl)
        if decl.max_occurs != -1 and len(values) > decl.max_occurs:
            raise ModelError(f"has {len(values)} values of {local_name(self._property(decl))}; "
                             f"the XML schema allows {decl.max_occurs}", self._where(iri))
        if not values and decl.min_occurs > 0:
            if not decl.nillable:
                raise ModelError(f"the XML schema needs {decl.name} "
                                 f"({local_name(self._property(decl))}), which the file does "
                                 "not give", self._where(iri))
            etree.SubElement(element, decl.name).set(f"{{{XSI}}}nil", "true")
            return
        for value in values:
            if decl.kind == "contained":
                self._element(element, decl.name, str(value), decl.type)
            elif decl.kind == "ref":
                etree.SubElement(element, decl.name).text = self._name(str(value))
            elif decl.kind == "data":
                etree.SubElement(element, decl.name).text = _lexical(value, decl, iri, self)
            else:
                etree.SubElement(element, decl.name).text = str(value)


def _lexical(value: Term, decl: ElementDecl, iri: str, writer: _XmlWriter) -> str:
    """The XML text of a literal, in the lexical form of the element's built-in type."""
    if not isinstance(value, Lit):
        raise ModelError(f"{decl.name} must be a literal, not <{value}>", writer._where(iri))
    raw = value.value
    if isinstance(raw, bool):
        return "true" if raw else "false"
    if decl.type in ("decimal", "double", "float") and isinstance(raw, int | float):
        number = float(raw)
        return str(int(number)) if number.is_integer() else format(Decimal(repr(number)), "f")
    return str(raw)


def _validated(root: Any, source: str) -> None:
    from kitcomp.loaders.xsd import compiled_schema

    schema = compiled_schema()
    if not schema.validate(root):
        first = next(iter(schema.error_log), None)
        detail = first.message if first is not None else "invalid"
        raise ModelError(f"cannot be written as valid kitcomp XML: {detail}", source)


# -- XML → OWL ------------------------------------------------------------------------------------

def xml_to_owl(path: Path) -> str:
    """A kitcomp XML instance file, or a workstation file of NIST's (read through its own
    schema, as an init or goal file is), as OWL/XML text holding the same triples."""
    from kitcomp.loaders.scene import foreign_workstation

    if foreign_workstation(path):
        from kitcomp.loaders.nist.xml import read_soap_xml
        from kitcomp.loaders.sniff import read_text

        return _owl_xml(read_soap_xml(read_text(path), path, "c."), imports=())
    return _owl_xml(read_graph(path, "c."))


def _owl_xml(graph: Graph, imports: Sequence[str] = ("https://kitcomp.org/ontologies/soap",)
             ) -> str:
    from lxml import etree

    owl = "http://www.w3.org/2002/07/owl#"
    subjects = [s for s in graph.iter_subjects() if not is_blank(s)]
    ontologies = [s for s in subjects if owl + "Ontology" in graph.types(s)]
    schema = {owl + "Ontology", owl + "Class", owl + "ObjectProperty", owl + "DatatypeProperty"}
    individuals = [s for s in subjects
                   if s not in ontologies and not schema.intersection(graph.types(s))]
    space = individuals[0][: len(individuals[0]) - len(local_name(individuals[0]))] \
        if individuals else "https://kitcomp.org/cell#"
    onto_iri = ontologies[0] if ontologies else space.rstrip("#/") + "/workstation"
    prefixes = {"kit": v.KIT, "soap": v.SOAP, "cell": space, "rdfs": RDFS, "xsd": XSD}
    root = etree.Element(f"{{{owl}}}Ontology", nsmap={None: owl})
    root.set("ontologyIRI", onto_iri)
    for name, iri in prefixes.items():
        etree.SubElement(root, f"{{{owl}}}Prefix", name=name, IRI=iri)
    for imported in imports:
        etree.SubElement(root, f"{{{owl}}}Import").text = imported
    writer = _OwlXmlWriter(root, prefixes)
    for onto in ontologies:
        for label in graph.objects(onto, v.LABEL):
            if isinstance(label, Lit):
                writer.annotation(str(label.value))
    for iri in individuals:
        writer.individual(graph, iri)
    for node in graph.instances(v.NEGATIVE_ASSERTION):
        writer.negative(graph, node)
    root.text = "\n    "
    for i, axiom in enumerate(root):
        axiom.tail = "\n" if i == len(root) - 1 else "\n    "
    body = str(etree.tostring(root, encoding="unicode"))
    return '<?xml version="1.0" encoding="utf-8"?>\n' + body + "\n"


class _OwlXmlWriter:
    """OWL/XML axioms about individuals, with abbreviated IRIs where a prefix fits."""

    def __init__(self, root: Any, prefixes: dict[str, str]) -> None:
        self.root = root
        self.prefixes = prefixes
        self.owl = "http://www.w3.org/2002/07/owl#"

    def _ref(self, parent: Any, tag: str, iri: str) -> None:
        from lxml import etree

        element = etree.SubElement(parent, f"{{{self.owl}}}{tag}")
        for name, space in self.prefixes.items():
            if iri.startswith(space) and iri != space:
                element.set("abbreviatedIRI", f"{name}:{iri[len(space):]}")
                return
        element.set("IRI", iri)

    def _axiom(self, tag: str) -> Any:
        from lxml import etree

        return etree.SubElement(self.root, f"{{{self.owl}}}{tag}")

    def annotation(self, label: str) -> None:
        from lxml import etree

        node = self._axiom("Annotation")
        self._ref(node, "AnnotationProperty", v.LABEL)
        etree.SubElement(node, f"{{{self.owl}}}Literal").text = label

    def individual(self, graph: Graph, iri: str) -> None:
        self._ref(self._axiom("Declaration"), "NamedIndividual", iri)
        for cls in graph.types(iri):
            if cls != v.NAMED_INDIVIDUAL:
                node = self._axiom("ClassAssertion")
                self._ref(node, "Class", cls)
                self._ref(node, "NamedIndividual", iri)
        for prop in sorted(graph.predicates(iri) - {RDF_TYPE}):
            for value in graph.objects(iri, prop):
                self.assertion(iri, prop, value)

    def assertion(self, iri: str, prop: str, value: Term) -> None:
        from lxml import etree

        if isinstance(value, Lit):
            node = self._axiom("DataPropertyAssertion")
            self._ref(node, "DataProperty", prop)
            self._ref(node, "NamedIndividual", iri)
            literal = etree.SubElement(node, f"{{{self.owl}}}Literal")
            if value.datatype and value.datatype != XSD + "string":
                literal.set("datatypeIRI", value.datatype)
            raw = value.value
            literal.text = ("true" if raw else "false") if isinstance(raw, bool) else \
                _number_text(raw)
            return
        node = self._axiom("ObjectPropertyAssertion")
        self._ref(node, "ObjectProperty", prop)
        self._ref(node, "NamedIndividual", iri)
        self._ref(node, "NamedIndividual", value)

    def negative(self, graph: Graph, node: str) -> None:
        axiom = self._axiom("NegativeObjectPropertyAssertion")
        self._ref(axiom, "ObjectProperty", str(graph.objects(node, v.NPA_PROPERTY)[0]))
        self._ref(axiom, "NamedIndividual", str(graph.objects(node, v.NPA_SOURCE)[0]))
        self._ref(axiom, "NamedIndividual", str(graph.objects(node, v.NPA_TARGET)[0]))


def _number_text(raw: str | int | float) -> str:
    if isinstance(raw, float):
        return str(int(raw)) if raw.is_integer() else format(Decimal(repr(raw)), "f")
    return str(raw)
