"""Compile benchmark: `python -m benchmarks.compile` (or `make bench`).

Generates cells of several sizes, times `kitcomp compile` end to end as a user runs it (a new
process each time, so start-up and imports count), and, on the largest cell, the parse alone by
our loader and by rdflib side by side. Medians of several runs; the table is printed and written
to benchmarks/results/compile.md.
"""

from __future__ import annotations

import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from benchmarks.orders import generated
from benchmarks.proc import label, showing

RESULTS = Path(__file__).resolve().parent / "results"
#: (part types, parts per kit, kits): 100, 1,000 and 10,000 parts.
SIZES = ((5, 10, 10), (10, 50, 20), (10, 500, 20))
RUNS = 5


def _median_seconds(command: list[str], runs: int = RUNS) -> float:
    times = []
    for _ in range(runs):
        with showing(label(command)):
            start = time.perf_counter()
            subprocess.run(command, check=True, capture_output=True)
            times.append(time.perf_counter() - start)
    return statistics.median(times)


def _parse_seconds(path: Path, runs: int = 3) -> tuple[float, float, int]:
    """Median seconds to parse `path` (RDF/XML) with our loader and with rdflib, and triples."""
    import rdflib

    from kitcomp.loaders.registry import read_graph

    ours, theirs, count = [], [], 0
    for _ in range(runs):
        start = time.perf_counter()
        count = len(read_graph(path))
        ours.append(time.perf_counter() - start)
        start = time.perf_counter()
        rdflib.Graph().parse(path, format="xml")
        theirs.append(time.perf_counter() - start)
    return statistics.median(ours), statistics.median(theirs), count


def main(sizes: tuple[tuple[int, int, int], ...] = SIZES, runs: int = RUNS,
         results: Path = RESULTS) -> None:
    kitcomp = str(Path(sys.executable).with_name("kitcomp"))
    rows = ["| parts | kits | init file | triples (init) | compile, end to end (s) |",
            "|---:|---:|---:|---:|---:|"]
    with tempfile.TemporaryDirectory() as tmp:
        largest, largest_parts = None, 0
        for spec, cell in generated(sizes, Path(tmp)):
            from kitcomp.loaders.registry import read_graph

            parts, kits = sum(n for _, n in spec.per_kit) * spec.kits, spec.kits

            triples = len(read_graph(cell / "init.owl"))
            seconds = _median_seconds([kitcomp, "compile", str(cell), "-o", str(cell / "out")],
                                      runs)
            size = (cell / "init.owl").stat().st_size / 1e6
            rows.append(f"| {parts:,} | {kits} | {size:.1f} MB | {triples:,} | "
                        f"{seconds:.2f} |")
            print(rows[-1], flush=True)
            largest, largest_parts = cell, parts
        assert largest is not None
        # `kitcomp generate` writes RDF/XML: the file is parsed as it is
        ours, theirs, count = _parse_seconds(largest / "init.owl")
    lines = [
        "# Compile benchmark",
        "",
        f"Machine: {platform.machine()}, Python {platform.python_version()}; "
        f"medians of {runs} runs, each a new `kitcomp compile` process.",
        "",
        *rows,
        "",
        f"Parsing the {largest_parts:,}-part init file as RDF/XML ({count:,} triples), same run, "
        f"medians of 3: kitcomp's loader {ours:.2f} s, rdflib {theirs:.2f} s "
        f"(rdflib takes {theirs / ours:.1f} times as long).",
        "",
    ]
    results.mkdir(exist_ok=True)
    (results / "compile.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
