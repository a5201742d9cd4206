"""Reasons benchmark: `python -m benchmarks.reasons`.

What looking for a reason costs (kitcomp.planning.reasons), and how fast a slip is explained:

* On cells that have a plan (a2b2c1 and generated orders of 100 to 10,000 parts): the check
  every `kitcomp plan` runs before planning (`quick_reason`), and the whole analysis
  (`explain_unsolvable`, run when the quick check finds something or the planner says
  unsolvable or times out), in-process, medians of several runs; and `kitcomp plan CELL --json`
  as a new process, whose `times.explain` is the check's share of the whole run.
* On slips: a2b2c1 with a kit design asking 6 parts D where the cell has 4, and the 10,000-part
  order with one kit asking one part C more than its tray holds for all kits: `kitcomp plan`
  end to end as a new process (exit 1, the reason in one line).

The tables are printed and written to benchmarks/results/reasons.md.
"""

from __future__ import annotations

import json
import os
import platform
import sys
import tempfile
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path

from benchmarks.proc import Run, median, run
from benchmarks.variants import state_capacity, with_part_type_d
from kitcomp.tools.generate import spec_for, write_cell

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
EXAMPLE = ROOT / "examples" / "a2b2c1"
#: (part types, parts per kit, kits): 100, 1,000 and 10,000 parts.
SIZES = ((5, 50, 2), (5, 50, 20), (10, 50, 200))
RUNS = 3
#: A kit design's count of one tray's parts in an init file: format with kit and tray.
CAPACITY = r'(capacity-kit\.{kit}\.{tray}"/><Literal[^>]*>)\d+<'


def _kitcomp() -> str:
    return str(Path(sys.executable).with_name("kitcomp"))


def _seconds(work: Callable[[], object]) -> str:
    """`wall / CPU` seconds, medians of RUNS runs (CPU time says more on a busy machine)."""
    wall, cpu = [], []
    for _ in range(RUNS):
        started, used = time.perf_counter(), time.process_time()
        work()
        wall.append(time.perf_counter() - started)
        cpu.append(time.process_time() - used)
    return f"{median(wall):.3f} / {median(cpu):.3f}"


def _plan(cell: Path) -> tuple[Run, dict[str, object]]:
    r = run([_kitcomp(), "plan", str(cell), "--json"])
    return r, json.loads(r.stdout) if r.stdout.strip() else {}


def with_part_d(out: Path, parts: int = 4, asked: int = 6) -> Path:
    """examples/a2b2c1 with a fourth parts tray, part_d_tray, holding `parts` parts of
    sku_part_d, and a kit design asking `asked` of them (benchmarks.variants)."""
    return with_part_type_d(out, parts, asked)


def big_slip(out: Path, kits: int = 200) -> Path:
    """An order of `kits` kits of 50 parts (10,000 parts for 200) with kit 7 asking 6 parts C
    (stated by hand in its init file, over its kit design's 5): one more than the tray holds
    (1,001 of 1,000 for 200 kits)."""
    write_cell(spec_for(10, 50, kits), out)
    state_capacity(out / "init.owl", "kit_a5b5c5d5e5f5g5h5i5j5_7", "part_c_tray", 6)
    return out


def _solvable(tmp: Path) -> list[str]:
    import kitcomp
    from kitcomp.planning.reasons import explain_unsolvable, quick_reason

    rows = ["| cell | parts | kits | quick check (wall / CPU s) | whole analysis (wall / CPU s) "
            "| kitcomp plan, end to end (s) | the check's share |",
            "|---|---:|---:|---:|---:|---:|---:|"]
    cells = [("a2b2c1", EXAMPLE, 12, 1)]
    for types, per_kit, kits in SIZES:
        cell = tmp / f"c{per_kit * kits}"
        write_cell(spec_for(types, per_kit, kits), cell)
        cells.append((f"{types}/{per_kit}/{kits}", cell, per_kit * kits, kits))
    for name, cell, parts, kits in cells:
        model = kitcomp.load(cell)
        quick = _seconds(partial(quick_reason, model))
        whole = _seconds(partial(explain_unsolvable, model))
        r, doc = _plan(cell)
        times = doc.get("times", {})
        assert isinstance(times, dict) and doc.get("status") == "solved", (name, r.code)
        share = float(times.get("explain", 0.0)) / r.seconds
        rows.append(f"| {name} | {parts:,} | {kits} | {quick} | {whole} | "
                    f"{r.seconds:.2f} | {share:.1%} |")
        print(rows[-1], flush=True)
    return rows


def _slips(tmp: Path) -> list[str]:
    rows = ["| slip | parts | kitcomp plan, end to end (s) | explain (s) | exit | reason |",
            "|---|---:|---:|---:|---:|---|"]
    slips = (("a2b2c1, 6 parts D asked, 4 in the cell", with_part_d(tmp / "d"), 16),
             ("10/50/200, one kit asks 6 parts C (1,001 of 1,000)", big_slip(tmp / "big"),
              10_000))
    for name, cell, parts in slips:
        r, doc = _plan(cell)
        times = doc.get("times", {})
        reason = doc.get("reason") or {}
        assert isinstance(times, dict) and isinstance(reason, dict)
        text = str(reason.get("text", ""))
        shown = text if len(text) <= 90 else text[:87] + "..."
        rows.append(f"| {name} | {parts:,} | {r.seconds:.2f} | "
                    f"{float(times.get('explain', 0.0)):.2f} | {r.code} | {shown} |")
        print(rows[-1], flush=True)
    return rows


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        solvable = _solvable(Path(tmp))
        slips = _slips(Path(tmp))
    head = (f"Machine: {platform.machine()}, {os.cpu_count()} CPU(s), Python "
            f"{platform.python_version()}, shared with "
            "other jobs; `python -m benchmarks.reasons`. Checks in-process on the loaded model "
            f"(medians of {RUNS} runs); `kitcomp plan CELL --json` as a new process (one run). "
            "The share is `times.explain` over the whole run: every plan pays the quick check "
            "(target: at most 5 %); the whole analysis runs only when the quick check finds "
            "something, or after the planner says unsolvable or times out.")
    text = "\n".join(["# Reasons benchmark", "", head, "", "## Cells that have a plan", "",
                      *solvable, "", "## Slips", "", *slips, ""])
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "reasons.md").write_text(text, encoding="utf-8")
    print(f"written to {RESULTS / 'reasons.md'}")


if __name__ == "__main__":
    main()
