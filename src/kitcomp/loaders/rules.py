"""Derivation rules (kitcomp.model.derivation) read from a rules file.

    # comment
    part-has-skuObject-sku(?p, ?s) :- hasSkuObject_Sku(?p, ?s)
    part-not-searched()
    quantity-of-parts-in-partstray(?t) = count ?p :- partsVessel-has-part(?t, ?p)
    capacity-of-kits-in-lbwk(?b) = ?n :- hasLargeBoxWithKits_Capacity(?b, ?n)
    part-found-flag() = 1
    goal (= quantity-of-parts-in-kit(?s, ?k) capacity-of-parts-in-kit(?s, ?k)) :- ...

One rule a line; a line ending in `\\` goes on. Atoms of a body are separated by commas; an atom
reads the goal file when written `goal:name(...)`.
"""

from __future__ import annotations

import re
from pathlib import Path

from kitcomp.errors import ModelError
from kitcomp.loaders.sniff import read_text, utf8_text
from kitcomp.model.derivation import BodyAtom, Rule
from kitcomp.model.soap import COMPARATORS

_NAME = r"[A-Za-z][\w.-]*"
_ATOM = re.compile(rf"\s*(?:(goal):)?({_NAME})\s*\(([^()]*)\)\s*")
_HEAD = re.compile(rf"^({_NAME})\s*\(([^()]*)\)\s*(.*)$", re.S)
_GOAL_COMPARE = re.compile(rf"^\(\s*(\S+)\s+({_NAME})\s*\(([^()]*)\)\s+({_NAME})\s*\(([^()]*)\)"
                           r"\s*\)\s*(.*)$", re.S)
_ARG = re.compile(rf"^(\?{_NAME}|{_NAME}|-?\d+(\.\d+)?)$")


def read_rules(path: Path) -> tuple[Rule, ...]:
    """The rules of a rules file; ModelError naming the file and line of a rule it cannot read."""
    text = utf8_text(read_text(path, 1 << 20), str(path))
    rules = []
    for number, line in _logical_lines(text):
        try:
            rules.append(_rule(line, number))
        except ValueError as e:
            raise ModelError(f"{e}: {line.strip()}", f"{path}: line {number}") from None
    return tuple(rules)


def _logical_lines(text: str) -> list[tuple[int, str]]:
    out: list[tuple[int, str]] = []
    pending, start = "", 0
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].rstrip()
        if not pending:
            start = number
        if line.endswith("\\"):
            pending += line[:-1] + " "
            continue
        pending += line
        if pending.strip():
            out.append((start, " ".join(pending.split())))
        pending = ""
    if pending.strip():
        out.append((start, " ".join(pending.split())))
    return out


def _rule(line: str, number: int) -> Rule:
    if line.startswith("goal "):
        return _goal(line[5:].strip(), number, line)
    head = _HEAD.match(line)
    if head is None:
        raise ValueError("a rule starts with a predicate or function and its arguments")
    name, args, rest = head.group(1), _args(head.group(2)), head.group(3).strip()
    if not rest:
        if any(a.startswith("?") for a in args):
            raise ValueError("a fact given without a body names no variables")
        return Rule("fact", name, args, (), line=number, text=line)
    if rest.startswith(":-"):
        return Rule("fact", name, args, _body(rest[2:]), line=number, text=line)
    if not rest.startswith("="):
        raise ValueError("expected ':-' (a fact rule) or '=' (a value)")
    value, _, body = rest[1:].partition(":-")
    value = value.strip()
    if value.startswith("count "):
        counted = value[6:].strip()
        if not counted.startswith("?") or not body.strip():
            raise ValueError("'count' takes a variable and a body: = count ?x :- ...")
        return Rule("count", name, args, _body(body), counted, line=number, text=line)
    if not _ARG.match(value) or (value.startswith("?") != bool(body.strip())):
        raise ValueError("a value is a number, or a variable read by a body")
    return Rule("value", name, args, _body(body) if body.strip() else (), value, line=number,
                text=line)


def _goal(rest: str, number: int, line: str) -> Rule:
    compare = _GOAL_COMPARE.match(rest)
    if compare is not None:
        op, body = compare.group(1), compare.group(6).strip()
        if op not in COMPARATORS:
            raise ValueError(f"unknown comparator {op!r}")
        if not body.startswith(":-"):
            raise ValueError("a goal rule needs a body: goal (...) :- ...")
        return Rule("goal", compare.group(2), _args(compare.group(3)), _body(body[2:]),
                    comparator=op, right=compare.group(4), right_args=_args(compare.group(5)),
                    line=number, text=line)
    head = _HEAD.match(rest)
    if head is None or not head.group(3).strip().startswith(":-"):
        raise ValueError("a goal rule is 'goal pred(args) :- body' or 'goal (op f(args) "
                         "g(args)) :- body'")
    return Rule("goal", head.group(1), _args(head.group(2)), _body(head.group(3).strip()[2:]),
                line=number, text=line)


def _args(text: str) -> tuple[str, ...]:
    args = tuple(a.strip() for a in text.split(",")) if text.strip() else ()
    for a in args:
        if not _ARG.match(a):
            raise ValueError(f"{a!r} is not a variable (?x), a name or a number")
    return args


def _body(text: str) -> tuple[BodyAtom, ...]:
    atoms, pos, text = [], 0, text.strip()
    while pos < len(text):
        found = _ATOM.match(text, pos)
        if found is None:
            raise ValueError(f"cannot read the body from {text[pos:pos + 30]!r}")
        atoms.append(BodyAtom(found.group(2), _args(found.group(3)), found.group(1) or "init"))
        pos = found.end()
        if pos < len(text):
            if text[pos] != ",":
                raise ValueError(f"expected ',' between atoms at {text[pos:pos + 30]!r}")
            pos += 1
    if not atoms:
        raise ValueError("an empty body")
    return tuple(atoms)
