"""Generated orders for the benchmarks: `kitcomp generate`'s cells, written as it writes them."""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from pathlib import Path

from kitcomp.tools.generate import CellSpec, spec_for, write_cell


def generated(sizes: Iterable[tuple[int, int, int]], folder: Path
              ) -> Iterator[tuple[CellSpec, Path]]:
    """For each (part types, parts per kit, kits) of `sizes`, its cell written below `folder`
    (named as the generator names it) and the spec it was made from."""
    for types, per_kit, kits in sizes:
        spec = spec_for(types, per_kit, kits)
        cell = folder / spec.name
        write_cell(spec, cell)
        yield spec, cell
