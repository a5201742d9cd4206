"""The shipped XML Schemas (schemas/kitting.xsd, schemas/soap.xsd) as plain values.

Every part of kitcomp that reads or writes XML instance files needs the same facts about the
schemas: which complexTypes exist and what they derive from, and for each type its elements in
order, with their kind (the Name, a data value, a nested value, a reference by Name, the class of
an occurrence), their type and how often they may occur. `read_schema_model` reads them once from
the .xsd files; the compiled lxml schema that validates instance files is `compiled_schema`.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from kitcomp.errors import LoadError
from kitcomp.resources import data_dir

XS = "http://www.w3.org/2001/XMLSchema"
XSI = "http://www.w3.org/2001/XMLSchema-instance"
XML_NS = "http://www.w3.org/XML/1998/namespace"
KITTING_NS = "https://kitcomp.org/schemas/kitting"
SOAP_NS = "https://kitcomp.org/schemas/soap"
OUR_NAMESPACES = (KITTING_NS, SOAP_NS)
KITTING_XSD = "kitting.xsd"
SOAP_XSD = "soap.xsd"
#: The simple type of every reference by Name, and the types naming an occurrence's class.
NAME_REF = "NameRefType"
CLASS_TYPES = {"SoapClassType": "soap", "KittingClassType": "kitting"}
#: The complexTypes of whole files (their root elements are not individuals).
FILE_TYPES = ("KittingInitType", "KittingGoalType", "KittingDomainType")
UNBOUNDED = -1

_KIND_NAME = "name"
KINDS = ("name", "data", "contained", "ref", "class")


@dataclass(frozen=True)
class ElementDecl:
    """One element of a complexType, as the schema declares it.

    `kind` is one of KINDS: the Name element; a data value (`type` is its XSD built-in type, e.g.
    "decimal"); a value nested in place (`type` is its complexType); a reference by Name (`type`
    is the complexType it refers to, "" for any individual); the class of an occurrence or
    parameter (`type` is "soap" or "kitting"). `max_occurs` is UNBOUNDED (-1) for no limit.
    """

    name: str
    owner: str
    kind: str
    type: str
    min_occurs: int
    max_occurs: int
    nillable: bool
    line: int

    @property
    def attribute(self) -> str:
        """The attribute this element stands for: its name without the reference suffix."""
        if self.kind == "ref" and self.name.endswith("Name"):
            return self.name[: -len("Name")]
        return self.name


@dataclass(frozen=True)
class TypeDecl:
    """A complexType: its name, namespace, base type, own elements in order, and where."""

    name: str
    namespace: str
    base: str | None
    own: tuple[ElementDecl, ...]
    source: str
    line: int

    @property
    def class_name(self) -> str:
        """The OWL class the type stands for: its name without the "Type" suffix."""
        return self.name[: -len("Type")] if self.name.endswith("Type") else self.name


@dataclass
class SchemaModel:
    """The complexTypes and global elements of one or more schema files."""

    types: dict[str, TypeDecl]
    roots: dict[tuple[str, str], str]
    sources: tuple[str, ...]
    _elements: dict[str, tuple[ElementDecl, ...]] = field(default_factory=dict, repr=False)

    def chain(self, name: str) -> list[TypeDecl]:
        """Type `name` and its base types, the root first."""
        found: list[TypeDecl] = []
        current: str | None = name
        while current is not None and current in self.types and \
                all(t.name != current for t in found):
            found.append(self.types[current])
            current = self.types[current].base
        return found[::-1]

    def elements(self, name: str) -> tuple[ElementDecl, ...]:
        """Every element of type `name`, inherited ones first, in schema order."""
        known = self._elements.get(name)
        if known is None:
            known = tuple(e for t in self.chain(name) for e in t.own)
            self._elements[name] = known
        return known

    def element(self, type_name: str, element: str) -> ElementDecl | None:
        """The declaration of child `element` of type `type_name` (None when it has none)."""
        for decl in self.elements(type_name):
            if decl.name == element:
                return decl
        return None

    def is_a(self, name: str, ancestor: str) -> bool:
        """Whether type `name` is `ancestor` or derives from it."""
        return any(t.name == ancestor for t in self.chain(name))

    def in_namespace(self, namespace: str) -> Iterator[TypeDecl]:
        """The complexTypes of `namespace`, in name order."""
        return iter(sorted((t for t in self.types.values() if t.namespace == namespace),
                           key=lambda t: t.name))


def _safe_parser() -> Any:
    from lxml import etree

    return etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                           dtd_validation=False, huge_tree=False, remove_comments=True)


def read_schema_file(path: Path, what: str = "XML Schema") -> Any:
    """The lxml tree of the schema file `path`, read as every input is: size-bounded, checked
    safe (no external DTD or entity) and depth-bounded before lxml parses it; its root must be
    xs:schema. Includes and imports are found beside it (never on the network)."""
    from lxml import etree

    from kitcomp.loaders.depth import check_depth
    from kitcomp.loaders.sniff import check_xml_safety, read_text

    data = read_text(path)
    check_xml_safety(data, path)
    check_depth(data, "xml", path)
    try:
        root = etree.fromstring(data, _safe_parser(), base_url=str(path.resolve()))
    except etree.XMLSyntaxError as e:
        reason = " ".join(str(e.msg or "").split()) or "cannot be parsed"
        raise LoadError(f"line {e.lineno}: not well-formed XML: {reason}", str(path)) from None
    if root.tag != f"{{{XS}}}schema":
        name = etree.QName(root).localname
        shown = f"{root.prefix}:{name}" if root.prefix else name
        start = re.search(rb"<" + re.escape(shown.encode()) + rb"[\s/>]", data)
        line = data[:start.start()].count(b"\n") + 1 if start else root.sourceline
        raise LoadError(f"line {line}: the root element is <{shown}>, not xs:schema: not an "
                        f"{what}", str(path))
    return root.getroottree()


def _local(qname: str) -> tuple[str, str]:
    """(prefix, local name) of a QName as written in a schema."""
    prefix, _, local = qname.rpartition(":")
    return prefix, local


def _occurs(node: Any, name: str, default: int = 1) -> int:
    value = node.get(name)
    if value is None:
        return default
    return UNBOUNDED if value == "unbounded" else int(value)


def _effective(node: Any, complex_type: Any) -> tuple[int, int]:
    """minOccurs and maxOccurs of an element, times those of the groups it is in."""
    low, high = _occurs(node, "minOccurs"), _occurs(node, "maxOccurs")
    parent = node.getparent()
    while parent is not None and parent is not complex_type:
        if parent.tag in (f"{{{XS}}}sequence", f"{{{XS}}}choice", f"{{{XS}}}all"):
            group_low, group_high = _occurs(parent, "minOccurs"), _occurs(parent, "maxOccurs")
            low = 0 if parent.tag == f"{{{XS}}}choice" else low * group_low
            if UNBOUNDED in (high, group_high):
                high = UNBOUNDED
            else:
                high *= group_high
        parent = parent.getparent()
    return low, high


def _refers_to(node: Any) -> str:
    for info in node.iterfind(f"{{{XS}}}annotation/{{{XS}}}appinfo/{{{KITTING_NS}}}refersTo"):
        return str(info.text or "").strip()
    return ""


def _element_decl(node: Any, owner: str, complex_type: Any, simple: dict[str, str],
                  complex_names: set[str], source: str) -> ElementDecl:
    name = node.get("name", "")
    prefix, local = _local(node.get("type", ""))
    ns = node.nsmap.get(prefix or None, "") if prefix else node.nsmap.get(None, "")
    low, high = _effective(node, complex_type)
    nillable = node.get("nillable") == "true"
    where = f"{source}: line {node.sourceline}: element {name} of {owner}"
    if ns == XS:
        kind, type_name = (_KIND_NAME if name == "Name" else "data"), local
    elif local == NAME_REF:
        kind, type_name = "ref", _refers_to(node)  # "" when it may name any individual
    elif local in CLASS_TYPES:
        kind, type_name = "class", CLASS_TYPES[local]
    elif local in simple:
        kind, type_name = "data", simple[local]
    elif local in complex_names or prefix:
        kind, type_name = "contained", local  # a type the schema lacks: lxml reports it
    else:
        raise LoadError(f"unknown type {node.get('type')!r}", where)
    return ElementDecl(name, owner, kind, type_name, low, high, nillable, node.sourceline or 0)


def _simple_types(trees: list[Any]) -> dict[str, str]:
    """Each simpleType's built-in base type (following restrictions of other simple types)."""
    bases: dict[str, str] = {}
    for tree in trees:
        for node in tree.getroot().iterfind(f"{{{XS}}}simpleType"):
            restriction = node.find(f"{{{XS}}}restriction")
            bases[node.get("name", "")] = _local(restriction.get("base", ""))[1] \
                if restriction is not None else "string"
    resolved: dict[str, str] = {}
    for name in bases:
        current, seen = name, set()
        while current in bases and current not in seen:
            seen.add(current)
            current = bases[current]
        resolved[name] = current
    return resolved


def _type_decl(node: Any, namespace: str, simple: dict[str, str], complex_names: set[str],
               source: str) -> TypeDecl:
    name = node.get("name", "")
    extension = node.find(f"{{{XS}}}complexContent/{{{XS}}}extension")
    base = _local(extension.get("base", ""))[1] if extension is not None else None
    own = tuple(_element_decl(e, name, node, simple, complex_names, source)
                for e in node.iter(f"{{{XS}}}element"))
    return TypeDecl(name, namespace, base, own, source, node.sourceline or 0)


def read_schema_model(paths: list[Path], read: Mapping[Path, Any] | None = None) -> SchemaModel:
    """The complexTypes and global elements of the schema files `paths`; the trees in `read`
    (from `read_schema_file`) are used as they are, the other files read."""
    known = read or {}
    trees = [known[path] if path in known else read_schema_file(path) for path in paths]
    simple = _simple_types(trees)
    complex_names = {n.get("name", "") for t in trees
                     for n in t.getroot().iterfind(f"{{{XS}}}complexType")}
    types: dict[str, TypeDecl] = {}
    roots: dict[tuple[str, str], str] = {}
    for path, tree in zip(paths, trees, strict=True):
        schema = tree.getroot()
        namespace = schema.get("targetNamespace", "")
        for node in schema.iterfind(f"{{{XS}}}complexType"):
            decl = _type_decl(node, namespace, simple, complex_names, str(path))
            types[decl.name] = decl
        for node in schema.iterfind(f"{{{XS}}}element"):
            roots[(namespace, node.get("name", ""))] = _local(node.get("type", ""))[1]
    return SchemaModel(types, roots, tuple(str(p) for p in paths))


def shipped_schema_paths() -> list[Path]:
    """schemas/kitting.xsd and schemas/soap.xsd, installed or in the source tree."""
    folder = data_dir("schemas")
    return [folder / KITTING_XSD, folder / SOAP_XSD]


@functools.cache
def shipped_model() -> SchemaModel:
    """The model of the shipped schemas (read once)."""
    return read_schema_model(shipped_schema_paths())


@functools.cache
def compiled_schema() -> Any:
    """The lxml XMLSchema of soap.xsd, which imports kitting.xsd: it validates every root."""
    from lxml import etree

    path = data_dir("schemas") / SOAP_XSD
    try:
        return etree.XMLSchema(etree.parse(str(path), _safe_parser()))
    except (OSError, etree.XMLSyntaxError, etree.XMLSchemaParseError) as e:
        raise LoadError(f"cannot read the XML schema: {e}", str(path)) from None
