"""A workcell generator: init and goal instance files (OWL/XML) for a kitting cell of any size.

The files have the form of examples/a2b2c1: the cell's objects as individuals of Kitting classes,
the initial state as predicate and function occurrences, the goal as predicate occurrences and
FunctionBool comparisons (seed section 4.3.2).
"""

from __future__ import annotations

import re
import string
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

from kitcomp.errors import KitcompError
from kitcomp.fileio import write_texts
from kitcomp.loaders.vocab import KIT, SOAP

XSD_DECIMAL = "http://www.w3.org/2001/XMLSchema#decimal"
CELL_BASE = "https://kitcomp.org/cells/"


@dataclass(frozen=True)
class CellSpec:
    """A kitting cell: part types with their count per kit, the number of kits, tray stock.

    Each parts tray holds what all kits need of its part type, or `stock` parts if that is more.
    """

    name: str
    per_kit: tuple[tuple[str, int], ...]
    kits: int = 1
    stock: int = 0

    def __post_init__(self) -> None:
        if self.kits < 1:
            raise KitcompError(f"a cell needs at least one kit, not {self.kits}")
        if not self.per_kit or any(n < 1 for _, n in self.per_kit):
            raise KitcompError("every part type needs at least one part per kit")
        if self.stock < 0:
            raise KitcompError("a parts tray's stock cannot be negative")
        parts = sum(self.tray_stock(n) for _, n in self.per_kit)
        if parts > MAX_PARTS:
            raise KitcompError(f"the cell would hold {parts:,} parts, more than the "
                               f"{MAX_PARTS:,} a generated cell may have (its init file would "
                               "be too large to read)")

    @property
    def design(self) -> str:
        """The kit design's name: part type letters with their counts, as a2b2c1."""
        return "".join(f"{t}{n}" for t, n in self.per_kit)

    def tray_stock(self, count_per_kit: int) -> int:
        """Parts in one parts tray: enough for every kit, or `stock` if that is more."""
        return max(count_per_kit * self.kits, self.stock)

    def kit_names(self) -> list[str]:
        """kit_<design> for one kit; kit_<design>_<i> for several."""
        if self.kits == 1:
            return [f"kit_{self.design}"]
        return [f"kit_{self.design}_{i}" for i in range(1, self.kits + 1)]


def type_letters(count: int) -> list[str]:
    """a, b, ..., z, then aa, ab, ... : one name per part type."""
    letters = string.ascii_lowercase
    names = list(letters)
    for first in letters:
        names += [first + second for second in letters]
    if count > len(names):
        raise KitcompError(f"at most {len(names)} part types, not {count}")
    return names[:count]


#: Most parts a generated cell holds: its init file stays well under the 512 MiB that kitcomp
#: reads (10,000 parts make 29.5 MB in 20 kits, 34.5 MB in 200), and generating it does not
#: exhaust the machine.
MAX_PARTS = 100_000
#: A cell name: it becomes part of IRIs, of the problem's name and of file contents.
CELL_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_-]{0,99}")


def spec_for(part_types: int, parts_per_kit: int, kits: int, name: str = "") -> CellSpec:
    """A cell of `kits` kits, each of `parts_per_kit` parts spread evenly over `part_types`."""
    if part_types < 1 or parts_per_kit < part_types:
        raise KitcompError("need at least one part type and at least one part per type per kit")
    if name and not CELL_NAME.fullmatch(name):
        raise KitcompError(f"--name {name!r}: a cell name is a letter, then letters, digits, _ "
                           "or - (at most 100): it becomes part of IRIs and of the PDDL")
    base, extra = divmod(parts_per_kit, part_types)
    counts = [base + (1 if i < extra else 0) for i in range(part_types)]
    per_kit = tuple(zip(type_letters(part_types), counts, strict=True))
    spec = CellSpec(name or "cell", per_kit, kits)
    return spec if name else CellSpec(f"{spec.design}x{kits}", per_kit, kits)


class _OwlXml:
    """OWL/XML text for one instance file."""

    def __init__(self, ontology_iri: str, cell_ns: str, label: str) -> None:
        self.lines = [
            '<?xml version="1.0" encoding="utf-8"?>',
            '<Ontology xmlns="http://www.w3.org/2002/07/owl#"'
            f" ontologyIRI={quoteattr(ontology_iri)}>",
            f'    <Prefix name="kit" IRI="{KIT}"/>',
            f'    <Prefix name="soap" IRI="{SOAP}"/>',
            f"    <Prefix name=\"cell\" IRI={quoteattr(cell_ns)}/>",
            '    <Prefix name="rdfs" IRI="http://www.w3.org/2000/01/rdf-schema#"/>',
            "    <Import>https://kitcomp.org/ontologies/soap</Import>",
            '    <Annotation><AnnotationProperty abbreviatedIRI="rdfs:label"/>'
            f"<Literal>{label}</Literal></Annotation>",
        ]

    def individual(self, name: str, cls: str, comment: str = "") -> None:
        self.lines.append(
            f'    <Declaration><NamedIndividual abbreviatedIRI="cell:{name}"/></Declaration>')
        self.lines.append(f'    <ClassAssertion><Class abbreviatedIRI="{cls}"/>'
                          f'<NamedIndividual abbreviatedIRI="cell:{name}"/></ClassAssertion>')
        if comment:
            self.lines.append(
                '    <AnnotationAssertion><AnnotationProperty abbreviatedIRI="rdfs:comment"/>'
                f"<AbbreviatedIRI>cell:{name}</AbbreviatedIRI><Literal>{comment}</Literal>"
                "</AnnotationAssertion>")

    def link(self, prop: str, subject: str, obj: str) -> None:
        self.lines.append(
            f'    <ObjectPropertyAssertion><ObjectProperty abbreviatedIRI="{prop}"/>'
            f'<NamedIndividual abbreviatedIRI="cell:{subject}"/>'
            f'<NamedIndividual abbreviatedIRI="cell:{obj}"/></ObjectPropertyAssertion>')

    def value(self, prop: str, subject: str, literal: str, datatype: str = "") -> None:
        dt = f" datatypeIRI={quoteattr(datatype)}" if datatype else ""
        self.lines.append(
            f'    <DataPropertyAssertion><DataProperty abbreviatedIRI="{prop}"/>'
            f'<NamedIndividual abbreviatedIRI="cell:{subject}"/>'
            f"<Literal{dt}>{literal}</Literal></DataPropertyAssertion>")

    def predicate(self, prefix: str, kind: str, *args: str) -> str:
        name = ".".join((prefix, kind, *args))
        self.individual(name, f"soap:{kind}")
        for prop, arg in zip(("Target", "Reference"), args, strict=False):
            self.link(f"soap:hasPredicate_{prop}Parameter", name, arg)
        return name

    def function(self, prefix: str, kind: str, *args: str) -> str:
        name = ".".join((prefix, kind, *args))
        self.individual(name, f"soap:{kind}")
        for prop, arg in zip(("Target", "Reference"), args, strict=False):
            self.link(f"soap:hasFunction_{prop}Parameter", name, arg)
        return name

    def text(self) -> str:
        return "\n".join([*self.lines, "</Ontology>", ""])


def _objects(doc: _OwlXml, spec: CellSpec) -> None:
    doc.individual("robot_1", "kit:Robot", "The kitting robot.")
    doc.individual("work_table_1", "kit:WorkTable", "Where kits are built.")
    doc.individual("changing_station_1", "kit:EndEffectorChangingStation")
    for tool, cls in (("part_gripper", "kit:VacuumEffectorSingleCup"),
                      ("tray_gripper", "kit:VacuumEffectorMultiCup")):
        doc.individual(tool, cls)
        doc.individual(f"{tool}_holder", "kit:EndEffectorHolder")
        doc.link("kit:hasEndEffectorHolder_EndEffector", f"{tool}_holder", tool)
        doc.link("kit:hasEndEffectorChangingStation_EndEffectorHolder", "changing_station_1",
                 f"{tool}_holder")
    doc.individual("empty_kit_tray_supply", "kit:LargeBoxWithEmptyKitTrays")
    doc.individual("finished_kit_receiver", "kit:LargeBoxWithKits")
    doc.individual("sku_kit_tray", "kit:StockKeepingUnit")
    doc.individual(f"kit_design_{spec.design}", "kit:KitDesign")
    doc.link("kit:hasKitDesign_KitTraySku", f"kit_design_{spec.design}", "sku_kit_tray")
    for i, kit in enumerate(spec.kit_names(), start=1):
        doc.individual(f"kit_tray_{i}", "kit:KitTray")
        doc.link("kit:hasSkuObject_Sku", f"kit_tray_{i}", "sku_kit_tray")
        doc.link("kit:hasLargeBoxWithEmptyKitTrays_KitTray", "empty_kit_tray_supply",
                 f"kit_tray_{i}")
        doc.individual(kit, "kit:Kit")
        doc.link("kit:hasKit_Tray", kit, f"kit_tray_{i}")
        doc.link("kit:hasKit_Design", kit, f"kit_design_{spec.design}")
    for letter, count in spec.per_kit:
        tray, sku = f"part_{letter}_tray", f"sku_part_{letter}"
        doc.individual(sku, "kit:StockKeepingUnit")
        doc.individual(tray, "kit:PartsTray")
        for n in range(1, spec.tray_stock(count) + 1):
            part = f"part_{letter}_{n}"
            doc.individual(part, "kit:Part")
            doc.link("kit:hasSkuObject_Sku", part, sku)


def _init_facts(doc: _OwlXml, spec: CellSpec) -> None:
    fact = doc.predicate
    fact("init", "robot-with-no-endeffector", "robot_1")
    fact("init", "worktable-empty", "work_table_1")
    fact("init", "part-not-searched")
    fact("init", "lbwekt-not-empty", "empty_kit_tray_supply")
    fact("init", "lbwk-not-full", "finished_kit_receiver")
    for tool in ("part_gripper", "tray_gripper"):
        fact("init", "endeffector-location-endeffectorholder", tool, f"{tool}_holder")
        fact("init", "endeffectorholder-holds-endeffector", f"{tool}_holder", tool)
        fact("init", "endeffectorholder-location-changingstation", f"{tool}_holder",
             "changing_station_1")
    for i, kit in enumerate(spec.kit_names(), start=1):
        fact("init", "kittray-location-lbwekt", f"kit_tray_{i}", "empty_kit_tray_supply")
        fact("init", "endeffector-type-kittray", "tray_gripper", f"kit_tray_{i}")
        fact("init", "endeffector-type-kit", "tray_gripper", kit)
        fact("init", "kit-kittray", kit, f"kit_tray_{i}")
    for letter, count in spec.per_kit:
        tray = f"part_{letter}_tray"
        fact("init", "partstray-not-empty", tray)
        stock = doc.function("init", "quantity-partstray", tray)
        doc.value("soap:hasFunction_Value", stock, str(spec.tray_stock(count)), XSD_DECIMAL)
        for n in range(1, spec.tray_stock(count) + 1):
            part = f"part_{letter}_{n}"
            fact("init", "part-location-partstray", part, tray)
            fact("init", "origin-part", part, tray)
            fact("init", "endeffector-type-part", "part_gripper", part)
        for kit in spec.kit_names():
            for kind, value in (("capacity-kit", count), ("quantity-kit", 0)):
                name = doc.function("init", kind, kit, tray)
                doc.value("soap:hasFunction_Value", name, str(value), XSD_DECIMAL)


def _goal(doc: _OwlXml, spec: CellSpec) -> None:
    for kit in spec.kit_names():
        doc.predicate("goal", "kit-location-lbwk", kit, "finished_kit_receiver")
        for letter, _ in spec.per_kit:
            tray = f"part_{letter}_tray"
            name = f"goal.{kit}.{tray}.complete"
            doc.individual(name, "soap:FunctionBool")
            doc.value("soap:hasFunctionBool_Comparator", name, "=")
            left = doc.function("goal", "quantity-kit", kit, tray)
            right = doc.function("goal", "capacity-kit", kit, tray)
            doc.link("soap:hasFunctionBool_LeftFunction", name, left)
            doc.link("soap:hasFunctionBool_RightFunction", name, right)


def cell_texts(spec: CellSpec, base: str = CELL_BASE) -> dict[str, str]:
    """The init.owl and goal.owl texts of `spec`."""
    cell_iri = f"{base}{spec.name}"
    init = _OwlXml(f"{cell_iri}/init", f"{cell_iri}#", "kitting-problem")
    _objects(init, spec)
    _init_facts(init, spec)
    goal = _OwlXml(f"{cell_iri}/goal", f"{cell_iri}#", "kitting-goal")
    _goal(goal, spec)
    return {"init.owl": init.text(), "goal.owl": goal.text()}


def write_cell(spec: CellSpec, out_dir: Path, base: str = CELL_BASE) -> list[Path]:
    """Write init.owl, goal.owl and Protégé's catalog-v001.xml for `spec` into `out_dir`."""
    from kitcomp.tools.catalog import CATALOG, catalog_text

    texts = cell_texts(spec, base)
    texts[CATALOG] = catalog_text(out_dir)
    return write_texts(out_dir, texts)
