"""End-to-end benchmark of a generated cell: `python -m benchmarks.cell` (or `make bench`).

For each order, as a user runs it, each command a new process: `kitcomp generate` (the
workstation), `kitcomp plan` (the plan, validated), `kitcomp commands` (the CRCL program,
validated against NIST's schema) and `kitcomp monitor --twin` (every step carried out on the
kinematic twin and checked before and after). Wall times, medians of a few runs of the whole
chain (fewer for the 1,000-part orders), the JVM and every start-up included; the CPU seconds
of each command beside them, and the machine's load. The table is printed and written to
benchmarks/results/cell.md.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import sys
import tempfile
from pathlib import Path

from benchmarks.proc import Run, run

RESULTS = Path(__file__).resolve().parent / "results"
CRCL_SCHEMA = Path(__file__).resolve().parents[1] / "schemas" / "crcl" / \
    "CRCLProgramInstance.xsd"
#: (part types, parts per kit, kits, runs): a small order, and 1,000 parts in 20 kits of
#: 3 part types (the issue's chain) and of 10.
ORDERS = ((3, 6, 3, 3), (3, 50, 20, 3), (10, 50, 20, 1))
#: The whole chain of a 1,000-part order must take at most this long (seconds, wall).
TARGET = 120.0
COMMANDS = ("generate", "plan", "commands", "monitor")


def _kitcomp() -> str:
    return str(Path(sys.executable).with_name("kitcomp"))


def _cpu() -> float:
    """CPU seconds (user + system) of the finished children so far, their JVMs included: on a
    shared machine the wall time says how loaded it was, this what a command cost."""
    used = resource.getrusage(resource.RUSAGE_CHILDREN)
    return used.ru_utime + used.ru_stime


def _checked(cmd: list[str], ok: tuple[int, ...] = (0,)) -> tuple[Run, float]:
    before = _cpu()
    done = run(cmd)
    if done.code not in ok:
        raise SystemExit(f"{' '.join(cmd)}: exit {done.code}")
    return done, _cpu() - before


def _chain(tmp: Path, types: int, per_kit: int, kits: int) -> dict[str, object]:
    """One run of the four commands: wall and CPU seconds of each, peak memory, the monitor's
    status and the plan's length."""
    k = _kitcomp()
    cell, plan, out = tmp / "cell", tmp / "p", tmp / "m"
    cmds = {
        "generate": [k, "generate", "--parts-types", str(types), "--parts-per-kit",
                     str(per_kit), "--kits", str(kits), "-o", str(cell), "-q"],
        "plan": [k, "plan", str(cell), "-o", str(plan), "-q"],
        "commands": [k, "commands", str(plan / "plan.txt"), "--cell", str(cell), "-o",
                     str(plan / "program.xml"), "--schema", str(CRCL_SCHEMA), "-q"],
        "monitor": [k, "monitor", str(cell), "--twin", "--plan", str(plan / "plan.txt"),
                    "-o", str(out), "--json"],
    }
    done = {name: _checked(cmd, ok=(0, 1) if name == "monitor" else (0,))
            for name, cmd in cmds.items()}
    report = json.loads(done["monitor"][0].stdout)
    return {**{name: r.seconds for name, (r, _) in done.items()},
            **{f"{name}_cpu": cpu for name, (_, cpu) in done.items()},
            "peak": max(r.peak_mb for r, _ in done.values()), "status": report["status"],
            "steps": len((plan / "plan.txt").read_text().splitlines())}


def _order(types: int, per_kit: int, kits: int, runs: int) -> dict[str, object]:
    """Medians of `runs` runs of the chain (each in a new folder)."""
    found = []
    for _ in range(runs):
        with tempfile.TemporaryDirectory() as tmp:
            found.append(_chain(Path(tmp), types, per_kit, kits))
    row: dict[str, object] = {
        name: statistics.median(float(str(r[name])) for r in found)
        for name in (*COMMANDS, *(f"{c}_cpu" for c in COMMANDS), "peak")}
    row["total"] = statistics.median(sum(float(str(r[c])) for c in COMMANDS) for r in found)
    row["cpu"] = statistics.median(sum(float(str(r[f"{c}_cpu"])) for c in COMMANDS)
                                   for r in found)
    statuses = sorted({str(r["status"]) for r in found})
    return {**row, "types": types, "parts": per_kit * kits, "kits": kits, "runs": runs,
            "steps": found[0]["steps"], "status": ", ".join(statuses)}


def _line(row: dict[str, object]) -> str:
    def s(name: str) -> str:
        return f"{float(str(row[name])):.2f}"

    return (f"| {row['parts']:,} | {row['types']} | {row['kits']} | {row['steps']:,} | "
            f"{row['runs']} | {s('generate')} | {s('plan')} | {s('commands')} | "
            f"{s('monitor')} | {s('total')} | {float(str(row['monitor_cpu'])):.1f} | "
            f"{float(str(row['cpu'])):.1f} | {float(str(row['peak'])):.0f} | {row['status']} |")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.cell", description=__doc__)
    parser.add_argument("--runs", type=int, default=0,
                        help="runs of every order (default: 3, 1 for the 10-type order)")
    args = parser.parse_args(argv)
    rows = ["| parts | part types | kits | plan steps | runs | generate (s) | plan (s) | "
            "commands (s) | monitor --twin (s) | end to end (s) | CPU, monitor (s) | "
            "CPU, all four (s) | peak memory (MB) | monitor |",
            "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    print("\n".join(rows), flush=True)
    found, loads = [], []
    for types, per_kit, kits, runs in ORDERS:
        found.append(_order(types, per_kit, kits, args.runs or runs))
        loads.append(os.getloadavg()[0])
        rows.append(_line(found[-1]))
        print(rows[-1], flush=True)
    verdicts = [f"* {r['parts']:,} parts of {r['types']} types in {r['kits']} kits: "
                f"{float(str(r['total'])):.1f} s end to end, "
                f"{'within' if float(str(r['total'])) <= TARGET else 'over'} the target of "
                f"{TARGET:.0f} s; {float(str(r['cpu'])):.1f} s of CPU, "
                f"{float(str(r['monitor_cpu'])):.1f} s of it the monitor's."
                for r in found if r["parts"] == 1000]
    text = "\n".join([
        "# End-to-end benchmark of a generated cell",
        "",
        f"Machine: {platform.machine()}, {os.cpu_count()} CPU(s), Python "
        f"{platform.python_version()}, shared with other jobs (load average "
        f"{min(loads):.1f} to {max(loads):.1f} after each order); `python -m benchmarks.cell`. "
        "Each order is carried out as a user does, each command a new process (wall time, the "
        "JVM and start-ups included; medians of the runs): `kitcomp generate`, `kitcomp plan "
        "CELL -o P`, `kitcomp commands P/plan.txt --cell CELL --schema CRCLProgramInstance.xsd` "
        "(a CRCL program, validated) and `kitcomp monitor CELL --twin --plan P/plan.txt` "
        "(every step on the kinematic twin, checked before and after). CPU: user and system "
        "seconds of the processes. Peak memory: the largest process tree of the four.",
        "",
        *rows,
        "",
        *verdicts,
        "",
    ])
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "cell.md").write_text(text, encoding="utf-8")
    print(f"written to {RESULTS / 'cell.md'}")


if __name__ == "__main__":
    main()
