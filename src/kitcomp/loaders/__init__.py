"""Loaders: files in any supported syntax → the typed model. Nothing parsed leaks out."""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from pathlib import Path

from kitcomp.errors import LoadError, ModelError
from kitcomp.loaders import nist
from kitcomp.loaders import vocab as v
from kitcomp.loaders.actions import read_domain
from kitcomp.loaders.fmea import read_failure_modes
from kitcomp.loaders.graph import Graph, Lit, merge
from kitcomp.loaders.imports import follow_imports
from kitcomp.loaders.instances import read_problem
from kitcomp.loaders.nist.cell import read_geometry_cell
from kitcomp.loaders.registry import read_graph
from kitcomp.loaders.schema import Schema, read_schema
from kitcomp.loaders.spatial import read_spatial
from kitcomp.model import Compiled, Domain
from kitcomp.model.derivation import GeometryCell
from kitcomp.model.knowledge import Knowledge
from kitcomp.resources import default_ontologies

__all__ = ["find_cell_files", "load_cell", "load_cell_and_knowledge", "load_cell_parts",
           "load_knowledge", "read_graph"]

INSTANCE_SUFFIXES = (".owl", ".rdf", ".owx", ".ofn", ".ttl", ".nt", ".xml")
DEFAULT_DOMAIN = "kitting-domain"
DEFAULT_PROBLEM = "kitting-problem"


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


def load_cell(
    cell: str | Path | None,
    ontologies: Sequence[str | Path],
    init: str | Path | None,
    goal: str | Path | None,
) -> Compiled:
    """Read the ontologies and the init and goal files of a cell into a domain and a problem."""
    return load_cell_and_knowledge(cell, ontologies, init, goal)[0]


def load_cell_and_knowledge(
    cell: str | Path | None,
    ontologies: Sequence[str | Path],
    init: str | Path | None,
    goal: str | Path | None,
) -> tuple[Compiled, Knowledge]:
    """`load_cell`, and the ontologies' knowledge (spatial formulas, class tree) with it."""
    knowledge, cell_read = load_cell_parts(cell, ontologies, init, goal)
    if not isinstance(cell_read, Compiled):
        raise ModelError("in NIST's SOAP dialect the problem is derived from the init and goal "
                         "files' geometry: load with kitcomp.load or "
                         "kitcomp.perception.observe.load_cell", cell_read.init.source)
    return cell_read, knowledge


def load_cell_parts(
    cell: str | Path | None,
    ontologies: Sequence[str | Path],
    init: str | Path | None,
    goal: str | Path | None,
) -> tuple[Knowledge, Compiled | GeometryCell]:
    """The ontologies' knowledge, and the cell: compiled (kitcomp's dialect, whose init and goal
    files state the facts), or its geometry and data to derive the problem from (NIST's)."""
    init_path, goal_path = _instance_paths(cell, init, goal)
    schema, domain = _read_ontologies(ontologies)
    knowledge = _knowledge(schema, domain)
    if schema.dialect == "nist":
        return knowledge, read_geometry_cell(init_path, goal_path, knowledge.class_names())
    init_graph = read_graph(init_path, "i.")
    goal_graph = read_graph(goal_path, "g.")
    problem = read_problem(schema, domain, init_graph, goal_graph,
                           _label([init_graph], DEFAULT_PROBLEM, None))
    return knowledge, Compiled(domain, problem)


def _read_ontologies(ontologies: Sequence[str | Path]) -> tuple[Schema, Domain]:
    given = [Path(p) for p in ontologies] or default_ontologies()
    number = itertools.count()  # each file's blank nodes its own, whatever the file is named
    files = follow_imports([(p, read_graph(p, f"o{next(number)}.")) for p in given],
                           lambda p: read_graph(p, f"o{next(number)}."))
    onto_paths = [p for p, _ in files]
    onto_graphs = [g for _, g in files]
    graph = merge(onto_graphs, ", ".join(str(p) for p in onto_paths))
    if nist.dialect_of(graph) == "nist":
        schema = read_schema(graph, nist.KITTING_ROOTS, "nist")
        return schema, nist.read_domain(schema)
    schema = read_schema(graph)
    return schema, read_domain(schema, _label(onto_graphs, DEFAULT_DOMAIN, v.ACTION))


def load_knowledge(ontologies: Sequence[str | Path] = ()) -> Knowledge:
    """The domain, the spatial formulas and the Kitting class tree of the ontologies."""
    return _knowledge(*_read_ontologies(ontologies))


def _knowledge(schema: Schema, domain: Domain) -> Knowledge:
    classes = sorted((schema.kitting_class(c) for c in schema.kitting), key=lambda c: c.name)
    if schema.dialect == "nist":
        return Knowledge(domain, nist.read_spatial(schema, domain), tuple(classes),
                         dialect="nist")
    return Knowledge(domain, read_spatial(schema), tuple(classes),
                     read_failure_modes(schema, domain))


def _instance_paths(
    cell: str | Path | None, init: str | Path | None, goal: str | Path | None
) -> tuple[Path, Path]:
    found_init, found_goal = (None, None)
    if cell is not None:
        found_init, found_goal = find_cell_files(Path(cell))
    init_path = Path(init) if init is not None else found_init
    goal_path = Path(goal) if goal is not None else found_goal
    if init_path is None or goal_path is None:
        missing = "init" if init_path is None else "goal"
        raise LoadError(f"no {missing} file: give a cell folder or --{missing} FILE")
    return init_path, goal_path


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
