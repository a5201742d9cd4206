"""The planner interface: engines by name, what a problem needs, configurations checked before
a planner runs, time limits, and engines added with one registry line."""

from __future__ import annotations

import importlib.util
import os
import time
from dataclasses import replace
from pathlib import Path

import pytest

import kitcomp
from kitcomp.errors import PlanningError
from kitcomp.model import Compiled
from kitcomp.planning import plan, plan_pddl, planners, registry
from kitcomp.planning.engine import Config, Formulation, Task, Verdict, needs
from kitcomp.planning.enhsp import Enhsp, configure

from .conftest import EXAMPLE, needs_java

LPG = importlib.util.find_spec("up_lpg") is not None
TAMER = importlib.util.find_spec("up_tamer") is not None
needs_lpg = pytest.mark.skipif(not LPG, reason="LPG is not installed (pip install 'kitcomp[lpg]')")
needs_tamer = pytest.mark.skipif(not TAMER,
                                 reason="tamer is not installed (pip install 'kitcomp[tamer]')")


@pytest.fixture(scope="module")
def a2b2c1() -> Compiled:
    return kitcomp.load(EXAMPLE)


def test_kitcomp_engines_do_not_shadow_unified_planning_ones() -> None:
    names = planners()
    assert names[:4] == ["enhsp", "enhsp-any", "enhsp-opt", "lpg"]
    assert all(n.startswith("up:") for n in names[4:])
    assert "up:enhsp" in names  # up-enhsp's own engine, under its own name
    assert registry.engine("up:enhsp").name == "up:enhsp"
    with pytest.raises(PlanningError, match=r"unknown planner 'tamer' \(unified-planning's "
                       r"tamer is up:tamer\)") if TAMER else pytest.raises(PlanningError):
        registry.engine("tamer")


def test_what_a_problem_needs(a2b2c1: Compiled) -> None:
    need = needs(a2b2c1)
    assert need.features == {"type-hierarchy", "numeric-fluents", "numeric-equality",
                             "numeric-updates"}
    assert need.where["numeric-updates"] == "action put-part: increase"
    no_numbers = Compiled(replace(a2b2c1.domain, functions=(), actions=()),
                          replace(a2b2c1.problem, values=(),
                                  goal=a2b2c1.problem.goal[:1]))
    assert "numeric-fluents" not in needs(no_numbers).features


class Broken:
    """An engine that drops a step of ENHSP's plan: added with one registry line."""

    name = "broken"

    def __init__(self) -> None:
        self.enhsp = Enhsp("enhsp")

    def supports(self) -> frozenset[str]:
        return self.enhsp.supports()  # type: ignore[return-value]

    def check(self) -> None:
        self.enhsp.check()

    def configure(self, text: str | None, formulation: Formulation) -> Config:
        return self.enhsp.configure(text, formulation)

    def solve(self, task: Task, config: Config, timeout: float | None) -> Verdict:
        found = self.enhsp.solve(task, config, timeout)
        return replace(found, steps=found.steps[:6] + found.steps[7:])


@pytest.mark.slow
@needs_java
def test_a_planner_is_one_registry_line_and_its_plan_is_validated(
        monkeypatch: pytest.MonkeyPatch, a2b2c1: Compiled) -> None:
    monkeypatch.setitem(registry.ENGINES, "broken", Broken)
    for formulation in ("faithful", "lifted"):
        result = plan(a2b2c1, "broken", formulation=formulation)  # type: ignore[arg-type]
        assert result.status == "error" and not result.steps
        assert result.planner == "broken"
        assert "does not validate" in result.message


@needs_java
@pytest.mark.parametrize("timeout", [float("inf"), 1e300])
def test_an_infinite_time_limit_is_no_limit(a2b2c1: Compiled, timeout: float) -> None:
    assert plan(a2b2c1, timeout=timeout).status == "solved"


@pytest.mark.parametrize("timeout", [float("nan"), 0.0, -1.0, "soon"])
def test_a_time_limit_that_is_no_positive_number_is_refused(a2b2c1: Compiled,
                                                            timeout: object) -> None:
    with pytest.raises(PlanningError, match="timeout must be a"):
        plan(a2b2c1, timeout=timeout)  # type: ignore[arg-type]
    with pytest.raises(PlanningError, match="timeout must be a"):
        plan_pddl("d.pddl", "p.pddl", timeout=timeout)  # type: ignore[arg-type]


# --------------------------------------------------------------------------- ENHSP's flags


@pytest.mark.parametrize(("text", "said"), [
    ("-h blah", "-h takes aibr, blcost, blind, hadd"),
    ("--bogus", "--bogus: not an ENHSP flag kitcomp passes on"),
    ("-h", "-h needs a value"),
    ("-h -s gbfs", "-h needs a value"),
    ("-planner sat-bogus", "-planner takes sat-hmrp"),
    ("-planner sat-hmrp -ha true", "-planner sets every other flag itself"),
    ("-s gbfs -s gbfs", "-s is given twice"),
    ("-dl nan", "-dl takes a finite number"),
    ("-s wa_star_4", "ENHSP has no such search"),
    ("-sp plan.txt", "kitcomp gives ENHSP its files"),
    ("-anytime", "an anytime search does not end by itself"),
    ("hadd", "unknown ENHSP configuration 'hadd'"),
])
def test_a_bad_enhsp_configuration_is_refused_in_one_line(text: str, said: str) -> None:
    with pytest.raises(PlanningError) as info:
        configure(text)
    assert said in info.value.message()
    assert "\n" not in info.value.message()


@pytest.mark.parametrize(("text", "proves"), [
    ("-h hadd -s gbfs", True),
    ("sat-hmrp", True),
    ("-s WAStar -h hrmax", True),
    ("-h hadd -s gbfs -dl 3", False),       # a bound on the plan's cost
    ("-h hadd -ha true", False),           # helpful actions prune
    ("-h hadd -ht true", False),
    ("-h hadd -s ehs", False),             # enforced hill-climbing
    ("-h hadd -tolerance 0.1", False),
    ("sat-hmrphj", False),
    ("-planner sat-hmrph", False),
])
def test_completeness_is_read_from_the_flags(text: str, proves: bool) -> None:
    assert configure(text).complete is proves


def test_a_preset_has_one_name_however_it_is_given() -> None:
    assert configure("sat-hmrphj").label == configure("-planner sat-hmrphj").label == \
        "sat-hmrphj"
    assert configure("  -h hadd   -s gbfs ").label == "-h hadd -s gbfs"


@pytest.mark.slow
@needs_java
def test_a_bounded_search_proves_nothing(a2b2c1: Compiled, tmp_path: Path) -> None:
    """ENHSP says "Problem unsolvable" when its cost bound cuts every plan: kitcomp runs a
    complete search, which finds one."""
    for formulation in ("faithful", "lifted"):
        result = plan(a2b2c1, configuration="-h hadd -s gbfs -dl 3",
                      formulation=formulation)  # type: ignore[arg-type]
        assert result.status == "solved", result.message
        assert "-h hadd -s gbfs -dl 3, then -h hadd -s gbfs" in result.configuration
    domain, problem = kitcomp.write_pddl(a2b2c1, tmp_path)
    result = plan_pddl(domain, problem, configuration="-h hadd -s gbfs -dl 3")
    assert result.status == "solved", result.message
    assert result.configuration == "-h hadd -s gbfs -dl 3, then -h hadd -s gbfs"


# -------------------------------------------------------------------------- other engines


@needs_lpg
def test_the_lifted_files_written_are_what_the_planner_was_given(tmp_path: Path) -> None:
    """ENHSP reads a count left without a value (none can be reached); LPG gets every one."""
    from click.testing import CliRunner

    from kitcomp.cli import main

    counts = {}
    for planner in ("enhsp", "lpg"):
        out = tmp_path / planner
        done = CliRunner().invoke(main, ["plan", str(EXAMPLE), "--planner", planner, "-o",
                                         str(out), "-q"])
        assert done.exit_code == 0, done.output
        text = (out / "lifted-problem.pddl").read_text()
        counts[planner] = text.count("(count-found-part-and-part-location-partstray ")
    assert counts == {"enhsp": 3, "lpg": 27}


@needs_lpg
def test_lpg_plans_and_its_plan_is_validated(a2b2c1: Compiled, tmp_path: Path) -> None:
    for formulation in ("faithful", "lifted"):
        result = plan(a2b2c1, "lpg", formulation=formulation)  # type: ignore[arg-type]
        assert result.status == "solved", result.message
        assert result.planner == "lpg" and result.configuration.startswith("-n 1")
        put = [s.args[1] for s in result.steps if s.action == "put-part"]
        assert len(put) == len(set(put)) == 5
        assert sorted(p[:6] for p in put) == ["part_a", "part_a", "part_b", "part_b", "part_c"]
    domain, problem = kitcomp.write_pddl(a2b2c1, tmp_path)
    result = plan_pddl(domain, problem, "lpg")
    assert result.status == "solved", result.message
    with pytest.raises(PlanningError, match="-cputime is not a flag kitcomp passes to LPG"):
        plan(a2b2c1, "lpg", configuration="-cputime 5")


@needs_lpg
def test_lpg_is_refused_a_problem_with_negative_conditions(tmp_path: Path) -> None:
    domain, problem = _tiny(tmp_path, "(not (done))")
    with pytest.raises(PlanningError) as info:
        plan_pddl(domain, problem, "lpg")
    assert info.value.message() == (
        "planner lpg cannot plan this problem: it needs negative conditions (action go: "
        "(not (done))), which lpg does not support")


@needs_tamer
def test_tamer_through_unified_planning(a2b2c1: Compiled, tmp_path: Path) -> None:
    with pytest.raises(PlanningError, match=r"planner up:tamer cannot plan this problem: it "
                       r"needs a type hierarchy \(type "):
        plan(a2b2c1, "up:tamer")
    domain, problem = _tiny(tmp_path, "(not (done))")
    result = plan_pddl(domain, problem, "up:tamer")
    assert result.status == "solved", result.message
    assert [s.text() for s in result.steps] == ["(go b1)"]
    assert result.planner == "up:tamer"


def _tiny(tmp_path: Path, precondition: str) -> tuple[Path, Path]:
    domain, problem = tmp_path / "d.pddl", tmp_path / "p.pddl"
    domain.write_text(f"""(define (domain tiny)
  (:requirements :strips :typing :negative-preconditions)
  (:types box)
  (:predicates (at ?b - box) (done))
  (:action go :parameters (?b - box) :precondition {precondition}
   :effect (and (at ?b) (done))))
""", encoding="utf-8")
    problem.write_text("""(define (problem t) (:domain tiny)
  (:objects b1 - box) (:init) (:goal (and (at b1) (done))))
""", encoding="utf-8")
    return domain, problem


# ------------------------------------------------------------------------------- start-up


def _children() -> list[int]:
    """The processes this one started that still run (Linux /proc)."""
    found: list[int] = []
    for task in Path("/proc/self/task").glob("*/children"):
        found += [int(p) for p in task.read_text().split()]
    return found


@needs_java
@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs Linux /proc")
@pytest.mark.parametrize("formulation", ["lifted", "faithful"])
def test_a_planner_started_early_is_used_or_killed(a2b2c1: Compiled,
                                                   formulation: Formulation) -> None:
    """ENHSP started for the lifted problem plans it; a request it does not fit (the faithful
    problem, other flags) is planned by a new process, and the early one is killed."""
    from kitcomp.planning import starting

    before = set(_children())
    with starting("enhsp", None, "lifted"):
        assert len(set(_children()) - before) == 1  # the JVM, waiting for its problem
        result = plan(a2b2c1, formulation=formulation)
        assert result.status == "solved", result.message
    assert set(_children()) <= before
    with starting("no-such-planner"), starting("enhsp", "-h blah"):
        assert set(_children()) <= before  # nothing started for a request that cannot be


@pytest.mark.slow
@needs_java
def test_enhsp_classes_are_loaded_from_an_archive_made_once(
        a2b2c1: Compiled, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("KITCOMP_CACHE", str(tmp_path / "cache"))
    assert plan(a2b2c1).status == "solved"
    (archive,) = (tmp_path / "cache").glob("classes-enhsp-*.jsa")
    made = archive.stat().st_mtime_ns
    assert plan(a2b2c1).status == "solved"
    assert archive.stat().st_mtime_ns == made
    assert len(list((tmp_path / "cache").glob("classes-*"))) == 1
    monkeypatch.setenv("KITCOMP_CACHE", "off")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert plan(a2b2c1).status == "solved"
    assert not (tmp_path / "home").exists()


@pytest.mark.slow
@needs_java
def test_class_archives_do_not_pile_up(a2b2c1: Compiled, tmp_path: Path,
                                       monkeypatch: pytest.MonkeyPatch) -> None:
    """Each new environment makes an archive of its own (about 3 MB): the oldest go."""
    from kitcomp.planning.java import MAX_ARCHIVES, STALE_SECONDS

    cache = tmp_path / "cache"
    cache.mkdir()
    now = time.time()
    old = [cache / f"classes-enhsp-old{n}.jsa" for n in range(MAX_ARCHIVES + 1)]
    for n, path in enumerate(old):
        path.write_bytes(b"x")
        os.utime(path, (now - 1000 + n, now - 1000 + n))
    stale, fresh = cache / "classes-enhsp-x.1.tmp", cache / "classes-enhsp-y.2.tmp"
    for path, age in ((stale, STALE_SECONDS + 60), (fresh, 60)):
        path.write_bytes(b"x")
        os.utime(path, (now - age, now - age))
    monkeypatch.setenv("KITCOMP_CACHE", str(cache))
    assert plan(a2b2c1).status == "solved"
    left = sorted(p.name for p in cache.glob("classes-*.jsa"))
    assert len(left) == MAX_ARCHIVES
    assert not old[0].exists() and not old[1].exists() and old[2].exists()
    assert not stale.exists() and fresh.exists()


@needs_java
@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs Linux /proc")
def test_a_session_keeps_the_next_planner_ready(a2b2c1: Compiled) -> None:
    """The monitor's re-plans: between two requests one planner process waits for the next
    problem; closing the session stops it."""
    from kitcomp.planning.session import Session

    before = set(_children())
    with Session() as again:
        for _ in range(2):
            assert again(a2b2c1).status == "solved"
            assert len(set(_children()) - before) == 1
    assert set(_children()) <= before
