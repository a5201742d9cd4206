"""XML instance files in the kitcomp schemas (schemas/kitting.xsd, soap.xsd) read into a Graph.

An init, goal, domain or workstation file is parsed safely (no DTD, no entities, no network,
bounded size and depth), validated against the shipped schemas, and turned into the triples the
same file would hold in OWL, in the Kitting and SOAP vocabulary: each element with a Name is an
individual (IRI: the root's xml:base + "#" + Name) of the class its type stands for (its xsi:type,
or the declared type; the Kind of an occurrence, the Class of a parameter); each child element is
the property `has<Class>_<Element>` of the type that declares it, with a literal, the nested
individual, or (for a ...Name reference) the individual named. The existing readers then build
the model from those triples, so an XML file and its OWL twin compile to the same PDDL.

Errors are LoadErrors naming the file, the line and the element.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from kitcomp.errors import LoadError
from kitcomp.loaders import vocab as v
from kitcomp.loaders.graph import RDF_TYPE, XSD, Graph, Lit, Term, Triple
from kitcomp.loaders.sniff import check_xml_safety
from kitcomp.loaders.xsd import (
    FILE_TYPES,
    KITTING_NS,
    OUR_NAMESPACES,
    SOAP_NS,
    XML_NS,
    XSI,
    ElementDecl,
    SchemaModel,
    compiled_schema,
    shipped_model,
)

#: Elements nested deeper than this are refused (libxml2 itself stops at 256).
MAX_XML_DEPTH = 64
#: The base of individuals' IRIs in a file without xml:base.
DEFAULT_BASE = "https://kitcomp.org/cell"
XML_BASE = f"{{{XML_NS}}}base"
XSI_TYPE = f"{{{XSI}}}type"
XSI_NIL = f"{{{XSI}}}nil"
_OWL_NS = {KITTING_NS: v.KIT, SOAP_NS: v.SOAP}
_FLOATS = {"decimal", "double", "float"}
_INTEGERS = {"integer", "positiveInteger", "nonNegativeInteger", "negativeInteger",
             "nonPositiveInteger", "int", "long", "short", "byte", "unsignedInt",
             "unsignedLong", "unsignedShort", "unsignedByte"}


# -- safe parsing ---------------------------------------------------------------------------------

def parse_xml(data: bytes, path: Path) -> Any:
    """The root element of `data`, parsed without DTDs, entities or network; depth-bounded."""
    from lxml import etree

    check_xml_safety(data, path)
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                             dtd_validation=False, huge_tree=False, remove_pis=True)
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as e:
        raise LoadError(_syntax_message(e), str(path)) from None
    info = root.getroottree().docinfo
    if info.doctype or info.internalDTD is not None:
        line = data[: max(data.find(b"<!DOCTYPE"), 0)].count(b"\n") + 1
        raise LoadError(f"line {line}: DOCTYPE declaration; kitcomp XML instance files take no "
                        "DTD and no entities", str(path))
    _check_depth(root, path)
    return root


def _syntax_message(error: Any) -> str:
    text = " ".join(str(error.msg or "").split()) or "cannot be parsed"
    text = re.sub(r",? line \d+, column \d+$", "", text)
    if "Excessive depth" in text:
        return f"line {error.lineno}: elements nested more than 256 deep; not allowed"
    if "Detected an entity reference loop" in text or "entity" in text.lower():
        return f"line {error.lineno}: not well-formed XML: {text} (entities are not allowed)"
    return f"line {error.lineno}: not well-formed XML: {text}"


def _check_depth(root: Any, path: Path) -> None:
    stack = [(root, 1)]
    while stack:
        element, depth = stack.pop()
        if depth > MAX_XML_DEPTH:
            raise LoadError(f"line {element.sourceline}: <{local_name(element)}> is nested "
                            f"{depth} elements deep, over the limit of {MAX_XML_DEPTH}",
                            str(path))
        stack.extend((child, depth + 1) for child in element if isinstance(child.tag, str))


def local_name(element: Any) -> str:
    """The element's tag without its namespace."""
    tag = str(element.tag)
    return tag.rsplit("}", 1)[-1]


def namespace_of(element: Any) -> str:
    """The element's namespace ('' when it has none)."""
    tag = str(element.tag)
    return tag[1:].split("}", 1)[0] if tag.startswith("{") else ""


def children(element: Any) -> Iterator[Any]:
    """The child elements (no comments or processing instructions)."""
    return (c for c in element if isinstance(c.tag, str))


def is_nil(element: Any) -> bool:
    """Whether the element says xsi:nil="true" (a value the file does not know)."""
    return str(element.get(XSI_NIL, "")).strip() in ("true", "1")


def text_of(element: Any) -> str:
    """The element's text, stripped."""
    return str(element.text or "").strip()


def is_ours(root: Any) -> bool:
    """Whether the root element is in one of the kitcomp schema namespaces."""
    return namespace_of(root) in OUR_NAMESPACES


# -- validation -----------------------------------------------------------------------------------

def validate(root: Any, path: Path) -> None:
    """Check `root` against the shipped schemas; the first error names its line and element."""
    schema = compiled_schema()
    if schema.validate(root):
        return
    errors = list(schema.error_log)
    first = errors[0] if errors else None
    if first is None:
        raise LoadError("does not match the kitcomp XML schema", str(path))
    raise LoadError(f"line {first.line}: {schema_message(str(first.message))}", str(path))


_PREFIXES = {KITTING_NS: "k:", SOAP_NS: "s:", "http://www.w3.org/2001/XMLSchema": "xs:"}


def schema_message(message: str) -> str:
    """libxml2's validation message, with namespaces shortened to prefixes."""
    text = " ".join(message.split()).rstrip(".")
    for ns, prefix in _PREFIXES.items():
        text = text.replace(f"{{{ns}}}", prefix)
    text = re.sub(r"\{[a-z][\w+.-]*:[^}\s']*\}", "", text)  # any other namespace
    text = re.sub(r"\[facet '\w+'\] ", "", text)
    match = re.match(r"Element '([^']+)'(, attribute '([^']+)')?: (.*)$", text)
    if match:
        attribute = f", attribute {match.group(3)}" if match.group(3) else ""
        text = f"element <{match.group(1)}>{attribute}: {match.group(4)}"
    return f"{text} (kitcomp XML schema)"


# -- instance files to triples --------------------------------------------------------------------

def read_instance(data: bytes, path: Path, blank_prefix: str = "b") -> Graph:
    """The triples of a kitcomp XML instance file (validated against the shipped schemas)."""
    root = parse_xml(data, path)
    if not is_ours(root):
        ns = namespace_of(root)
        where = f"in namespace {ns}" if ns else "in no namespace"
        raise LoadError(
            f"line {root.sourceline}: root element <{local_name(root)}> is {where}, not in "
            f"kitcomp's ({KITTING_NS} or {SOAP_NS}); only kitcomp XML instance files are read "
            "as init, goal or domain files (check-predicates, relations and convert --to scene "
            "also read other workstation files)", str(path))
    validate(root, path)
    return _Reader(shipped_model(), path, blank_prefix).graph(root)


def iri_base(root: Any) -> str:
    """The base of the file's IRIs: its root's xml:base, or DEFAULT_BASE."""
    return str(root.get(XML_BASE) or DEFAULT_BASE).strip()


def join_iri(base: str, name: str) -> str:
    """The IRI of individual `name` in a file with base `base`."""
    return base + name if base.endswith(("#", "/")) else f"{base}#{name}"


def class_iri(text: str, default_ns: str) -> str:
    """A class named in a Kind or Class element: a full IRI, or a local name in `default_ns`."""
    return text if "://" in text or text.startswith("urn:") else default_ns + text


def literal(text: str, xsd_type: str) -> Lit:
    """The literal an element of built-in type `xsd_type` holds."""
    if xsd_type in _FLOATS:
        return Lit(float(text), XSD + xsd_type, text.strip())
    if xsd_type in _INTEGERS:
        return Lit(int(text), XSD + xsd_type)
    if xsd_type == "boolean":
        return Lit(text in ("true", "1"), XSD + "boolean")
    return Lit(text, XSD + "string")


class _Reader:
    """Turns one validated instance document into triples."""

    def __init__(self, model: SchemaModel, path: Path, blank_prefix: str) -> None:
        self.model = model
        self.path = path
        self.blank_prefix = blank_prefix
        self.base = DEFAULT_BASE
        self.triples: list[Triple] = []
        self.origins: dict[str, str] = {}
        self.blanks = 0

    def graph(self, root: Any) -> Graph:
        self.base = iri_base(root)
        type_name = self.model.roots[(namespace_of(root), local_name(root))]
        if type_name in FILE_TYPES:
            self._file(root, type_name)
        else:
            self._individual(root, type_name)
        return Graph(self.triples, str(self.path), self.origins)

    def _where(self, element: Any) -> str:
        return f"{self.path}: line {element.sourceline}"

    def _file(self, root: Any, type_name: str) -> None:
        stem = type_name.removeprefix("Kitting").removesuffix("Type").lower()
        onto = f"{self.base.rstrip('#/')}/{stem}"
        self.triples.append((onto, RDF_TYPE, v.OWL_ONTOLOGY))
        self.origins[onto] = self._where(root)
        for child in children(root):
            decl = self.model.element(type_name, local_name(child))
            if decl is None:
                continue
            if decl.kind == "name":
                self.triples.append((onto, v.LABEL, Lit(text_of(child), XSD + "string")))
            elif decl.kind == "contained" and not is_nil(child):
                self._individual(child, decl.type)

    def _type_of(self, element: Any, declared: str) -> str:
        written = element.get(XSI_TYPE)
        if not written:
            return declared
        local = str(written).strip().rpartition(":")[2]
        return local if local in self.model.types else declared

    def _individual(self, element: Any, declared: str) -> str:
        type_name = self._type_of(element, declared)
        decls = {d.name: d for d in self.model.elements(type_name)}
        name_element = next((c for c in children(element) if local_name(c) == "Name"), None)
        iri = join_iri(self.base, text_of(name_element) if name_element is not None else "")
        self.origins.setdefault(iri, self._where(element))
        if not any(d.kind == "class" for d in decls.values()):
            owl_ns = _OWL_NS[self.model.types[type_name].namespace]
            self.triples.append((iri, RDF_TYPE, owl_ns + self.model.types[type_name].class_name))
        for child in children(element):
            decl = decls.get(local_name(child))
            if decl is not None and not is_nil(child):
                self._value(iri, child, decl)
        return iri

    def _property(self, decl: ElementDecl) -> tuple[str, bool]:
        """The OWL property of an element, and whether it is negated (NotPredicate)."""
        owner = self.model.types[decl.owner]
        attribute = decl.attribute
        negated = attribute.startswith("Not") and \
            self.model.element(decl.owner, attribute[3:]) is not None
        if negated:
            attribute = attribute[3:]
        return f"{_OWL_NS[owner.namespace]}has{owner.class_name}_{attribute}", negated

    def _value(self, iri: str, child: Any, decl: ElementDecl) -> None:
        if decl.kind == "name":
            return
        if decl.kind == "class":
            default_ns = v.SOAP if decl.type == "soap" else v.KIT
            self.triples.append((iri, RDF_TYPE, class_iri(text_of(child), default_ns)))
            return
        obj: Term
        if decl.kind == "data":
            obj = literal(text_of(child), decl.type)
        elif decl.kind == "ref":
            obj = join_iri(self.base, text_of(child))
        else:
            obj = self._individual(child, decl.type)
        prop, negated = self._property(decl)
        if negated:
            self._negative(iri, prop, str(obj), child)
        else:
            self.triples.append((iri, prop, obj))

    def _negative(self, source: str, prop: str, target: str, child: Any) -> None:
        self.blanks += 1
        node = f"_:{self.blank_prefix}xml{self.blanks}"
        self.origins[node] = self._where(child)
        self.triples += [(node, RDF_TYPE, v.NEGATIVE_ASSERTION), (node, v.NPA_SOURCE, source),
                         (node, v.NPA_PROPERTY, prop), (node, v.NPA_TARGET, target)]
