"""NIST's RCC8Set text formulas ("(X-TPP or X-NTPP) and Z-Plus") as spatial formula values.

    formula := disjunction
    disjunction := conjunction ("or" conjunction)*
    conjunction := unary ("and" unary)*
    unary := "not" unary | "(" formula ")" | test
    test := X-DC | Y-EC | Z-NTPPi | X-Plus | Z-Minus | ...    (axis, RCC8 relation or direction)
          | Greater-Z | Smaller-Z | ...                      (a's centre above / below b's: Plus
                                                              / Minus along that axis)

"and" binds tighter than "or"; the words are case-insensitive, the tests are written as in
NIST's files. The result is the same formula values the OWL class expressions of kitcomp's own
ontology give (kitcomp.model.spatial).
"""

from __future__ import annotations

import re
from collections.abc import Callable

from kitcomp.model.spatial import (
    AXES,
    DIRECTION_NAMES,
    RCC8_NAMES,
    AllOf,
    AnyOf,
    AxisTest,
    Formula,
    Negation,
)

_TOKEN = re.compile(r"\s*(?:(?P<paren>[()])|(?P<word>[A-Za-z][A-Za-z0-9_-]*)|(?P<bad>\S))")
#: NIST's comparisons of centres, and the direction each is.
_COMPARISONS = {"Greater": "Plus", "Smaller": "Minus"}
MAX_DEPTH = 64


class FormulaError(ValueError):
    """An RCC8Set text that is not a formula; says what and at which column."""


def parse_rcc8_set(text: str) -> Formula:
    """The formula of an RCC8Set text; FormulaError when it cannot be read."""
    tokens = [(m.start(m.lastgroup) + 1, str(m.group(m.lastgroup)), m.lastgroup)
              for m in _TOKEN.finditer(text) if m.lastgroup]
    if not tokens:
        raise FormulaError("empty formula")
    parser = _Parser(tokens)
    formula = parser.disjunction(0)
    if parser.pos < len(tokens):
        column, word, _ = tokens[parser.pos]
        raise FormulaError(f"unexpected {word!r} at column {column}")
    return formula


class _Parser:
    def __init__(self, tokens: list[tuple[int, str, str]]) -> None:
        self.tokens = tokens
        self.pos = 0

    def peek(self) -> str:
        return self.tokens[self.pos][1].lower() if self.pos < len(self.tokens) else ""

    def disjunction(self, depth: int) -> Formula:
        return self._joined("or", self.conjunction, AnyOf, depth)

    def conjunction(self, depth: int) -> Formula:
        return self._joined("and", self.unary, AllOf, depth)

    def _joined(self, word: str, operand: Callable[[int], Formula],
                join: type[AllOf] | type[AnyOf], depth: int) -> Formula:
        """One or more `operand`s separated by `word`, as one `join` of them (flattened)."""
        items = [operand(depth)]
        while self.peek() == word:
            self.pos += 1
            items.append(operand(depth))
        return items[0] if len(items) == 1 else join(tuple(_flat(items, join)))

    def unary(self, depth: int) -> Formula:
        if depth > MAX_DEPTH:
            raise FormulaError(f"nested more than {MAX_DEPTH} deep")
        if self.pos >= len(self.tokens):
            raise FormulaError("the formula ends where a test or '(' is expected")
        column, word, kind = self.tokens[self.pos]
        self.pos += 1
        if word.lower() == "not":
            return Negation(self.unary(depth + 1))
        if word == "(":
            inner = self.disjunction(depth + 1)
            if self.peek() != ")":
                raise FormulaError(f"'(' at column {column} is not closed")
            self.pos += 1
            return inner
        if kind != "word" or word.lower() in ("and", "or"):
            raise FormulaError(f"unexpected {word!r} at column {column}")
        return _test(word, column)


def _flat(items: list[Formula], kind: type[AllOf] | type[AnyOf]) -> list[Formula]:
    out: list[Formula] = []
    for item in items:
        out += list(item.items) if isinstance(item, kind) else [item]
    return out


def _test(word: str, column: int) -> AxisTest:
    head, _, tail = word.partition("-")
    if head.lower() in AXES and (tail in RCC8_NAMES or tail in DIRECTION_NAMES):
        return AxisTest(word, head.lower(), tail)
    if head in _COMPARISONS and tail.lower() in AXES:
        return AxisTest(word, tail.lower(), _COMPARISONS[head])
    raise FormulaError(f"{word!r} at column {column} is not a test: an axis X, Y or Z, '-', "
                       f"and one of {', '.join(RCC8_NAMES + DIRECTION_NAMES)} (X-EC), or "
                       "Greater-Z / Smaller-Z")
