"""The floor plan of a generated kitting workstation: every object's place and shape, sized to fit.

* the work table, at the world origin, as large as a kit tray needs;
* the tool-changing station at the table's -x end, a holder on its top for each gripper, each
  gripper in its holder;
* at the +x end, the empty kit-tray supply (a box holding every kit tray side by side, each kit
  posed on its tray) and the finished-kit receiver (a box with room for every kit);
* behind the table (+y), a parts table with the parts trays in rows on it, each part in a slot
  of a grid in its tray;
* the robot above everything.

Lengths are metres; a box's origin is the middle of its bottom face (NIST's convention), so an
object resting on another is posed at the other's height.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

Vec3 = tuple[float, float, float]

#: A part's box, and the pitch of the slots that hold parts in trays and kits.
PART = (0.04, 0.04, 0.02)
PITCH = 0.05
#: The margin around a grid of slots, and between objects set side by side.
MARGIN = 0.01
SPACING = 0.3
TRAY_HEIGHT = 0.05
BOX_HEIGHT = 0.2
TABLE = (1.0, 0.8, 0.75)
PARTS_TABLE_HEIGHT = 0.7
#: Parts trays in one row on the parts table, at most this long (metres) before a new row.
ROW_LENGTH = 3.0
STATION = (0.5, 0.3, 0.8)
HOLDER = (0.12, 0.12, 0.1)
PART_GRIPPER = (0.06, 0.08)  # a cylinder: diameter, height
TRAY_GRIPPER = (0.1, 0.08, 0.08)
ROBOT = (0.12, 0.12, 0.2)


@dataclass(frozen=True)
class Placed:
    """One object: its class, the object its pose is relative to ("" for the workstation), the
    point of its origin there, its own shape ("box" or "cylinder" sizes) unless its SKU or a
    component gives it one, and a description."""

    name: str
    cls: str
    ref: str
    point: Vec3
    box: Vec3 | None = None
    cylinder: tuple[float, float] | None = None
    open_top: bool = False
    comment: str = ""


@dataclass(frozen=True)
class Grid:
    """Slots in rows: `columns` along x and `rows` along y, PITCH apart, inside a margin."""

    count: int
    columns: int = field(init=False)
    rows: int = field(init=False)

    def __post_init__(self) -> None:
        columns = max(1, math.ceil(math.sqrt(self.count)))
        object.__setattr__(self, "columns", columns)
        object.__setattr__(self, "rows", max(1, math.ceil(self.count / columns)))

    @property
    def size(self) -> tuple[float, float]:
        """The length and width of a tray holding the grid."""
        return (self.columns * PITCH + 2 * MARGIN, self.rows * PITCH + 2 * MARGIN)

    def point(self, i: int) -> Vec3:
        """The i-th slot, relative to the tray's origin (the middle of its floor)."""
        length, width = self.size
        column, row = i % self.columns, i // self.columns
        return (-length / 2 + MARGIN + PITCH * (column + 0.5),
                -width / 2 + MARGIN + PITCH * (row + 0.5), 0.0)


@dataclass
class Layout:
    """Every placed object of a generated cell, and the kit design's slots."""

    objects: list[Placed] = field(default_factory=list)
    #: (part type, slot point relative to the kit tray), in kit design order.
    slots: list[tuple[str, Vec3]] = field(default_factory=list)
    kit_tray: Vec3 = (0.0, 0.0, 0.0)
    parts_trays: dict[str, Vec3] = field(default_factory=dict)

    def add(self, *placed: Placed) -> None:
        self.objects.extend(placed)


def _boxes(count: int, item: tuple[float, float]) -> tuple[Grid, Vec3]:
    """A grid of `count` items of size `item` side by side, and the box that holds it."""
    grid = Grid(count)
    return grid, (grid.columns * (item[0] + 2 * MARGIN) + 2 * MARGIN,
                  grid.rows * (item[1] + 2 * MARGIN) + 2 * MARGIN, BOX_HEIGHT)


def _in_box(grid: Grid, box: Vec3, item: tuple[float, float], i: int) -> Vec3:
    column, row = i % grid.columns, i // grid.columns
    return (-box[0] / 2 + 2 * MARGIN + (item[0] + 2 * MARGIN) * column + item[0] / 2,
            -box[1] / 2 + 2 * MARGIN + (item[1] + 2 * MARGIN) * row + item[1] / 2, 0.0)


def lay_out(per_kit: tuple[tuple[str, int], ...], kit_names: list[str],
            stock: dict[str, int]) -> Layout:
    """The workstation of a cell with kits of `per_kit` parts (type, count), the kits named, and
    `stock` parts of each type in its tray."""
    out = Layout()
    design = Grid(sum(n for _, n in per_kit))
    kit = (*design.size, TRAY_HEIGHT)
    out.kit_tray = kit
    i = 0
    for letter, n in per_kit:
        for _ in range(n):
            out.slots.append((letter, design.point(i)))
            i += 1
    table = (max(TABLE[0], kit[0] + 0.2), max(TABLE[1], kit[1] + 0.2), TABLE[2])
    out.add(Placed("work_table_1", "WorkTable", "", (0.0, 0.0, 0.0), box=table,
                   comment="Where kits are built."))
    _station(out, table)
    far = _kit_boxes(out, table, kit, kit_names)
    top = _parts(out, max(table[1] / 2, far), per_kit, stock)
    out.add(Placed("robot_1", "Robot", "", (0.0, 0.0, max(top, table[2]) + 0.5), box=ROBOT,
                   comment="The kitting robot, parked above the cell."))
    return out


def _station(out: Layout, table: Vec3) -> None:
    x = -table[0] / 2 - SPACING - STATION[0] / 2
    out.add(Placed("changing_station_1", "EndEffectorChangingStation", "", (x, 0.0, 0.0),
                   box=STATION, comment="Where the robot changes grippers."))
    for tool, cls, dx in (("part_gripper", "VacuumEffectorSingleCup", -0.1),
                          ("tray_gripper", "VacuumEffectorMultiCup", 0.1)):
        holder = f"{tool}_holder"
        out.add(Placed(holder, "EndEffectorHolder", "changing_station_1", (dx, 0.0, STATION[2]),
                       box=HOLDER, open_top=True))
        if tool == "part_gripper":
            out.add(Placed(tool, cls, holder, (0.0, 0.0, 0.0), cylinder=PART_GRIPPER))
        else:
            out.add(Placed(tool, cls, holder, (0.0, 0.0, 0.0), box=TRAY_GRIPPER))


def _kit_boxes(out: Layout, table: Vec3, kit: Vec3, kit_names: list[str]) -> float:
    """The supply (in front, -y) and the receiver (behind, +y) beside the table; how far the
    receiver reaches along +y."""
    grid, box = _boxes(len(kit_names), kit[:2])
    x = table[0] / 2 + SPACING + box[0] / 2
    out.add(Placed("empty_kit_tray_supply", "LargeBoxWithEmptyKitTrays", "",
                   (x, -box[1] / 2 - SPACING / 2, 0.0), box=box, open_top=True,
                   comment="The empty kit trays, side by side."),
            Placed("finished_kit_receiver", "LargeBoxWithKits", "",
                   (x, box[1] / 2 + SPACING / 2, 0.0), box=box, open_top=True,
                   comment="Where finished kits go."))
    for i, name in enumerate(kit_names, start=1):
        tray = f"kit_tray_{i}"
        out.add(Placed(tray, "KitTray", "empty_kit_tray_supply", _in_box(grid, box, kit[:2],
                                                                          i - 1)),
                Placed(name, "Kit", tray, (0.0, 0.0, 0.0)))
    return box[1] + SPACING / 2


def _parts(out: Layout, behind: float, per_kit: tuple[tuple[str, int], ...],
           stock: dict[str, int]) -> float:
    """The parts table (beyond `behind` along +y), its trays in rows and their parts; the
    height of the tallest."""
    sizes = {letter: Grid(stock[letter]).size for letter, _ in per_kit}
    rows: list[list[str]] = [[]]
    for letter, _ in per_kit:
        length = sum(sizes[t][0] + SPACING / 3 for t in rows[-1]) + sizes[letter][0]
        if rows[-1] and length > ROW_LENGTH:
            rows.append([])
        rows[-1].append(letter)
    row_length = max(sum(sizes[t][0] for t in row) + SPACING / 3 * (len(row) + 1)
                     for row in rows)
    row_width = [max(sizes[t][1] for t in row) for row in rows]
    stand = (row_length, sum(row_width) + SPACING / 3 * (len(rows) + 1), PARTS_TABLE_HEIGHT)
    y0 = behind + SPACING + stand[1] / 2
    out.add(Placed("parts_table", "BoxyObject", "", (0.0, y0, 0.0), box=stand,
                   comment="The table the parts trays stand on."))
    y = -stand[1] / 2 + SPACING / 3
    for row, width in zip(rows, row_width, strict=True):
        x = -stand[0] / 2 + SPACING / 3
        for letter in row:
            length, tray_width = sizes[letter]
            tray = f"part_{letter}_tray"
            out.parts_trays[letter] = (length, tray_width, TRAY_HEIGHT)
            out.add(Placed(tray, "PartsTray", "parts_table",
                           (x + length / 2, y + width / 2, stand[2])))
            grid = Grid(stock[letter])
            for n in range(stock[letter]):
                out.add(Placed(f"part_{letter}_{n + 1}", "Part", tray, grid.point(n)))
            x += length + SPACING / 3
        y += width + SPACING / 3
    return stand[2] + TRAY_HEIGHT
