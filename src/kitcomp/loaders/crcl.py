"""CRCL programs (NIST's Canonical Robot Command Language) read back into robot commands.

The file is read as every kitcomp XML file is (bounded size, no DTD, no entities, no network,
bounded depth: `kitcomp.loaders.xml.parse_xml`), then command by command: a CRCLProgram is
InitCanon, MiddleCommands, EndCanon, each with a CommandID. The commands `kitcomp commands`
writes are read (MoveTo, SetEndEffector, Open/CloseToolChanger, Message, SetLengthUnits); a
MoveThroughTo becomes a MoveTo per waypoint; settings the twin has its own values for (speeds,
accelerations, tolerances) are passed over. Points are turned into metres from the program's
length unit. A Message starts a plan step (kitcomp writes the step as its text): every command
after the n-th Message carries step n. Errors are one LoadError naming the file, line and element.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from kitcomp.errors import LoadError
from kitcomp.loaders.sniff import read_text
from kitcomp.loaders.xml import XSI_TYPE, children, local_name, parse_xml, text_of
from kitcomp.model.commands import KINDS, Command, ToolPose

#: CRCL programs larger than this are refused before being read (bytes).
MAX_PROGRAM_BYTES = 64 * 1024 * 1024
#: CRCL's length units, in metres.
UNITS = {"meter": 1.0, "millimeter": 0.001, "inch": 0.0254}
#: Commands that only set what the twin has its own settings for.
PASSED_OVER = frozenset({
    "SetTransSpeed", "SetTransAccel", "SetRotSpeed", "SetRotAccel", "SetEndPoseTolerance",
    "SetIntermediatePoseTolerance", "SetAngleUnits", "SetForceUnits", "SetTorqueUnits",
    "ConfigureJointReports", "SetEndEffectorParameters", "SetMotionCoordination"})
#: How far an axis may be from unit length (CRCL asks for unit vectors).
AXIS_TOLERANCE = 1e-3


def read_program(path: str | Path, max_bytes: int = MAX_PROGRAM_BYTES) -> tuple[Command, ...]:
    """The commands of the CRCL program in file `path` (see the module docstring)."""
    p = Path(path)
    return parse_program(read_text(p, max_bytes), p)


def parse_program(data: bytes, path: Path) -> tuple[Command, ...]:
    """The commands of CRCL program text `data` (from file `path`, named in errors)."""
    return _Reader(path).program(parse_xml(data, path))


class _Reader:
    def __init__(self, path: Path) -> None:
        self.path, self.scale, self.step = path, 1.0, 0

    def fail(self, element: Any, what: str) -> LoadError:
        return LoadError(f"line {element.sourceline}: <{local_name(element)}>: {what}",
                         str(self.path))

    def program(self, root: Any) -> tuple[Command, ...]:
        if local_name(root) != "CRCLProgram":
            raise self.fail(root, "not a CRCL program (its root element is CRCLProgram)")
        items = list(children(root))
        if not items or local_name(items[0]) != "InitCanon":
            raise self.fail(items[0] if items else root, "a CRCL program starts with InitCanon")
        if local_name(items[-1]) != "EndCanon" or len(items) < 2:
            raise self.fail(items[-1], "a CRCL program ends with EndCanon")
        out: list[Command] = []
        for element in items:
            self.command_id(element)
            name = local_name(element)
            if name in ("InitCanon", "EndCanon"):
                out.append(Command(name))
            elif name == "MiddleCommand":
                out += self.middle(element)
            else:
                raise self.fail(element, "expected a MiddleCommand between InitCanon and "
                                "EndCanon")
        if sum(1 for e in items if local_name(e) in ("InitCanon", "EndCanon")) != 2:
            raise self.fail(root, "a CRCL program has one InitCanon and one EndCanon")
        return tuple(out)

    def child(self, element: Any, name: str) -> Any:
        found = next((c for c in children(element) if local_name(c) == name), None)
        if found is None:
            raise self.fail(element, f"has no <{name}>")
        return found

    def number(self, element: Any, name: str) -> float:
        node = self.child(element, name)
        try:
            value = float(text_of(node))
        except ValueError:
            raise self.fail(node, f"{text_of(node)!r} is not a number") from None
        if not math.isfinite(value):
            raise self.fail(node, f"{text_of(node)} is not a finite number")
        return value

    def command_id(self, element: Any) -> None:
        node = self.child(element, "CommandID")
        if not text_of(node).isdigit():
            raise self.fail(node, f"{text_of(node)!r} is not a command ID (a whole number)")

    def middle(self, element: Any) -> list[Command]:
        kind = str(element.get(XSI_TYPE, "")).rpartition(":")[2].removesuffix("Type")
        if kind in PASSED_OVER:
            return []
        if kind == "MoveThroughTo":
            straight = self.flag(element, "MoveStraight")
            points = [c for c in children(element) if local_name(c) == "Waypoint"]
            if not points:
                raise self.fail(element, "a MoveThroughTo has at least one <Waypoint>")
            return [Command("MoveTo", self.step, self.pose(p), straight) for p in points]
        if kind not in KINDS or kind in ("InitCanon", "EndCanon"):
            known = ", ".join(k for k in KINDS if k not in ("InitCanon", "EndCanon"))
            raise self.fail(element, f"xsi:type {kind or '(none)'!r}: the commands read are "
                            f"{known}, MoveThroughTo and settings")
        if kind == "Message":
            self.step += 1
            return [Command(kind, self.step, text=text_of(self.child(element, "Message")))]
        if kind == "SetLengthUnits":
            return [self.units(element)]
        if kind == "MoveTo":
            return [Command(kind, self.step, self.pose(self.child(element, "EndPosition")),
                            self.flag(element, "MoveStraight"))]
        if kind == "SetEndEffector":
            setting = self.number(element, "Setting")
            if not 0.0 <= setting <= 1.0:
                raise self.fail(self.child(element, "Setting"), f"{setting:g} is not a "
                                "setting from 0 to 1")
            return [Command(kind, self.step, setting=setting)]
        return [Command(kind, self.step)]

    def flag(self, element: Any, name: str) -> bool:
        node = self.child(element, name)
        if text_of(node) not in ("true", "false", "1", "0"):
            raise self.fail(node, f"{text_of(node)!r} is not true or false")
        return text_of(node) in ("true", "1")

    def units(self, element: Any) -> Command:
        node = self.child(element, "UnitName")
        name = text_of(node)
        if name not in UNITS:
            raise self.fail(node, f"length unit {name!r}: one of {', '.join(UNITS)}")
        self.scale = UNITS[name]
        return Command("SetLengthUnits", self.step, text=name)

    def pose(self, element: Any) -> ToolPose:
        point = self.child(element, "Point")
        x, y, z = (self.number(point, a) * self.scale for a in "XYZ")
        axes = []
        for name in ("XAxis", "ZAxis"):
            node = self.child(element, name)
            vector = tuple(self.number(node, a) for a in "IJK")
            if abs(math.sqrt(sum(v * v for v in vector)) - 1.0) > AXIS_TOLERANCE:
                raise self.fail(node, f"({', '.join(f'{v:g}' for v in vector)}) is not a unit "
                                "vector")
            axes.append(vector)
        dot = sum(a * b for a, b in zip(axes[0], axes[1], strict=True))
        if abs(dot) > AXIS_TOLERANCE:
            raise self.fail(element, "its XAxis and ZAxis are not at right angles")
        return ToolPose((x, y, z), (axes[0][0], axes[0][1], axes[0][2]),
                        (axes[1][0], axes[1][1], axes[1][2]))
