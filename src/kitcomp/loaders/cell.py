"""A cell's files read into the model (kitcomp.model.cell.CellFiles), whatever the dialect: the
ontologies' knowledge and what the robot can do, the problem the init and goal files state
(kitcomp's dialect), both files' facts and geometry, the kits, and the rules that derive what the
files do not state. Nothing is derived here: that needs the truth tables of the spatial formulas
(kitcomp.perception.cell.load_cell builds the Cell from these files).

An init or goal file is an ontology file in any syntax, a kitcomp XML instance file, or (in
NIST's dialect) a kitting workstation XML file read through its own schema. Its geometry is the
workstation it describes: every object with a PrimaryLocation, posed and shaped.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from kitcomp.errors import LoadError, ModelError, warn
from kitcomp.loaders import nist
from kitcomp.loaders import vocab as v
from kitcomp.loaders.actions import read_domain
from kitcomp.loaders.fmea import read_failure_modes
from kitcomp.loaders.graph import Graph, Lit, merge
from kitcomp.loaders.imports import (
    CATALOG,
    follow_imports,
    imports_of,
    ontology_iris,
    resolve_import,
)
from kitcomp.loaders.instances import read_problem
from kitcomp.loaders.kitting import read_kitting
from kitcomp.loaders.primitives import (
    NIST_PRIMITIVES,
    read_containers,
    read_kinds,
    read_primitive_map,
    with_primitives,
)
from kitcomp.loaders.registry import read_graph
from kitcomp.loaders.rules import read_rules
from kitcomp.loaders.schema import Schema, read_schema
from kitcomp.loaders.spatial import read_spatial
from kitcomp.loaders.statements import read_instances
from kitcomp.model import Domain, KittingClass
from kitcomp.model.cell import CellFiles, InstanceFile
from kitcomp.model.fmea import FailureMode
from kitcomp.model.knowledge import Dialect, Knowledge
from kitcomp.model.primitive import PrimitiveKind, Repertoire
from kitcomp.model.scene import Scene
from kitcomp.resources import data_dir, default_ontologies

INSTANCE_SUFFIXES = (".owl", ".rdf", ".owx", ".ofn", ".ttl", ".nt", ".xml")
DEFAULT_DOMAIN = "kitting-domain"
DEFAULT_PROBLEM = "kitting-problem"
#: The rules that derive what a dialect's init and goal files do not state.
RULES_FILES = {Dialect.KITCOMP: "kitting.rules", Dialect.NIST: "nist-kitting.rules"}
#: kitcomp's SOAP core: it declares the primitive kinds NIST's SOAP lacks.
SOAP_FILE = "soap-core.owl"
#: The failure modes of the kitting domain: read whenever the domain they describe (what the
#: file imports) is read, unless the ontologies given hold it already.
FMEA_FILE = "fmea.owl"


def find_cell_files(cell: Path) -> tuple[Path, Path]:
    """The init and goal files of a cell folder (init.* and goal.*)."""
    if not cell.is_dir():
        raise LoadError("not a folder (a cell folder holds init.* and goal.*)", str(cell))
    return _one_named(cell, "init"), _one_named(cell, "goal")


def _one_named(cell: Path, stem: str) -> Path:
    found = sorted(p for p in cell.iterdir() if p.stem == stem and p.suffix in INSTANCE_SUFFIXES)
    if not found:
        raise LoadError(f"no {stem} file ({stem}.owl, {stem}.ttl, ...) in this folder", str(cell))
    if len(found) > 1:
        names = ", ".join(p.name for p in found)
        raise LoadError(f"more than one {stem} file ({names}); name one with --{stem}", str(cell))
    return found[0]


def instance_paths(
    cell: str | Path | None, init: str | Path | None, goal: str | Path | None
) -> tuple[Path, Path]:
    """The init and goal files: those named, else the cell folder's."""
    found_init, found_goal = (None, None)
    if cell is not None:
        found_init, found_goal = find_cell_files(Path(cell))
    init_path = Path(init) if init is not None else found_init
    goal_path = Path(goal) if goal is not None else found_goal
    if init_path is None or goal_path is None:
        missing = "init" if init_path is None else "goal"
        raise LoadError(f"no {missing} file: give a cell folder or --{missing} FILE")
    return init_path, goal_path


@dataclass(frozen=True)
class Ontologies:
    """The ontology files as read: their classes and kinds, and the knowledge."""

    schema: Schema
    knowledge: Knowledge
    paths: tuple[str, ...]
    #: The rules file the ontologies name (soap:hasOntology_Rules), None when none does.
    rules: Path | None = None


def read_ontologies(ontologies: Sequence[str | Path] = ()) -> Ontologies:
    """The ontologies (the shipped Kitting, SOAP and FMEA ones when none are given), read once,
    with the failure modes of the domain they hold (see FMEA_FILE): the dialect is told by their
    namespaces."""
    given = [Path(p) for p in ontologies] or default_ontologies()
    number = itertools.count()  # each file's blank nodes its own, whatever the file is named
    files = follow_imports([(p, read_graph(p, f"o{next(number)}.")) for p in given],
                           lambda p: read_graph(p, f"o{next(number)}."))
    companion = _failure_modes_for(files, lambda p: read_graph(p, f"o{next(number)}."))
    return _knowledge_of(files + companion, companion[0][0] if companion else None)


def _failure_modes_for(files: list[tuple[Path, Graph]],
                       read: Callable[[Path], Graph]) -> list[tuple[Path, Graph]]:
    """The shipped fmea.owl when the files read hold every ontology it imports (the domain its
    failure modes describe) and not fmea.owl's own ontology; else nothing."""
    path = data_dir("ontologies") / FMEA_FILE
    declared = set().union(*(ontology_iris(g) for _, g in files))
    if any(p.resolve() == path.resolve() for p, _ in files) or not path.is_file():
        return []
    graph = read(path)
    if ontology_iris(graph) & declared or not set(imports_of(graph)) <= declared:
        return []
    return [(path, graph)]


def _knowledge_of(files: list[tuple[Path, Graph]], companion: Path | None) -> Ontologies:
    """The knowledge of the ontology files read (imports followed); failure modes of the
    `companion` file (read though not given) that do not fit the actions are said and left."""
    paths = tuple(str(p) for p, _ in files)
    graphs = [g for _, g in files]
    graph = merge(graphs, ", ".join(paths))
    if nist.dialect_of(graph) is Dialect.NIST:
        return _nist_knowledge(graph, paths)
    schema = read_schema(graph)
    repertoire = Repertoire(read_kinds(graph), read_containers(graph), graph.source)
    domain = read_domain(schema, _label(graphs, DEFAULT_DOMAIN, v.ACTION), repertoire)
    knowledge = Knowledge(domain, read_spatial(schema), _classes(schema),
                          _failure_modes(schema, domain, companion), repertoire=repertoire)
    return Ontologies(schema, knowledge, paths, _named_rules(files))


def _nist_knowledge(graph: Graph, paths: tuple[str, ...]) -> Ontologies:
    """The knowledge of NIST's SOAP dialect (its readers are imported for it alone)."""
    from kitcomp.loaders.nist.domain import read_domain as read_nist_domain
    from kitcomp.loaders.nist.spatial import read_spatial as read_nist_spatial

    schema = read_schema(graph, nist.KITTING_ROOTS, Dialect.NIST)
    mapping = read_primitive_map(data_dir("ontologies") / NIST_PRIMITIVES)
    repertoire = Repertoire(_shipped_kinds(), mapping.containers,
                            f"{mapping.source}, {data_dir('ontologies') / SOAP_FILE}")
    domain = with_primitives(read_nist_domain(schema), graph, mapping, repertoire)
    knowledge = Knowledge(domain, read_nist_spatial(schema, domain), _classes(schema),
                          dialect=Dialect.NIST, repertoire=repertoire)
    return Ontologies(schema, knowledge, paths)


def _failure_modes(schema: Schema, domain: Domain,
                   companion: Path | None) -> tuple[FailureMode, ...]:
    try:
        return read_failure_modes(schema, domain)
    except ModelError as e:
        if companion is None:
            raise
        warn(f"its failure modes do not fit these ontologies' actions ({e}); read without "
             "them: the monitor names no failure mode", str(companion))
        return ()


def _named_rules(files: list[tuple[Path, Graph]]) -> Path | None:
    """The rules file the first ontology that names one names: beside its file, else (a copy
    of a shipped ontology) the shipped rules file of that name."""
    for path, graph in files:
        for onto in graph.instances(v.OWL_ONTOLOGY):
            for named in graph.objects(onto, v.HAS_RULES):
                if not isinstance(named, Lit) or not str(named.value).strip():
                    continue
                for found in (path.parent / str(named.value).strip(),
                              data_dir("ontologies") / str(named.value).strip()):
                    if found.is_file():
                        return found
                raise LoadError(f"names the rules file {str(named.value).strip()!r} "
                                "(hasOntology_Rules), which is neither beside it nor shipped",
                                str(path))
    return None


def cell_ontologies(init_graph: Graph, init_path: Path) -> list[Path]:
    """The ontologies a cell's init file imports (its domain), when one of them is not one
    kitcomp ships; [] (the shipped ones) otherwise. Each import resolves as owl:imports do
    (kitcomp.loaders.imports); one that resolves to nothing is said in a warning."""
    from kitcomp.loaders.imports import shipped_ontologies

    iris = imports_of(init_graph)
    if set(iris) <= set(shipped_ontologies()):
        return []
    found = []
    for iri in iris:
        target, _ = resolve_import(iri, init_path)
        if target is None:
            warn(f"imports <{iri}>, which no {CATALOG} beside it names and no file on this "
                 "machine is; read without it", str(init_path))
        elif target not in found:
            found.append(target)
    return found


@functools.cache
def _shipped_kinds() -> tuple[PrimitiveKind, ...]:
    return read_kinds(read_graph(data_dir("ontologies") / SOAP_FILE, "k."))


def _classes(schema: Schema) -> tuple[KittingClass, ...]:
    return tuple(sorted((schema.kitting_class(c) for c in schema.kitting),
                        key=lambda c: c.name))


def read_cell_files(
    cell: str | Path | None,
    ontologies: Sequence[str | Path] = (),
    init: str | Path | None = None,
    goal: str | Path | None = None,
    *,
    mesh_outside: bool = False,
) -> CellFiles:
    """Everything a cell's files say, read once (see the module's doc). What the files state is
    checked before their geometry is read: a misspelt reference is named as such."""
    from kitcomp.loaders.scene import foreign_workstation

    init_path, goal_path = instance_paths(cell, init, goal)
    init_graph = None
    if not ontologies and not foreign_workstation(init_path):
        init_graph = read_graph(init_path, "i.")
        ontologies = cell_ontologies(init_graph, init_path)
    onto = read_ontologies(ontologies)
    knowledge = onto.knowledge
    if init_graph is None:
        init_graph = _instance_graph(init_path, knowledge.dialect, "i.")
    goal_graph = _instance_graph(goal_path, knowledge.dialect, "g.")
    stated = None
    if knowledge.dialect is Dialect.KITCOMP:
        stated = read_problem(onto.schema, knowledge.domain, init_graph, goal_graph,
                              _label([init_graph], DEFAULT_PROBLEM, None))
    init_file = _instance_file(init_graph, init_path, knowledge, mesh_outside)
    goal_file = _instance_file(goal_graph, goal_path, knowledge, mesh_outside)
    rules_path = onto.rules or data_dir("ontologies") / RULES_FILES[knowledge.dialect]
    return CellFiles(knowledge, stated, init_file, goal_file, read_rules(rules_path),
                     str(rules_path), read_kitting(init_file.facts, goal_file.facts),
                     onto.paths)


def _instance_graph(path: Path, dialect: Dialect, prefix: str) -> Graph:
    """The triples of one init or goal file; NIST's workstation XML read through its own
    schema."""
    from kitcomp.loaders.scene import foreign_workstation

    if not foreign_workstation(path):
        return read_graph(path, prefix)
    if dialect is not Dialect.NIST:
        raise LoadError("a workstation XML file outside kitcomp's namespace is an init or goal "
                        "file with NIST's SOAP ontology (its classes are NIST's); give kitcomp's "
                        "XML (KittingInit, or a KittingWorkstation in kitcomp's namespace) or "
                        "OWL", str(path))
    from kitcomp.loaders.nist.xml import read_soap_xml
    from kitcomp.loaders.sniff import read_text

    return read_soap_xml(read_text(path), path, prefix)


def _instance_file(graph: Graph, path: Path, knowledge: Knowledge,
                   mesh_outside: bool) -> InstanceFile:
    """One init or goal file: what it states, and its geometry (None when it has none)."""
    from kitcomp.loaders.scene import foreign_workstation, read_any_scene
    from kitcomp.loaders.scene.owl import located, read_owl_scene

    classes = knowledge.class_names()
    scene: Scene | None = None
    if foreign_workstation(path):
        scene, _ = read_any_scene(path, classes, mesh_outside=mesh_outside)
    elif located(graph):
        scene, _ = read_owl_scene(graph, path, classes, mesh_outside=mesh_outside)
    return InstanceFile(str(path), read_instances(graph), scene)


def _label(graphs: list[Graph], default: str, holding: str | None) -> str:
    """The rdfs:label of the ontology in the graph that holds individuals of `holding`."""
    for graph in graphs:
        if holding is not None and not graph.instances(holding):
            continue
        for onto in graph.instances(v.OWL_ONTOLOGY):
            for label in graph.objects(onto, v.LABEL):
                if isinstance(label, Lit) and str(label.value).strip():
                    return str(label.value).strip()
    return default


def load_knowledge(ontologies: Sequence[str | Path] = ()) -> Knowledge:
    """The domain, the spatial formulas and the Kitting class tree of the ontologies."""
    return read_ontologies(ontologies).knowledge


