"""Exact numbers: the values of numeric fluents, kept as they are written.

PDDL's numbers are rationals, and a plan is valid or not by exact arithmetic (unified-planning's
validator uses exact rationals too): with capacities 0.3 and put-part adding 0.1, three parts
fill a kit exactly, which binary floating point denies (0.1 + 0.1 + 0.1 != 0.3). So the model
keeps every number exactly: an `int` when it is whole (counts and capacities, the usual case,
stay as fast as ints are), else a `fractions.Fraction`. Fraction rather than Decimal: sums and
comparisons of fractions are exact whatever the number of digits, where Decimal rounds to its
context's precision (28 digits by default) without saying so.

Planners read numbers as IEEE doubles. A number a double cannot hold as written (NaN, infinity,
1e400, a 400-digit decimal, 1e-400, or digits beyond a double's precision) would be planned as
another number than the one the ontology states; `unholdable` says why, and the loaders refuse
such input at the file and IRI that holds it.
"""

from __future__ import annotations

import math
import re
from decimal import Decimal
from fractions import Fraction

Number = int | Fraction

_DECIMAL = re.compile(r"([+-]?)(\d*)(?:\.(\d*))?(?:[eE]([+-]?\d+))?")
#: Exponents beyond this are refused before any arithmetic (10**1e9 would take forever); every
#: number a double holds is far inside it.
MAX_EXPONENT = 4000


def exact(value: int | float | Fraction | Decimal | str) -> Number:
    """`value` as an exact number: an int when whole, else a Fraction. A float is taken as its
    shortest decimal (repr: 0.1 is 1/10); text as a decimal or in scientific notation.
    ValueError when it is not a finite decimal number."""
    if isinstance(value, bool):
        raise ValueError(f"{value!r} is a truth value, not a number")
    if isinstance(value, int):
        return value
    if isinstance(value, Fraction):
        return _decimal_only(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"{value!r} is not a finite number")
        return _normal(Fraction(repr(value)))
    if isinstance(value, Decimal):
        if not value.is_finite():
            raise ValueError(f"{str(value)!r} is not a finite number")
        return _text(str(value))
    if isinstance(value, str):
        return _text(value)
    raise ValueError(f"{value!r} is not a number")


def _text(text: str) -> Number:
    found = _DECIMAL.fullmatch(text.strip())
    if found is None or not (found.group(2) or found.group(3)):
        written = text.strip()
        plain = written.lower().lstrip("+-")
        if plain in ("nan", "inf", "infinity"):
            raise ValueError(f"{written!r} is not a finite number")
        raise ValueError(f"{written[:40]!r} is not a number")
    sign, whole, fraction, exponent = found.groups()
    digits = (whole or "") + (fraction or "")
    _refuse_long(text, whole or "", digits, exponent or "0")
    shift = int(exponent or 0) - len(fraction or "")
    if abs(shift) > MAX_EXPONENT + len(digits):
        raise ValueError(f"{shown(text)} is beyond the largest number a planner holds")
    magnitude = Fraction(int(digits)) * Fraction(10) ** shift
    return _normal(-magnitude if sign == "-" else magnitude)


def _refuse_long(text: str, whole: str, digits: str, exponent: str) -> None:
    """ValueError for a number whose digits or exponent are too long to be worth reading (and
    longer than Python's int() reads): none is a number a double holds as written."""
    if len(exponent.lstrip("+-").lstrip("0")) > len(str(MAX_EXPONENT)):
        raise ValueError(f"{shown(text)} " + ("is closer to 0 than a planner's numbers reach"
                                              if exponent.startswith("-") else
                                              "is beyond the largest number a planner holds"))
    if len(digits.strip("0")) <= MAX_EXPONENT:
        return
    if len(whole.lstrip("0")) + int(exponent) > MAX_EXPONENT:
        raise ValueError(f"{shown(text)} is beyond the largest number a planner holds")
    raise ValueError(f"{shown(text)} has more digits than a planner's numbers hold")


def _normal(value: Fraction) -> Number:
    return value.numerator if value.denominator == 1 else value


def _decimal_only(value: Fraction) -> Number:
    """A fraction that a finite decimal writes (its denominator has no prime but 2 and 5)."""
    rest = value.denominator
    for prime in (2, 5):
        while rest % prime == 0:
            rest //= prime
    if rest != 1:
        raise ValueError(f"{value} is not a finite decimal number")
    return _normal(value)


def unholdable(value: Number) -> str:
    """'' when a planner that reads numbers as IEEE doubles holds `value` exactly as written (the
    double reads back as the same decimal), else why not, said of the number: "is beyond the
    largest number a planner holds (about 1.8e308)"."""
    try:
        double = float(value)
    except OverflowError:
        double = math.inf
    if not math.isfinite(double):
        return "is beyond the largest number a planner holds (about 1.8e308)"
    if double == 0 and value != 0:
        return "is closer to 0 than a planner's numbers reach (it would plan with 0)"
    if Fraction(repr(double)) != value:
        return ("has more digits than a planner's numbers hold (it would plan with "
                f"{number_text(exact(double))})")
    return ""


class UnplannableNumber(ValueError):
    """A value a planner cannot take: no finite decimal number (`unholdable` False; the message
    is `exact`'s, naming the value) or a number a double does not hold as written (`unholdable`
    True; `why` says it of the number, the message is the number as written and `why`)."""

    def __init__(self, message: str, why: str = "") -> None:
        super().__init__(message)
        self.why = why
        self.unholdable = bool(why)


def plannable(value: int | float | Fraction | Decimal | str) -> Number:
    """`value` as an exact number that a planner reading IEEE doubles holds as written;
    UnplannableNumber otherwise (each reader words it for its own file)."""
    try:
        found = exact(value)
    except ValueError as e:
        raise UnplannableNumber(str(e)) from None
    why = unholdable(found)
    if why:
        raise UnplannableNumber(f"{shown(str(value))} {why}", why)
    return found


def shown(text: str) -> str:
    """A number as written, shortened for a message when it is long."""
    text = text.strip()
    return repr(text if len(text) <= 40 else f"{text[:20]}...{text[-8:]} ({len(text)} characters)")


def number_text(value: Number) -> str:
    """`value` as an exact decimal, as PDDL and messages write it: 2, 0.3, -1.25 (never an
    exponent, never rounded)."""
    if isinstance(value, int):
        return str(value)
    value = Fraction(value)
    if value.denominator == 1:
        return str(value.numerator)
    twos = fives = 0
    rest = value.denominator
    while rest % 2 == 0:
        rest, twos = rest // 2, twos + 1
    while rest % 5 == 0:
        rest, fives = rest // 5, fives + 1
    if rest != 1:
        raise ValueError(f"{value} is not a finite decimal number")
    places = max(twos, fives)
    scaled = abs(value.numerator) * 10 ** places // value.denominator
    digits = str(scaled).rjust(places + 1, "0")
    text = f"{digits[:-places]}.{digits[-places:]}".rstrip("0").rstrip(".")
    return f"-{text}" if value < 0 else text

