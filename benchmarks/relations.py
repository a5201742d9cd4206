"""Relations benchmark: `python -m benchmarks.relations`.

Times the vectorised per-axis RCC8 table (`kitcomp.geometry.relations`), the direction and gap
tables, for 100, 1,000 and 3,000 random objects (medians of 5 runs), and, in the same run, a plain
Python loop over pairs calling the scalar `relation_1d` on fewer objects. Rates are pair-axis
relations per second (N * N * 3 per table). The table is printed and written to
benchmarks/results/relations.md.
"""

from __future__ import annotations

import functools
import os
import platform
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from kitcomp.geometry import directions, gaps, relation_1d, relations

RESULTS = Path(__file__).resolve().parent / "results"
SIZES = (100, 1_000, 3_000)
LOOP_SIZE = 150
RUNS = 5
TOL = 0.005


def random_bounds(n: int, seed: int = 0) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """n boxes in a 4 m cube, 1 cm to 50 cm a side, on a millimetre grid (so contacts occur)."""
    rng = np.random.default_rng(seed)
    lo = np.round(rng.uniform(0.0, 4.0, (n, 3)), 3)
    return lo, lo + np.round(rng.uniform(0.01, 0.5, (n, 3)), 3)


def median_seconds(run: Callable[[], object], runs: int = RUNS) -> float:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def python_loop(lo: NDArray[np.float64], hi: NDArray[np.float64]) -> list[int]:
    """The per-pair loop a first version would write: one scalar call per pair and axis."""
    lo_l, hi_l = lo.tolist(), hi.tolist()
    n = len(lo_l)
    return [int(relation_1d(lo_l[i][k], hi_l[i][k], lo_l[j][k], hi_l[j][k], TOL))
            for i in range(n) for j in range(n) for k in range(3)]


def rate(n: int, seconds: float) -> str:
    return f"{3 * n * n / seconds:,.3g}".replace("e+0", "e").replace("e+", "e")


def main() -> None:
    rows = ["| objects | pair-axis entries | relations (s) | relations / s | directions / s "
            "| gaps / s |", "|---:|---:|---:|---:|---:|---:|"]
    for n in SIZES:
        lo, hi = random_bounds(n)
        rel = median_seconds(functools.partial(relations, lo, hi, TOL))
        dirs = median_seconds(functools.partial(directions, lo, hi, TOL))
        gap = median_seconds(functools.partial(gaps, lo, hi))
        rows.append(f"| {n:,} | {3 * n * n:,} | {rel:.4f} | {rate(n, rel)} | {rate(n, dirs)} | "
                    f"{rate(n, gap)} |")
        print(rows[-1], flush=True)
    lo, hi = random_bounds(LOOP_SIZE)
    loop = median_seconds(lambda: python_loop(lo, hi), runs=3)
    vec = median_seconds(lambda: relations(lo, hi, TOL))
    assert python_loop(lo, hi) == relations(lo, hi, TOL).reshape(-1).tolist()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    lines = [
        "# Relations benchmark",
        "",
        f"Machine: {platform.machine()}, {os.cpu_count()} CPUs, Python "
        f"{platform.python_version()}, numpy {np.__version__}; load average at the end "
        f"{load:.1f}. Random boxes on a millimetre grid, tolerance {TOL} m; medians of {RUNS} "
        "runs. A rate counts pair-axis entries (N x N x 3) per second.",
        "",
        *rows,
        "",
        f"Same run, {LOOP_SIZE} objects ({3 * LOOP_SIZE ** 2:,} entries): a pure-Python loop "
        f"calling `relation_1d` per pair and axis makes {rate(LOOP_SIZE, loop)} relations / s "
        f"({loop:.3f} s); the vectorised table makes {rate(LOOP_SIZE, vec)} / s "
        f"({loop / vec:,.0f}x), with identical results.",
        "",
    ]
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "relations.md").write_text("\n".join(lines), encoding="utf-8")
    print(lines[-2])


if __name__ == "__main__":
    main()
