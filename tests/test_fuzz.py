"""Property: any damage to a shipped input file is refused cleanly or read.

Every input file kitcomp ships (the example cell in OWL and XML, the ontologies, the scenes and
the workstation file), a plan (text and JSON), the example's PDDL and a stored run (the
monitor's world model) is damaged and fed to the command that reads it: `compile` (ontologies,
init and goal files), `check-predicates` (scenes), `commands` (plans), `plan --domain
--problem` (PDDL) or `monitor --resume` (checkpoints). The damage is a cut, flipped bytes, a
number replaced by a hostile one (NaN, inf, 1e400, a 400-digit integer, ...), a name replaced
by a hostile one (a PDDL keyword, a type name, non-ASCII, empty, 10,000 characters) or nesting
300 to 3,000 levels deep inserted in the file's own brackets. The command may succeed (a
changed comment changes nothing) or refuse the file, but only with exit status 0, 1 or 2 (and 4,
the planner's time-out): never an internal error (3), a planner error (5: what the reader let
through made the planner fail) or a signal (a native parser crashing). A refusal is one line
(warnings aside) with no traceback.

The commands run in one worker process (tests/fuzzing.py), so that a crash is seen and named.
Examples are drawn deterministically and their number is bounded, to keep the suite fast;
KITCOMP_FUZZ_EXAMPLES=N draws N random ones per file instead (`make fuzz`: 300).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import sqlite3
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from .conftest import EXAMPLE, ONTOLOGIES, needs_java
from .fuzzing import Worker

ONTOLOGY_FILES = [ONTOLOGIES / n for n in ("kitting.owl", "soap.owl", "fmea.owl")]
CELL_FILES = [EXAMPLE / "init.owl", EXAMPLE / "goal.owl", EXAMPLE / "xml" / "init.xml",
              EXAMPLE / "xml" / "goal.xml"]
SCENE_FILES = sorted([*EXAMPLE.glob("scenes/*.json"), *EXAMPLE.glob("runs/*/*.json"),
                      EXAMPLE / "workstation.xml"])
#: Examples per file in the suite: deterministic and few. KITCOMP_FUZZ_EXAMPLES=N draws N random
#: ones instead (a longer search, run by hand).
SOAK = int(os.environ.get("KITCOMP_FUZZ_EXAMPLES", "0"))
EXAMPLES_PER_FILE = SOAK or 25

FUZZ = settings(max_examples=EXAMPLES_PER_FILE, derandomize=not SOAK, database=None,
                deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])


@pytest.fixture(scope="module")
def worker() -> Iterator[Worker]:
    w = Worker()
    yield w
    w.close()


@st.composite
def damaged(draw: st.DrawFn, data: bytes) -> bytes:
    """`data` cut short, or with a few bytes changed (set to another random byte)."""
    if draw(st.booleans()):
        return data[: draw(st.integers(0, len(data) - 1))]
    changed = bytearray(data)
    for _ in range(draw(st.integers(1, 8))):
        changed[draw(st.integers(0, len(data) - 1))] ^= draw(st.integers(1, 255))
    return bytes(changed)


NUMBER = re.compile(rb"(?<![\w.])-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?![\w.])")
NAME = re.compile(rb"(?<![\w#/:.-])[A-Za-z_][A-Za-z0-9_]*(?:[-_][A-Za-z0-9]+)*(?![\w(])")
HOSTILE_NUMBERS = [b"NaN", b"nan", b"inf", b"-inf", b"Infinity", b"1e400", b"-1e400",
                   b"1e-400", b"9" * 400, b"-" + b"9" * 400, b"0" * 50 + b"1", b"1e308",
                   b"-0", b"0x10", b"1_000", b"2.5e+2147483648", b"true", b"null"]
HOSTILE_NAMES = [b"not", b"and", b"either", b"define", b"forall", b"object", b"KitTray",
                 b"kit_\xc3\xa4", b"p(a)2", b"", b" ", b"a b", b"x" * 10_000, b"world",
                 b"-1", b"\"", b"<", b"&amp;", b"]]>", b"?x", b";", b"#"]
#: Each kind of file: the brackets it nests with (inserted at a random place, deep).
NESTING = {"json": (b"[", b"]"), "xml": (b"<a>", b"</a>"), "owl": (b"<a>", b"</a>"),
           "plan": (b"(", b")"), "pddl": (b"(", b")")}


@st.composite
def hostile(draw: st.DrawFn, data: bytes, kind: str) -> bytes:
    """`data` damaged as above, or one number or name replaced by a hostile one, or nesting
    of `kind`'s own brackets 300 to 3,000 levels deep inserted somewhere."""
    how = draw(st.sampled_from(["damage", "number", "name", "nesting"]))
    if how == "damage":
        return draw(damaged(data))
    if how == "nesting":
        at = draw(st.integers(0, len(data)))
        opening, closing = NESTING[kind]
        levels = draw(st.sampled_from([300, 1_000, 3_000]))
        return data[:at] + opening * levels + closing * levels + data[at:]
    pattern, choices = (NUMBER, HOSTILE_NUMBERS) if how == "number" else (NAME, HOSTILE_NAMES)
    found = list(pattern.finditer(data))
    if not found:
        return draw(damaged(data))
    hit = found[draw(st.integers(0, len(found) - 1))]
    return data[:hit.start()] + draw(st.sampled_from(choices)) + data[hit.end():]


def _kind(path: Path) -> str:
    return {".json": "json", ".xml": "xml", ".owl": "owl", ".txt": "plan"}[path.suffix]


def _clean(code: int, stderr: str, file: Path, also: tuple[int, ...] = ()) -> None:
    assert code in (0, 1, 2, *also), f"{file.name}: exit status {code}; stderr: {stderr!r}"
    assert "Traceback" not in stderr and "internal error" not in stderr, stderr
    assert all(ln.startswith("kitcomp") for ln in stderr.splitlines()), f"noise: {stderr!r}"
    if code == 2:
        lines = [ln for ln in stderr.splitlines() if not ln.startswith("kitcomp: warning: ")]
        assert len(lines) == 1, f"{file.name}: not one line: {lines!r}"


def _compile_argv(replaced: Path, damaged_copy: Path, out: Path) -> list[object]:
    ontologies = [damaged_copy if p == replaced else p for p in ONTOLOGY_FILES]
    owl = replaced.suffix == ".owl"
    xml = EXAMPLE / "xml"
    init = EXAMPLE / "init.owl" if owl or replaced not in CELL_FILES else xml / "init.xml"
    goal = EXAMPLE / "goal.owl" if owl or replaced not in CELL_FILES else xml / "goal.xml"
    init = damaged_copy if replaced.stem == "init" else init
    goal = damaged_copy if replaced.stem == "goal" else goal
    return ["compile", *ontologies, "--init", init, "--goal", goal, "-o", out]


@pytest.mark.slow
@pytest.mark.parametrize("file", ONTOLOGY_FILES + CELL_FILES, ids=lambda p: p.name)
def test_compile_survives_damaged_input(file: Path, worker: Worker, tmp_path: Path) -> None:
    original = file.read_bytes()

    @FUZZ
    @given(hostile(original, _kind(file)))
    def case(data: bytes) -> None:
        copy = tmp_path / f"damaged{file.suffix}"
        copy.write_bytes(data)
        out = tmp_path / "out"
        outcome = worker.run(_compile_argv(file, copy, out))
        _clean(outcome.code, outcome.stderr, file)
        if outcome.code == 2:  # refused: nothing written
            assert not (out / "domain.pddl").exists() and not (out / "problem.pddl").exists()
        for written in out.glob("*.pddl") if out.exists() else ():
            written.unlink()

    case()


@pytest.mark.parametrize("file", SCENE_FILES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_check_predicates_survives_damaged_input(file: Path, worker: Worker,
                                                 tmp_path: Path) -> None:
    original = file.read_bytes()

    @settings(FUZZ, max_examples=SOAK or 8)
    @given(hostile(original, _kind(file)))
    def case(data: bytes) -> None:
        copy = tmp_path / f"damaged{file.suffix}"
        copy.write_bytes(data)
        outcome = worker.run(["check-predicates", copy])
        _clean(outcome.code, outcome.stderr, file)

    case()


PLAN = EXAMPLE / "runs" / "part-dropped" / "plan.txt"
PLAN_FILES = {"plan.txt": PLAN.read_bytes(),
              "plan.json": json.dumps({"status": "solved", "plan": [
                  {"action": s.split()[1].lstrip("("),
                   "args": s.rstrip(")\n").split()[2:]}
                  for s in PLAN.read_text(encoding="utf-8").splitlines() if s.strip()]},
                  indent=1).encode()}


@pytest.mark.parametrize("name", sorted(PLAN_FILES))
def test_commands_survives_a_damaged_plan(name: str, worker: Worker, tmp_path: Path) -> None:
    original = PLAN_FILES[name]

    @settings(FUZZ, max_examples=SOAK or 15)
    @given(hostile(original, "json" if name.endswith(".json") else "plan"))
    def case(data: bytes) -> None:
        copy = tmp_path / name
        copy.write_bytes(data)
        out = tmp_path / "program.xml"
        outcome = worker.run(["commands", copy, "--scene", EXAMPLE / "scenes" / "00-initial.json",
                              "-o", out])
        _clean(outcome.code, outcome.stderr, copy)
        if outcome.code == 2:
            assert not out.exists()
        out.unlink(missing_ok=True)

    case()


@pytest.fixture(scope="module")
def pddl_files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, bytes]:
    """The example's domain.pddl and problem.pddl, as `compile` writes them."""
    from kitcomp.api import emit_domain, emit_problem, load

    model = load(EXAMPLE)
    return {"domain.pddl": emit_domain(model).encode(),
            "problem.pddl": emit_problem(model).encode()}


@pytest.mark.slow
@needs_java
@pytest.mark.parametrize("name", ["domain.pddl", "problem.pddl"])
def test_plan_survives_damaged_pddl(name: str, pddl_files: dict[str, bytes], worker: Worker,
                                    tmp_path: Path) -> None:
    """PDDL given with --domain/--problem: kitcomp's reader refuses what the planner would crash
    on or misread, so the planner only sees files it can plan (or time out on: exit 4)."""
    @settings(FUZZ, max_examples=SOAK or 6)
    @given(hostile(pddl_files[name], "pddl"))
    def case(data: bytes) -> None:
        files = {n: tmp_path / n for n in pddl_files}
        for other, text in pddl_files.items():
            files[other].write_bytes(data if other == name else text)
        outcome = worker.run(["plan", "--domain", files["domain.pddl"], "--problem",
                              files["problem.pddl"], "--timeout", PDDL_TIMEOUT, "-q"])
        _clean(outcome.code, outcome.stderr, files[name], also=(4,))

    case()


#: Seconds the planner may take on a damaged PDDL problem the reader accepted (the example plans
#: in about a second).
PDDL_TIMEOUT = 20


@pytest.fixture(scope="module")
def stopped_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, bytes]:
    """A monitored run stopped after step 4 (its snapshots ran out): the snapshots, and the
    world model it left."""
    from click.testing import CliRunner

    from kitcomp.cli import main

    root = tmp_path_factory.mktemp("stopped")
    scenes = root / "scenes"
    scenes.mkdir()
    for snapshot in sorted((EXAMPLE / "runs" / "part-dropped").glob("*.json"))[:5]:
        shutil.copy(snapshot, scenes)
    out = root / "out"
    result = CliRunner().invoke(main, ["monitor", str(EXAMPLE), "--scenes", str(scenes),
                                       "--plan", str(PLAN), "-o", str(out)])
    assert result.exit_code == 1, result.stderr
    return scenes, (out / "world.sqlite").read_bytes()


def _documents(db: bytes, folder: Path) -> Iterator[tuple[str, int, str]]:
    path = folder / "read.sqlite"
    path.write_bytes(db)
    with sqlite3.connect(path) as con:
        for table in ("checkpoint", "step"):
            for seq, doc in con.execute(f"SELECT seq, doc FROM {table}"):
                yield table, seq, doc
    con.close()


@pytest.mark.slow
@pytest.mark.parametrize("how", ["documents", "bytes"])
def test_resume_survives_a_damaged_world_model(how: str, stopped_run: tuple[Path, bytes],
                                               worker: Worker, tmp_path: Path) -> None:
    """The stored checkpoints and step records with hostile numbers, names and nesting; or the
    SQLite file itself damaged. `--resume` goes on or refuses in one line, and a file whose
    pages SQLite's integrity check finds damaged is always refused."""
    scenes, db = stopped_run
    docs = list(_documents(db, tmp_path))

    @settings(FUZZ, max_examples=SOAK or 12)
    @given(st.data())
    def case(data: st.DataObject) -> None:
        out = tmp_path / "out"
        out.mkdir(exist_ok=True)
        world = out / "world.sqlite"
        if how == "bytes":
            world.write_bytes(data.draw(damaged(db)))
        else:
            table, seq, doc = data.draw(st.sampled_from(docs))
            world.write_bytes(db)
            changed = data.draw(hostile(doc.encode(), "json")).decode("utf-8", "replace")
            with sqlite3.connect(world) as con:
                con.execute(f"UPDATE {table} SET doc = ? WHERE seq = ?", (changed, seq))
            con.close()
        sound = _integrity(world)
        outcome = worker.run(["monitor", EXAMPLE, "--scenes", scenes, "--resume", "-o", out])
        _clean(outcome.code, outcome.stderr, world)
        if not sound:
            assert outcome.code == 2, outcome.stderr
        shutil.rmtree(out)

    case()


def _integrity(path: Path) -> bool:
    """Whether SQLite reads `path` and finds its pages sound."""
    try:
        with sqlite3.connect(path) as con:
            sound = [r[0] for r in con.execute("PRAGMA integrity_check")] == ["ok"]
        con.close()
        return sound
    except (sqlite3.DatabaseError, UnicodeDecodeError):  # a message quoting damaged bytes
        return False


def test_the_worker_sees_a_crash() -> None:
    """The property is only as good as its crash detection: a segfault is reported as one."""
    crashing = Worker("import ctypes, sys\nsys.stdin.readline()\nctypes.string_at(0)\n")
    try:
        outcome = crashing.run(["compile"])
    finally:
        crashing.close()
    assert outcome.code == -signal.SIGSEGV
