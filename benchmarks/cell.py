"""End-to-end benchmark of a generated cell: `python -m benchmarks.cell` (or `make bench`).

For each order, as a user runs it, each command a new process: `kitcomp generate` (the
workstation), `kitcomp plan` (the plan, validated), `kitcomp commands` (the CRCL program,
validated against NIST's schema) and `kitcomp monitor --twin` (every step carried out on the
kinematic twin and checked before and after). Wall times of one run (the JVM and every start-up
included), the machine's load with them; the table is printed and written to
benchmarks/results/cell.md.
"""

from __future__ import annotations

import json
import os
import platform
import resource
import sys
import tempfile
from pathlib import Path

from benchmarks.proc import Run, run

RESULTS = Path(__file__).resolve().parent / "results"
CRCL_SCHEMA = Path(__file__).resolve().parents[1] / "schemas" / "crcl" / \
    "CRCLProgramInstance.xsd"
#: (part types, parts per kit, kits): a small order and a 1,000-part, 20-kit one.
ORDERS = ((3, 6, 3), (10, 50, 20))
#: The whole chain of the large order must take at most this long (seconds, wall).
TARGET = 120.0


def _kitcomp() -> str:
    return str(Path(sys.executable).with_name("kitcomp"))


#: CPU seconds (user + system) of each command measured, its JVM included: on a shared machine
#: the wall time says how loaded it was, this what the command cost.
CPU: dict[str, float] = {}


def _cpu() -> float:
    used = resource.getrusage(resource.RUSAGE_CHILDREN)
    return used.ru_utime + used.ru_stime


def _checked(cmd: list[str], ok: tuple[int, ...] = (0,)) -> Run:
    before = _cpu()
    done = run(cmd)
    CPU[cmd[1]] = _cpu() - before
    if done.code not in ok:
        raise SystemExit(f"{' '.join(cmd)}: exit {done.code}")
    return done


def _order(tmp: Path, types: int, per_kit: int, kits: int) -> dict[str, object]:
    k = _kitcomp()
    cell, plan, out = tmp / "cell", tmp / "p", tmp / "m"
    times = {
        "generate": _checked([k, "generate", "--parts-types", str(types), "--parts-per-kit",
                              str(per_kit), "--kits", str(kits), "-o", str(cell), "-q"]),
        "plan": _checked([k, "plan", str(cell), "-o", str(plan), "-q"]),
        "commands": _checked([k, "commands", str(plan / "plan.txt"), "--cell", str(cell), "-o",
                              str(plan / "program.xml"), "--schema", str(CRCL_SCHEMA), "-q"]),
        "monitor": _checked([k, "monitor", str(cell), "--twin", "--plan",
                             str(plan / "plan.txt"), "-o", str(out), "--json"], ok=(0, 1)),
    }
    report = json.loads(times["monitor"].stdout)
    steps = len((plan / "plan.txt").read_text().splitlines())
    return {"parts": per_kit * kits, "kits": kits, "steps": steps,
            **{name: r.seconds for name, r in times.items()},
            "total": sum(r.seconds for r in times.values()),
            "cpu": sum(CPU[name] for name in times), "monitor_cpu": CPU["monitor"],
            "peak": max(r.peak_mb for r in times.values()), "status": report["status"]}


def main() -> None:
    rows = ["| parts | kits | plan steps | generate (s) | plan (s) | commands (s) | monitor "
            "--twin (s) | end to end (s) | CPU, all four (s) | peak memory (MB) | monitor |",
            "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    found = []
    for types, per_kit, kits in ORDERS:
        with tempfile.TemporaryDirectory() as tmp:
            row = _order(Path(tmp), types, per_kit, kits)
        found.append(row)
        rows.append(f"| {row['parts']:,} | {row['kits']} | {row['steps']:,} | "
                    f"{row['generate']:.2f} | {row['plan']:.2f} | {row['commands']:.2f} | "
                    f"{row['monitor']:.2f} | {row['total']:.2f} | {row['cpu']:.1f} | "
                    f"{row['peak']:.0f} | "
                    f"{row['status']} |")
        print(rows[-1], flush=True)
    load = os.getloadavg()[0]
    large = found[-1]
    verdict = ("within" if float(str(large["total"])) <= TARGET else "over")
    text = "\n".join([
        "# End-to-end benchmark of a generated cell",
        "",
        f"Machine: {platform.machine()}, {os.cpu_count()} CPU(s), Python "
        f"{platform.python_version()}, shared with other jobs (load average {load:.1f} at the "
        "end); `python -m benchmarks.cell`. Each order is carried out as a user does, each "
        "command a new process (one run, wall time, the JVM and start-ups included): "
        "`kitcomp generate`, `kitcomp plan CELL -o P`, `kitcomp commands P/plan.txt --cell "
        "CELL --schema CRCLProgramInstance.xsd` (a CRCL program, validated) and `kitcomp "
        "monitor CELL --twin --plan P/plan.txt` (every step on the kinematic twin, checked "
        "before and after). Peak memory: the largest process tree of the four.",
        "",
        *rows,
        "",
        f"* {large['parts']:,} parts in {large['kits']} kits: {large['total']:.1f} s end to "
        f"end, {verdict} the target of {TARGET:.0f} s; {large['cpu']:.1f} s of CPU, "
        f"{large['monitor_cpu']:.1f} s of it the monitor's.",
        "",
    ])
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "cell.md").write_text(text, encoding="utf-8")
    print(f"written to {RESULTS / 'cell.md'}")


if __name__ == "__main__":
    main()
