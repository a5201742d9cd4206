"""RCC8 relations and cardinal directions per axis, with a length tolerance, for all pairs at once.

Seed section 4.2.2 extends RCC8 to three dimensions by applying it along each axis and adding the
directions "+" and "-". Here each object is its world-frame axis-aligned bounds (see
`kitcomp.geometry.shapes`), and along one axis the 1-D relation of a = [a0, a1] to b = [b0, b1]
is decided, with tolerance t >= 0 (metres, the scene's sensor uncertainty), from

    gap = max(a0, b0) - min(a1, b1)   (> 0: apart by that much; < 0: overlap of that length)
    d0 = a0 - b0,  d1 = a1 - b1       (how far the lower and upper ends disagree)

in this order, the first that holds:

    DC     gap > t                         apart by more than t
    EQ     |d0| <= t and |d1| <= t         both ends agree within t
    EC     gap >= -t                       touching within t, overlapping by at most t
    TPP    a inside b (d0 >= -t, d1 <= t)  and an end agrees within t  (|d0| <= t or |d1| <= t)
    NTPP   a inside b, d0 > t and d1 < -t  strictly inside by more than t at both ends
    TPPi, NTPPi   the same with a and b swapped
    PO     otherwise (overlap > t, neither inside the other)

So exactly one relation holds for every pair and axis, and relation(b, a) is the converse of
relation(a, b): every quantity above is computed so that swapping a and b flips its sign exactly
(IEEE subtraction is antisymmetric; max and min are symmetric). Comparisons are inclusive: a gap
of exactly t is still contact.

Directions compare centres: a is PLUS (in the +axis direction of) b when a's centre exceeds b's
by more than t, MINUS when it is below by more than t, SAME otherwise.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from enum import IntEnum
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray


class RCC8(IntEnum):
    """The eight RCC8 base relations; the values are the int8 codes of the vectorised tables."""

    DC = 0
    EC = 1
    PO = 2
    EQ = 3
    TPP = 4
    NTPP = 5
    TPPi = 6
    NTPPi = 7

    @property
    def converse(self) -> RCC8:
        """The relation of b to a when this is the relation of a to b."""
        return CONVERSE[self]


#: relation(a, b) -> relation(b, a).
CONVERSE: Mapping[RCC8, RCC8] = MappingProxyType({
    RCC8.DC: RCC8.DC, RCC8.EC: RCC8.EC, RCC8.PO: RCC8.PO, RCC8.EQ: RCC8.EQ,
    RCC8.TPP: RCC8.TPPi, RCC8.NTPP: RCC8.NTPPi, RCC8.TPPi: RCC8.TPP, RCC8.NTPPi: RCC8.NTPP,
})


def _readonly(a: NDArray[np.int8]) -> NDArray[np.int8]:
    a.setflags(write=False)
    return a


#: CONVERSE as an int8 lookup table: CONVERSE_CODES[codes] converts a whole table.
CONVERSE_CODES: NDArray[np.int8] = _readonly(
    np.array([CONVERSE[r] for r in sorted(RCC8)], dtype=np.int8)
)


class Direction(IntEnum):
    """Cardinal direction of a relative to b along one axis; the converse is the negation."""

    MINUS = -1
    SAME = 0
    PLUS = 1

    @property
    def converse(self) -> Direction:
        """The direction of b relative to a."""
        return Direction(-self.value)


class Axis(IntEnum):
    """World axes; the value is the index in the last dimension of the (N, N, 3) tables."""

    X = 0
    Y = 1
    Z = 2


# -- the rule, shared by the scalar and the vectorised forms -------------------------------------

_BELOW, _WITHIN, _ABOVE = 0, 1, 2  # a difference d against t: d < -t, |d| <= t, d > t


def _classify(gap_class: int, e0: int, e1: int) -> RCC8:
    """The relation from the classes of gap (as a difference: _ABOVE = DC), d0 and d1."""
    if gap_class == _ABOVE:
        return RCC8.DC
    if e0 == _WITHIN and e1 == _WITHIN:
        return RCC8.EQ
    if gap_class == _WITHIN:
        return RCC8.EC
    touching = _WITHIN in (e0, e1)
    if e0 >= _WITHIN and e1 <= _WITHIN:
        return RCC8.TPP if touching else RCC8.NTPP
    if e0 <= _WITHIN and e1 >= _WITHIN:
        return RCC8.TPPi if touching else RCC8.NTPPi
    return RCC8.PO


def _class_of(d: float, tol: float) -> int:
    return _ABOVE if d > tol else (_WITHIN if d >= -tol else _BELOW)


def _bits_class(at_least: int, above: int) -> int:
    return _ABOVE if above else (_WITHIN if at_least else _BELOW)


def _build_table() -> NDArray[np.int8]:
    """64 entries indexed by the bits (gap>t, gap>=-t, d0>=-t, d0>t, d1>=-t, d1>t)."""
    table = np.empty(64, dtype=np.int8)
    for idx in range(64):
        bits = [(idx >> (5 - k)) & 1 for k in range(6)]
        gap_class = _bits_class(bits[1], bits[0])
        table[idx] = _classify(gap_class, _bits_class(bits[2], bits[3]),
                               _bits_class(bits[4], bits[5]))
    return _readonly(table)


_TABLE = _build_table()


# -- scalar forms ---------------------------------------------------------------------------------

def _check_tol(tol: float) -> float:
    t = float(tol)
    if not math.isfinite(t) or t < 0.0:
        raise ValueError(f"tolerance must be a finite number >= 0, got {tol}")
    return t


def gap_1d(a0: float, a1: float, b0: float, b1: float) -> float:
    """Signed separation of [a0, a1] and [b0, b1]: positive = gap, negative = overlap length."""
    return max(a0, b0) - min(a1, b1)


def relation_1d(a0: float, a1: float, b0: float, b1: float, tol: float) -> RCC8:
    """The RCC8 relation of interval [a0, a1] to [b0, b1] with tolerance `tol` (module doc)."""
    t = _check_tol(tol)
    if not a0 <= a1 or not b0 <= b1:
        raise ValueError(f"intervals must have lo <= hi: [{a0}, {a1}], [{b0}, {b1}]")
    return _classify(_class_of(gap_1d(a0, a1, b0, b1), t), _class_of(a0 - b0, t),
                     _class_of(a1 - b1, t))


def direction_1d(a0: float, a1: float, b0: float, b1: float, tol: float) -> Direction:
    """Where [a0, a1] lies from [b0, b1]: by centres, SAME within `tol`."""
    t = _check_tol(tol)
    d = (a0 + a1) / 2.0 - (b0 + b1) / 2.0
    return Direction.PLUS if d > t else (Direction.MINUS if d < -t else Direction.SAME)


def describe(axis: Axis, relation: RCC8, gap: float) -> str:
    """An explanation of one axis, e.g. "z: DC, gap 0.042 m" or "x: PO, overlap 0.010 m"."""
    amount = f"gap {gap:.3f} m" if gap >= 0.0 else f"overlap {-gap:.3f} m"
    return f"{axis.name.lower()}: {relation.name}, {amount}"


# -- vectorised forms -----------------------------------------------------------------------------

#: Elements per temporary block: small enough that a block's temporaries stay in the L2 cache.
BLOCK_ELEMENTS = 1 << 15
#: Below this many pair-axis entries one thread does it all (thread start-up would dominate).
PARALLEL_MIN = 1 << 18

Int8Table = NDArray[np.int8]


def _axis_major(lo: ArrayLike, hi: ArrayLike, name: str) -> tuple[NDArray[np.float64], ...]:
    """Validated (3, N) contiguous copies of bounds given as (N, 3)."""
    lo_a = np.asarray(lo, dtype=np.float64)
    hi_a = np.asarray(hi, dtype=np.float64)
    if lo_a.ndim != 2 or lo_a.shape[1] != 3 or lo_a.shape != hi_a.shape:
        raise ValueError(f"{name} bounds must be two (N, 3) arrays, got {lo_a.shape} and "
                         f"{hi_a.shape}")
    if not (np.isfinite(lo_a).all() and np.isfinite(hi_a).all()):
        raise ValueError(f"{name} bounds have a coordinate that is not a finite number")
    if (lo_a > hi_a).any():
        row = int(np.argwhere(lo_a > hi_a)[0][0])
        raise ValueError(f"{name} bounds of object {row} have lo > hi")
    return np.ascontiguousarray(lo_a.T), np.ascontiguousarray(hi_a.T)


@dataclass(frozen=True)
class _Job:
    """One row block of one axis: rows [r0, r1) of a against all of b along `axis`."""

    axis: int
    r0: int
    r1: int


def _jobs(rows: int, cols: int) -> list[_Job]:
    step = max(1, BLOCK_ELEMENTS // max(cols, 1))
    return [_Job(k, r0, min(rows, r0 + step)) for k in range(3) for r0 in range(0, rows, step)]


def _workers(entries: int) -> int:
    if entries < PARALLEL_MIN:
        return 1
    try:
        cpus = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cpus = os.cpu_count() or 1
    return max(1, min(cpus, 8))


def _run(jobs: list[_Job], work: Callable[[list[_Job]], None], entries: int) -> None:
    """Run `work` on shares of `jobs`, in threads when the table is large (numpy drops the GIL)."""
    n = min(_workers(entries), len(jobs))
    if n <= 1:
        work(jobs)
        return
    from concurrent.futures import ThreadPoolExecutor  # for large tables only

    with ThreadPoolExecutor(max_workers=n) as pool:
        for result in [pool.submit(work, jobs[w::n]) for w in range(n)]:
            result.result()


def _table(na: int, nb: int, dtype: type[np.generic],
           block: Callable[[int, slice, NDArray[Any], _Scratch], None]) -> NDArray[Any]:
    """An (na, nb, 3) table of `dtype` filled block by block: `block(axis, rows, out, scratch)`
    writes rows `rows` of a against all of b along `axis` into `out` (in threads when large).
    The result is a view of an axis-major buffer."""
    buf = np.empty((3, na, nb), dtype=dtype)

    def work(share: list[_Job]) -> None:
        scratch = _Scratch(max((j.r1 - j.r0 for j in share), default=0), nb)
        for j in share:
            r = slice(j.r0, j.r1)
            block(j.axis, r, buf[j.axis, r], scratch)

    _run(_jobs(na, nb), work, 3 * na * nb)
    return buf.transpose(1, 2, 0)


class _Scratch:
    """Temporaries of one worker, reused across its blocks."""

    def __init__(self, rows: int, cols: int) -> None:
        self.f1 = np.empty((rows, cols), dtype=np.float64)
        self.f2 = np.empty((rows, cols), dtype=np.float64)
        self.b = np.empty((rows, cols), dtype=np.bool_)
        self.idx = np.empty((rows, cols), dtype=np.int8)

    def view(self, rows: int) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                       NDArray[np.bool_], NDArray[np.int8]]:
        return self.f1[:rows], self.f2[:rows], self.b[:rows], self.idx[:rows]


def _push_bit(idx: NDArray[np.int8], b: NDArray[np.bool_]) -> None:
    """idx = 2 * idx + b, in place."""
    np.add(idx, idx, out=idx)
    np.add(idx, b.view(np.int8), out=idx)


def _relation_block(a0: NDArray[np.float64], a1: NDArray[np.float64], b0: NDArray[np.float64],
                    b1: NDArray[np.float64], tol: float, out: Int8Table, s: _Scratch) -> None:
    """Codes of rows a (c, 1) against b (N,) into out (c, N): the 6-bit index, then the table."""
    f1, f2, b, idx = s.view(out.shape[0])
    np.maximum(a0, b0, out=f1)
    np.minimum(a1, b1, out=f2)
    np.subtract(f1, f2, out=f1)                     # gap
    np.greater(f1, tol, out=b)
    np.copyto(idx, b.view(np.int8))
    np.greater_equal(f1, -tol, out=b)
    _push_bit(idx, b)
    for lo_end, hi_end in ((a0, b0), (a1, b1)):     # d0, then d1
        np.subtract(lo_end, hi_end, out=f1)
        np.greater_equal(f1, -tol, out=b)
        _push_bit(idx, b)
        np.greater(f1, tol, out=b)
        _push_bit(idx, b)
    np.take(_TABLE, idx, out=out, mode="clip")


def relations_between(lo_a: ArrayLike, hi_a: ArrayLike, lo_b: ArrayLike, hi_b: ArrayLike,
                      tol: float) -> Int8Table:
    """RCC8 codes (Na, Nb, 3) of every object of a against every object of b, per axis.

    `out[i, j, k]` is the `RCC8` value of a[i] to b[j] along axis k. The result is a view of an
    axis-major buffer (`out[:, :, k]` is contiguous); `np.ascontiguousarray` it if needed.
    """
    t = _check_tol(tol)
    al, ah = _axis_major(lo_a, hi_a, "a")
    bl, bh = _axis_major(lo_b, hi_b, "b")

    def block(k: int, r: slice, out: NDArray[Any], scratch: _Scratch) -> None:
        _relation_block(al[k, r, None], ah[k, r, None], bl[k], bh[k], t, out, scratch)

    return _table(al.shape[1], bl.shape[1], np.int8, block)


def relations(lo: ArrayLike, hi: ArrayLike, tol: float) -> Int8Table:
    """RCC8 codes (N, N, 3) of every ordered pair of objects with bounds lo, hi (N, 3)."""
    return relations_between(lo, hi, lo, hi, tol)


def directions_between(lo_a: ArrayLike, hi_a: ArrayLike, lo_b: ArrayLike, hi_b: ArrayLike,
                       tol: float) -> Int8Table:
    """Direction codes (Na, Nb, 3): +1 where a[i] is PLUS of b[j] along the axis, -1, or 0."""
    t = _check_tol(tol)
    al, ah = _axis_major(lo_a, hi_a, "a")
    bl, bh = _axis_major(lo_b, hi_b, "b")
    ca, cb = (al + ah) / 2.0, (bl + bh) / 2.0

    def block(k: int, r: slice, out: NDArray[Any], scratch: _Scratch) -> None:
        f1, _, b, _ = scratch.view(out.shape[0])
        np.subtract(ca[k, r, None], cb[k], out=f1)
        np.greater(f1, t, out=b)
        np.copyto(out, b.view(np.int8))
        np.less(f1, -t, out=b)
        np.subtract(out, b.view(np.int8), out=out)

    return _table(ca.shape[1], cb.shape[1], np.int8, block)


def directions(lo: ArrayLike, hi: ArrayLike, tol: float) -> Int8Table:
    """Direction codes (N, N, 3) of every ordered pair (`Direction` values as int8)."""
    return directions_between(lo, hi, lo, hi, tol)


def gaps_between(lo_a: ArrayLike, hi_a: ArrayLike, lo_b: ArrayLike,
                 hi_b: ArrayLike) -> NDArray[np.float64]:
    """Signed separations (Na, Nb, 3): positive = gap, negative = length of the overlap."""
    al, ah = _axis_major(lo_a, hi_a, "a")
    bl, bh = _axis_major(lo_b, hi_b, "b")

    def block(k: int, r: slice, out: NDArray[Any], scratch: _Scratch) -> None:
        _, f2, _, _ = scratch.view(out.shape[0])
        np.maximum(al[k, r, None], bl[k], out=out)
        np.minimum(ah[k, r, None], bh[k], out=f2)
        np.subtract(out, f2, out=out)

    return _table(al.shape[1], bl.shape[1], np.float64, block)


def gaps(lo: ArrayLike, hi: ArrayLike) -> NDArray[np.float64]:
    """Signed separations (N, N, 3) of every ordered pair, per axis (symmetric in the pair).

    float64, so 216 MB at N = 3,000: for explanations of a few pairs use `gaps_between` on the
    objects concerned, or `gap_1d`.
    """
    return gaps_between(lo, hi, lo, hi)


def converse_codes(codes: Int8Table) -> Int8Table:
    """The converse of every code in a table (CONVERSE applied element-wise)."""
    return CONVERSE_CODES[np.asarray(codes, dtype=np.intp)]
