"""The kitcomp command line: wiring and printing only. The only package that prints or exits.

Exit status: 0 success; 1 a checked predicate does not hold (check-predicates), the goal is
proven unsolvable (plan) or a monitored run stopped short; 2 bad input (one line on stderr: where,
and what is wrong); 3 an internal error (a bug: please report it; KITCOMP_DEBUG=1 shows the
traceback); 4 the planner timed out; 5 the planner failed; 141 the reader of the output went
away (a closed pipe, as a shell reports a tool that SIGPIPE ended); 130 interrupted (Ctrl-C),
143 and 129 ended by SIGTERM or SIGHUP (the planner kitcomp ran is killed with it).
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator, MutableMapping
from typing import Any

import click

from kitcomp.cli.common import Main
from kitcomp.cli.feedback import verbosity_options

#: Each command's module (its function is `<name>_command`): a command's module is imported when
#: it runs or its help is shown, so that `kitcomp plan` imports no other command's code.
_MODULES = {"compile": ("compile",), "execute": ("commands", "monitor", "simulate"),
            "perceive": ("check-predicates", "relations"), "plan": ("plan",),
            "tools": ("check-models", "convert", "example", "generate"), "twins": ("render",)}
COMMANDS = {name: f"kitcomp.cli.{module}" for module, names in _MODULES.items()
            for name in names}


class _Commands(MutableMapping[str, click.Command]):
    """The group's commands by name, each imported (and given -q, -v and --progress) when it is
    first looked up."""

    def __init__(self) -> None:
        self._loaded: dict[str, click.Command] = {}

    def __getitem__(self, name: str) -> click.Command:
        if name not in self._loaded:
            if name not in COMMANDS:
                raise KeyError(name)
            command: click.Command = getattr(importlib.import_module(COMMANDS[name]),
                                             f"{name.replace('-', '_')}_command")
            command.params.extend(verbosity_options())
            self._loaded[name] = command
        return self._loaded[name]

    def __setitem__(self, name: str, command: click.Command) -> None:
        self._loaded[name] = command

    def __delitem__(self, name: str) -> None:
        raise TypeError("kitcomp's commands are fixed")

    def __iter__(self) -> Iterator[str]:
        return iter(sorted(set(COMMANDS) | set(self._loaded)))

    def __len__(self) -> int:
        return len(set(COMMANDS) | set(self._loaded))


class _Kitcomp(Main):
    """The group; its help ends with where the documents it names are installed."""

    def format_epilog(self, ctx: click.Context, formatter: Any) -> None:
        from kitcomp.resources import data_dir

        formatter.write_paragraph()
        formatter.write_text("kitcomp's documentation (json.md, nist.md and the others the help "
                             "names) is installed with it, in")
        formatter.write(f"  {data_dir('docs')}\n")  # whole, however long: to be copied


@click.group("kitcomp", cls=_Kitcomp, commands=_Commands(),
             context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="kitcomp")
def main() -> None:
    """Knowledge-driven robot kitting: ontologies → PDDL → plan → robot commands."""


main.params.extend(verbosity_options())
