"""The monitor's world model on disk: an SQLite file with a checkpoint after each step.

A new run starts a new file; `--resume` opens the one there and checks it before anything runs:
a missing, empty or foreign database, one with any table, index, view or trigger the monitor does
not make, damaged pages (SQLite's integrity check), or a document that is not one the monitor
wrote (schemas/world-model.schema.json; numbers finite, the step index within the plan) is
refused with the file named, never read as a different run. The file is vetted read-only, so
nothing stored in it (a trigger) runs before it is accepted.
"""

from __future__ import annotations

import functools
import json
import math
import re
import sqlite3
from collections.abc import Callable
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from kitcomp.errors import KitcompError
from kitcomp.execution.records import StepRecord
from kitcomp.model.plan import PlanStep
from kitcomp.model.state import State
from kitcomp.resources import data_dir

#: The monitor's tables, as SQLite keeps their definitions: nothing else may be in the file.
_TABLES = {"checkpoint": "CREATE TABLE checkpoint (seq INTEGER PRIMARY KEY, doc TEXT)",
           "step": "CREATE TABLE step (seq INTEGER PRIMARY KEY, doc TEXT)"}
_SCHEMA_FILE = "world-model.schema.json"
_START_AGAIN = "start again without --resume"


@dataclass(frozen=True)
class Checkpoint:
    """Where a stored run stands: its current plan, the next step, the snapshot, the state."""

    plan: tuple[PlanStep, ...]
    index: int
    scene: int  # -1 once the run is over
    state: State
    status: str
    plans: list[list[dict[str, Any]]]


def _fast_commits(db: sqlite3.Connection) -> None:
    """A commit after each step without waiting for the disk each time (a wait of 15-20 ms: a
    3,000-step run spent a minute in it). The database stays whole if the process dies; a
    system crash or power cut may damage it, and --resume refuses a damaged world model."""
    db.execute("PRAGMA synchronous=OFF")


class Store:
    """The run in an SQLite file: the state after each step, and the step records."""

    def __init__(self, path: Path, db: sqlite3.Connection) -> None:
        self.path, self.db = path, db

    @classmethod
    def create(cls, path: Path) -> Store:
        """A new, empty world model at `path` (one there before is replaced)."""
        try:
            path.unlink(missing_ok=True)
            db = sqlite3.connect(path)
            _fast_commits(db)
            db.executescript("".join(f"{sql};" for sql in _TABLES.values()))
        except (OSError, sqlite3.Error) as e:
            raise KitcompError(f"cannot create the world model database: {e}", str(path)) from None
        return cls(path, db)

    @classmethod
    def open(cls, path: Path) -> Store:
        """The world model a run left at `path`, to resume; refused when there is none, or
        when it is not exactly the monitor's (see the module docstring)."""
        if not path.is_file() or path.stat().st_size == 0:
            raise KitcompError("no run to resume: the world model database is missing or empty "
                               "(run without --resume to start one)", str(path))
        _vet(path)
        try:
            db = sqlite3.connect(path.resolve().as_uri() + "?mode=rw", uri=True)
        except (sqlite3.Error, UnicodeDecodeError) as e:
            raise KitcompError(f"not a world model database: {_said(e)}", str(path)) from None
        return cls(path, db)

    def save(self, record: StepRecord | None, checkpoint: dict[str, Any] | str) -> None:
        """Add the record of the step just run, and make `checkpoint` (a document, or its JSON
        text) the one to resume from (it replaces the one before: a run of thousands of steps
        keeps one checkpoint, not one per step, each holding the whole plan and state)."""
        try:
            text = checkpoint if isinstance(checkpoint, str) else json.dumps(checkpoint,
                                                                             allow_nan=False)
            with self.db:
                if record is not None:
                    doc = json.dumps(record.to_json(), allow_nan=False)
                    self.db.execute("INSERT INTO step (doc) VALUES (?)", (doc,))
                self.db.execute("DELETE FROM checkpoint")
                self.db.execute("INSERT INTO checkpoint (doc) VALUES (?)", (text,))
        except (sqlite3.Error, ValueError) as e:
            raise KitcompError(f"cannot write the world model: {e}", str(self.path)) from None

    def last(self) -> Checkpoint:
        """The latest checkpoint, checked to be one the monitor wrote."""
        rows = self._rows("SELECT seq, doc FROM checkpoint ORDER BY seq DESC LIMIT 1")
        if not rows:
            raise KitcompError("no run to resume: the world model has no checkpoint",
                               str(self.path))
        seq, doc = rows[0]
        (steps,), = self._rows("SELECT COUNT(*) FROM step")
        try:
            return _checkpoint(_document(doc, "checkpoint"), steps)
        except (ValueError, TypeError) as e:
            raise self._damaged(f"checkpoint {seq}", e) from None

    def records(self) -> list[StepRecord]:
        """The records of the steps run so far, in order."""
        found: list[StepRecord] = []
        for seq, doc in self._rows("SELECT seq, doc FROM step ORDER BY seq"):
            try:
                record = StepRecord.from_json(_document(doc, "step"))
                if found and record.number <= found[-1].number:
                    raise ValueError(f"step {record.number} comes after step "
                                     f"{found[-1].number}")
            except (ValueError, TypeError) as e:
                raise self._damaged(f"step record {seq}", e) from None
            found.append(record)
        return found

    def _rows(self, query: str) -> list[tuple[Any, ...]]:
        try:
            return list(self.db.execute(query))
        except (sqlite3.Error, UnicodeDecodeError) as e:
            raise KitcompError(f"the world model database is damaged: {_said(e)}",
                               str(self.path)) from None

    def _damaged(self, what: str, error: Exception) -> KitcompError:
        reason = " ".join(str(error).split())[:160] or type(error).__name__
        return KitcompError(f"the world model is damaged: {what} is not one the monitor wrote "
                            f"({reason}); {_START_AGAIN}", str(self.path))


def _vet(path: Path) -> None:
    """Refuse `path` unless it holds exactly the monitor's tables and SQLite finds its pages
    sound; read-only, so that nothing stored in the file can run."""
    try:
        with closing(sqlite3.connect(path.resolve().as_uri() + "?mode=ro", uri=True)) as db:
            db.execute("PRAGMA trusted_schema = OFF")
            objects = [(str(t), str(n), " ".join(str(s or "").split()))
                       for t, n, s in db.execute("SELECT type, name, sql FROM sqlite_master")]
            _check_objects(objects, str(path))
            problems = [" ".join(str(r[0]).replace("*** in database main ***", "").split())
                        for r in db.execute("PRAGMA integrity_check(1)")]
    except (sqlite3.Error, UnicodeDecodeError) as e:
        raise KitcompError(f"not a world model database: {_said(e)}", str(path)) from None
    if problems != ["ok"]:
        raise KitcompError(f"the world model database is damaged (SQLite's integrity check: "
                           f"{'; '.join(problems)[:160]}); {_START_AGAIN}", str(path))


def _said(error: sqlite3.Error | UnicodeDecodeError) -> str:
    """SQLite's message. It may quote a damaged file's bytes: when they are no UTF-8, Python's
    sqlite3 raises UnicodeDecodeError for the message itself, which is decoded here."""
    if isinstance(error, UnicodeDecodeError):
        return bytes(error.object).decode("utf-8", "replace")
    return str(error)


def _check_objects(objects: list[tuple[str, str, str]], where: str) -> None:
    tables = {name: sql for kind, name, sql in objects if kind == "table"}
    if not tables.keys() >= _TABLES.keys():
        raise KitcompError("not a world model database: it has no checkpoint and step tables "
                           "(run without --resume to start a new one)", where)
    other = sorted(f"{'an' if kind == 'index' else 'a'} {kind} {name!r}" for kind, name, _ in
                   objects if kind != "table" or name not in _TABLES)
    if other:
        raise KitcompError(f"not a world model database: it has {', '.join(other[:3])}, which "
                           f"the monitor does not make; {_START_AGAIN}", where)
    for name, sql in sorted(tables.items()):
        if sql != _TABLES[name]:
            raise KitcompError(f"not a world model database: its table {name} is not the "
                               f"monitor's ({sql[:80]!r}); {_START_AGAIN}", where)


def _document(doc: Any, kind: str) -> Any:
    """The JSON document `doc` of `kind` ("checkpoint" or "step"), checked against its schema;
    ValueError (or TypeError) saying what is wrong."""
    if not isinstance(doc, str):
        raise TypeError(f"its document is {type(doc).__name__}, not JSON text")
    try:
        value = json.loads(doc, parse_constant=_no_constant, parse_float=_finite)
    except RecursionError:
        raise ValueError("its JSON is nested too deeply") from None
    fastjsonschema = _fastjsonschema()
    try:
        _validator(kind)(value)
    except fastjsonschema.JsonSchemaValueException as e:
        said = str(e.message).removeprefix("data.").removeprefix("data ")
        for words, plain in _PLAIN.items():
            said = said.replace(words, plain)
        raise ValueError(said) from None
    return value


#: fastjsonschema's words, said plainly.
_PLAIN = {"must be array": "must be a list", "must be object": "must be a JSON object",
          "must be integer": "must be a whole number", "must be string": "must be text",
          "must be number": "must be a number"}


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number the monitor writes")


def _finite(text: str) -> float:
    number = float(text)
    if not math.isfinite(number):
        raise ValueError(f"{text} is not a finite number")
    return number


def _fastjsonschema() -> Any:
    import importlib

    return importlib.import_module("fastjsonschema")  # untyped; imported on first use


@functools.cache
def _validator(kind: str) -> Callable[[Any], Any]:
    """schemas/world-model.schema.json's `kind` compiled (fastjsonschema); its references to
    the other shipped schemas are read from the shipped files, never fetched."""
    folder = data_dir("schemas")

    def shipped(uri: str) -> Any:
        prefix = "https://kitcomp.org/schemas/"
        name = uri.removeprefix(prefix).split("#")[0]
        if not uri.startswith(prefix) or "/" in name:
            raise ValueError(f"the schema refers to {uri}, which kitcomp does not ship")
        return json.loads((folder / name).read_text(encoding="utf-8"))

    schema = {**shipped(f"https://kitcomp.org/schemas/{_SCHEMA_FILE}"), "$ref": f"#/$defs/{kind}"}
    check: Callable[[Any], Any] = _fastjsonschema().compile(schema, handlers={"https": shipped})
    return check


#: A value the state writes as text: an exact decimal ("0.3").
_DECIMAL = re.compile(r"-?\d+(?:\.\d+)?")


def _checkpoint(doc: dict[str, Any], steps: int) -> Checkpoint:
    """The checkpoint of a schema-checked document: what the schema cannot say is checked here
    (the step index within the plan, the snapshot within the steps run, finite values)."""
    plan = doc["plan"]
    index, scene = doc["index"], doc["scene"]
    if not 0 <= index <= len(plan):
        raise ValueError(f"step index {index!r} is outside the plan (0 to {len(plan)})")
    if not -1 <= scene <= steps + 1:
        raise ValueError(f"snapshot number {scene!r} is not a snapshot of the {steps} steps run")
    for value in doc["state"]["values"]:
        *term, number = value
        if not all(isinstance(t, str) for t in term) or isinstance(number, bool) or (
                isinstance(number, str) and not _DECIMAL.fullmatch(number)):
            raise TypeError(f"value {value!r} is not a function term and a number")
        try:
            finite = math.isfinite(float(number))
        except OverflowError:
            finite = False
        if not finite:
            raise ValueError(f"the value of ({' '.join(term)}) is not a finite number")
    return Checkpoint(tuple(PlanStep.from_json(s) for s in plan), index, scene,
                      State.from_json(doc["state"]), doc["status"], doc["plans"])
