"""Start-up benchmark: `python -m benchmarks.startup` (or `make bench`).

Small cells are planned in well under a second, so what a plan costs besides the planner's own
search is measured here, side by side in one run (alternating, medians):

* `kitcomp plan CELL` end to end, a new process (read the OWL files, compile, plan the lifted
  formulation with ENHSP, bind, validate), against ENHSP alone on the lifted PDDL kitcomp writes
  for the cell, with the same search flags: as a user runs it (`java -jar enhsp.jar ...`) and
  with the JVM options kitcomp gives it;
* re-plans as the execution monitor makes them: its planner called again and again in one
  process (kitcomp.cli.common.planner_for(..., again=True), the planner the monitor calls: a
  kitcomp.planning.session.Session), the first call and the later ones, against ENHSP alone and
  against `kitcomp plan` as a new process.

Cells: examples/a2b2c1 and a generated 6-part cell (3 part types, 6 parts per kit, 1 kit). The
tables are printed and written to benchmarks/results/startup.md.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

from benchmarks.proc import median, run, write_results
from kitcomp.tools.generate import spec_for, write_cell

ROOT = Path(__file__).resolve().parent.parent
RESULTS = Path(__file__).resolve().parent / "results"
RUNS = 9
REPLANS = 6
FLAGS = ("-npm", "-h", "hadd", "-s", "gbfs")  # the lifted formulation's default search

#: One process that plans a cell again and again with the monitor's planner; prints seconds.
REPLAN_SCRIPT = """
import json, sys, time
import kitcomp
from kitcomp.cli.common import planner_for
model = kitcomp.load(sys.argv[1])
plan = planner_for("enhsp", None, None, again=True)
seconds = []
for _ in range(int(sys.argv[2])):
    time.sleep(0.5)  # the monitor checks steps between re-plans
    started = time.perf_counter()
    result = plan(model)
    seconds.append(time.perf_counter() - started)
    assert result.solved, result.message
print(json.dumps(seconds))
"""


def _kitcomp() -> str:
    return str(Path(sys.executable).with_name("kitcomp"))


def _enhsp(out: Path, tuned: bool) -> list[str]:
    from kitcomp.planning.enhsp_process import jar
    from kitcomp.planning.java import JVM_OPTIONS, QUICK_JVM_OPTIONS, check_java

    options = [*JVM_OPTIONS, *QUICK_JVM_OPTIONS] if tuned else []
    return [check_java(), *options, "-jar", str(jar()), "-o", str(out / "lifted-domain.pddl"),
            "-f", str(out / "lifted-problem.pddl"), "-sp", str(out / "enhsp-plan.txt"), *FLAGS]


def _cells(tmp: Path) -> list[tuple[str, Path]]:
    six = tmp / "six"
    write_cell(spec_for(3, 6, 1), six)
    return [("a2b2c1", ROOT / "examples" / "a2b2c1"), ("6 parts (3/6/1)", six)]


def _plan_rows(cells: list[tuple[str, Path]], tmp: Path, runs: int) -> list[str]:
    rows = []
    for name, cell in cells:
        out = tmp / f"out-{cell.name}"
        subprocess.run([_kitcomp(), "plan", str(cell), "-o", str(out), "-q"], check=True,
                       capture_output=True)
        ours, plain, tuned = [], [], []
        for _ in range(runs):
            ours.append(run([_kitcomp(), "plan", str(cell), "-q"]))
            plain.append(run(_enhsp(out, tuned=False)))
            tuned.append(run(_enhsp(out, tuned=True)))
        assert all(r.code == 0 for r in (*ours, *plain, *tuned))
        k, p, t = (median([r.seconds for r in rs]) for rs in (ours, plain, tuned))
        rows.append(f"| {name} | {k:.2f} | {p:.2f} | {k / p:.2f}x | {t:.2f} | {k / t:.2f}x |")
    return rows


def _replan_rows(cells: list[tuple[str, Path]], tmp: Path, runs: int) -> list[str]:
    rows = []
    for name, cell in cells:
        out = tmp / f"out-{cell.name}"
        calls, alone, process = [], [], []
        for _ in range(max(1, runs // 3)):
            done = run([sys.executable, "-c", REPLAN_SCRIPT, str(cell), str(REPLANS)])
            assert done.code == 0
            calls.append(json.loads(done.stdout))
            for _ in range(3):
                alone.append(run(_enhsp(out, tuned=False)).seconds)
                process.append(run([_kitcomp(), "plan", str(cell), "-q"]).seconds)
        first = median([c[0] for c in calls])
        later = median([s for c in calls for s in c[1:]])
        a, p = median(alone), median(process)
        rows.append(f"| {name} | {first:.2f} | {later:.2f} | {a:.2f} | {later / a:.2f}x | "
                    f"{p:.2f} |")
    return rows


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.startup", description=__doc__)
    parser.add_argument("--runs", type=int, default=RUNS)
    parser.add_argument("--out", type=Path, default=RESULTS / "startup.md")
    args = parser.parse_args(argv)
    plan_head = ["| cell | kitcomp plan, end to end (s) | ENHSP alone, `java -jar` (s) | "
                 "kitcomp / ENHSP | ENHSP alone, kitcomp's JVM options, no class archive (s) | "
                 "kitcomp / ENHSP |",
                 "|---|---:|---:|---:|---:|---:|"]
    replan_head = ["| cell | first plan in the process (s) | each re-plan (s) | ENHSP alone, "
                   "`java -jar` (s) | re-plan / ENHSP | `kitcomp plan`, a new process (s) |",
                   "|---|---:|---:|---:|---:|---:|"]
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    with tempfile.TemporaryDirectory() as tmp:
        cells = _cells(Path(tmp))
        plan_rows = _plan_rows(cells, Path(tmp), args.runs)
        print("\n".join([*plan_head, *plan_rows]), flush=True)
        replan_rows = _replan_rows(cells, Path(tmp), args.runs)
        print("\n".join([*replan_head, *replan_rows]), flush=True)
    lines = [
        "# Start-up benchmark",
        "",
        f"Machine: {platform.machine()}, {os.cpu_count()} CPU(s), Python "
        f"{platform.python_version()}"
        + (f", load average {load:.1f} at the start" if load is not None else "") + "; "
        f"`python -m benchmarks.startup`. Medians of {args.runs} runs, kitcomp and ENHSP "
        "alternating, each a new process. *kitcomp plan*: `kitcomp plan CELL -q` (read the OWL "
        "files, compile, plan the lifted formulation, bind, validate). *ENHSP alone*: ENHSP on "
        "the lifted PDDL kitcomp writes for the cell (`plan -o`), with the same search "
        f"(`{' '.join(FLAGS[1:])}`), as `java -jar enhsp.jar` and with the JVM options kitcomp "
        "gives it.",
        "",
        *plan_head,
        *plan_rows,
        "",
        "Re-plans as the execution monitor makes them: its planner (a planning session, "
        f"what the monitor calls) called {REPLANS} times in one process; the first call "
        "imports what planning needs, and each later one pays neither Python's start nor an "
        "import nor the JVM's (the session starts the next JVM when a call ends). Medians over "
        f"{max(1, args.runs // 3)} such processes; ENHSP alone and `kitcomp plan` alternate "
        "with them.",
        "",
        *replan_head,
        *replan_rows,
        "",
    ]
    write_results(args.out, lines)


if __name__ == "__main__":
    main()
