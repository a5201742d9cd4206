"""What the command line tells a person while it works: progress, and how much to say.

Library code reports progress through a `kitcomp.progress.Progress` callable; this module is the
one place it is rendered. On a terminal's stderr (or with --progress) each phase is a line of
rich's live display with a spinner, a bar when the count is known, and the time it has taken;
finished phases stay on screen with their time. -v writes the phases as plain lines instead
(for logs), -q silences everything but errors.

rich rather than hand-written cursor control: it measures the terminal, redraws in place, keeps
other output on stderr readable while the display is live, and falls back to nothing when it is
not wanted.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Hashable, Iterator
from contextlib import contextmanager
from typing import Any

import click

from kitcomp.progress import Progress, silent

QUIET, VERBOSE, FORCE = "kitcomp.quiet", "kitcomp.verbose", "kitcomp.progress"
_HELD = "kitcomp.held-warnings"


def _meta() -> dict[str, Any]:
    ctx = click.get_current_context(silent=True)
    return ctx.meta if ctx is not None else {}


def quiet() -> bool:
    """Whether -q was given: say nothing but errors."""
    return bool(_meta().get(QUIET))


def say(message: str) -> None:
    """An informational line on stderr, unless -q (after the warnings held so far)."""
    if not quiet():
        flush_warnings()
        click.echo(message, err=True)


def warning(text: str, kind: Hashable | None = None) -> None:
    """A warning about the input. -v writes each at once; otherwise the warnings of one kind
    (`kind`: where in kitcomp they come from; by default the text) are held and said on one
    line, the first with a count of the others, before the command's next line on stderr or
    when it ends (`flush_warnings`)."""
    meta = _meta()
    if meta.get(QUIET):
        return
    if meta.get(VERBOSE) or click.get_current_context(silent=True) is None:
        click.echo(f"kitcomp: warning: {text}", err=True)
        return
    meta.setdefault(_HELD, {}).setdefault(text if kind is None else kind, []).append(text)


def flush_warnings() -> None:
    """Say the held warnings, one line per kind: `kitcomp: warning: FIRST (and 3 more like it;
    -v shows each)`."""
    for texts in _meta().pop(_HELD, {}).values():
        more = f" (and {len(texts) - 1} more like it; -v shows each)" if len(texts) > 1 else ""
        click.echo(f"kitcomp: warning: {texts[0]}{more}", err=True)


def done(message: str) -> None:
    """The line saying what a command wrote (files, counts) on stdout, unless -q."""
    if not quiet():
        click.echo(message)


def _store(ctx: click.Context, param: click.Parameter, value: Any) -> None:
    if value:
        ctx.meta[f"kitcomp.{param.name}"] = True


def verbosity_options() -> list[click.Option]:
    """-q, -v and --progress, for the group and for every command (before or after its name)."""
    return [
        click.Option(["-q", "--quiet"], is_flag=True, expose_value=False, callback=_store,
                     help="Say nothing but errors (no progress, summaries or warnings)."),
        click.Option(["-v", "--verbose"], is_flag=True, expose_value=False, callback=_store,
                     help="Write each phase of the work to stderr as a line, with its time."),
        click.Option(["--progress"], is_flag=True, expose_value=False, callback=_store,
                     help="Show live progress on stderr even when it is not a terminal."),
    ]


class _Lines:
    """Phases as plain lines: `kitcomp: planning kit_3 (2/20) [1.2 s]`: a line when a phase
    starts or moves on, none when it only says it is done."""

    def __init__(self) -> None:
        self.started = time.perf_counter()
        self.phase = ""

    def __call__(self, phase: str, done: int | None = None, total: int | None = None) -> None:
        count = f" ({done}/{total})" if done is not None and total else ""
        if phase != self.phase or (count and done != total):
            self.phase = phase
            click.echo(f"kitcomp: {phase}{count} [{time.perf_counter() - self.started:.1f} s]",
                       err=True)


class _Live:
    """Phases in rich's live display on stderr."""

    def __init__(self) -> None:
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            SpinnerColumn,
            TextColumn,
            TimeElapsedColumn,
        )

        self.view = Progress(SpinnerColumn(finished_text="[green]done"),
                             TextColumn("{task.description}"), BarColumn(),
                             MofNCompleteColumn(), TimeElapsedColumn(),
                             console=Console(stderr=True, force_terminal=True),
                             transient=False)
        self.tasks: dict[str, Any] = {}
        self.current: Any = None

    def __call__(self, phase: str, done: int | None = None, total: int | None = None) -> None:
        task = self.tasks.get(phase)
        if task is None and self._counting(total):  # the next item of one count: the same bar
            task = self.tasks[phase] = self.current
        elif task is None:
            self._finish_current()
            task = self.tasks[phase] = self.view.add_task(phase, total=total)
        self.current = task
        self.view.update(task, description=phase, completed=done or 0, total=total)

    def _counting(self, total: int | None) -> bool:
        """Whether the current phase counts items out of the same `total` (planning kit 3 of
        20, then kit 4 of 20: one bar, named after the item it is at)."""
        return (total is not None and self.current is not None
                and self.view.tasks[self.current].total == total)

    def _finish_current(self) -> None:
        if self.current is not None:
            t = self.view.tasks[self.current]
            self.view.update(self.current, total=t.total or 1, completed=t.total or 1)

    def __enter__(self) -> _Live:
        self.view.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._finish_current()
        self.view.stop()


@contextmanager
def progress_shown() -> Iterator[Progress]:
    """The progress callable for this command run, rendered as the options and stderr ask."""
    meta = _meta()
    if meta.get(QUIET):
        yield silent
    elif meta.get(FORCE) or (sys.stderr.isatty() and not meta.get(VERBOSE)):
        with _Live() as live:
            yield live
    elif meta.get(VERBOSE):
        yield _Lines()
    else:
        yield silent
