"""NIST's XML files read as the triples their OWL twins hold, so the NIST reader reads both the
same way: the SOAP XML twin (soapInstances.xml, root element SOAP, of soapInstances.owl) and
workstation files (root element KittingWorkstation, as kittingInstancesInitGearBox.xml, twins of
kittingInstances*.owl).

The file's own schema (xsi:schemaLocation or xsi:noNamespaceSchemaLocation: NIST's soap.xsd, which
includes kittingWorkstation.xsd, or kittingWorkstation.xsd) says what each element is: an element
of complexType CType with a Name is the individual of class C named so; a child element E declared
by type OType is the property hasO_E (a reference, EName, links to the individual named; a value is
a literal); the types' derivations are the classes' subclass axioms (seed 4.1: the XML Schema and
OWL models are conceptually identical). Types of soap.xsd are SOAP classes, types of the files it
includes are Kitting classes; a SOAP type derived from a Kitting type is not a Kitting class (the
OWL twin does not say so either).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from kitcomp.errors import LoadError, warn
from kitcomp.loaders.graph import OWL, RDF_TYPE, RDFS, XSD, Graph, Lit, Triple
from kitcomp.loaders.nist import vocab as n
from kitcomp.loaders.xml import XSI_TYPE, children, local_name, parse_xml, text_of
from kitcomp.loaders.xsd import (
    XS,
    XSI,
    SchemaModel,
    TypeDecl,
    read_schema_file,
    read_schema_model,
)

#: The root element of each kind of file, and the schema file it is read through.
ROOTS = {"SOAP": "soap.xsd", "KittingWorkstation": "kittingWorkstation.xsd"}
_REFERENCE_TYPES = ("IDREF", "IDREFS", "NameRefType")


def read_soap_xml(data: bytes, path: Path, blank_prefix: str = "b") -> Graph:
    """The triples of NIST's XML file `data` (read from `path`: SOAP or KittingWorkstation), in
    NIST's OWL terms; an element without a Name is the blank node `_:<blank_prefix><n>`."""
    root = parse_xml(data, path)
    kind = local_name(root)
    if kind not in ROOTS:
        raise LoadError(f"line {root.sourceline}: root element <{kind}> is none of NIST's XML "
                        f"files ({', '.join(ROOTS)})", str(path))
    schema, given = _schema(root, path, ROOTS[kind])
    schemas = [given, *_included(schema, given)]
    model = read_schema_model(schemas, {given: schema})
    soap_types = {t.name for t in model.types.values()
                  if Path(t.source) == schemas[0] and kind == "SOAP"}
    converter = _Converter(model, soap_types, path, blank_prefix)
    triples = list(converter.classes())
    triples += converter.walk(root, f"{kind}Type")
    return Graph(triples, str(path))


def _schema(root: Any, path: Path, default: str) -> tuple[Any, Path]:
    """The tree and the path of the file's schema (its schemaLocation, or the file of that
    name beside it), read as every input is (size-bounded, checked safe)."""
    named = (str(root.get(f"{{{XSI}}}schemaLocation", "")).split()
             or str(root.get(f"{{{XSI}}}noNamespaceSchemaLocation", "")).split())
    given = path.parent / named[-1] if named else None
    if given is None or not given.is_file():
        beside = path.parent / (given.name if given is not None else default)
        if not beside.is_file():
            what = "SOAP XML" if default == ROOTS["SOAP"] else "workstation XML"
            raise LoadError(f"NIST's {what} is read through its schema; neither its "
                            f"schemaLocation ({named[-1] if named else 'none'}) nor {beside.name}"
                            " beside it is found", str(path))
        if given is not None:
            warn(f"schemaLocation {named[-1]} does not exist here; read {beside.name} beside the "
                 "file instead", str(path))
        given = beside
    return read_schema_file(given), given


def _included(schema: Any, given: Path) -> list[Path]:
    """The schema files `schema` (read from `given`) includes."""
    return [given.parent / str(node.get("schemaLocation"))
            for node in schema.getroot().iterfind(f"{{{XS}}}include")
            if node.get("schemaLocation")]


class _Converter:
    def __init__(self, model: SchemaModel, soap_types: set[str], path: Path,
                 blank_prefix: str) -> None:
        self.model = model
        self.soap_types = soap_types
        self.path = path
        self.blank_prefix = blank_prefix
        self.blanks = itertools.count(1)  # one per nameless element, even many on one line

    def iri(self, type_name: str) -> str:
        """The class IRI of complexType `type_name`."""
        name = self.model.types[type_name].class_name
        return (n.SOAP if type_name in self.soap_types else n.KTW) + name

    def classes(self) -> Iterator[Triple]:
        """Every complexType as a class, under the type it derives from."""
        for t in self.model.types.values():
            yield self.iri(t.name), RDF_TYPE, OWL + "Class"
            if t.base in self.model.types and (
                    (t.name in self.soap_types) == (t.base in self.soap_types)):
                yield self.iri(t.name), RDFS + "subClassOf", self.iri(t.base)

    def walk(self, element: Any, type_name: str) -> list[Triple]:
        """The triples of `element` (of complexType `type_name`) and everything in it."""
        written = str(element.get(XSI_TYPE, "")).rpartition(":")[2]
        type_name = written or type_name
        if type_name not in self.model.types:
            raise LoadError(f"line {element.sourceline}: <{local_name(element)}> is of type "
                            f"{type_name}, which its schema does not declare", str(self.path))
        subject = self.subject(element)
        out: list[Triple] = [(subject, RDF_TYPE, self.iri(type_name))]
        for child in children(element):
            out += self.child(subject, type_name, child)
        return out

    def subject(self, element: Any) -> str:
        name = next((c for c in children(element) if local_name(c) == "Name"), None)
        if name is None or not text_of(name):
            return f"_:{self.blank_prefix}{next(self.blanks)}"
        return n.KTW + text_of(name)

    def child(self, subject: str, type_name: str, child: Any) -> list[Triple]:
        tag = local_name(child)
        decl = self.model.element(type_name, tag)
        if decl is None:
            raise LoadError(f"line {child.sourceline}: <{tag}> is no element of "
                            f"{type_name} in its schema", str(self.path))
        if decl.kind == "name":
            return []
        owner: TypeDecl = self.model.types[decl.owner]
        prefix = n.SOAP if decl.owner in self.soap_types else n.KTW
        if decl.kind == "contained":
            inner = self.walk(child, decl.type)
            return [(subject, f"{prefix}has{owner.class_name}_{tag}", inner[0][0]), *inner]
        if decl.kind == "ref" or (decl.type in _REFERENCE_TYPES and tag.endswith("Name")):
            attribute = tag[: -len("Name")]
            return [(subject, f"{prefix}has{owner.class_name}_{attribute}",
                     n.KTW + text_of(child))]
        return [(subject, f"{prefix}has{owner.class_name}_{tag}",
                 Lit(text_of(child), XSD + decl.type))]
