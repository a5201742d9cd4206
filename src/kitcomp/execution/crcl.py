"""CRCL program XML (NIST's Canonical Robot Command Language), written with lxml."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from kitcomp.errors import LoadError
from kitcomp.model.commands import Command, ToolPose

XSI = "http://www.w3.org/2001/XMLSchema-instance"


def _number(value: float) -> str:
    text = f"{value:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _pose(parent: object, tag: str, pose: ToolPose) -> None:
    from lxml import etree

    node = etree.SubElement(parent, tag)
    point = etree.SubElement(node, "Point")
    for axis, value in zip("XYZ", pose.point, strict=True):
        etree.SubElement(point, axis).text = _number(value)
    for name, vector in (("XAxis", pose.x_axis), ("ZAxis", pose.z_axis)):
        element = etree.SubElement(node, name)
        for axis, value in zip("IJK", vector, strict=True):
            etree.SubElement(element, axis).text = _number(value)


def _middle(root: object, command: Command, command_id: int) -> None:
    from lxml import etree

    node = etree.SubElement(root, "MiddleCommand", {f"{{{XSI}}}type": f"{command.kind}Type"})
    etree.SubElement(node, "CommandID").text = str(command_id)
    if command.kind == "MoveTo" and command.pose is not None:
        etree.SubElement(node, "MoveStraight").text = "true" if command.straight else "false"
        _pose(node, "EndPosition", command.pose)
    elif command.kind == "SetEndEffector" and command.setting is not None:
        etree.SubElement(node, "Setting").text = _number(command.setting)
    elif command.kind == "Message":
        etree.SubElement(node, "Message").text = command.text
    elif command.kind == "Dwell" and command.seconds is not None:
        etree.SubElement(node, "DwellTime").text = _number(command.seconds)
    elif command.kind == "RunProgram":
        etree.SubElement(node, "ProgramText").text = command.text
    elif command.kind == "SetLengthUnits":
        etree.SubElement(node, "UnitName").text = command.text


def program_xml(commands: Sequence[Command]) -> bytes:
    """The CRCLProgram document: InitCanon, the middle commands, EndCanon; CommandIDs 1, 2, ..."""
    from lxml import etree

    if not commands or commands[0].kind != "InitCanon" or commands[-1].kind != "EndCanon":
        raise ValueError("a CRCL program starts with InitCanon and ends with EndCanon")
    root = etree.Element("CRCLProgram", nsmap={"xsi": XSI})
    for command_id, command in enumerate(commands, start=1):
        if command.kind in ("InitCanon", "EndCanon"):
            node = etree.SubElement(root, command.kind)
            etree.SubElement(node, "CommandID").text = str(command_id)
        else:
            _middle(root, command, command_id)
    return bytes(etree.tostring(root, xml_declaration=True, encoding="UTF-8",
                                pretty_print=True))


def validate_program(xml: bytes, schema: Path) -> list[str]:
    """Errors of `xml` against the CRCL schema file (CRCLProgramInstance.xsd); [] when valid.

    The schema's includes are read from its own folder; nothing is fetched from the network.
    """
    from lxml import etree

    from kitcomp.loaders.xsd import read_schema_file

    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)
    tree = read_schema_file(schema, "XML Schema (give CRCLProgramInstance.xsd)")
    try:
        xsd = etree.XMLSchema(tree)
    except etree.XMLSchemaParseError as e:
        reason = " ".join(str(e).split())[:300]
        raise LoadError(f"cannot read the CRCL schema: {reason}", str(schema)) from None
    doc = etree.fromstring(xml, parser)
    if xsd.validate(doc):
        return []
    return [f"line {e.line}: {e.message}" for e in xsd.error_log]
