"""Counting benchmark: `python -m benchmarks.counting`.

Generates the 200-part/10-kit and 1,000-part/20-kit orders and plans each, side by side in one
run (alternating, medians of 3), through kitcomp.planning.plan (load once, then plan, bind and
validate; every ENHSP run is a new JVM):

* plain: the shipped kitting domain, the default (counted, per kit);
* inspection: the same order planned with the shipped examples/inspection/inspection.owl
  (inspect-part before put-part; benchmarks/inspection.py), the default; its plan length
  against the lower bound, the plain plan plus one inspection a part;
* faithful per kit: the plain order, `formulation="faithful"` (each kit's sub-problem narrowed
  to the parts its goal can use).

The table is printed and written to benchmarks/results/counting.md.
"""

from __future__ import annotations

import argparse
import platform
import tempfile
import time
from pathlib import Path

from benchmarks.inspection import with_inspection
from benchmarks.orders import generated
from benchmarks.proc import median, write_results
from kitcomp.model import Compiled

RESULTS = Path(__file__).resolve().parent / "results"
#: (part types, parts per kit, kits): 200 parts in 10 kits, 1,000 in 20.
SIZES = ((10, 20, 10), (5, 50, 20))
RUNS = 3
TIMEOUT = 300.0


def _timed(model: Compiled, formulation: str, timeout: float) -> tuple[float, int, str]:
    from kitcomp.planning import plan

    started = time.perf_counter()
    result = plan(model, formulation=formulation, timeout=timeout)
    return time.perf_counter() - started, len(result.steps), result.status


def _rows(model: Compiled, inspected: Compiled, parts: int, kits: int, runs: int,
          timeout: float) -> list[str]:
    cases = {"plain": (model, "lifted"), "inspection": (inspected, "lifted"),
             "faithful per kit (plain)": (model, "faithful")}
    seen: dict[str, list[tuple[float, int, str]]] = {k: [] for k in cases}
    for _ in range(runs):
        for name, (m, formulation) in cases.items():
            seen[name].append(_timed(m, formulation, timeout))
    plain = median([s for s, _, _ in seen["plain"]])
    plain_steps = min(n for _, n, st in seen["plain"] if st == "solved")
    rows = []
    for name, runs_of in seen.items():
        seconds = median([s for s, _, _ in runs_of])
        steps = min(n for _, n, _ in runs_of)
        status = "/".join(sorted({st for _, _, st in runs_of}))
        bound = plain_steps + (parts if name == "inspection" else 0)
        over = f"{100 * (steps - bound) / bound:+.1f} %" if status == "solved" else "—"
        rows.append(f"| {parts:,} | {kits} | {name} | {seconds:.2f} | {seconds / plain:.2f}x "
                    f"| {steps} | {bound} | {over} | {status} |")
    return rows


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.counting", description=__doc__)
    parser.add_argument("--runs", type=int, default=RUNS)
    parser.add_argument("--timeout", type=float, default=TIMEOUT)
    parser.add_argument("--out", type=Path, default=RESULTS / "counting.md")
    args = parser.parse_args(argv)
    import kitcomp

    header = ["| parts | kits | order | plan, bind, validate (s) | against plain | steps | "
              "lower bound | over the bound | status |",
              "|---:|---:|---|---:|---:|---:|---:|---:|---|"]
    rows: list[str] = []
    print("\n".join(header), flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        for spec, cell in generated(SIZES, Path(tmp)):
            model = kitcomp.load(cell)
            parts = sum(1 for o in model.problem.objects if o.type == "Part")
            inspected = with_inspection(cell)
            for row in _rows(model, inspected, parts, spec.kits, args.runs, args.timeout):
                rows.append(row)
                print(row, flush=True)
    lines = [
        "# Counting benchmark",
        "",
        f"Machine: {platform.machine()}, Python {platform.python_version()}; "
        f"`python -m benchmarks.counting`. Medians of {args.runs} runs, the orders alternating, "
        "each through `kitcomp.planning.plan` on a loaded cell (compile to the counted model, "
        "plan per kit with ENHSP, bind, validate against the per-part problem). *inspection*: "
        "the same order with the shipped examples/inspection/inspection.owl (inspect-part "
        "must make `part-inspected ?part` true before put-part); its lower bound is the "
        "shortest plain plan plus one inspection a part. *faithful per kit*: the plain order "
        "planned per part, each kit's sub-problem narrowed to the parts its goal can use.",
        "",
        *header, *rows, ""]
    write_results(args.out, lines)


if __name__ == "__main__":
    main()
