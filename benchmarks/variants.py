"""Variants of the shipped a2b2c1 cell, made as a user makes them: by adding individuals to its
init file (OWL/XML), nothing else. Used by the benchmarks and the tests.

`add_part_type(cell, parts, slots)` adds part type D: its SKU and shape, a parts tray (on the
floor beside the parts stand) holding `parts` parts, and `slots` slots of sku_part_d in the kit
design (the kit's capacity for D is derived from them).
"""

from __future__ import annotations

import shutil
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "a2b2c1"
DECIMAL = "http://www.w3.org/2001/XMLSchema#decimal"
#: Where parts D lie along their tray's length (the tray is 0.3 m long), by count of parts.
PART_SPACING = 0.06
#: Where slots D lie in the kit tray (0.3 x 0.2 m): the first in its free corner, more along
#: its far edge (over other slots: a kit asking that many is one to plan, not to build).
SLOT_SPACING = 0.045


def _owl(*items: str) -> str:
    return "\n".join(f"    {i}" for i in items)


def individual(name: str, cls: str) -> str:
    """An individual of a class of the Kitting ontology."""
    return _owl(f'<Declaration><NamedIndividual abbreviatedIRI="cell:{name}"/></Declaration>',
                f'<ClassAssertion><Class abbreviatedIRI="kit:{cls}"/><NamedIndividual '
                f'abbreviatedIRI="cell:{name}"/></ClassAssertion>')


def link(prop: str, subject: str, obj: str) -> str:
    """An object property assertion of the Kitting ontology."""
    return _owl(f'<ObjectPropertyAssertion><ObjectProperty abbreviatedIRI="kit:{prop}"/>'
                f'<NamedIndividual abbreviatedIRI="cell:{subject}"/><NamedIndividual '
                f'abbreviatedIRI="cell:{obj}"/></ObjectPropertyAssertion>')


def value(prop: str, subject: str, number: float) -> str:
    """A decimal data property assertion of the Kitting ontology."""
    return _owl(f'<DataPropertyAssertion><DataProperty abbreviatedIRI="kit:{prop}"/>'
                f'<NamedIndividual abbreviatedIRI="cell:{subject}"/><Literal datatypeIRI='
                f'"{DECIMAL}">{round(number, 6)}</Literal></DataPropertyAssertion>')


def pose(name: str, ref: str, point: tuple[float, float, float]) -> list[str]:
    """A pose location of `name` relative to `ref`, axes along the reference's."""
    lines = [individual(f"{name}_location", "PoseOnlyLocation"),
             link("hasSolidObject_PrimaryLocation", name, f"{name}_location"),
             link("hasPhysicalLocation_RefObject", f"{name}_location", ref),
             individual(f"{name}_point", "Point"),
             link("hasPoseLocation_Point", f"{name}_location", f"{name}_point")]
    lines += [value(f"hasPoint_{c}", f"{name}_point", v)
              for c, v in zip("XYZ", point, strict=True)]
    for axis, vector in (("XAxis", (1, 0, 0)), ("ZAxis", (0, 0, 1))):
        lines += [individual(f"{name}_{axis}", "Vector"),
                  link(f"hasPoseLocation_{axis}", f"{name}_location", f"{name}_{axis}")]
        lines += [value(f"hasVector_{c}", f"{name}_{axis}", v)
                  for c, v in zip("IJK", vector, strict=True)]
    return lines


def part_type_d(parts: int = 2, slots: int = 1) -> str:
    """The OWL/XML lines of part type D with `parts` parts and `slots` kit design slots."""
    lines = [individual("sku_part_d", "StockKeepingUnit"),
             individual("shape_sku_part_d", "BoxyShape"),
             value("hasBoxyShape_Length", "shape_sku_part_d", 0.04),
             value("hasBoxyShape_Width", "shape_sku_part_d", 0.03),
             value("hasBoxyShape_Height", "shape_sku_part_d", 0.02),
             link("hasStockKeepingUnit_Shape", "sku_part_d", "shape_sku_part_d"),
             link("hasStockKeepingUnit_EndEffectorRef", "sku_part_d", "part_gripper"),
             individual("part_d_tray", "PartsTray"),
             link("hasSkuObject_Sku", "part_d_tray", "sku_parts_tray"),
             link("hasPartsTray_PartSku", "part_d_tray", "sku_part_d"),
             *pose("part_d_tray", "kitting_workstation_1", (0.0, 1.3, 0.0))]
    for n in range(1, parts + 1):
        part = f"part_d_{n}"
        x = (n - (parts + 1) / 2) * PART_SPACING
        lines += [individual(part, "Part"), link("hasSkuObject_Sku", part, "sku_part_d"),
                  *pose(part, "part_d_tray", (x, 0.0, 0.0))]
    for n in range(1, slots + 1):
        slot, point = f"slot_a2b2c1_d_{n}", f"slot_a2b2c1_d_{n}_point"
        lines += [individual(slot, "PartRefAndPose"),
                  link("hasKitDesign_PartRefAndPose", "kit_design_a2b2c1", slot),
                  link("hasPartRefAndPose_Sku", slot, "sku_part_d"),
                  individual(point, "Point"),
                  link("hasPartRefAndPose_Point", slot, point),
                  value("hasPoint_X", point, 0.1 - (n - 1) * SLOT_SPACING),
                  value("hasPoint_Y", point, 0.065), value("hasPoint_Z", point, 0.0)]
    return "\n".join(lines) + "\n"


def with_part_type_d(out: Path, parts: int = 2, slots: int = 1) -> Path:
    """A copy of examples/a2b2c1 in `out` (made) with part type D added to its init file."""
    out.mkdir(parents=True)
    for name in ("init.owl", "goal.owl", "catalog-v001.xml"):
        shutil.copy(EXAMPLE / name, out / name)
    init = out / "init.owl"
    text = init.read_text(encoding="utf-8")
    init.write_text(text.replace("</Ontology>", part_type_d(parts, slots) + "</Ontology>"),
                    encoding="utf-8")
    return out


def state_capacity(init: Path, kit: str, tray: str, count: int) -> None:
    """State by hand, in a generated cell's init file (RDF/XML), that `kit` takes `count` parts
    of `tray`: a statement over what its kit design says (statements win; compile warns)."""
    term = f"init.capacity-kit.{kit}.{tray}"
    stated = (f'  <soap:capacity-kit rdf:about="#{term}">\n'
              f'    <soap:hasFunction_TargetParameter rdf:resource="#{kit}"/>\n'
              f'    <soap:hasFunction_ReferenceParameter rdf:resource="#{tray}"/>\n'
              f'    <soap:hasFunction_Value rdf:datatype="{DECIMAL}">{count}'
              '</soap:hasFunction_Value>\n'
              '  </soap:capacity-kit>\n')
    text = init.read_text(encoding="utf-8")
    init.write_text(text.replace("</rdf:RDF>", stated + "</rdf:RDF>"), encoding="utf-8")
