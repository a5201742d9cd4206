"""A generated order on the twins: each part gets a place of its own in its kit (the middle slot
of an odd grid too), each finished kit a place of its own in the receiver, and the monitored run
on the physics twin reaches the goal with no failure mode named."""

from __future__ import annotations

import importlib.util
import json
import math
from itertools import combinations
from pathlib import Path

import pytest
from click.testing import CliRunner, Result

from kitcomp.cli import main
from kitcomp.loaders.crcl import read_program

from .conftest import JAVA_MISSING

#: Its tests share costly module fixtures: they run on one core, so each fixture is made
#: once (make test: --dist loadgroup).
pytestmark = pytest.mark.xdist_group(__name__)

#: Two kits of 25 parts of four types: a 5 x 5 grid of slots, one in the middle of the kit tray
#: (a kit's origin), as in the 100-part order of benchmarks/twin.py.
ORDER = ("--parts-types", "4", "--parts-per-kit", "25", "--kits", "2")


def _kitcomp(*args: object) -> Result:
    return CliRunner().invoke(main, [str(a) for a in args])


@pytest.fixture(scope="module")
def planned(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """`kitcomp generate ... -o g && kitcomp plan g -o p`: the cell and its plan."""
    if JAVA_MISSING is not None:
        pytest.skip(JAVA_MISSING)
    here = tmp_path_factory.mktemp("generated")
    cell, plans = here / "g", here / "p"
    for args in (("generate", *ORDER, "-o", cell), ("plan", cell, "-o", plans, "-q")):
        done = _kitcomp(*args)
        assert done.exit_code == 0, done.output + done.stderr
    return cell, plans / "plan.txt"


def test_every_part_and_kit_is_released_at_a_place_of_its_own(
        planned: tuple[Path, Path]) -> None:
    """The program's release points, by destination (a kit, the finished-kit receiver): no two
    closer than a part is wide (4 cm), so nothing is set down on what is already there."""
    cell, plan = planned
    program = plan.parent / "program.xml"
    done = _kitcomp("commands", plan, "--cell", cell, "-o", program)
    assert done.exit_code == 0, done.stderr
    steps = {int(n): text.strip("()\n").split()
             for n, text in (line.split(" ", 1) for line in plan.read_text().splitlines())}
    releases: dict[str, list[tuple[float, float]]] = {}
    last: tuple[float, float] | None = None
    for command in read_program(program):
        if command.kind == "MoveTo" and command.pose is not None:
            last = command.pose.point[:2]
        action = steps.get(command.step, [""])
        if command.kind == "SetEndEffector" and action[0] in ("put-part", "put-kit"):
            assert last is not None
            releases.setdefault(action[3], []).append(last)  # the kit, the receiver
    assert sorted(len(v) for v in releases.values()) == [2, 25, 25]  # two kits, the receiver
    for dest, points in releases.items():
        for a, b in combinations(points, 2):
            assert math.dist(a, b) >= 0.04, (dest, a, b)


@pytest.mark.slow
@pytest.mark.skipif(importlib.util.find_spec("mujoco") is None,
                    reason="the physics twin needs the sim extra (kitcomp[sim])")
def test_a_generated_order_reaches_the_goal_on_the_physics_twin(
        planned: tuple[Path, Path]) -> None:
    """`kitcomp monitor g --twin mujoco --plan p/plan.txt -o m`: every step checks out on the
    twin's snapshots, one plan, the goal reached."""
    cell, plan = planned
    done = _kitcomp("monitor", cell, "--twin", "mujoco", "--plan", plan, "-o",
                    plan.parent.parent / "m", "--json")
    report = json.loads(done.stdout)
    modes = [(s["number"], m["name"]) for s in report["steps"] for m in s["failure_modes"]]
    assert modes == []
    assert (done.exit_code, report["status"], len(report["plans"])) == (0, "goal-reached", 1)
    assert len(report["steps"]) == len(plan.read_text().splitlines())
