"""Planning benchmark: `python -m benchmarks.plan`.

Generates cells of 6 to 1,000 parts and, for each, times as new processes, side by side in one
run (alternating, medians of 3):

* `kitcomp plan CELL --json` end to end (load the OWL files, emit PDDL, plan the default lifted
  formulation with ENHSP, bind parts, validate against the per-part problem), with the phases it
  reports;
* the same cell in NIST's hand-written numeric formulation (NIST's domain-fluents.pddl and a
  problem written from the cell, benchmarks/nist_formulation.py), planned by ENHSP alone with its
  best preset on it, `-planner sat-hmrph`;
* the faithful (per-part) formulation for the smaller cells.

The table is printed and written to benchmarks/results/plan.md.
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import tempfile
from pathlib import Path

from benchmarks.nist_formulation import domain_file, problem_text
from benchmarks.orders import generated
from benchmarks.proc import Run, median, run, write_results

RESULTS = Path(__file__).resolve().parent / "results"
#: (part types, parts per kit, kits): 6, 100, 300 and 1,000 parts.
SIZES = ((3, 6, 1), (5, 50, 2), (5, 50, 6), (5, 50, 20))
FAITHFUL_UP_TO = 100  # parts: beyond, the per-part problem takes minutes
NIST_PRESET = "sat-hmrph"
RUNS = 3
TIMEOUT = 120.0


def _kitcomp(cell: Path, formulation: str, timeout: float) -> Run:
    exe = Path(sys.executable).with_name("kitcomp")
    return run([str(exe), "plan", str(cell), "--json", "--formulation", formulation,
                "--timeout", f"{timeout:g}"], timeout + 60)


def _nist(domain: Path, problem: Path, timeout: float) -> Run:
    from kitcomp.planning.enhsp_process import jar
    from kitcomp.planning.java import check_java

    with tempfile.TemporaryDirectory() as tmp:
        return run([check_java(), "-jar", str(jar()), "-o", str(domain), "-f", str(problem),
                    "-sp", str(Path(tmp) / "plan.txt"), "-npm", "-planner", NIST_PRESET],
                   timeout)


def _phases(runs: list[Run]) -> dict[str, float]:
    docs = [json.loads(r.stdout) for r in runs if r.code == 0]
    keys = ("compile", "plan", "bind", "validate")
    return {k: median([float(d["times"].get(k, 0.0)) for d in docs]) for k in keys} if docs else {}


def _steps(runs: list[Run]) -> str:
    docs = [json.loads(r.stdout) for r in runs if r.code == 0]
    return f"{len(docs[0]['plan'])}" if docs else "—"


def _cell_rows(cell: Path, parts: int, kits: int, runs: int, timeout: float) -> list[str]:
    nist_problem = cell / "nist-problem.pddl"
    import kitcomp

    nist_problem.write_text(problem_text(kitcomp.load(cell)), encoding="utf-8")
    ours: list[Run] = []
    theirs: list[Run] = []
    faithful: list[Run] = []
    for _ in range(runs):
        ours.append(_kitcomp(cell, "lifted", timeout))
        if not theirs or theirs[-1].code == 0:  # once it finds no plan in time, it never will
            theirs.append(_nist(domain_file(), nist_problem, timeout))
        if parts <= FAITHFUL_UP_TO:
            faithful.append(_kitcomp(cell, "faithful", timeout))
    rows = [_row(parts, kits, "lifted", ours, theirs, timeout)]
    if faithful:
        rows.append(_row(parts, kits, "faithful", faithful, theirs, timeout))
    return rows


def _row(parts: int, kits: int, formulation: str, ours: list[Run], theirs: list[Run],
         timeout: float) -> str:
    ok = [r for r in ours if r.code == 0]
    nist_ok = [r for r in theirs if r.code == 0]
    mine = median([r.seconds for r in ok]) if ok else float("nan")
    p = _phases(ours)
    phases = " / ".join(f"{p[k]:.2f}" for k in ("compile", "plan", "bind", "validate")) \
        if p else "—"
    if nist_ok:
        base = median([r.seconds for r in nist_ok])
        shown, ratio = f"{base:.2f}", f"{base / mine:.1f}x" if ok else "—"
    elif theirs and theirs[-1].seconds >= timeout:
        shown, ratio = f"no plan in {timeout:g}", f"> {timeout / mine:.0f}x" if ok else "—"
    else:
        shown, ratio = f"exit {theirs[-1].code}" if theirs else "—", "—"
    memory = median([r.peak_mb for r in ok]) if ok else float("nan")
    status = "valid" if len(ok) == len(ours) else f"exit {sorted({r.code for r in ours})}"
    return (f"| {parts:,} | {kits} | {formulation} | {mine:.2f} | {phases} | {memory:.0f} | "
            f"{_steps(ours)} | {status} | {shown} | {ratio} |")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.plan", description=__doc__)
    parser.add_argument("--runs", type=int, default=RUNS)
    parser.add_argument("--timeout", type=float, default=TIMEOUT,
                        help="seconds per planner run (default %(default)s)")
    parser.add_argument("--out", type=Path, default=RESULTS / "plan.md")
    args = parser.parse_args(argv)

    header = ["| parts | kits | formulation | kitcomp plan, end to end (s) | compile / plan / "
              "bind / validate (s) | peak memory (MB) | steps | plan | NIST formulation, "
              f"ENHSP {NIST_PRESET} (s) | kitcomp faster by |",
              "|---:|---:|---|---:|---|---:|---:|---|---:|---:|"]
    rows: list[str] = []
    print("\n".join(header), flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        for spec, cell in generated(SIZES, Path(tmp)):
            parts = sum(spec.tray_stock(n) for _, n in spec.per_kit)
            for row in _cell_rows(cell, parts, spec.kits, args.runs, args.timeout):
                rows.append(row)
                print(row, flush=True)
    lines = [
        "# Planning benchmark",
        "",
        f"Machine: {platform.machine()}, Python {platform.python_version()}; "
        f"`python -m benchmarks.plan`. Medians of {args.runs} runs, each a new process, kitcomp "
        "and the NIST formulation alternating. *kitcomp plan*: `kitcomp plan CELL --json` (the "
        "JVM start included), phases as it reports them; the plan is validated against the "
        "per-part problem before it is printed. *NIST formulation*: NIST's hand-written "
        "domain-fluents.pddl with a problem for the same cell (benchmarks/nist_formulation.py), "
        f"ENHSP alone with `-planner {NIST_PRESET}`, not validated; after one run that finds "
        f"no plan within {args.timeout:g} s it is not run again for that cell. Peak memory: "
        "the whole process tree (Python and the JVM), sampled.",
        "",
        *header,
        *rows,
        "",
    ]
    write_results(args.out, lines)


if __name__ == "__main__":
    main()
