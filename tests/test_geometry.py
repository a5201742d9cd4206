"""Geometry: poses, shape bounds, and the per-axis RCC8 relations against a scalar reference."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from kitcomp.geometry import (
    CONVERSE,
    IDENTITY,
    RCC8,
    Axis,
    Box,
    Cylinder,
    Direction,
    GeometryError,
    Mesh,
    Pose,
    bounds_arrays,
    compose,
    converse_codes,
    describe,
    direction_1d,
    directions,
    directions_between,
    gap_1d,
    gaps,
    relation_1d,
    relations,
    relations_between,
)
from kitcomp.geometry import rcc8 as rcc8_module

# -- a scalar reference, written from the definitions, independent of the library -----------------


def reference_relation(a0: float, a1: float, b0: float, b1: float, t: float) -> RCC8:
    """The 1-D relation as the rcc8 module docstring defines it, as literally as possible."""
    gap = max(a0, b0) - min(a1, b1)
    d0, d1 = a0 - b0, a1 - b1
    if gap > t:
        return RCC8.DC
    if abs(d0) <= t and abs(d1) <= t:
        return RCC8.EQ
    if gap >= -t:
        return RCC8.EC
    touch = abs(d0) <= t or abs(d1) <= t
    if d0 >= -t and d1 <= t:
        return RCC8.TPP if touch else RCC8.NTPP
    if d0 <= t and d1 >= -t:
        return RCC8.TPPi if touch else RCC8.NTPPi
    return RCC8.PO


def holding(a0: float, a1: float, b0: float, b1: float, t: float) -> list[RCC8]:
    """Every relation whose standalone definition (no precedence order) holds."""
    gap = max(a0, b0) - min(a1, b1)
    d0, d1 = a0 - b0, a1 - b1
    w0, w1 = abs(d0) <= t, abs(d1) <= t
    overlap = gap < -t
    tests = {
        RCC8.DC: gap > t,
        RCC8.EQ: gap <= t and w0 and w1,
        RCC8.EC: -t <= gap <= t and not (w0 and w1),
        RCC8.TPP: overlap and d0 >= -t and d1 <= t and (w0 != w1),
        RCC8.NTPP: overlap and d0 > t and d1 < -t,
        RCC8.TPPi: overlap and d0 <= t and d1 >= -t and (w0 != w1),
        RCC8.NTPPi: overlap and d0 < -t and d1 > t,
        RCC8.PO: overlap and ((d0 < -t and d1 < -t) or (d0 > t and d1 > t)),
    }
    return [r for r, ok in tests.items() if ok]


def reference_direction(a0: float, a1: float, b0: float, b1: float, t: float) -> Direction:
    d = (a0 + a1) / 2.0 - (b0 + b1) / 2.0
    if d > t:
        return Direction.PLUS
    if d < -t:
        return Direction.MINUS
    return Direction.SAME


# -- strategies -----------------------------------------------------------------------------------

# Millimetre grid values hit the boundaries (gap == t, ends equal) that matter most.
grid = st.integers(-300, 300).map(lambda k: k / 1000.0)
free = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False)
coordinate = st.one_of(grid, free)
tolerance = st.sampled_from([0.0, 0.001, 0.005, 0.02, 0.1]) | st.floats(0.0, 0.2)


@st.composite
def interval(draw: st.DrawFn) -> tuple[float, float]:
    a, b = draw(coordinate), draw(coordinate)
    return (a, b) if a <= b else (b, a)


@st.composite
def bounds(draw: st.DrawFn, max_n: int = 10) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    n = draw(st.integers(1, max_n))
    lo = np.empty((n, 3))
    hi = np.empty((n, 3))
    for i in range(n):
        for k in range(3):
            lo[i, k], hi[i, k] = draw(interval())
    return lo, hi


# -- the 1-D relation -----------------------------------------------------------------------------


@given(interval(), interval(), tolerance)
def test_exactly_one_relation_holds(a: tuple[float, float], b: tuple[float, float],
                                    t: float) -> None:
    held = holding(*a, *b, t)
    assert len(held) == 1, (a, b, t, held)
    assert relation_1d(*a, *b, t) == held[0] == reference_relation(*a, *b, t)


@given(interval(), interval(), tolerance)
def test_converse_scalar(a: tuple[float, float], b: tuple[float, float], t: float) -> None:
    assert relation_1d(*b, *a, t) == CONVERSE[relation_1d(*a, *b, t)]
    assert direction_1d(*b, *a, t) == direction_1d(*a, *b, t).converse


@given(interval(), tolerance)
def test_eq_reflexive_scalar(a: tuple[float, float], t: float) -> None:
    assert relation_1d(*a, *a, t) == RCC8.EQ
    assert direction_1d(*a, *a, t) == Direction.SAME


@given(st.floats(0.001, 0.1), st.floats(0.0, 0.99), st.floats(1.01, 10.0), grid)
def test_gap_below_tolerance_is_contact_above_is_apart(t: float, small: float, large: float,
                                                        start: float) -> None:
    a = (start - 0.5, start)
    assert relation_1d(*a, start + small * t, start + 1.0, t) == RCC8.EC
    assert relation_1d(*a, start + large * t, start + 1.0, t) == RCC8.DC
    # an overlap smaller than t is contact too (a sensed interpenetration)
    assert relation_1d(*a, start - small * t, start + 1.0, t) == RCC8.EC


def test_worked_cases() -> None:
    t = 0.005
    assert relation_1d(0.75, 0.77, 0.75, 0.80, t) == RCC8.TPP      # part on a tray's bottom
    assert relation_1d(0.75, 0.80, 0.0, 0.75, t) == RCC8.EC        # tray on a table top
    assert relation_1d(0.80, 0.85, 0.0, 0.75, t) == RCC8.DC        # 5 cm above the table
    assert relation_1d(0.1, 0.2, 0.0, 0.3, t) == RCC8.NTPP
    assert relation_1d(0.0, 0.3, 0.1, 0.2, t) == RCC8.NTPPi
    assert relation_1d(0.0, 0.2, 0.1, 0.3, t) == RCC8.PO
    assert relation_1d(0.0, 0.3, 0.003, 0.297, t) == RCC8.EQ       # ends agree within t
    assert relation_1d(0.0, 0.3, 0.0, 0.2, t) == RCC8.TPPi
    assert direction_1d(0.75, 0.77, 0.0, 0.75, t) == Direction.PLUS


def test_converse_table_is_an_involution() -> None:
    for r in RCC8:
        assert CONVERSE[CONVERSE[r]] == r
        assert r.converse == CONVERSE[r]
    assert {r for r in RCC8 if CONVERSE[r] == r} == {RCC8.DC, RCC8.EC, RCC8.PO, RCC8.EQ}


def test_describe() -> None:
    assert describe(Axis.Z, RCC8.DC, 0.042) == "z: DC, gap 0.042 m"
    assert describe(Axis.X, RCC8.PO, -0.01) == "x: PO, overlap 0.010 m"


# -- the vectorised tables ------------------------------------------------------------------------


@given(bounds(), tolerance)
def test_vectorised_equals_reference(b: tuple[NDArray[np.float64], NDArray[np.float64]],
                                     t: float) -> None:
    lo, hi = b
    codes, dirs, gap = relations(lo, hi, t), directions(lo, hi, t), gaps(lo, hi)
    n = lo.shape[0]
    assert codes.shape == dirs.shape == gap.shape == (n, n, 3)
    assert codes.dtype == dirs.dtype == np.int8
    valid = {int(r) for r in RCC8}
    for i in range(n):
        for j in range(n):
            for k in range(3):
                a, c = (lo[i, k], hi[i, k]), (lo[j, k], hi[j, k])
                assert int(codes[i, j, k]) in valid
                assert codes[i, j, k] == reference_relation(*a, *c, t)
                assert dirs[i, j, k] == reference_direction(*a, *c, t)
                assert gap[i, j, k] == gap_1d(*a, *c)


@given(bounds(), tolerance)
def test_vectorised_converse_and_reflexive(b: tuple[NDArray[np.float64], NDArray[np.float64]],
                                           t: float) -> None:
    lo, hi = b
    codes, dirs, gap = relations(lo, hi, t), directions(lo, hi, t), gaps(lo, hi)
    swapped = codes.transpose(1, 0, 2)
    assert (swapped == converse_codes(codes)).all()
    assert (dirs.transpose(1, 0, 2) == -dirs).all()
    assert (gap.transpose(1, 0, 2) == gap).all()
    diag = np.arange(lo.shape[0])
    assert (codes[diag, diag] == RCC8.EQ).all()
    assert (dirs[diag, diag] == Direction.SAME).all()


@given(bounds(6), bounds(6), tolerance)
@settings(max_examples=50)
def test_between_two_sets(a: tuple[NDArray[np.float64], NDArray[np.float64]],
                          b: tuple[NDArray[np.float64], NDArray[np.float64]], t: float) -> None:
    ab = relations_between(*a, *b, t)
    ba = relations_between(*b, *a, t)
    assert ab.shape == (a[0].shape[0], b[0].shape[0], 3)
    assert (ba.transpose(1, 0, 2) == converse_codes(ab)).all()
    d = directions_between(*a, *b, t)
    assert d.shape == ab.shape


def test_large_tables_blocks_and_threads_agree(monkeypatch: pytest.MonkeyPatch) -> None:
    """Many blocks in several threads give what one thread with one block per row gives."""
    rng = np.random.default_rng(7)
    n = 450
    lo = np.round(rng.uniform(-1, 1, (n, 3)), 3)
    hi = lo + np.round(rng.uniform(0, 0.3, (n, 3)), 3)
    threaded = relations(lo, hi, 0.005)
    assert rcc8_module._workers(3 * n * n) >= 1
    monkeypatch.setattr(rcc8_module, "PARALLEL_MIN", 1 << 62)
    monkeypatch.setattr(rcc8_module, "BLOCK_ELEMENTS", 1)
    serial = relations(lo, hi, 0.005)
    assert (threaded == serial).all()
    for i, j, k in rng.integers(0, n, (300, 3)):
        kk = int(k) % 3
        assert threaded[i, j, kk] == reference_relation(lo[i, kk], hi[i, kk], lo[j, kk],
                                                        hi[j, kk], 0.005)


def test_vectorised_rejects_bad_input() -> None:
    lo = np.zeros((2, 3))
    with pytest.raises(ValueError, match="lo > hi"):
        relations(lo, lo - 1.0, 0.005)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        relations(np.zeros((2, 2)), np.zeros((2, 2)), 0.005)
    with pytest.raises(ValueError, match="tolerance"):
        relations(lo, lo, -0.001)
    with pytest.raises(ValueError, match="finite"):
        relations(lo, np.full((2, 3), np.nan), 0.005)
    with pytest.raises(ValueError, match="tolerance"):
        relation_1d(0, 1, 0, 1, math.nan)


def test_empty_scene_tables() -> None:
    empty = np.zeros((0, 3))
    assert relations(empty, empty, 0.005).shape == (0, 0, 3)
    assert gaps(empty, empty).shape == (0, 0, 3)


# -- poses ----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "field", "reason"),
    [
        ({"point": (0.0, math.nan, 0.0)}, "point", "not a finite number"),
        ({"point": (math.inf, 0.0, 0.0)}, "point", "not a finite number"),
        ({"x_axis": (0.0, 0.0, 0.0)}, "x_axis", "zero length"),
        ({"z_axis": (0.0, 0.0, 0.0)}, "z_axis", "zero length"),
        ({"x_axis": (2.0, 0.0, 0.0)}, "x_axis", "not a unit vector"),
        ({"x_axis": (0.6, 0.0, 0.8)}, "z_axis", "not orthogonal"),
        ({"z_axis": (0.0, 0.0, math.nan)}, "z_axis", "not a finite number"),
    ],
)
def test_pose_validation(kwargs: dict[str, tuple[float, float, float]], field: str,
                         reason: str) -> None:
    with pytest.raises(GeometryError, match=reason) as info:
        Pose(**kwargs)
    assert info.value.field == field
    assert isinstance(info.value, ValueError)


def test_pose_accepts_rounded_axes() -> None:
    p = Pose((0.0, 0.0, 0.0), (0.7071, 0.7071, 0.0), (0.0, 0.0, 1.0))
    m = p.matrix()
    assert np.allclose(m[:3, :3].T @ m[:3, :3], np.eye(3))
    assert np.allclose(p.y_axis, (-0.7071, 0.7071, 0.0))


@st.composite
def poses(draw: st.DrawFn) -> Pose:
    q = np.array([draw(st.floats(-1, 1)) for _ in range(4)])
    assume(np.linalg.norm(q) > 0.1)
    w, x, y, z = q / np.linalg.norm(q)
    r = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])
    px, py, pz = (draw(st.floats(-5, 5)) for _ in range(3))
    x_col, z_col = r[:, 0].tolist(), r[:, 2].tolist()
    return Pose((px, py, pz), (x_col[0], x_col[1], x_col[2]), (z_col[0], z_col[1], z_col[2]))


@given(poses(), poses(), poses())
def test_composition(a: Pose, b: Pose, c: Pose) -> None:
    pts = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [-0.5, 0.1, 0.2]])
    assert np.allclose(compose(a, b).apply(pts), a.apply(b.apply(pts)))
    assert np.allclose(compose(compose(a, b), c).matrix(), compose(a, compose(b, c)).matrix())
    assert np.allclose(compose(a, IDENTITY).matrix(), a.matrix())
    assert np.allclose(compose(IDENTITY, a).matrix(), a.matrix())
    assert np.allclose(np.cross(a.z_axis, a.x_axis), a.y_axis)


def test_compose_yaws_and_translations() -> None:
    yaw90 = Pose((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    twice = compose(yaw90, yaw90)
    assert np.allclose(twice.x_axis, (-1.0, 0.0, 0.0))
    assert np.allclose(twice.point, (1.0, 1.0, 0.0))
    assert np.allclose(yaw90.compose(Pose((0.5, 0.0, 0.0))).point, (1.0, 0.5, 0.0))


# -- shapes and bounds ----------------------------------------------------------------------------

size = st.floats(0.001, 2.0)


@given(size, size, size, st.tuples(free, free, free))
def test_box_bounds_under_yaw(length: float, width: float, height: float,
                              point: tuple[float, float, float]) -> None:
    box = Box(length, width, height)
    lo, hi = box.world_bounds(Pose(point).matrix())
    assert np.allclose(hi - lo, (length, width, height))
    assert np.allclose(lo, (point[0] - length / 2, point[1] - width / 2, point[2]))
    lo90, hi90 = box.world_bounds(Pose(point, (0.0, 1.0, 0.0)).matrix())
    assert np.allclose(hi90 - lo90, (width, length, height))       # 90 degree yaw swaps L and W
    assert np.allclose((lo90 + hi90)[:2] / 2, point[:2])


def test_box_bounds_over_approximate_when_yawed_45() -> None:
    c = math.sqrt(0.5)
    lo, hi = Box(1.0, 1.0, 1.0).world_bounds(Pose((0, 0, 0), (c, c, 0.0)).matrix())
    assert np.allclose(hi - lo, (math.sqrt(2), math.sqrt(2), 1.0))


def test_cylinder_bounds() -> None:
    cyl = Cylinder(0.1, 0.5)
    lo, hi = cyl.world_bounds(Pose((1.0, 2.0, 3.0)).matrix())
    assert np.allclose(lo, (0.9, 1.9, 3.0)) and np.allclose(hi, (1.1, 2.1, 3.5))
    lying = Pose((0.0, 0.0, 0.1), (0.0, 0.0, -1.0), (1.0, 0.0, 0.0))  # axis along +x
    lo, hi = cyl.world_bounds(lying.matrix())
    assert np.allclose(lo, (0.0, -0.1, 0.0)) and np.allclose(hi, (0.5, 0.1, 0.2))


def test_mesh_bounds_and_bad_shapes() -> None:
    cube = Mesh(np.array([[x, y, z] for x in (0, 1) for y in (0, 2) for z in (0, 3)], float))
    lo, hi = cube.world_bounds(Pose((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)).matrix())
    assert np.allclose(lo, (-1.0, 0.0, 0.0)) and np.allclose(hi, (1.0, 1.0, 3.0))
    with pytest.raises(GeometryError, match="box width must be positive"):
        Box(1.0, 0.0, 1.0)
    with pytest.raises(GeometryError, match="cylinder radius must be positive"):
        Cylinder(-0.1, 1.0)
    with pytest.raises(GeometryError, match="not a finite number"):
        Box(1.0, 1.0, math.inf)
    with pytest.raises(GeometryError, match="non-empty"):
        Mesh(np.zeros((0, 3)))


class _Obj:
    def __init__(self, lo: tuple[float, float, float], hi: tuple[float, float, float]) -> None:
        self.lo, self.hi = lo, hi


class _Scene:
    def __init__(self, objects: list[_Obj]) -> None:
        self.objects = objects


def test_bounds_arrays() -> None:
    lo, hi = bounds_arrays(_Scene([_Obj((0, 0, 0), (1, 1, 1)), _Obj((1, 2, 3), (4, 5, 6))]))
    assert lo.shape == hi.shape == (2, 3)
    assert lo[1].tolist() == [1, 2, 3] and hi[1].tolist() == [4, 5, 6]
    assert bounds_arrays(_Scene([]))[0].shape == (0, 3)
