"""The kitcomp command line: wiring and printing only. The only package that prints or exits.

Exit status: 0 success; 1 a checked predicate does not hold (check-predicates), the goal is
proven unsolvable (plan) or a monitored run stopped short; 2 bad input (one line on stderr: where,
and what is wrong); 3 an internal error (a bug: please report it; KITCOMP_DEBUG=1 shows the
traceback); 4 the planner timed out; 5 the planner failed; 141 the reader of the output went
away (a closed pipe, as a shell reports a tool that SIGPIPE ended).
"""

from __future__ import annotations

from typing import Any

import click

from kitcomp.cli.common import Main
from kitcomp.cli.compile import compile_command
from kitcomp.cli.execute import commands_command, monitor_command, simulate_command
from kitcomp.cli.feedback import verbosity_options
from kitcomp.cli.perceive import check_predicates_command, relations_command
from kitcomp.cli.plan import plan_command
from kitcomp.cli.tools import (
    check_models_command,
    convert_command,
    example_command,
    generate_command,
)
from kitcomp.cli.twins import render_command


class _Kitcomp(Main):
    """The group; its help ends with where the documents it names are installed."""

    def format_epilog(self, ctx: click.Context, formatter: Any) -> None:
        from kitcomp.resources import data_dir

        formatter.write_paragraph()
        formatter.write_text("kitcomp's documentation (json.md, nist.md and the others the help "
                             "names) is installed with it, in")
        formatter.write(f"  {data_dir('docs')}\n")  # whole, however long: to be copied


@click.group("kitcomp", cls=_Kitcomp,
             context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="kitcomp")
def main() -> None:
    """Knowledge-driven robot kitting: ontologies → PDDL → plan → robot commands."""


for _command in (compile_command, plan_command, simulate_command, monitor_command,
                 generate_command, check_predicates_command, relations_command,
                 commands_command, check_models_command, convert_command, example_command,
                 render_command):
    _command.params.extend(verbosity_options())
    main.add_command(_command)
main.params.extend(verbosity_options())
