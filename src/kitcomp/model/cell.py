"""A cell: what the ontologies know, the problem its files state or imply, its geometry and its
kits, read once for every command (kitcomp.perception.cell.load_cell builds it).

The kit designs are NIST's KitDesign and PartRefAndPose (kitting.owl declares both): a design
names the stock-keeping unit of its kit tray and, for every part the kit holds, the part's SKU
and its pose relative to the kit tray (a slot). A kit names its design and the tray it is built
on; an object names its SKU.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from kitcomp.model.derivation import Instances, Origin, Rule
from kitcomp.model.knowledge import Dialect, Knowledge
from kitcomp.model.problem import Compiled, Problem
from kitcomp.model.scene import Scene

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Slot:
    """One place of a kit design (a PartRefAndPose): a part of `sku`, posed relative to the kit
    tray at `point` (metres) with its X and Z axes."""

    name: str
    sku: str
    point: Vec3
    x_axis: Vec3 = (1.0, 0.0, 0.0)
    z_axis: Vec3 = (0.0, 0.0, 1.0)


@dataclass(frozen=True)
class KitDesign:
    """A kit design: the SKU of its kit tray ("" when the file names none) and its slots."""

    name: str
    tray_sku: str
    slots: tuple[Slot, ...]

    def skus(self) -> tuple[str, ...]:
        """The SKUs its slots ask for, sorted, each once."""
        return tuple(sorted({s.sku for s in self.slots}))


@dataclass(frozen=True)
class KitOrder:
    """A kit to build: its design and the kit tray it is built on ("" when not named)."""

    kit: str
    design: str
    tray: str = ""


@dataclass(frozen=True)
class Kitting:
    """What a cell's files say about its kits: designs, kits, and the SKU of each object."""

    designs: tuple[KitDesign, ...] = ()
    kits: tuple[KitOrder, ...] = ()
    #: (object, SKU) for every object that names its stock-keeping unit.
    skus: tuple[tuple[str, str], ...] = ()
    _designs: dict[str, KitDesign] = field(init=False, repr=False, compare=False)
    _kits: dict[str, KitOrder] = field(init=False, repr=False, compare=False)
    _skus: dict[str, str] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_designs", {d.name: d for d in self.designs})
        object.__setattr__(self, "_kits", {k.kit: k for k in self.kits})
        object.__setattr__(self, "_skus", dict(self.skus))

    def design_of(self, kit: str) -> KitDesign | None:
        """The design of kit `kit`, if the files name one."""
        order = self._kits.get(kit)
        return self._designs.get(order.design) if order is not None else None

    def kit(self, name: str) -> KitOrder | None:
        """What the files say about kit `name`."""
        return self._kits.get(name)

    def sku_of(self, name: str) -> str | None:
        """The SKU object `name` names, if any."""
        return self._skus.get(name)


@dataclass(frozen=True)
class Provenance:
    """Where a cell came from: its files, and where each derived item of its problem came from."""

    ontologies: tuple[str, ...]
    init: str
    goal: str
    #: The rules file the derivation ran ("" when the files state every fact).
    rules: str = ""
    #: Every derived init fact, value and goal condition, with where it came from.
    origins: tuple[Origin, ...] = ()


@dataclass(frozen=True)
class InstanceFile:
    """One init or goal file as read: what it states, and its geometry (None when it has none)."""

    source: str
    facts: Instances
    scene: Scene | None = None


@dataclass(frozen=True)
class CellFiles:
    """A cell's files as read, before anything is derived: the ontologies' knowledge, the problem
    the init and goal files state (None in NIST's dialect, whose files state no facts), both
    files' facts and geometry, the derivation rules and the kits."""

    knowledge: Knowledge
    stated: Problem | None
    init: InstanceFile
    goal: InstanceFile
    rules: tuple[Rule, ...]
    rules_source: str
    kitting: Kitting
    ontologies: tuple[str, ...] = ()


@dataclass(frozen=True)
class Cell:
    """A cell ready for every command: the knowledge (what the robot can do included), the
    compiled problem, the initial scene (None when the files give no geometry), the kits, and
    where it all came from."""

    knowledge: Knowledge
    compiled: Compiled
    scene: Scene | None
    kitting: Kitting
    provenance: Provenance

    @property
    def dialect(self) -> Dialect:
        """Whose SOAP vocabulary the cell's ontologies use."""
        return self.knowledge.dialect

    @property
    def problem(self) -> Problem:
        """The cell's planning problem."""
        return self.compiled.problem
