"""Physics twin benchmark: `python -m benchmarks.twin`.

The a2b2c1 CRCL program (the plan of tests/data/a2b2c1-plan.txt, turned into commands as
`kitcomp commands` does) carried out on the MuJoCo twin from scenes/00-initial.json, a snapshot
taken after each step: without a fault and with a drop at step 9 (put-part). Wall seconds
against simulated seconds (how much faster than real time). Then larger cells
(benchmarks/scenes.py: trays of 30 parts on stands) built and brought to rest, and one part
carried from its tray into the kit; one 3-D picture; and whole monitored runs on the twin
(`kitcomp monitor --twin mujoco`): a2b2c1 with a drop at step 9 (re-plan included; target under
30 s) and a generated 100-part order. Medians of 3, in one process after a
warm-up (imports and MuJoCo's first model are not counted). The table is printed and written to
benchmarks/results/twin.md.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from benchmarks.scenes import kitting_scene

ROOT = Path(__file__).resolve().parents[1]
RESULTS = Path(__file__).resolve().parent / "results"
SCENE = ROOT / "examples" / "a2b2c1" / "scenes" / "00-initial.json"
PLAN = ROOT / "tests" / "data" / "a2b2c1-plan.txt"
SIZES = (100, 1_000)
RUNS = 3


def _steps() -> list[Any]:
    from kitcomp.pddl.plans import parse_plan_text

    return list(parse_plan_text(PLAN.read_text()))


def _timed(work: Callable[[], Any], runs: int) -> tuple[float, Any]:
    seconds, result = [], None
    for _ in range(runs):
        start = time.perf_counter()
        result = work()
        seconds.append(time.perf_counter() - start)
    return statistics.median(seconds), result


def _program_run(knowledge: Any, scene: Any, commands: Any, faults: dict[int, Any]) -> float:
    """Carry the program out; the simulated seconds it took."""
    from kitcomp.execution.physics import PhysicsTwin, run_program

    twin = PhysicsTwin(knowledge)
    for _ in run_program(twin, scene, commands, "bench", faults):
        pass
    return twin.engine.time


def _cell() -> Any:
    from kitcomp import load_cell

    return load_cell(ROOT / "examples" / "a2b2c1")


def _a2b2c1_rows(knowledge: Any, runs: int) -> list[str]:
    from kitcomp.execution.commands import plan_commands
    from kitcomp.execution.physics import parse_fault
    from kitcomp.loaders.scene import read_scene

    scene = read_scene(SCENE)
    commands = plan_commands(_steps(), _cell(), scene)
    rows = []
    for label, faults in (("no fault", {}), ("9:drop", {9: parse_fault("drop")})):
        wall, simulated = _timed(lambda f=faults: _program_run(knowledge, scene, commands, f),
                                 runs)
        rows.append(f"| a2b2c1, 25 steps, {label} | {len(scene.objects)} | {wall:.2f} | "
                    f"{simulated:.1f} | {simulated / wall:.0f} | {wall / 25 * 1000:.0f} |")
        print(rows[-1], flush=True)
    return rows


def _scale_rows(knowledge: Any, runs: int) -> list[str]:
    from kitcomp.execution.commands import plan_commands
    from kitcomp.execution.physics import PhysicsTwin, program_steps
    from kitcomp.loaders.scene import parse_scene
    from kitcomp.model.plan import PlanStep

    steps = [PlanStep("attach-eff", ("robot_1", "part_gripper", "part_gripper_holder")),
             PlanStep("take-part", ("robot_1", "part_1_1", "tray_1", "part_gripper",
                                    "work_table_1", "kit_1")),
             PlanStep("put-part", ("robot_1", "part_1_1", "kit_1", "work_table_1", "tray_1"))]
    rows = []
    for n in SIZES:
        scene = parse_scene(json.dumps(kitting_scene(n)), f"cell-{n}.json")
        program = program_steps(plan_commands(steps, _cell(), scene))
        twin = PhysicsTwin(knowledge)
        build, _ = _timed(lambda s=scene, t=twin: t.reset(s), runs)

        def carry(s: Any = scene, t: PhysicsTwin = twin, p: Any = program) -> float:
            t.reset(s)
            begin = t.engine.time
            for step in p:
                t.run(step.commands)
            t.snapshot()
            return t.engine.time - begin

        whole, simulated = _timed(carry, runs)
        wall = whole - build
        rows.append(f"| {n:,} objects: build and rest | {len(scene.objects):,} | {build:.2f} | "
                    "| | |")
        rows.append(f"| {n:,} objects: carry one part (3 steps) | {len(scene.objects):,} | "
                    f"{wall:.2f} | {simulated:.1f} | {simulated / wall:.0f} | "
                    f"{wall / 3 * 1000:.0f} |")
        print(*rows[-2:], sep="\n", flush=True)
    return rows


def _picture(knowledge: Any, runs: int) -> str:
    from kitcomp.errors import KitcompError
    from kitcomp.execution.physics import cell_png
    from kitcomp.loaders.scene import read_scene

    scene = read_scene(SCENE)
    try:
        seconds, png = _timed(lambda: cell_png(scene, knowledge, highlight=("part_b_1",),
                                               size=(1200, 800)), runs)
    except KitcompError as e:
        return f"3-D picture: none ({e.message()})."
    return (f"A labelled 3-D picture of the a2b2c1 cell (1200 x 800, PNG of {len(png):,} bytes): "
            f"{seconds:.2f} s.")


#: The monitored a2b2c1 run with a drop, re-plan included, must take at most this long (s).
TARGET = 30.0
#: A generated order of 100 parts: (part types, parts per kit, kits).
ORDER = (4, 25, 4)


def _monitored_rows() -> list[str]:
    """Whole monitored runs on the physics twin, each command a new process as a user runs it:
    a2b2c1 with --fail 9:drop (the re-plan, the report's 3-D pictures and every start-up
    included) and a generated 100-part order. Wall seconds of `kitcomp monitor` alone."""
    import sys
    import tempfile

    from benchmarks.proc import run

    k = str(Path(sys.executable).with_name("kitcomp"))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        here = Path(tmp)
        types, per_kit, kits = ORDER
        cases = (("a2b2c1, --fail 9:drop", ["example", "a2b2c1"], ["--fail", "9:drop"]),
                 (f"generated, {per_kit * kits} parts in {kits} kits",
                  ["generate", "--parts-types", str(types), "--parts-per-kit", str(per_kit),
                   "--kits", str(kits)], []))
        for n, (label, make, extra) in enumerate(cases):
            cell, plan, out = here / f"c{n}", here / f"p{n}", here / f"m{n}"
            for cmd in ([k, *make, "-o", str(cell), "-q"], [k, "plan", str(cell), "-o",
                                                           str(plan), "-q"]):
                if run(cmd).code != 0:
                    raise SystemExit(f"{' '.join(cmd)}: failed")
            done = run([k, "monitor", str(cell), "--twin", "mujoco", *extra, "--plan",
                        str(plan / "plan.txt"), "-o", str(out), "--json"])
            report = json.loads(done.stdout)
            modes = sorted({m["name"] for s in report["steps"] for m in s["failure_modes"]})
            rows.append(f"| {label} | {len(report['steps'])} | {len(report['plans'])} | "
                        f"{', '.join(modes) or 'none'} | {report['status']} | "
                        f"{done.seconds:.1f} | {done.peak_mb:.0f} |")
            print(rows[-1], flush=True)
    return rows


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.twin", description=__doc__)
    parser.add_argument("--runs", type=int, default=RUNS)
    parser.add_argument("--out", type=Path, default=RESULTS / "twin.md")
    args = parser.parse_args(argv)
    from kitcomp.loaders import load_knowledge

    knowledge = load_knowledge()
    _timed(lambda: _a2b2c1_rows(knowledge, 1), 1)  # warm-up: imports, MuJoCo's first model
    header = ["| run | objects | wall (s) | simulated (s) | faster than real time | "
              "wall per step (ms) |", "|---|---:|---:|---:|---:|---:|"]
    print("\n".join(header), flush=True)
    rows = _a2b2c1_rows(knowledge, args.runs) + _scale_rows(knowledge, args.runs)
    picture = _picture(knowledge, args.runs)
    print(picture)
    monitored = ["| `kitcomp monitor --twin mujoco` | steps | plans | failure modes | status | "
                 "wall (s) | peak memory (MB) |", "|---|---:|---:|---|---|---:|---:|"]
    print("\n".join(monitored), flush=True)
    monitored += _monitored_rows()
    a2b2c1 = float(monitored[2].split("|")[6])
    verdict = (f"The monitored a2b2c1 run with a drop took {a2b2c1:.1f} s: "
               f"{'within' if a2b2c1 <= TARGET else 'over'} the {TARGET:.0f} s target.")
    print(verdict)
    lines = ["# Physics twin benchmark", "",
             f"Machine: {platform.machine()}, Python {platform.python_version()}; "
             f"`python -m benchmarks.twin`. Medians of {args.runs} runs in one process after a "
             "warm-up. *a2b2c1*: the program of tests/data/a2b2c1-plan.txt from "
             "scenes/00-initial.json, a settled snapshot after every step. *N objects*: "
             "benchmarks/scenes.py's cells (30 parts to a tray), built as a MuJoCo model and "
             "brought to rest, then one part carried into the kit.", "",
             *header, *rows, "", picture, "",
             "Monitored runs (`kitcomp monitor CELL --twin mujoco --plan PLAN`, a new process "
             "each, after `kitcomp plan`): every step carried out on the twin and checked, the "
             "re-plans and report.html's pictures included.", "", *monitored, "", verdict, ""]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines), encoding="utf-8")


if __name__ == "__main__":
    main()
