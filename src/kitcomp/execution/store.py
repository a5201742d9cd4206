"""The monitor's world model on disk: an SQLite file with a checkpoint after each step.

A new run starts a new file; `--resume` opens the one there and checks it before anything runs:
a missing, empty or foreign database, or a checkpoint that is not one the monitor wrote (cut,
edited, damaged), is refused with the file named, never read as a different run.
"""

from __future__ import annotations

import json
import sqlite3
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from kitcomp.errors import KitcompError
from kitcomp.execution.records import StepRecord
from kitcomp.model.plan import PlanStep
from kitcomp.model.state import State

_SCHEMA = ("CREATE TABLE IF NOT EXISTS checkpoint (seq INTEGER PRIMARY KEY, doc TEXT);"
           "CREATE TABLE IF NOT EXISTS step (seq INTEGER PRIMARY KEY, doc TEXT);")
_TABLES = {"checkpoint", "step"}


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
            db.executescript(_SCHEMA)
        except (OSError, sqlite3.Error) as e:
            raise KitcompError(f"cannot create the world model database: {e}", str(path)) from None
        return cls(path, db)

    @classmethod
    def open(cls, path: Path) -> Store:
        """The world model a run left at `path`, to resume; refused when there is none."""
        if not path.is_file() or path.stat().st_size == 0:
            raise KitcompError("no run to resume: the world model database is missing or empty "
                               "(run without --resume to start one)", str(path))
        try:
            db = sqlite3.connect(path.resolve().as_uri() + "?mode=rw", uri=True)
            tables = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        except sqlite3.Error as e:
            raise KitcompError(f"not a world model database: {e}", str(path)) from None
        if not tables >= _TABLES:
            raise KitcompError("not a world model database: it has no checkpoint and step "
                               "tables (run without --resume to start a new one)", str(path))
        return cls(path, db)

    def save(self, record: StepRecord | None, checkpoint: dict[str, Any]) -> None:
        """Add the record of the step just run, and make `checkpoint` the one to resume from
        (it replaces the one before: a run of thousands of steps keeps one checkpoint, not one
        per step, each holding the whole plan and state)."""
        try:
            with self.db:
                if record is not None:
                    doc = json.dumps(record.to_json())
                    self.db.execute("INSERT INTO step (doc) VALUES (?)", (doc,))
                self.db.execute("DELETE FROM checkpoint")
                self.db.execute("INSERT INTO checkpoint (doc) VALUES (?)",
                                (json.dumps(checkpoint),))
        except sqlite3.Error as e:
            raise KitcompError(f"cannot write the world model: {e}", str(self.path)) from None

    def last(self) -> Checkpoint:
        """The latest checkpoint, checked to be one the monitor wrote."""
        rows = self._rows("SELECT seq, doc FROM checkpoint ORDER BY seq DESC LIMIT 1")
        if not rows:
            raise KitcompError("no run to resume: the world model has no checkpoint",
                               str(self.path))
        seq, doc = rows[0]
        try:
            return _checkpoint(json.loads(doc))
        except (ValueError, TypeError, KeyError, IndexError) as e:
            raise self._damaged(f"checkpoint {seq}", e) from None

    def records(self) -> list[StepRecord]:
        """The records of the steps run so far, in order."""
        found = []
        for seq, doc in self._rows("SELECT seq, doc FROM step ORDER BY seq"):
            try:
                found.append(_record(json.loads(doc)))
            except (ValueError, TypeError, KeyError) as e:
                raise self._damaged(f"step record {seq}", e) from None
        return found

    def _rows(self, query: str) -> list[tuple[int, Any]]:
        try:
            return list(self.db.execute(query))
        except sqlite3.Error as e:
            raise KitcompError(f"the world model database is damaged: {e}",
                               str(self.path)) from None

    def _damaged(self, what: str, error: Exception) -> KitcompError:
        reason = " ".join(str(error).split())[:120] or type(error).__name__
        return KitcompError(f"the world model is damaged: {what} is not one the monitor wrote "
                            f"({reason}); start again without --resume", str(self.path))


def _strings(value: Any, what: str) -> list[str]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise TypeError(f"{what} is not a list of names")
    return value


def _step(doc: Any) -> dict[str, Any]:
    """A plan step as the report has it: {"action": name, "args": [names]}."""
    if not isinstance(doc, dict) or not isinstance(doc.get("action"), str):
        raise TypeError("a step is not {action, args}")
    _strings(doc.get("args"), "a step's args")
    return doc


def _checkpoint(doc: Any) -> Checkpoint:
    if not isinstance(doc, dict):
        raise TypeError("not a JSON object")
    plan = doc["plan"]
    if not isinstance(plan, list) or not all(_strings(s, "a step") for s in plan):
        raise TypeError("plan is not a list of steps")
    index, scene = doc["index"], doc["scene"]
    if not isinstance(index, int) or not 0 <= index <= len(plan):
        raise ValueError(f"step index {index!r} is outside the plan (0 to {len(plan)})")
    if not isinstance(scene, int) or scene < -1:
        raise ValueError(f"snapshot number {scene!r} is not a snapshot")
    state = doc["state"]
    if not isinstance(state, dict) or not isinstance(state["atoms"], list) or not isinstance(
            state["values"], list):
        raise TypeError("state is not a JSON object of atoms and values")
    for atom in state["atoms"]:
        if not _strings(atom, "a fact"):
            raise TypeError("an empty fact")
    for value in state["values"]:
        if not isinstance(value, list) or len(value) < 2 or not isinstance(
                value[-1], (int, float)) or not _strings(value[:-1], "a function term"):
            raise TypeError(f"value {value!r} is not a function term and a number")
    plans = doc["plans"]
    if not isinstance(plans, list) or not all(isinstance(p, list) for p in plans):
        raise TypeError("plans is not a list of plans")
    return Checkpoint(tuple(PlanStep(s[0], tuple(s[1:])) for s in plan), index, scene,
                      State.from_json(state), str(doc["status"]),
                      [[_step(s) for s in p] for p in plans])


def _record(doc: Any) -> StepRecord:
    if not isinstance(doc, dict):
        raise TypeError("not a JSON object")
    _step(doc)
    for phase in (doc["pre"], doc["post"]):
        if phase is not None and not (isinstance(phase, dict) and isinstance(
                phase.get("failed"), list) and all(isinstance(f, dict) for f in phase["failed"])):
            raise TypeError("a phase is not {checked_on, scene, failed}")
    record = StepRecord.from_json(doc)
    if not isinstance(record.number, int) or not isinstance(record.decision, str) or not (
            isinstance(record.message, str)):
        raise TypeError("step number, decision or message of the wrong kind")
    if not isinstance(record.failure_modes, list) or not all(
            isinstance(m, dict) and m.keys() >= _MODE_KEYS for m in record.failure_modes):
        raise TypeError("failure_modes is not a list of failure modes")
    return record


_MODE_KEYS = {"name", "description", "severity", "occurrence", "detection", "rpn"}
