"""Protégé's XML catalog for a cell folder: its imports resolved to the shipped ontologies, offline.

A cell's init and goal files import the SOAP ontology (which imports Kitting) by IRI. Protégé
looks for `catalog-v001.xml` beside the file it opens and follows its `<uri name=IRI uri=FILE>`
entries; without one it tries the IRI on the network. The entries written here are those of the
shipped `ontologies/catalog-v001.xml`, pointing from the cell folder to the very ontology files
kitcomp compiles with.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path
from urllib.parse import quote
from xml.sax.saxutils import quoteattr

from kitcomp.resources import data_dir

CATALOG = "catalog-v001.xml"
_NS = "{urn:oasis:names:tc:entity:xmlns:xml:catalog}"


def shipped_entries() -> list[tuple[str, Path]]:
    """(ontology IRI, file) for each entry of the shipped ontologies' catalog, sorted by IRI."""
    folder = data_dir("ontologies")
    root = ET.parse(folder / CATALOG).getroot()
    return sorted((e.attrib["name"], folder / e.attrib["uri"]) for e in root.iter(f"{_NS}uri"))


def _reference(target: Path, folder: Path) -> str:
    """`target` as a URI reference from `folder`: relative when it can be, else a file: URI."""
    target = target.resolve()
    try:
        return quote(Path(os.path.relpath(target, folder.resolve())).as_posix())
    except ValueError:  # another drive: no relative path exists
        return target.as_uri()


def own_entries(text: str) -> list[tuple[str, str]]:
    """(ontology IRI, file name) for each entry of a cell's catalog naming a file of the cell's
    own folder (its domain ontology, say), sorted by IRI."""
    root = ET.fromstring(text)
    return sorted((e.attrib["name"], e.attrib["uri"]) for e in root.iter(f"{_NS}uri")
                  if "/" not in e.attrib.get("uri", "/") and "name" in e.attrib)


def catalog_text(folder: Path, own: list[tuple[str, str]] | None = None) -> str:
    """The catalog-v001.xml for a cell written to `folder`: the shipped ontologies, and `own`
    entries (files in the folder itself, as they are)."""
    lines = ['<?xml version="1.0" encoding="UTF-8" standalone="no"?>',
             "<!-- Lets Protégé resolve this cell's imports to kitcomp's ontologies, offline. -->",
             '<catalog prefer="public" xmlns="urn:oasis:names:tc:entity:xmlns:xml:catalog">']
    for iri, name in own or []:
        lines.append(f"    <uri name={quoteattr(iri)} uri={quoteattr(name)}/>")
    for iri, path in shipped_entries():
        lines.append(f"    <uri name={quoteattr(iri)} uri={quoteattr(_reference(path, folder))}/>")
    lines.append("</catalog>")
    return "\n".join(lines) + "\n"
