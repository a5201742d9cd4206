"""Plans and stored runs that are not what they should be: refused before anything runs.

Every plan step is checked against the domain (action, arity, argument types, known objects)
before any output, and the refusal names the plan file and line. The monitor checks the whole
plan before its first step; `--resume` refuses a missing or damaged world model and a `--plan`
that is not the stored run's, unless `--restart`.
"""

from __future__ import annotations

import json
import shutil
import sqlite3
from collections.abc import Callable
from pathlib import Path

import pytest

from .conftest import EXAMPLE
from .refusals import invoke, nothing_in, refused

SCENE = EXAMPLE / "scenes" / "00-initial.json"
RUN = EXAMPLE / "runs" / "part-dropped"
PLAN = RUN / "plan.txt"
ILL_TYPED = "1 (attach-eff tray_gripper_holder robot_1 tray_gripper)\n"


def _plan(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "plan.txt"
    path.write_text(text, encoding="utf-8")
    return path


def test_commands_refuses_an_ill_typed_step(tmp_path: Path) -> None:
    plan = _plan(tmp_path, ILL_TYPED)
    out = tmp_path / "out"
    refused(invoke(["commands", plan, "--cell", EXAMPLE, "--scene", SCENE,
                    "-o", out / "program.xml"]), plan, "line 1",
            ("argument 1 of attach-eff, tray_gripper_holder, is of type "
             "EndEffectorHolder, not Robot (?robot)",))
    nothing_in(out)


@pytest.mark.parametrize(("text", "words"), [
    (ILL_TYPED, ("tray_gripper_holder, is of type EndEffectorHolder, not Robot",)),
    ("1 (fly-away robot_1)\n", ("no action 'fly-away'",)),
    ("1 (attach-eff robot_1 tray_gripper)\n", ("takes 3 arguments",)),
    ("1 (attach-eff robot_1 tray_gripper tray_gripper_holder)\n2 (put-kit-tray robot_1 "
     "kit_tray_9 work_table_1)\n", ("kit_tray_9",)),
])
def test_simulate_refuses_a_bad_step(text: str, words: tuple[str, ...], tmp_path: Path) -> None:
    plan = _plan(tmp_path, text)
    out = tmp_path / "out"
    where = f"line {text.count(chr(10))}"
    refused(invoke(["simulate", EXAMPLE, "--scene", SCENE, "--plan", plan, "-o", out]), plan,
            where, words)
    nothing_in(out)


@pytest.mark.parametrize("fail", ["999:drop", "0:drop", "6:drop"])
def test_simulate_refuses_a_failure_outside_the_plan(fail: str, tmp_path: Path) -> None:
    result = invoke(["simulate", EXAMPLE, "--scene", SCENE, "--plan", PLAN, "--steps", "5",
                     "--fail", fail, "-o", tmp_path / "out"])
    assert result.exit_code == 2, result.stderr
    assert result.stderr.startswith(f"kitcomp: --fail {fail}: step ")
    assert "not one of the 5 steps simulated" in result.stderr
    nothing_in(tmp_path / "out")


def test_monitor_checks_the_whole_plan_before_the_first_step(tmp_path: Path) -> None:
    lines = PLAN.read_text(encoding="utf-8").splitlines(keepends=True)
    lines[2] = "3 (put-kit-tray robot_1 kit_tray_1)\n"
    plan = _plan(tmp_path, "".join(lines))
    out = tmp_path / "out"
    refused(invoke(["monitor", EXAMPLE, "--scenes", RUN, "--plan", plan, "-o", out]), plan,
            "line 3", ("put-kit-tray takes 3 arguments",))
    nothing_in(out)  # no world.sqlite, no report


# ------------------------------------------------------------------ --resume


@pytest.fixture(scope="module")
def stopped_once(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """A run stopped after step 4 (the snapshots ran out): (scenes folder, output folder)."""
    scenes = tmp_path_factory.mktemp("stopped") / "scenes"
    scenes.mkdir()
    for snapshot in sorted(RUN.glob("*.json"))[:5]:
        shutil.copy(snapshot, scenes)
    out = scenes.parent / "out"
    result = invoke(["monitor", EXAMPLE, "--scenes", scenes, "--plan", PLAN, "-o", out])
    assert result.exit_code == 1, result.stderr
    assert "no snapshot after step 5" in result.stdout
    return scenes, out


@pytest.fixture
def stopped(stopped_once: tuple[Path, Path], tmp_path: Path) -> tuple[Path, Path]:
    """The stopped run's scenes and a copy of its output folder, for a test to change."""
    scenes, out = stopped_once
    return scenes, Path(shutil.copytree(out, tmp_path / "out"))


def _resume(scenes: Path, out: Path, *extra: object) -> object:
    return invoke(["monitor", EXAMPLE, "--scenes", scenes, "--resume", "-o", out, *extra])


def test_resume_refuses_another_plan_unless_restart(stopped: tuple[Path, Path],
                                                    tmp_path: Path) -> None:
    scenes, out = stopped
    other = _plan(tmp_path, "".join(PLAN.read_text(encoding="utf-8").splitlines(
        keepends=True)[:20]))
    refused(_resume(scenes, out, "--plan", other), other, None,
            ("not the plan of the stored run", "step 21", "--restart"))
    again = _resume(scenes, out, "--plan", PLAN)  # the same plan is fine
    assert again.exit_code == 1 and "no snapshot after step 5" in again.stdout
    restarted = _resume(scenes, out, "--plan", other, "--restart")
    assert restarted.exit_code == 1, restarted.stderr
    with sqlite3.connect(out / "world.sqlite") as db:
        docs = [json.loads(r[0]) for r in db.execute("SELECT doc FROM checkpoint")]
    assert len(docs[0]["plan"]) == 20  # a new run of the new plan, not the old one resumed


def test_a_refused_resume_or_plan_starts_no_planner(stopped: tuple[Path, Path], tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """The plan and the stored run are checked before the re-planner (a planning session, whose
    JVM takes about 0.1 s of a core to start) is made: a refused run starts no planner."""
    from kitcomp.planning import session

    made: list[object] = []

    class Counted(session.Session):
        def __init__(self, *args: object, **kwargs: object) -> None:
            made.append(self)
            super().__init__(*args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(session, "Session", Counted)
    scenes, out = stopped
    other = _plan(tmp_path, "".join(PLAN.read_text(encoding="utf-8").splitlines(
        keepends=True)[:20]))
    (tmp_path / "bad").mkdir()
    bad = _plan(tmp_path / "bad", "1 (put-part robot_1 nothing kit_a2b2c1)\n")
    assert _resume(scenes, out, "--plan", other).exit_code == 2
    assert invoke(["monitor", EXAMPLE, "--scenes", scenes, "--plan", bad, "-o",
                   tmp_path / "new"]).exit_code == 2
    assert made == []
    assert _resume(scenes, out, "--plan", PLAN).exit_code == 1  # accepted: it has its planner
    assert len(made) == 1


def test_resume_without_a_stored_run_says_so(tmp_path: Path) -> None:
    out = tmp_path / "out"
    refused(_resume(RUN, out), out / "world.sqlite", None, ("no run to resume",))
    assert not (out / "world.sqlite").exists()


def _last_checkpoint(db: sqlite3.Connection, change: Callable[[dict], object]) -> None:
    seq, doc = db.execute("SELECT seq, doc FROM checkpoint ORDER BY seq DESC LIMIT 1").fetchone()
    changed = change(json.loads(doc))
    db.execute("UPDATE checkpoint SET doc = ? WHERE seq = ?",
               (changed if isinstance(changed, str) else json.dumps(changed), seq))


def _set(key: str, value: object) -> Callable[[dict], dict]:
    return lambda doc: {**doc, key: value}


def _pages(path: Path) -> None:
    data = bytearray(path.read_bytes())
    data[4096:8192] = b"\xff" * 4096
    path.write_bytes(bytes(data))


TAMPERED: dict[str, tuple[Callable[[Path], None], str]] = {
    "index -3": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, _set("index", -3))),
                 "step index -3 is outside the plan"),
    "index 9999": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, _set("index", 9999))),
                   "step index 9999 is outside the plan"),
    "not JSON": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, lambda d: "{not json")),
                 "is not one the monitor wrote"),
    "plan null": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, _set("plan", None))),
                  "plan must be a list"),
    "unknown step": (lambda p: _in_db(p, lambda db: _last_checkpoint(
        db, lambda d: {**d, "plan": [{"action": "fly", "args": ["robot_1"]}], "index": 0})),
        "no action 'fly'"),
    "record": (lambda p: _in_db(p, lambda db: db.execute(
        "UPDATE step SET doc = '[1, 2]' WHERE seq = 2")), "step record 2"),
    "pages": (_pages, "damaged"),
    "empty": (lambda p: p.write_bytes(b""), "no run to resume"),
    "not SQLite": (lambda p: p.write_text("hello\n"), "not a world model database"),
    "other schema": (lambda p: (p.unlink(), _in_db(p, lambda db: db.execute(
        "CREATE TABLE x (a)"))), "no checkpoint and step tables"),
    "extra table": (lambda p: _in_db(p, lambda db: db.execute("CREATE TABLE x (a)")),
                    "a table 'x', which the monitor does not make"),
    # a trigger that would wipe the step records on the next checkpoint: it must never fire
    "trigger": (lambda p: _in_db(p, lambda db: db.execute(
        "CREATE TRIGGER wipe AFTER INSERT ON checkpoint BEGIN DELETE FROM step; END")),
        "a trigger 'wipe'"),
    "view": (lambda p: _in_db(p, lambda db: db.execute("CREATE VIEW v AS SELECT 1")),
             "a view 'v'"),
    "index": (lambda p: _in_db(p, lambda db: db.execute("CREATE INDEX i ON step (doc)")),
              "an index 'i'"),
    "other columns": (lambda p: _in_db(p, lambda db: db.executescript(
        "ALTER TABLE step ADD COLUMN extra TEXT")), "its table step is not the monitor's"),
    "freelist": (lambda p: _header(p, 36, 5), "SQLite's integrity check: Main freelist"),
    "NaN": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, _value("NaN"))),
            "NaN is not a number the monitor writes"),
    "Infinity": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, _value("-Infinity"))),
                 "-Infinity is not a number the monitor writes"),
    "1e400": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, _value("1e400"))),
              "1e400 is not a finite number"),
    "huge integer": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, _value("9" * 400))),
                     "is not a finite number"),
    "status bogus": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, _set("status",
                                                                            "bogus"))),
                     "status must be one of"),
    "index true": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, _set("index", True))),
                   "index must be a whole number"),
    "scene 999": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, _set("scene", 999))),
                  "snapshot number 999 is not a snapshot of the 4 steps run"),
    "message": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, _set("message", 5))),
                "message must be text"),
    "extra key": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, _set("owner", "x"))),
                  "must not contain {'owner'} properties"),
    "blob": (lambda p: _in_db(p, lambda db: db.execute(
        "UPDATE checkpoint SET doc = X'7B7D' WHERE seq = (SELECT MAX(seq) FROM checkpoint)")),
        "its document is bytes, not JSON text"),
    "deep": (lambda p: _in_db(p, lambda db: _last_checkpoint(
        db, lambda d: json.dumps({**d, "message": "x"}).replace('"x"', "[" * 3000 + "]" * 3000))),
        "its JSON is nested too deeply"),
    "value text": (lambda p: _in_db(p, lambda db: _last_checkpoint(db, _value('"lots"'))),
                   "is not a function term and a number"),
    "record decision": (lambda p: _in_db(p, lambda db: _record(db, 2, "decision", "bogus")),
                        "step record 2"),
    "record number": (lambda p: _in_db(p, lambda db: _record(db, 3, "number", 1)),
                      "step 1 comes after step 2"),
    "record mode": (lambda p: _in_db(p, lambda db: _record(db, 1, "failure_modes", [{}])),
                    "failure_modes[0] must contain"),
    # found by the fuzz: SQLite's message quoted the damaged schema's bytes, which were no UTF-8
    # (a UnicodeDecodeError, exit 3) or held a character that splits a line (two lines)
    "schema bytes": (lambda p: _bytes(p, b"PRIMARY KEY", b"PRIMARY KE\xeb"),
                     'malformed database schema (step) - near "KE\ufffd": syntax error'),
    "schema control": (lambda p: _bytes(p, b"tablecheckpointcheckpoint",
                                        b"table\x1eheckpointcheckpoint"),
                       "malformed database schema (\\x1eheckpoint)"),
}


def _bytes(path: Path, old: bytes, new: bytes) -> None:
    """The first `old` in the file's bytes replaced by `new` (as long)."""
    data = path.read_bytes()
    assert old in data and len(old) == len(new)
    path.write_bytes(data.replace(old, new, 1))


def _value(text: str) -> Callable[[dict], str]:
    """The checkpoint with its first numeric value written as `text` (JSON cannot say NaN)."""
    def change(doc: dict) -> str:
        doc["state"]["values"][0][-1] = 123456789
        return json.dumps(doc).replace("123456789", text, 1)
    return change


def _record(db: sqlite3.Connection, seq: int, key: str, value: object) -> None:
    (doc,) = db.execute("SELECT doc FROM step WHERE seq = ?", (seq,)).fetchone()
    db.execute("UPDATE step SET doc = ? WHERE seq = ?",
               (json.dumps({**json.loads(doc), key: value}), seq))


def _header(path: Path, offset: int, value: int) -> None:
    """A 4-byte field of the SQLite header set to `value` (36: the freelist's page count)."""
    data = bytearray(path.read_bytes())
    data[offset:offset + 4] = value.to_bytes(4, "big")
    path.write_bytes(bytes(data))


def _in_db(path: Path, change: Callable[[sqlite3.Connection], object]) -> None:
    with sqlite3.connect(path) as db:
        change(db)
    db.close()


@pytest.mark.parametrize("name", sorted(TAMPERED))
def test_resume_refuses_a_damaged_world_model(name: str, stopped: tuple[Path, Path]) -> None:
    scenes, out = stopped
    damage, words = TAMPERED[name]
    damage(out / "world.sqlite")
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    refused(_resume(scenes, out), out / "world.sqlite", None, (words,))
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_resume_reads_an_exact_decimal_stored_as_text(stopped: tuple[Path, Path]) -> None:
    """A value the state writes as an exact decimal ("0.5") is one the monitor wrote."""
    scenes, out = stopped
    _in_db(out / "world.sqlite", lambda db: _last_checkpoint(db, _value('"0.5"')))
    again = _resume(scenes, out)
    assert again.exit_code == 1, again.stderr
    assert "no snapshot after step 5" in again.stdout


@pytest.mark.parametrize("command", ["commands", "simulate", "monitor"])
def test_a_plan_json_nested_too_deeply_is_refused(command: str, tmp_path: Path) -> None:
    """Found by the fuzz: a plan.json nested 3,000 deep was a RecursionError (exit 3)."""
    plan = tmp_path / "plan.json"
    plan.write_text('{"plan": [' + "[" * 3000 + "]" * 3000 + "]}", encoding="utf-8")
    out = tmp_path / "out"
    argv = {"commands": ["commands", plan, "--cell", EXAMPLE, "--scene", SCENE, "-o",
                         out / "program.xml"],
            "simulate": ["simulate", EXAMPLE, "--scene", SCENE, "--plan", plan, "-o", out],
            "monitor": ["monitor", EXAMPLE, "--scenes", RUN, "--plan", plan, "-o", out]}[command]
    refused(invoke(argv), plan, None, ("nested too deeply",))
    nothing_in(out)
