"""A workcell generator: init and goal instance files (RDF/XML) for a kitting cell of any size.

The init file is the workstation (kitcomp.tools.layout): every object posed and shaped, the
stock-keeping units with the grippers that handle them, the kit design with a slot for every
part; the facts of the initial state are derived from it when it is loaded (its geometry and
ontologies/kitting.rules), as for examples/a2b2c1. The goal file holds the goal as predicate
occurrences and FunctionBool comparisons (seed section 4.3.2): every kit in the finished-kit
receiver, complete.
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
from kitcomp.tools.layout import PART, Layout, Placed, Vec3, lay_out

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


XSD = "http://www.w3.org/2001/XMLSchema#"
#: The X and Z axes of every pose of a generated cell: the world's (one individual each).
X_AXIS, Z_AXIS = "x_axis", "z_axis"


class _RdfXml:
    """RDF/XML text for one instance file (owlready2 reads it straight, the fastest syntax)."""

    def __init__(self, ontology_iri: str, cell_iri: str, label: str) -> None:
        self.lines = [
            '<?xml version="1.0" encoding="utf-8"?>',
            '<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#"',
            '         xmlns:rdfs="http://www.w3.org/2000/01/rdf-schema#"',
            '         xmlns:owl="http://www.w3.org/2002/07/owl#"',
            f'         xmlns:kit="{KIT}" xmlns:soap="{SOAP}"',
            f"         xml:base={quoteattr(cell_iri)}>",
            f"  <owl:Ontology rdf:about={quoteattr(ontology_iri)}>",
            f"    <rdfs:label>{label}</rdfs:label>",
            '    <owl:imports rdf:resource="https://kitcomp.org/ontologies/soap"/>',
            "  </owl:Ontology>",
        ]

    def individual(self, name: str, cls: str, *body: str, comment: str = "") -> None:
        """An individual of `cls` ("kit:Part") with property elements `body`."""
        note = [f"    <rdfs:comment>{comment}</rdfs:comment>"] if comment else []
        self.lines += [f'  <{cls} rdf:about="#{name}">', *note, *body, f"  </{cls}>"]

    def predicate(self, prefix: str, kind: str, *args: str) -> str:
        name = ".".join((prefix, kind, *args))
        self.individual(name, f"soap:{kind}", *(
            f'    <soap:hasPredicate_{prop}Parameter rdf:resource="#{arg}"/>'
            for prop, arg in zip(("Target", "Reference"), args, strict=False)))
        return name

    def text(self) -> str:
        return "\n".join([*self.lines, "</rdf:RDF>", ""])


def link(prop: str, obj: str, indent: int = 4) -> str:
    """`<prop rdf:resource="#obj"/>`: a link to an individual of the cell."""
    return f'{" " * indent}<{prop} rdf:resource="#{obj}"/>'


def value(prop: str, number: float, indent: int = 4) -> str:
    """`<prop rdf:datatype="xsd:decimal">number</prop>`."""
    text = f"{number:.9f}".rstrip("0").rstrip(".")
    text = "0" if text in ("", "-0") else text
    return f'{" " * indent}<{prop} rdf:datatype="{XSD}decimal">{text}</{prop}>'


def _vector(prop: str, name: str, components: Vec3, names: tuple[str, str, str],
            cls: str, indent: int) -> list[str]:
    pad = " " * indent
    return [f"{pad}<{prop}>", f'{pad}  <kit:{cls} rdf:about="#{name}">',
            *(value(f"kit:has{cls}_{c}", v, indent + 4)
              for c, v in zip(names, components, strict=True)),
            f"{pad}  </kit:{cls}>", f"{pad}</{prop}>"]


def pose(name: str, ref: str, point: Vec3) -> list[str]:
    """`name`'s primary location: a pose relative to `ref`, its axes along the reference's."""
    return ["    <kit:hasSolidObject_PrimaryLocation>",
            f'      <kit:PoseOnlyLocation rdf:about="#{name}_location">',
            link("kit:hasPhysicalLocation_RefObject", ref, 8),
            *_vector("kit:hasPoseLocation_Point", f"{name}_point", point, ("X", "Y", "Z"),
                     "Point", 8),
            link("kit:hasPoseLocation_XAxis", X_AXIS, 8),
            link("kit:hasPoseLocation_ZAxis", Z_AXIS, 8),
            "      </kit:PoseOnlyLocation>", "    </kit:hasSolidObject_PrimaryLocation>"]


def shape(prop: str, name: str, box: Vec3 | None = None,
          cylinder: tuple[float, float] | None = None, open_top: bool = False) -> list[str]:
    """A shape design nested under `prop`: a box (length, width, height) or a cylinder
    (diameter, height)."""
    top = f'        <kit:has{{}}_HasTop rdf:datatype="{XSD}boolean">' \
          f'{"false" if open_top else "true"}</kit:has{{}}_HasTop>'
    if box is not None:
        body = [value(f"kit:hasBoxyShape_{d}", v, 8)
                for d, v in zip(("Length", "Width", "Height"), box, strict=True)]
        cls = "BoxyShape"
    else:
        assert cylinder is not None
        body = [value("kit:hasCylindricalShape_Diameter", cylinder[0], 8),
                value("kit:hasCylindricalShape_Height", cylinder[1], 8)]
        cls = "CylindricalShape"
    return [f"    <{prop}>", f'      <kit:{cls} rdf:about="#{name}">', *body,
            top.format(cls, cls), f"      </kit:{cls}>", f"    </{prop}>"]


def _skus(doc: _RdfXml, spec: CellSpec, layout: Layout) -> None:
    """The stock-keeping units: their shapes and the grippers that handle their objects."""
    doc.individual("sku_kit_tray", "kit:StockKeepingUnit",
                   *shape("kit:hasStockKeepingUnit_Shape", "shape_sku_kit_tray",
                          box=layout.kit_tray, open_top=True),
                   link("kit:hasStockKeepingUnit_EndEffectorRef", "tray_gripper"))
    for letter, _ in spec.per_kit:
        doc.individual(f"sku_part_{letter}", "kit:StockKeepingUnit",
                       *shape("kit:hasStockKeepingUnit_Shape", f"shape_sku_part_{letter}",
                              box=PART),
                       link("kit:hasStockKeepingUnit_EndEffectorRef", "part_gripper"))
        doc.individual(f"sku_part_{letter}_tray", "kit:StockKeepingUnit",
                       *shape("kit:hasStockKeepingUnit_Shape", f"shape_sku_part_{letter}_tray",
                              box=layout.parts_trays[letter], open_top=True))


def _design(doc: _RdfXml, spec: CellSpec, layout: Layout) -> None:
    """The kit design: its tray's SKU and a slot (SKU, pose on the tray) for every part."""
    design = f"kit_design_{spec.design}"
    slots = [f"slot_{spec.design}_{i}" for i in range(1, len(layout.slots) + 1)]
    doc.individual(design, "kit:KitDesign", link("kit:hasKitDesign_KitTraySku", "sku_kit_tray"),
                   *(link("kit:hasKitDesign_PartRefAndPose", s) for s in slots))
    for slot, (letter, point) in zip(slots, layout.slots, strict=True):
        doc.individual(slot, "kit:PartRefAndPose", link("kit:hasPartRefAndPose_Sku",
                                                        f"sku_part_{letter}"),
                       *_vector("kit:hasPartRefAndPose_Point", f"{slot}_point", point,
                                ("X", "Y", "Z"), "Point", 4),
                       link("kit:hasPartRefAndPose_XAxis", X_AXIS),
                       link("kit:hasPartRefAndPose_ZAxis", Z_AXIS))


def _objects(doc: _RdfXml, spec: CellSpec, layout: Layout) -> None:
    """Every object of the workstation, where it is and what shapes it."""
    for axis, components in ((X_AXIS, (1.0, 0.0, 0.0)), (Z_AXIS, (0.0, 0.0, 1.0))):
        doc.individual(axis, "kit:Vector", *(value(f"kit:hasVector_{c}", v) for c, v in zip(
            "IJK", components, strict=True)), comment="A direction the poses share.")
    doc.individual("kitting_workstation_1", "kit:KittingWorkstation",
                   "    <kit:hasKittingWorkstation_LengthUnit>meter"
                   "</kit:hasKittingWorkstation_LengthUnit>",
                   comment="The workstation: the world frame of its objects.")
    holders = {"part_gripper": "part_gripper_holder", "tray_gripper": "tray_gripper_holder"}
    for o in layout.objects:
        body = pose(o.name, o.ref or "kitting_workstation_1", o.point)
        if o.cls in ("WorkTable", "BoxyObject") and o.box is not None:
            body += [value(f"kit:hasBoxyObject_{d}", v)
                     for d, v in zip(("Length", "Width", "Height"), o.box, strict=True)]
        elif o.box is not None or o.cylinder is not None:
            body += shape("kit:hasSolidObject_InternalShape", f"shape_{o.name}", o.box,
                          o.cylinder, o.open_top)
        body += _links(o, spec, holders)
        doc.individual(o.name, f"kit:{o.cls}", *body, comment=o.comment)


def _links(o: Placed, spec: CellSpec, holders: dict[str, str]) -> list[str]:
    """What an object names besides its place: its SKU, its kit's tray and design, the
    gripper a holder holds, the holders a station has."""
    if o.cls == "Part":
        return [link("kit:hasSkuObject_Sku", f"sku_part_{o.name.split('_')[1]}")]
    if o.cls == "PartsTray":
        letter = o.name.split("_")[1]
        return [link("kit:hasSkuObject_Sku", f"sku_part_{letter}_tray"),
                link("kit:hasPartsTray_PartSku", f"sku_part_{letter}")]
    if o.cls == "KitTray":
        return [link("kit:hasSkuObject_Sku", "sku_kit_tray")]
    if o.cls == "Kit":
        return [link("kit:hasKit_Tray", o.ref), link("kit:hasKit_Design",
                                                      f"kit_design_{spec.design}")]
    if o.cls == "EndEffectorHolder":
        tool = next(t for t, h in holders.items() if h == o.name)
        return [link("kit:hasEndEffectorHolder_EndEffector", tool)]
    if o.cls == "EndEffectorChangingStation":
        return [link("kit:hasEndEffectorChangingStation_EndEffectorHolder", h)
                for h in sorted(holders.values())]
    return []


def _goal(doc: _RdfXml, spec: CellSpec) -> None:
    """Every kit in the finished-kit receiver, holding what its design asks for."""
    for kit in spec.kit_names():
        doc.predicate("goal", "kit-location-lbwk", kit, "finished_kit_receiver")
        for letter, _ in spec.per_kit:
            tray = f"part_{letter}_tray"
            left, right = (f"goal.{kind}.{kit}.{tray}" for kind in ("quantity-kit",
                                                                     "capacity-kit"))
            doc.individual(f"goal.{kit}.{tray}.complete", "soap:FunctionBool",
                           "    <soap:hasFunctionBool_Comparator>=</soap:hasFunctionBool_"
                           "Comparator>",
                           link("soap:hasFunctionBool_LeftFunction", left),
                           link("soap:hasFunctionBool_RightFunction", right))
            for name, kind in ((left, "quantity-kit"), (right, "capacity-kit")):
                doc.individual(name, f"soap:{kind}",
                               link("soap:hasFunction_TargetParameter", kit),
                               link("soap:hasFunction_ReferenceParameter", tray))


def cell_texts(spec: CellSpec, base: str = CELL_BASE) -> dict[str, str]:
    """The init.owl and goal.owl texts of `spec`: the workstation (every object posed and
    shaped, the SKUs and the kit design) and the goal."""
    cell_iri = f"{base}{spec.name}"
    layout = lay_out(spec.per_kit, spec.kit_names(),
                     {letter: spec.tray_stock(n) for letter, n in spec.per_kit})
    init = _RdfXml(f"{cell_iri}/init", cell_iri, "kitting-problem")
    _skus(init, spec, layout)
    _design(init, spec, layout)
    _objects(init, spec, layout)
    goal = _RdfXml(f"{cell_iri}/goal", cell_iri, "kitting-goal")
    _goal(goal, spec)
    return {"init.owl": init.text(), "goal.owl": goal.text()}


def write_cell(spec: CellSpec, out_dir: Path, base: str = CELL_BASE) -> list[Path]:
    """Write init.owl, goal.owl and Protégé's catalog-v001.xml for `spec` into `out_dir`."""
    from kitcomp.tools.catalog import CATALOG, catalog_text

    texts = cell_texts(spec, base)
    texts[CATALOG] = catalog_text(out_dir)
    return write_texts(out_dir, texts)
