"""The raw layer of a scene: per-axis RCC8 relations and directions of ordered pairs."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Any

from kitcomp.errors import LoadError
from kitcomp.geometry import RCC8, Direction, bounds_arrays, directions_between, relations_between
from kitcomp.model.scene import Scene

#: Rows of pairs computed at once (rows * objects entries per block).
BLOCK_ROWS = 256
#: Most ordered pairs listed at once: the listing is quadratic in the objects (12,000 objects
#: make 144 million pairs); a larger scene is listed for a few objects (`only`).
MAX_PAIRS = 1_000_000


def pair_rows(scene: Scene, only: Sequence[str] = ()) -> Iterator[dict[str, Any]]:
    """Every ordered pair of distinct objects (with one of `only` when given, in scene order):
    `{"a", "b", "x", "y", "z", "directions": {...}}`, computed in blocks of rows."""
    for name in only:
        if not scene.has(name):
            raise LoadError(f"no object {name!r} in the scene", scene.source)
    count = pair_count(scene, only)
    if count > MAX_PAIRS:
        raise LoadError(f"{len(scene.names)} objects make {count:,} ordered pairs, more than the "
                        f"{MAX_PAIRS:,} listed at once: name a few objects (--object)",
                        scene.source)
    lo, hi = bounds_arrays(scene)
    names = scene.names
    wanted = set(only)
    for start in range(0, len(names), BLOCK_ROWS):
        rows = slice(start, start + BLOCK_ROWS)
        codes = relations_between(lo[rows], hi[rows], lo, hi, scene.tolerance)
        dirs = directions_between(lo[rows], hi[rows], lo, hi, scene.tolerance)
        for i, a in enumerate(names[rows]):
            for j in range(len(names)):
                b = names[j]
                if a == b or (wanted and a not in wanted and b not in wanted):
                    continue
                rel = {ax: RCC8(int(codes[i, j, k])).name for k, ax in enumerate("xyz")}
                way = {ax: Direction(int(dirs[i, j, k])).name.title()
                       for k, ax in enumerate("xyz")}
                yield {"a": a, "b": b, **rel, "directions": way}


def pair_count(scene: Scene, only: Sequence[str] = ()) -> int:
    """How many ordered pairs `pair_rows` lists."""
    n, k = len(scene.names), len(set(only))
    return n * (n - 1) if not k else n * (n - 1) - (n - k) * (n - k - 1)
