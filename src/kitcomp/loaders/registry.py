"""From a file to a Graph: syntax detection, then the parser for that syntax, imported lazily.

RDF/XML and N-Triples go straight to owlready2's compiled parser. The rarer syntaxes are first
turned into one of those by the library that reads them best: Turtle by rdflib, OWL functional
syntax and OWL/XML by py-horned-owl (owlready2's own OWL/XML reader drops negative property
assertions, which SOAP effects need). XML instance files in the kitcomp schemas (kitxml) are
validated and turned into triples by kitcomp.loaders.xml.
"""

from __future__ import annotations

import importlib
from pathlib import Path

from kitcomp.loaders.depth import check_depth
from kitcomp.loaders.graph import Graph, Triple
from kitcomp.loaders.sniff import check_xml_safety, detect, read_text

# syntax -> (module, function, syntax it produces); absent: parsed as it is.
_CONVERTERS: dict[str, tuple[str, str, str]] = {
    "turtle": ("kitcomp.loaders.turtle", "to_ntriples", "ntriples"),
    "ofn": ("kitcomp.loaders.horned", "to_rdfxml", "rdfxml"),
    "owlxml": ("kitcomp.loaders.horned", "to_rdfxml", "rdfxml"),
}
#: The names of the converted syntaxes, for errors found after conversion.
_WRITTEN_AS = {"turtle": "Turtle", "ofn": "OWL functional syntax", "owlxml": "OWL/XML"}


def read_graph(path: Path, blank_prefix: str = "b") -> Graph:
    """The triples of one ontology file in any supported syntax."""
    data = read_text(path)
    syntax = detect(data, path)
    source = str(path)
    if syntax == "kitxml":
        from kitcomp.loaders.xml import read_instance

        return read_instance(data, path, blank_prefix)
    if syntax == "nistsoap":
        from kitcomp.loaders.nist.xml import read_soap_xml

        return read_soap_xml(data, path, blank_prefix)
    from kitcomp.loaders import kept

    found = kept.kept(data, syntax, blank_prefix)
    if found is not None:  # only the triples of a text that passed the checks below are kept
        return Graph(found, source)
    if syntax in ("rdfxml", "owlxml"):
        check_xml_safety(data, path)
    check_depth(data, syntax, path)
    if syntax == "ntriples":
        from kitcomp.loaders.turtle import check_ntriples

        check_ntriples(data, source)
    triples = _parse(data, syntax, source, blank_prefix)
    kept.keep(data, syntax, blank_prefix, triples)
    return Graph(triples, source)


def _parse(data: bytes, syntax: str, source: str, blank_prefix: str) -> list[Triple]:
    """The triples of `data`, converted first when its syntax is one owlready2 does not read."""
    written_as = None
    if syntax in _CONVERTERS:
        module, function, syntax_out = _CONVERTERS[syntax]
        convert = getattr(importlib.import_module(module), function)
        data = convert(data, source) if syntax == "turtle" else convert(data, syntax, source)
        written_as, syntax = _WRITTEN_AS[syntax], syntax_out
    from kitcomp.loaders import owlready

    return owlready.parse(data, syntax, source, blank_prefix, written_as)


def syntax_of(path: Path) -> str:
    """The syntax `read_graph` would parse `path` as."""
    return detect(read_text(path), path)
