"""A cell's kits, read from what its instance files state (kitcomp.model.derivation.Instances):
kit designs (KitDesign, its KitTraySku and PartRefAndPose slots: a SKU and a pose relative to the
kit tray), the kits (their design and tray), and the SKU of every object. kitcomp's Kitting
ontology and NIST's name these properties alike (a kit's tray is hasKit_Tray in kitcomp's,
hasKit_KitTray in NIST's); lengths are in the file's LengthUnit, read here in metres.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence

from kitcomp.errors import ModelError
from kitcomp.loaders.units import LENGTH_UNITS
from kitcomp.model.cell import KitDesign, KitOrder, Kitting, Slot
from kitcomp.model.derivation import Instances
from kitcomp.model.scene import Matrix4, Scene, SceneObject, Vec3

DESIGN_CLASS = "KitDesign"
DESIGN_SLOT = "hasKitDesign_PartRefAndPose"
DESIGN_TRAY_SKU = "hasKitDesign_KitTraySku"
SLOT_SKU = "hasPartRefAndPose_Sku"
SLOT_POSE = {"point": "hasPartRefAndPose_Point", "x_axis": "hasPartRefAndPose_XAxis",
             "z_axis": "hasPartRefAndPose_ZAxis"}
COMPONENTS = {"point": ("hasPoint_X", "hasPoint_Y", "hasPoint_Z"),
              "x_axis": ("hasVector_I", "hasVector_J", "hasVector_K"),
              "z_axis": ("hasVector_I", "hasVector_J", "hasVector_K")}
KIT_DESIGN = "hasKit_Design"
KIT_TRAY = ("hasKit_Tray", "hasKit_KitTray")
OBJECT_SKU = "hasSkuObject_Sku"
LENGTH_UNIT = "hasKittingWorkstation_LengthUnit"


class _Links:
    """The links of one or more instance files, by property and subject."""

    def __init__(self, files: Sequence[Instances]) -> None:
        self.values: defaultdict[tuple[str, str], list[str]] = defaultdict(list)
        self.classes: defaultdict[str, set[str]] = defaultdict(set)
        for facts in files:
            for prop, subject, obj in facts.links:
                self.values[(prop, subject)].append(obj)
            for name, cls in facts.classes:
                self.classes[cls].add(name)
        self.source = ", ".join(f.source for f in files)

    def one(self, prop: str, subject: str) -> str | None:
        found = sorted(set(self.values.get((prop, subject), [])))
        if len(found) > 1:
            raise ModelError(f"{subject} has {len(found)} values of {prop} ({', '.join(found)}); "
                             "one is needed", self.source)
        return found[0] if found else None

    def all(self, prop: str, subject: str) -> list[str]:
        return sorted(set(self.values.get((prop, subject), [])))

    def subjects(self, prop: str) -> list[str]:
        return sorted({s for p, s in self.values if p == prop})


def read_kitting(init: Instances, goal: Instances) -> Kitting:
    """The designs, kits and SKUs both files state (a kit may be only in the goal file)."""
    links = _Links([init, goal])
    scale = _scale(links)
    designs = tuple(_design(links, d, scale) for d in sorted(
        links.classes.get(DESIGN_CLASS, set()) | set(links.subjects(DESIGN_SLOT))))
    kits = []
    for kit in links.subjects(KIT_DESIGN):
        design = links.one(KIT_DESIGN, kit) or ""
        tray = next((t for p in KIT_TRAY if (t := links.one(p, kit)) is not None), "")
        kits.append(KitOrder(kit, design, tray))
    skus = tuple((o, s) for o in links.subjects(OBJECT_SKU)
                 if (s := links.one(OBJECT_SKU, o)) is not None)
    return Kitting(designs, tuple(kits), skus)


def _scale(links: _Links) -> float:
    units = {u for (p, _), us in links.values.items() if p == LENGTH_UNIT for u in us}
    if len(units) > 1:
        raise ModelError(f"the files give {len(units)} LengthUnits ({', '.join(sorted(units))})",
                         links.source)
    unit = next(iter(units), "meter")
    scale = LENGTH_UNITS.get(unit.lower())
    if scale is None:
        raise ModelError(f"LengthUnit {unit!r} is not one of {', '.join(sorted(LENGTH_UNITS))}",
                         links.source)
    return scale


def _design(links: _Links, name: str, scale: float) -> KitDesign:
    slots = []
    for slot in links.all(DESIGN_SLOT, name):
        sku = links.one(SLOT_SKU, slot)
        if sku is None:
            raise ModelError(f"slot {slot} of kit design {name} names no SKU ({SLOT_SKU})",
                             links.source)
        pose = {key: _vector(links, slot, prop, key) for key, prop in SLOT_POSE.items()}
        point = pose["point"] or (0.0, 0.0, 0.0)
        slots.append(Slot(slot, sku, (point[0] * scale, point[1] * scale, point[2] * scale),
                          pose["x_axis"] or (1.0, 0.0, 0.0), pose["z_axis"] or (0.0, 0.0, 1.0)))
    return KitDesign(name, links.one(DESIGN_TRAY_SKU, name) or "", tuple(slots))


def _vector(links: _Links, slot: str, prop: str,
            key: str) -> tuple[float, float, float] | None:
    node = links.one(prop, slot)
    if node is None:
        return None
    values = []
    for component in COMPONENTS[key]:
        text = links.one(component, node)
        try:
            value = float(text) if text is not None else None
        except ValueError:
            value = None
        if value is None or value != value or abs(value) == float("inf"):
            raise ModelError(f"slot {slot}: {component} of {node} is {text!r}, not a number",
                             links.source)
        values.append(value)
    return (values[0], values[1], values[2])


def _apply(m: Matrix4, p: Vec3) -> Vec3:
    return (m[0][0] * p[0] + m[0][1] * p[1] + m[0][2] * p[2] + m[0][3],
            m[1][0] * p[0] + m[1][1] * p[1] + m[1][2] * p[2] + m[1][3],
            m[2][0] * p[0] + m[2][1] * p[1] + m[2][2] * p[2] + m[2][3])


def _rotation(x_axis: Vec3, z_axis: Vec3) -> tuple[Vec3, Vec3, Vec3]:
    """The rows of the rotation whose columns are X, Y = Z x X and Z."""
    y = (z_axis[1] * x_axis[2] - z_axis[2] * x_axis[1], z_axis[2] * x_axis[0] - z_axis[0] *
         x_axis[2], z_axis[0] * x_axis[1] - z_axis[1] * x_axis[0])
    return ((x_axis[0], y[0], z_axis[0]), (x_axis[1], y[1], z_axis[1]),
            (x_axis[2], y[2], z_axis[2]))


def _extents(rows: Sequence[Sequence[float]], size: Vec3) -> Vec3:
    """The axis-aligned extents of a box of `size` turned by the rotation `rows`."""
    out = [sum(abs(r[k]) * size[k] for k in range(3)) for r in rows]
    return (out[0], out[1], out[2])


def _local_size(o: SceneObject) -> Vec3:
    """An object's own size, from its world bounds and its rotation (exact for the quarter
    turns kitting poses use)."""
    world = (o.hi[0] - o.lo[0], o.hi[1] - o.lo[1], o.hi[2] - o.lo[2])
    m = o.transform
    columns = [(abs(m[0][k]), abs(m[1][k]), abs(m[2][k])) for k in range(3)]
    return _extents(columns, world)


def check_kitting(kitting: Kitting, scene: Scene) -> None:
    """A kit design that cannot be built in this geometry is refused (ModelError): a slot whose
    part would not lie in its kit's tray, two slots of a design at one place, or two objects of
    the scene posed in one slot."""
    sizes: dict[str, Vec3] = {}
    for o in scene.objects:
        sku = kitting.sku_of(o.name)
        if sku is not None and sku not in sizes:
            sizes[sku] = _local_size(o)
    tol = scene.tolerance
    for order in kitting.kits:
        design = kitting.design_of(order.kit)
        if design is None or not order.tray or not scene.has(order.tray):
            continue
        tray = scene.get(order.tray)
        places: list[tuple[str, Vec3]] = []
        cells: dict[tuple[int, int], str] = {}
        for slot in design.slots:
            at = _apply(tray.transform, slot.point)
            turn = [[sum(r[i] * s[i][k] for i in range(3)) for k in range(3)]
                    for r in _rows(tray.transform)
                    for s in [_rotation(slot.x_axis, slot.z_axis)]]
            half = tuple(e / 2.0 for e in _extents(turn, sizes.get(slot.sku, (0.0, 0.0, 0.0))))
            for k, axis in enumerate("xy"):
                if at[k] - half[k] < tray.lo[k] - tol or at[k] + half[k] > tray.hi[k] + tol:
                    raise ModelError(
                        f"slot {slot.name} of kit design {design.name} lies outside kit tray "
                        f"{order.tray} (along {axis}, its part spans {at[k] - half[k]:.4f} to "
                        f"{at[k] + half[k]:.4f} m; the tray {tray.lo[k]:.4f} to "
                        f"{tray.hi[k]:.4f} m)", scene.source)
            other = _near(cells, at, tol)
            if other is not None:
                raise ModelError(f"slots {other} and {slot.name} of kit design "
                                 f"{design.name} are at one place", scene.source)
            cells[_cell(at, tol)] = slot.name
            places.append((slot.name, at))
        _one_per_slot(scene, order.kit, order.tray, cells, tol)


def _rows(m: Matrix4) -> tuple[Vec3, Vec3, Vec3]:
    return ((m[0][0], m[0][1], m[0][2]), (m[1][0], m[1][1], m[1][2]),
            (m[2][0], m[2][1], m[2][2]))


def _cell(at: Sequence[float], tol: float) -> tuple[int, int]:
    step = max(tol, 1e-9)
    return (round(at[0] / step), round(at[1] / step))


def _near(cells: dict[tuple[int, int], str], at: Sequence[float], tol: float) -> str | None:
    """The slot within `tol` of `at` (x and y), if one is in `cells`."""
    x, y = _cell(at, tol)
    return next((cells[(x + i, y + j)] for i in (-1, 0, 1) for j in (-1, 0, 1)
                 if (x + i, y + j) in cells), None)


def _one_per_slot(scene: Scene, kit: str, tray: str, cells: dict[tuple[int, int], str],
                  tol: float) -> None:
    taken: dict[str, str] = {}
    for o in scene.objects:
        if o.ref not in (kit, tray) or o.name in (kit, tray):
            continue
        slot = _near(cells, o.point, tol)
        if slot is None:
            continue
        if slot in taken:
            raise ModelError(f"two objects in one slot: {taken[slot]} and {o.name} are both at "
                             f"slot {slot} of kit {kit}", scene.source)
        taken[slot] = o.name
