"""Names that are no safe PDDL names (PDDL's own words, a type's name, case clashes, non-ASCII)
are renamed in every file kitcomp writes; plans come back under the ontology's names where the
output says so, and plan.txt beside the PDDL uses the PDDL's."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import kitcomp
from kitcomp.model import PlanStep
from kitcomp.pddl.names import RESERVED, NameMap, Names
from kitcomp.planning import unified
from kitcomp.planning.validate import check_pddl

from .conftest import EXAMPLE, needs_java
from .refusals import invoke

#: Parts renamed to names a planner or unified-planning refuses as they are: every part A and B,
#: so that any plan puts odd names into the kit.
RENAMES = {"part_a_1": "not", "part_a_2": "either", "part_a_3": "object", "part_a_4": "and",
           "part_b_1": "KitTray", "part_b_2": "robot", "part_b_3": "kittray", "part_b_4": "part_ä"}


def test_pddl_names_are_safe_and_distinct_across_namespaces() -> None:
    taken: set[str] = set()
    types = NameMap(["KitTray", "Part"], taken)
    objects = NameMap(["not", "and", "kittray", "KitTray", "p(a)2", "kit_ä", "Define"], taken)
    assert types.pddl("KitTray") == "KitTray"
    pddl = {n: objects.pddl(n) for n in ("not", "and", "kittray", "KitTray", "p(a)2", "kit_ä",
                                         "Define")}
    assert pddl["not"] == "not-2" and pddl["and"] == "and-2" and pddl["Define"] == "Define-2"
    assert pddl["p(a)2"] == "p_a_2" and pddl["kit_ä"] == "kit__"
    lowered = [p.lower() for p in pddl.values()]
    assert len(set(lowered)) == len(lowered) and "kittray" not in lowered
    assert not set(lowered) & RESERVED
    assert all(objects.original(p.upper()) == o for o, p in pddl.items())


def test_the_problem_and_domain_names_are_safe_too() -> None:
    model = kitcomp.load(EXAMPLE)
    odd = Names(type(model)(model.domain, type(model.problem)(
        "cell ä", model.problem.domain_name, model.problem.objects, model.problem.init,
        model.problem.values, model.problem.goal)))
    assert odd.problem == "cell__" and odd.domain == model.domain.name
    assert Names(model).objects.renamed() == []


@pytest.fixture
def odd_cell(example_copy: Path) -> Path:
    """a2b2c1 with parts named as RENAMES says."""
    for file in ("init.owl", "goal.owl"):
        text = (example_copy / file).read_text(encoding="utf-8")
        for old, new in RENAMES.items():
            text = text.replace(f'cell:{old}"', f'cell:{new}"')
        (example_copy / file).write_text(text, encoding="utf-8")
    model = kitcomp.load(example_copy)
    assert set(RENAMES.values()) <= {o.name for o in model.problem.objects}
    return example_copy


@needs_java
def test_plan_files_under_out_validate_together(odd_cell: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = invoke(["plan", odd_cell, "-o", out, "--json", "--validator", "both"])
    assert result.exit_code == 0, result.stderr
    doc = json.loads((out / "plan.json").read_text(encoding="utf-8"))
    assert json.loads(result.stdout) == doc
    used = {a for s in doc["plan"] for a in s["args"]}
    assert len(used & set(RENAMES.values())) == 4  # two parts A and two parts B
    pddl_used = {a for s in doc["pddl_plan"] for a in s["args"]}
    assert not pddl_used & set(RENAMES.values())  # every odd name renamed in the PDDL
    text = (out / "plan.txt").read_text(encoding="utf-8")
    assert text.splitlines() == [f"{i} ({' '.join([s['action'], *s['args']])})"
                                 for i, s in enumerate(doc["pddl_plan"], start=1)]
    domain = (out / "domain.pddl").read_text(encoding="utf-8")
    problem = (out / "problem.pddl").read_text(encoding="utf-8")
    steps = [PlanStep(s["action"], tuple(s["args"])) for s in doc["pddl_plan"]]
    assert check_pddl(domain, problem, steps) is None
    up = unified.read_pddl_texts(domain, problem, ("domain.pddl", "problem.pddl"))
    assert unified.validation_message(up, steps) is None


@needs_java
def test_the_printed_plan_says_which_names_it_uses(odd_cell: Path) -> None:
    result = invoke(["plan", odd_cell])
    assert result.exit_code == 0, result.stderr
    first, *steps = result.stdout.splitlines()
    assert first.startswith("; the ontology's names; in the PDDL files")
    renamed = {o for o in RENAMES.values() if f" {o} " in first}
    assert len(renamed) == 4 and all(any(f" {o} " in s for s in steps) for o in renamed)


def test_a_class_named_like_a_reserved_word_is_renamed() -> None:
    types = NameMap(["Object", "Number", "Kit"])
    assert (types.pddl("Object"), types.pddl("Number"), types.pddl("Kit")) == \
        ("Object-2", "Number-2", "Kit")
