"""A large scene is evaluated in row blocks of the rectangles a question needs; the answers must
be the ones the whole N-by-N tables give."""

from __future__ import annotations

import pytest
from benchmarks.scenes import kitting_scene

from kitcomp.loaders import load_knowledge
from kitcomp.loaders.scene import scene_from_doc
from kitcomp.model.knowledge import Knowledge
from kitcomp.perception import evaluate
from kitcomp.perception.checks import all_bindings, spatial_facts
from kitcomp.perception.evaluate import Evaluator
from kitcomp.perception.explain import explain


@pytest.fixture(scope="module")
def knowledge() -> Knowledge:
    return load_knowledge()


def _both(knowledge: Knowledge, monkeypatch: pytest.MonkeyPatch,
          objects: int) -> tuple[Evaluator, Evaluator]:
    scene = scene_from_doc(kitting_scene(objects), "generated", None, knowledge.class_names())
    whole = Evaluator(knowledge, scene)
    assert whole.full
    monkeypatch.setattr(evaluate, "FULL_TABLE_OBJECTS", 0)
    monkeypatch.setattr(evaluate, "BLOCK_ENTRIES", 997)  # many small, uneven blocks
    blocked = Evaluator(knowledge, scene)
    assert not blocked.full
    return whole, blocked


def test_blocked_listing_equals_whole_tables(knowledge: Knowledge,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    whole, blocked = _both(knowledge, monkeypatch, 140)
    facts, looked = spatial_facts(whole)
    assert spatial_facts(blocked) == (facts, looked)
    predicates = {a.predicate for a in facts}
    assert {"part-location-partstray", "endeffector-location-endeffectorholder",
            "robot-with-no-endeffector"} <= predicates
    assert "robot-empty" not in predicates  # it wears no end effector: nothing to hold with
    parts = sum(o.cls == "Part" for o in whole.scene.objects)
    assert parts > 100
    # every part lies in its tray
    assert sum(a.predicate == "part-location-partstray" for a in facts) == parts


def test_blocked_answers_and_explanations_equal_whole_tables(
        knowledge: Knowledge, monkeypatch: pytest.MonkeyPatch) -> None:
    whole, blocked = _both(knowledge, monkeypatch, 60)
    bindings = all_bindings(whole)
    assert len(bindings) > 200
    for lit in bindings[::3]:
        a = lit.atom
        assert blocked.holds(a.predicate, a.args) == whole.holds(a.predicate, a.args), a
    for lit in bindings[::23]:
        a = lit.atom
        assert explain(blocked, a.predicate, a.args) == explain(whole, a.predicate, a.args), a
