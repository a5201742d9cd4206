"""Progress of long work, as library code reports it: a phase, and how far it has got.

Library functions take a `progress` callable and call it as work goes on; only the command line
turns the calls into something a person sees (on a terminal's stderr). The default says nothing.

    >>> def show(phase: str, done: int | None = None, total: int | None = None) -> None:
    ...     print(phase, done, total)
    >>> show("planning kit", 3, 20)
    planning kit 3 20
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol, TypeVar


class Progress(Protocol):
    """`(phase, done, total)`: a phase has started or moved on (`done` of `total` items)."""

    def __call__(self, phase: str, done: int | None = None, total: int | None = None) -> None:
        ...


def silent(phase: str, done: int | None = None, total: int | None = None) -> None:
    """Report nothing (the default)."""


T = TypeVar("T")


def reported(progress: Progress, phase: str, total: int, work: Callable[[], T]) -> T:
    """`work()`, with `phase` reported as started (0 of `total` items) and as done."""
    progress(phase, 0, total)
    result = work()
    progress(phase, total, total)
    return result
