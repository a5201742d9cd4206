"""Error kinds of kitcomp. Each says where (file, line or IRI) and what is wrong.

Library code raises these; only the command line turns them into one line and exit status 2.
"""

from __future__ import annotations

import warnings


class KitcompError(Exception):
    """Base of every error kitcomp reports to a user."""

    def __init__(self, what: str, where: str | None = None) -> None:
        self.what = what
        self.where = where
        super().__init__(self.message())

    def message(self) -> str:
        """The one-line form: `where: what`. A character that would break the line or hide
        (a newline, a control character read from a damaged file) is written as its escape."""
        return one_line(f"{self.where}: {self.what}" if self.where else self.what)


def one_line(text: str) -> str:
    """`text` with every character that is not printable (newlines, tabs, control characters,
    line and paragraph separators) written as its Python escape: `\\x1e`, `\\n`."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                   for c in text)


class LoadError(KitcompError):
    """A file cannot be read or parsed (missing, unreadable, not well-formed, unknown syntax)."""


class ModelError(KitcompError):
    """The files parse but break the Kitting/SOAP rules (occurrences, types, unknown names)."""


class EmitError(KitcompError):
    """PDDL cannot be written (for example the output folder cannot be created)."""


class PlanningError(KitcompError):
    """The planner cannot be run as asked (an unknown planner or configuration, a problem it
    cannot plan)."""


class PlannerUnavailable(PlanningError):
    """The planner cannot run on this machine (no Java 17, a package not installed): the
    command line exits with the planner-error status, 5, not the bad-input one."""


class KitcompWarning(UserWarning):
    """Input kitcomp reads, but had to interpret: said on one line, and the work goes on."""


def warn(what: str, where: str | None = None) -> None:
    """Tell the user about input read with an interpretation (the command line prints one line
    `kitcomp: warning: where: what`; library callers get a `KitcompWarning`)."""
    warnings.warn(KitcompWarning(f"{where}: {what}" if where else what), stacklevel=2)


class MissingExtra(KitcompError):
    """A feature needs an optional dependency (an extra such as kitcomp[plot]) not installed."""


def stopped_by(signum: int) -> BaseException:
    """The exception that ends kitcomp when signal `signum` tells it to stop: KeyboardInterrupt
    for SIGINT (Ctrl-C), else SystemExit with status 128 + the signal (SIGTERM: 143)."""
    import signal

    return KeyboardInterrupt() if signum == signal.SIGINT else SystemExit(128 + signum)
