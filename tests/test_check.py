"""check-predicates on the shipped scenes: good steps hold, failed steps name what broke."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main
from kitcomp.loaders import load_knowledge
from kitcomp.loaders.plan import parse_step
from kitcomp.loaders.scene import read_scene
from kitcomp.model.knowledge import Knowledge
from kitcomp.perception.checks import action_literals, all_bindings, run_checks
from kitcomp.perception.evaluate import Evaluator

from .conftest import EXAMPLE, ONTOLOGIES

SCENES = EXAMPLE / "scenes"
ATTACH_TRAY = "attach-eff robot_1 tray_gripper tray_gripper_holder"
TAKE_TRAY = "take-kit-tray robot_1 kit_tray_1 empty_kit_tray_supply tray_gripper work_table_1"
PUT_TRAY = "put-kit-tray robot_1 kit_tray_1 work_table_1"
TAKE_B = "take-part robot_1 part_b_1 part_b_tray part_gripper work_table_1 kit_a2b2c1"
PUT_B = "put-part robot_1 part_b_1 kit_a2b2c1 work_table_1 part_b_tray"

# (scene, action, phase): each scene is the state after one plan step and before the next.
GOOD = [
    ("00-initial", ATTACH_TRAY, "pre"),
    ("01-after-attach-tray-gripper", ATTACH_TRAY, "post"),
    ("01-after-attach-tray-gripper", TAKE_TRAY, "pre"),
    ("02-after-take-kit-tray", TAKE_TRAY, "post"),
    ("02-after-take-kit-tray", PUT_TRAY, "pre"),
    ("03-after-put-kit-tray", PUT_TRAY, "post"),
    ("03-after-put-kit-tray", "create-kit kit_a2b2c1 kit_tray_1 work_table_1", "pre"),
    ("03-after-put-kit-tray", "remove-eff robot_1 tray_gripper tray_gripper_holder", "pre"),
    ("04-after-attach-part-gripper", "look-for-part robot_1 part_b_1 part_b_tray part_gripper",
     "pre"),
    ("04-after-attach-part-gripper", TAKE_B, "pre"),
    ("05-after-take-part-b", TAKE_B, "post"),
    ("05-after-take-part-b", PUT_B, "pre"),
    ("06-after-put-part-b", PUT_B, "post"),
]


@pytest.fixture(scope="module")
def knowledge() -> Knowledge:
    return load_knowledge()


def _checks(knowledge: Knowledge, scene: str, action: str, phase: str, explain: bool = False):
    ev = Evaluator(knowledge, read_scene(SCENES / f"{scene}.json", knowledge.class_names()))
    return run_checks(ev, action_literals(knowledge, parse_step(action), phase), explain)


@pytest.mark.parametrize(("scene", "action", "phase"), GOOD)
def test_every_spatial_condition_holds_in_the_good_scenes(
    knowledge: Knowledge, scene: str, action: str, phase: str
) -> None:
    checks = _checks(knowledge, scene, action, phase)
    spatial = [c for c in checks if c.spatial]
    assert spatial, "the action has spatial conditions"
    assert [c for c in spatial if not c.ok] == []


def test_dropped_part_breaks_exactly_part_location_kit(knowledge: Knowledge) -> None:
    checks = _checks(knowledge, "90-failed-part-dropped", PUT_B, "post", explain=True)
    failed = [c for c in checks if not c.ok]
    assert [(c.predicate, c.args) for c in failed] == [
        ("part-location-kit", ("part_b_1", "kit_a2b2c1"))]
    assert "x: DC, gap 0.073 m" in failed[0].explanation
    assert "RestsIn" in failed[0].explanation


def test_tray_not_released_breaks_the_put_kit_tray_effects(knowledge: Knowledge) -> None:
    checks = _checks(knowledge, "91-failed-kittray-not-on-table", PUT_TRAY, "post", True)
    failed = {(c.predicate, c.expected) for c in checks if not c.ok}
    assert failed == {
        ("kittray-location-worktable", True), ("on-worktable-kittray", True),
        ("robot-empty", True), ("kittray-location-robot", False),
        ("robot-holds-kittray", False), ("worktable-empty", False),
    }
    on_table = next(c for c in checks if c.predicate == "kittray-location-worktable")
    assert "z: DC, gap 0.050 m" in on_table.explanation


def test_non_spatial_predicates_are_reported_not_guessed(knowledge: Knowledge) -> None:
    checks = _checks(knowledge, "06-after-put-part-b", PUT_B, "post")
    flags = [c for c in checks if c.predicate == "part-not-searched"]
    assert flags and flags[0].holds is None and not flags[0].spatial


def test_listing_finds_the_initial_state(knowledge: Knowledge) -> None:
    ev = Evaluator(knowledge, read_scene(SCENES / "00-initial.json", knowledge.class_names()))
    held = {(c.predicate, *c.args) for c in run_checks(ev, all_bindings(ev), False) if c.holds}
    assert ("kittray-location-lbwekt", "kit_tray_1", "empty_kit_tray_supply") in held
    assert ("part-location-partstray", "part_a_3", "part_a_tray") in held
    assert ("part-location-partstray", "part_a_3", "part_b_tray") not in held
    assert ("worktable-empty", "work_table_1") in held
    assert ("robot-with-no-endeffector", "robot_1") in held


def test_exit_status_follows_the_checks(runner: CliRunner) -> None:
    good = runner.invoke(main, ["check-predicates", str(SCENES / "06-after-put-part-b.json"),
                                "--action", PUT_B, "--phase", "post"])
    assert good.exit_code == 0, good.output
    bad = runner.invoke(main, ["check-predicates", str(SCENES / "90-failed-part-dropped.json"),
                               "--action", PUT_B, "--phase", "post", "--explain"])
    assert bad.exit_code == 1
    assert "FAIL (part-location-kit part_b_1 kit_a2b2c1)" in bad.output
    assert "gap 0.073 m" in bad.output


def test_json_output(runner: CliRunner) -> None:
    result = runner.invoke(main, [
        "check-predicates", str(SCENES / "90-failed-part-dropped.json"),
        "--predicate", "part-location-kit part_b_1 kit_a2b2c1", "--explain", "--json"])
    assert result.exit_code == 1
    doc = json.loads(result.output)
    assert doc["ok"] is False
    (check,) = doc["checks"]
    assert check["predicate"] == "part-location-kit"
    assert check["args"] == ["part_b_1", "kit_a2b2c1"]
    assert check["holds"] is False and check["spatial"] is True
    tree = check["explanation"]
    assert set(tree) == {"relation", "holds", "detail", "children"}
    assert tree["relation"] == "part-location-kit: RestsIn" and tree["holds"] is False

    def gaps(node: dict) -> list[float]:
        own = [node["detail"]["gap"]] if "gap" in node["detail"] else []
        return own + [g for c in node["children"] for g in gaps(c)]

    assert 0.073 in [round(g, 3) for g in gaps(tree)]


def test_relations_json(runner: CliRunner) -> None:
    result = runner.invoke(main, ["relations", str(SCENES / "00-initial.json"), "--json",
                                  "--object", "part_a_1"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.output)["pairs"]
    row = next(r for r in rows if r["a"] == "part_a_1" and r["b"] == "part_a_tray")
    assert (row["x"], row["y"], row["z"]) == ("NTPP", "NTPP", "TPP")
    assert row["directions"]["z"] == "Minus"
    back = next(r for r in rows if r["a"] == "part_a_tray" and r["b"] == "part_a_1")
    assert back["z"] == "TPPi"


@pytest.mark.parametrize(("args", "words"), [
    (["--action", "fly robot_1"], "no action 'fly' in the domain"),
    (["--action", "put-kit-tray robot_1 kit_tray_1"], "takes 3 arguments"),
    (["--predicate", "part-location-kit part_z_9 kit_a2b2c1"], "part_z_9 not in the scene"),
    (["--predicate", "part-location-kit robot_1 kit_a2b2c1"], "robot_1 is a Robot"),
    (["--predicate", "part-levitates part_a_1"], "unknown predicate 'part-levitates'"),
])
def test_bad_queries_exit_2(runner: CliRunner, args: list[str], words: str) -> None:
    result = runner.invoke(main, ["check-predicates", str(SCENES / "00-initial.json"), *args])
    assert result.exit_code == 2
    assert words in result.stderr
    assert "Traceback" not in result.stderr


def test_a_new_predicate_needs_no_python(tmp_path: Path, runner: CliRunner) -> None:
    """A predicate added to soap.owl (as data) is evaluated with no change to kitcomp."""
    import rdflib
    from rdflib import OWL, RDF, RDFS, BNode, Namespace

    soap = Namespace("https://kitcomp.org/ontologies/soap#")
    kit = Namespace("https://kitcomp.org/ontologies/kitting#")
    g = rdflib.Graph().parse(ONTOLOGIES / "soap.owl", format="xml")
    new = soap["part-away-from-kit"]
    g.add((new, RDF.type, OWL.Class))
    g.add((new, RDFS.subClassOf, soap.Predicate))
    for prop, cls in ((soap.hasPredicate_TargetParameter, kit.Part),
                      (soap.hasPredicate_ReferenceParameter, kit.Kit)):
        r = BNode()
        g.add((r, RDF.type, OWL.Restriction))
        g.add((r, OWL.onProperty, prop))
        g.add((r, OWL.allValuesFrom, cls))
        g.add((new, RDFS.subClassOf, r))
    g.add((new, OWL.equivalentClass, soap.NotInContactWith))
    g.serialize(tmp_path / "soap.owl", format="xml")
    args = ["check-predicates", "--ontology", str(ONTOLOGIES / "kitting.owl"),
            "--ontology", str(tmp_path / "soap.owl"),
            "--predicate", "part-away-from-kit part_b_1 kit_a2b2c1"]
    dropped = runner.invoke(main, [*args[:1], str(SCENES / "90-failed-part-dropped.json"),
                                   *args[1:]])
    assert dropped.exit_code == 0, dropped.output
    placed = runner.invoke(main, [*args[:1], str(SCENES / "06-after-put-part-b.json"),
                                  *args[1:]])
    assert placed.exit_code == 1


def test_init_from_scene_replaces_only_the_spatial_facts(runner: CliRunner, tmp_path: Path) -> None:
    plain = runner.invoke(main, ["compile", str(EXAMPLE), "-o", str(tmp_path / "plain")])
    assert plain.exit_code == 0
    result = runner.invoke(main, [
        "compile", str(EXAMPLE), "--init-from-scene", str(SCENES / "06-after-put-part-b.json"),
        "-o", str(tmp_path / "scene")])
    assert result.exit_code == 0, result.output
    before = (tmp_path / "plain" / "problem.pddl").read_text()
    after = (tmp_path / "scene" / "problem.pddl").read_text()
    assert "(part-location-kit part_b_1 kit_a2b2c1)" in after
    assert "(part-location-partstray part_b_1 part_b_tray)" not in after
    assert "(kit-location-worktable kit_a2b2c1 work_table_1)" in after
    assert "(worktable-empty work_table_1)" not in after
    for kept in ("(part-not-searched)", "(origin-part part_b_1 part_b_tray)",
                 "(endeffector-type-part part_gripper part_b_1)",
                 "(= (capacity-kit kit_a2b2c1 part_a_tray) 2)"):
        assert kept in before and kept in after


def test_plot_draws_the_scene(runner: CliRunner, tmp_path: Path) -> None:
    picture = tmp_path / "scene.png"
    result = runner.invoke(main, [
        "check-predicates", str(SCENES / "90-failed-part-dropped.json"), "--action", PUT_B,
        "--phase", "post", "--plot", str(picture)])
    assert result.exit_code == 1
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert picture.stat().st_size > 10_000


def test_dropped_part_names_its_failure_mode(runner: CliRunner) -> None:
    result = runner.invoke(main, ["check-predicates", str(SCENES / "90-failed-part-dropped.json"),
                                  "--action", PUT_B, "--phase", "post", "--json"])
    assert result.exit_code == 1
    (mode,) = json.loads(result.output)["failure_modes"]
    assert mode["name"] == "part-dropped"
    assert (mode["severity"], mode["occurrence"], mode["detection"], mode["rpn"]) == (8, 4, 2, 64)
    assert mode["remedy"] == []  # no canned plan: the monitor re-plans


def test_unreleased_tray_is_the_more_specific_mode(runner: CliRunner) -> None:
    result = runner.invoke(main, [
        "check-predicates", str(SCENES / "91-failed-kittray-not-on-table.json"),
        "--action", PUT_TRAY, "--phase", "post"])
    assert result.exit_code == 1
    assert "failure mode kit-tray-not-released of put-kit-tray" in result.output
    assert "kit-tray-dropped" not in result.output  # the tray is still held: not dropped
    assert "RPN 24" in result.output
    assert "remedy: (put-kit-tray robot_1 kit_tray_1 work_table_1)" in result.output


def test_good_step_names_no_failure(runner: CliRunner) -> None:
    result = runner.invoke(main, ["check-predicates", str(SCENES / "06-after-put-part-b.json"),
                                  "--action", PUT_B, "--phase", "post", "--json"])
    assert result.exit_code == 0
    assert json.loads(result.output)["failure_modes"] == []


def test_shipped_failure_modes_cover_the_seed(knowledge: Knowledge) -> None:
    modes = {m.name: m for m in knowledge.failure_modes}
    for name in ("part-dropped", "parts-tray-empty", "parts-swapped", "kit-tray-missing"):
        assert name in modes
    assert modes["parts-tray-empty"].severity == 9  # seed Table 2: supply runs out, 8-9
    assert 6 <= modes["parts-swapped"].severity <= 7  # seed Table 2: parts switched, 6-7
    for m in modes.values():
        assert m.rpn == m.severity * m.occurrence * m.detection


@pytest.mark.parametrize(("remedy", "said"), [
    ("put-part ?robot ?part ?kit ?worktable ?partstray; put-parts ?robot",
     "remedy step 'put-parts ?robot': no action 'put-parts' in the domain"),
    ("put-part ?robot ?part", "remedy step 'put-part ?robot ?part': put-part takes 5"),
])
def test_a_remedy_step_that_is_no_instance_of_its_action_is_refused(
        remedy: str, said: str, tmp_path: Path, runner: CliRunner) -> None:
    stderr = _refused_with_fmea(runner, tmp_path, ">put-part ?robot ?part ?kit ?worktable "
                                "?partstray</fmea:hasFailure", f">{remedy}</fmea:hasFailure")
    assert said in stderr, stderr


def _refused_with_fmea(runner: CliRunner, tmp_path: Path, old: str, new: str) -> str:
    """check-predicates with fmea.owl's first `old` written `new`: refused, naming the file."""
    text = (ONTOLOGIES / "fmea.owl").read_text()
    broken = text.replace(old, new, 1)
    assert broken != text
    (tmp_path / "fmea.owl").write_text(broken)
    result = runner.invoke(main, [
        "check-predicates", str(SCENES / "00-initial.json"),
        "--ontology", str(ONTOLOGIES / "kitting.owl"), "--ontology", str(ONTOLOGIES / "soap.owl"),
        "--ontology", str(tmp_path / "fmea.owl")])
    assert result.exit_code == 2
    assert "fmea.owl" in result.stderr, result.stderr
    return result.stderr


@pytest.mark.parametrize(("rating", "said"), [
    ("11", "hasFailureMode_Severity '11' is not a whole number from 1 to 10"),
    ("2.5", "hasFailureMode_Severity value '2.5' is not a valid xsd:positiveInteger"),
    # a rating is no planner's number: it was refused as "beyond the largest number a planner
    # holds" (an OverflowError, exit 3, before numbers were exact)
    ("9" * 400, "'99999999999999999999...99999999 (400 characters)' is not a whole number"),
    ("NaN", "hasFailureMode_Severity value 'NaN' is not a valid xsd:positiveInteger"),
])
def test_bad_failure_mode_rating_is_refused(rating: str, said: str, tmp_path: Path,
                                            runner: CliRunner) -> None:
    stderr = _refused_with_fmea(runner, tmp_path, ">8</fmea:hasFailureMode_Severity>",
                                f">{rating}</fmea:hasFailureMode_Severity>")
    assert said in stderr, stderr
