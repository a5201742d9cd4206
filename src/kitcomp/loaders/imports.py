"""owl:imports of ontology files, followed to files on this machine.

An import is already satisfied when a file read declares that ontology IRI (or is that very
file). Otherwise it resolves, first found first, through

1. a `catalog-v001.xml` beside the importing file (Protégé's catalog: `<uri name=IRI uri=PATH>`);
2. a `file:` IRI naming a file that exists;
3. a `file:` IRI naming a file that does not exist (another machine's disk, as in NIST's files):
   the file of the same name beside the importing file, with a warning;
4. the IRI of an ontology kitcomp ships (the shipped ontologies' catalog): the shipped file.

An import that resolves to nothing is said in a warning; the ontologies are read without it.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from urllib.parse import unquote, urlparse

from kitcomp.errors import warn
from kitcomp.loaders import vocab as v
from kitcomp.loaders.graph import Graph

CATALOG = "catalog-v001.xml"


def ontology_iris(graph: Graph) -> set[str]:
    """The IRIs of the ontologies `graph` declares."""
    return set(graph.instances(v.OWL_ONTOLOGY))


def imports_of(graph: Graph) -> list[str]:
    """The IRIs the ontologies of `graph` import, in file order."""
    return [str(i) for onto in graph.instances(v.OWL_ONTOLOGY)
            for i in graph.objects(onto, v.IMPORTS)]


def follow_imports(
    files: list[tuple[Path, Graph]], read: Callable[[Path], Graph]
) -> list[tuple[Path, Graph]]:
    """`files` and every file their imports resolve to (each read once, by `read`)."""
    found = list(files)
    seen = {p.resolve() for p, _ in found}
    known = set().union(*(ontology_iris(g) for _, g in found)) if found else set()
    i = 0
    while i < len(found):
        importer, graph = found[i]
        i += 1
        for iri in imports_of(graph):
            if iri in known:
                continue
            target, redirected = resolve_import(iri, importer)
            if target is None:
                warn(f"imports <{iri}>, which no file given declares, no {CATALOG} beside it "
                     "names and no file on this machine is; read without it", str(importer))
                known.add(iri)
                continue
            known.add(iri)
            if target.resolve() in seen:
                continue
            seen.add(target.resolve())
            if redirected:
                warn(f"imports <{iri}>, which does not exist on this machine; read "
                     f"{target.name} beside it instead", str(importer))
            imported = read(target)
            known |= ontology_iris(imported)
            found.append((target, imported))
    return found


def resolve_import(iri: str, importer: Path) -> tuple[Path | None, bool]:
    """The file `iri` names for `importer`, and whether it stands in for a missing one."""
    listed = _catalog(importer.parent).get(iri)
    if listed is not None and listed.is_file():
        return listed, False
    if not iri.startswith("file:"):
        shipped = shipped_ontologies().get(iri)
        return (shipped, False) if shipped is not None and shipped.is_file() else (None, False)
    named = Path(unquote(urlparse(iri).path))
    if named.is_file():
        return named, False
    beside = importer.parent / named.name
    return (beside, True) if beside.is_file() else (None, False)


def shipped_ontologies() -> dict[str, Path]:
    """Ontology IRI -> file of each ontology kitcomp ships (its catalog's entries)."""
    from kitcomp.resources import data_dir

    return _catalog(data_dir("ontologies"))


def _catalog(folder: Path) -> dict[str, Path]:
    """IRI → file of the catalog in `folder` ({} when there is none)."""
    path = folder / CATALOG
    if not path.is_file():
        return {}
    from kitcomp.loaders.sniff import read_bytes
    from kitcomp.loaders.xml import local_name, parse_xml

    root = parse_xml(read_bytes(path, 1 << 20), path)
    return {str(e.get("name")): folder / str(e.get("uri")) for e in root.iter()
            if isinstance(e.tag, str) and local_name(e) == "uri" and e.get("name")
            and e.get("uri")}
