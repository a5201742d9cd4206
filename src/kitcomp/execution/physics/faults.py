"""Faults the physics twin can be told to have in one plan step; physics does the rest.

* drop: the vacuum (or grip) is lost halfway along the step's first motion that carries an
  object: the object falls from there.
* misplace: the step's motions are offset sideways by a distance (metres, along world x unless
  a direction is given), so a place releases the object beside where it should go.
* slip: the cup holds only a little more than the object's weight, so the object comes off as
  soon as the tool accelerates it (a lift, the start of a transfer).
* tool-not-attached: the tool changer does not lock; the end effector stays in its holder.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

KINDS = ("drop", "misplace", "slip", "tool-not-attached")
#: How far a misplace moves the step's motions when no distance is given (m).
MISPLACE = 0.08


@dataclass(frozen=True)
class Fault:
    """A fault of one step: its kind and, for misplace, the offset (metres, world frame)."""

    kind: str
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"unknown fault {self.kind!r}: one of {', '.join(KINDS)}")
        if not all(math.isfinite(v) for v in self.offset):
            raise ValueError("a fault's offset must be finite")
        if self.kind != "misplace" and any(self.offset):
            raise ValueError(f"only a misplace has an offset, not a {self.kind}")

    def text(self) -> str:
        """The form `parse_fault` reads back."""
        if self.kind != "misplace":
            return self.kind
        return "misplace:" + ",".join(f"{v:g}" for v in self.offset)


def parse_fault(text: str) -> Fault:
    """`drop`, `slip`, `tool-not-attached`, `misplace`, `misplace:0.1` (along x) or
    `misplace:0.05,0.02` (x, y) or `misplace:DX,DY,DZ`; ValueError saying what is wrong."""
    kind, _, rest = text.strip().partition(":")
    if kind != "misplace":
        if rest:
            raise ValueError(f"fault {kind!r} takes no value (only misplace:DISTANCE does)")
        return Fault(kind)
    if not rest:
        return Fault(kind, (MISPLACE, 0.0, 0.0))
    try:
        values = [float(v) for v in rest.split(",")]
    except ValueError:
        raise ValueError(f"misplace:{rest}: the offset is metres, as misplace:0.1 or "
                         "misplace:0.05,0.02") from None
    if not 1 <= len(values) <= 3:
        raise ValueError(f"misplace:{rest}: one to three numbers (x, y, z)")
    x, y, z = (*values, 0.0, 0.0)[:3]
    return Fault(kind, (x, y, z))
