"""What every command shares: error reporting, exit codes, common options, reading inputs."""

from __future__ import annotations

import contextlib
import math
import os
import re
import sys
import warnings
from collections.abc import Callable, Sequence
from functools import wraps
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import click

from kitcomp.errors import KitcompError, KitcompWarning, LoadError, PlannerUnavailable, stopped_by

if TYPE_CHECKING:
    from kitcomp.model.cell import Cell
    from kitcomp.model.derivation import Origin
    from kitcomp.model.plan import PlanResult, PlanStep
    from kitcomp.model.problem import Compiled
    from kitcomp.model.scene import Scene

    Planner = Callable[[Compiled], PlanResult]

EXIT_FAILED_CHECK = 1

EXIT_BAD_INPUT = 2

EXIT_INTERNAL = 3

#: A reader that stopped reading (`kitcomp ... | head`): the status a shell gives a Unix tool
#: that SIGPIPE ended (128 + 13), and nothing on stderr.
EXIT_BROKEN_PIPE = 141

#: Ctrl-C (SIGINT): the status a shell gives a tool that SIGINT ended (128 + 2); SIGTERM and
#: SIGHUP end kitcomp with 128 + their number too (143, 129).
EXIT_INTERRUPTED = 130

#: The exit status for each planner status: solved 0, unsolvable 1, time-out 4, error 5.
PLAN_EXIT = {"solved": 0, "unsolvable": 1, "timeout": 4, "error": 5}

F = TypeVar("F", bound=Callable[..., Any])


class PlannerStopped(Exception):
    """A command needed a plan and the planner gave none: it exits with the planner's status."""

    def __init__(self, result: PlanResult) -> None:
        super().__init__(result.status)
        self.result = result

    def line(self) -> str:
        """`the planner timed out: no plan within 0.01 s (lifted)`."""
        said = {"timeout": "the planner timed out", "error": "the planner failed",
                "unsolvable": "the planner proved the goal unsolvable"}
        head = said.get(self.result.status, f"the planner says {self.result.status}")
        return head + (f": {self.result.message}" if self.result.message else "")


def reported(func: F) -> F:
    """Run a command; turn kitcomp errors into one line and exit status 2."""

    @wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("always", KitcompWarning)
                    warnings.showwarning = _show_warning
                    return func(*args, **kwargs)
            finally:
                from kitcomp.cli.feedback import flush_warnings

                flush_warnings()  # one line per kind of warning, before any error
                sys.stdout.flush()  # a closed pipe shows here, not as Python exits
        except BrokenPipeError:
            _silence_stdout()
            sys.exit(EXIT_BROKEN_PIPE)
        except KitcompError as e:
            if kwargs.get("as_json"):
                echo_json(error_json(e))
            click.echo(f"kitcomp: {e.message()}", err=True)
            # a planner that cannot run here (no Java 17) is a planner error, not bad input
            sys.exit(PLAN_EXIT["error"] if isinstance(e, PlannerUnavailable) else EXIT_BAD_INPUT)
        except PlannerStopped as e:
            if kwargs.get("as_json"):
                echo_json({"error": {"kind": "planning", "file": None, "where": None,
                                     "what": e.line()}})
            click.echo(f"kitcomp: {e.line()}", err=True)
            sys.exit(PLAN_EXIT.get(e.result.status, EXIT_INTERNAL))
        except click.exceptions.Exit:
            raise
        except Exception as e:  # a bug, not bad input: one line unless debugging
            if os.environ.get("KITCOMP_DEBUG"):
                raise
            what = f"internal error ({type(e).__name__}: {e}); run with KITCOMP_DEBUG=1 for details"
            if kwargs.get("as_json"):
                echo_json({"error": {"kind": "internal", "file": None, "where": None,
                                     "what": what}})
            click.echo(f"kitcomp: {what}", err=True)
            sys.exit(EXIT_INTERNAL)

    return wrapper  # type: ignore[return-value]


class Seconds(click.FloatRange):
    """A time limit in seconds: positive, finite and at most a million (about 11 days)."""

    name = "number of seconds"

    def __init__(self) -> None:
        super().__init__(min=0, max=1e6, min_open=True)

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None
                ) -> Any:
        seconds = super().convert(value, param, ctx)
        if not math.isfinite(seconds):
            self.fail(f"{value!r} is not a number of seconds", param, ctx)
        return seconds


class Main(click.Group):
    """The command group: a usage error is one line on stderr (what is wrong, and where the
    help is), exit status 2, as every other bad input."""

    def main(self, *args: Any, **kwargs: Any) -> Any:
        kwargs["standalone_mode"] = False
        stop_on_signals()
        try:
            return super().main(*args, **kwargs)
        except click.UsageError as e:
            if isinstance(e, _NO_ARGS) and e.ctx is not None:  # `kitcomp` alone: the help
                click.echo(e.ctx.get_help(), err=True)
                sys.exit(EXIT_BAD_INPUT)
            line = _usage_line(e)
            argv = kwargs.get("args") or (args[0] if args else None) or sys.argv[1:]
            if "--json" in argv:
                echo_json({"error": {"kind": "input", "file": None, "where": None,
                                     "what": line}})
            click.echo(line, err=True)
            sys.exit(EXIT_BAD_INPUT)
        except click.ClickException as e:
            click.echo(f"kitcomp: {' '.join(e.format_message().split())}", err=True)
            sys.exit(EXIT_BAD_INPUT)
        except click.Abort:  # Ctrl-C (click turns KeyboardInterrupt into Abort)
            click.echo("kitcomp: interrupted", err=True)
            sys.exit(EXIT_INTERRUPTED)
        except click.exceptions.Exit as e:
            sys.exit(e.exit_code)


_NO_ARGS = getattr(click.exceptions, "NoArgsIsHelpError", ())


def stop_on_signals() -> None:
    """SIGTERM and SIGHUP end kitcomp as an exit does (status 128 + the signal), and SIGINT
    (Ctrl-C) as an abort does, so that no output is left half written; each first kills the
    planners kitcomp runs (kitcomp.planning.processes.stop_all), so that none outlives it even
    where a library swallows the exception (a signal whose handler someone else set is left)."""
    import signal

    def stop(signum: int, _frame: object) -> None:
        if "kitcomp.planning.processes" in sys.modules:  # else no planner was ever started
            from kitcomp.planning.processes import stop_all

            stop_all(signum)
        raise stopped_by(signum)

    for name in ("SIGINT", "SIGTERM", "SIGHUP"):
        number = getattr(signal, name, None)
        if number is None:
            continue
        ours = signal.default_int_handler if name == "SIGINT" else signal.SIG_DFL
        if signal.getsignal(number) == ours:
            with contextlib.suppress(ValueError):  # not the main thread: left as it is
                signal.signal(number, stop)


def _usage_line(error: click.UsageError) -> str:
    """`kitcomp compile: no such option '--jsn' (did you mean '--json'?); see 'kitcomp compile
    --help'`: click's usage error on one line."""
    command = error.ctx.command_path if error.ctx is not None else "kitcomp"
    what = " ".join(error.format_message().split()).rstrip(".")
    what = re.sub(r"\.?\s*\(?(Did you mean [^?]*\?)\)?", lambda m: f" ({m.group(1).lower()})",
                  what)
    return f"{command}: {what[:1].lower()}{what[1:]}; see '{command} --help'"


def _silence_stdout() -> None:
    """Point stdout at /dev/null, so that Python's last flush finds no closed pipe."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # not a real file (a test's capture)
        pass


_ERROR_KINDS = {"LoadError": "load", "ModelError": "model", "EmitError": "emit",
                "PlanningError": "planning", "MissingExtra": "missing-extra"}


def error_json(error: KitcompError) -> dict[str, Any]:
    """`{"error": {"kind", "file", "where", "what"}}` for a kitcomp error (docs/json.md)."""
    kind = next((_ERROR_KINDS[c.__name__] for c in type(error).__mro__
                 if c.__name__ in _ERROR_KINDS), "input")
    file, where = _file_and_place(error.where)
    return {"error": {"kind": kind, "file": file, "where": where, "what": error.what}}


def _file_and_place(where: str | None) -> tuple[str | None, str | None]:
    """Split `where` into the file it names and the place in it (line, IRI) when it can."""
    if not where:
        return None, None
    if Path(where).exists():
        return where, None
    head, sep, tail = where.rpartition(":")
    if sep and tail.strip().isdigit() and Path(head).exists():
        return head, f"line {tail.strip()}"
    for marker in (" $", " line ", ", line ", " at "):  # " $": a JSON path in a scene
        head, sep, tail = where.partition(marker)
        if sep and Path(head).exists():
            return head, f"{marker.strip(' ,')}{'' if marker == ' $' else ' '}{tail}".strip()
    if where.startswith(("http://", "https://", "urn:")) or " " in where:
        return None, where
    return where, None  # a file that is not there (or not yet)


def echo_json(doc: Any) -> None:
    """Print one JSON document on stdout (the form every --json output takes)."""
    import json

    click.echo(json.dumps(doc, indent=2))


JSON_OPTION = click.option("--json", "as_json", is_flag=True,
                           help="Print one JSON document (its forms: json.md in kitcomp's docs, "
                                "see kitcomp --help); errors too.")


_SHOW_OTHER = warnings.showwarning


def _show_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                  file: Any = None, line: str | None = None) -> None:
    """kitcomp's own warnings as lines on stderr, grouped by where they come from (the same
    check on many objects is one line with a count); any other warning as Python shows it."""
    if issubclass(category, KitcompWarning):
        from kitcomp.cli.feedback import warning

        warning(str(message), (filename, lineno))
    else:
        _SHOW_OTHER(message, category, filename, lineno, file, line)


TRUST_OPTION = click.option(
    "--trust", type=click.Choice(["declared", "geometry"]), default="declared",
    show_default=True,
    help="Where a file declares an object in or on another (PoseLocationIn/On) and its geometry "
         "disagrees: which wins.")

EXPLAIN_INIT_OPTION = click.option(
    "--explain-init", "explain_init", is_flag=True,
    help="List every init fact, numeric value and goal condition derived from the files' "
         "geometry and data, and where it came from.")


def origin_lines(origins: Sequence[Origin]) -> list[str]:
    """One line per derived item: the item, then where it came from."""
    if not origins:
        return ["nothing derived: the init and goal files state their facts"]
    return [f"{o.item}  <- {o.source}" for o in origins]


INIT_OPTION = click.option("--init", "init", type=click.Path(path_type=Path),
                            help="Init instance file.")

GOAL_OPTION = click.option("--goal", "goal", type=click.Path(path_type=Path),
                            help="Goal instance file.")


def cell_command(name: str) -> Callable[[Callable[..., Any]], click.Command]:
    """The command `name` that reads a cell as `command_cell` does: its PATHS (a cell folder
    and/or ontology files), --init and --goal first, then the options decorated below it."""
    def command(f: Callable[..., Any]) -> click.Command:
        for decorate in (GOAL_OPTION, INIT_OPTION,
                         click.argument("paths", nargs=-1, type=click.Path(path_type=Path))):
            f = decorate(f)
        return click.command(name)(f)
    return command


def command_cell(paths: Sequence[Path], init: Path | None, goal: Path | None,
                  scene: Path | None = None, trust: str = "declared") -> Cell:
    """The cell of a command's CELL... (a cell folder, or ontology files) with --init/--goal;
    `scene` (--scene) in place of its own geometry."""
    from dataclasses import replace

    from kitcomp.perception.cell import load_cell

    cell, ontologies = split_paths(tuple(paths))
    loaded = load_cell(cell, ontologies, init, goal, trust=trust, mesh_outside=mesh_outside())
    if scene is not None:
        loaded = replace(loaded, scene=read_scene_file(scene, loaded.knowledge.class_names()))
    return loaded


SCENE_OVERRIDE = click.option(
    "--scene", type=click.Path(path_type=Path),
    help="A scene snapshot (scene.json or workstation XML) to use instead of the cell's own "
         "geometry.")


def split_paths(paths: tuple[Path, ...]) -> tuple[Path | None, list[Path]]:
    """A cell folder (at most one) and ontology files among the command's paths."""
    for p in paths:
        if not p.exists():
            raise LoadError("no such file or folder", str(p))
    folders = [p for p in paths if p.is_dir()]
    if len(folders) > 1:
        raise KitcompError(f"give one cell folder, not {len(folders)}")
    return (folders[0] if folders else None), [p for p in paths if not p.is_dir()]


def _remember_mesh_outside(ctx: click.Context, param: click.Parameter, value: bool) -> bool:
    ctx.meta["kitcomp.mesh_outside"] = value
    return value


MESH_OPTION = click.option(
    "--allow-mesh-outside", is_flag=True, expose_value=False, callback=_remember_mesh_outside,
    help="Read a scene's mesh files even outside the scene file's folder (absolute or ../ "
         "paths); refused by default.")


def cell_options(f: F) -> F:
    """--trust, --json and --allow-mesh-outside, in that order: the options of a command that
    reads a whole cell and its geometry."""
    for decorate in (MESH_OPTION, JSON_OPTION, TRUST_OPTION):
        f = decorate(f)
    return f


def mesh_outside() -> bool:
    """Whether the command was given --allow-mesh-outside."""
    ctx = click.get_current_context(silent=True)
    return bool(ctx is not None and ctx.meta.get("kitcomp.mesh_outside"))


def read_scene_file(path: Path, known_classes: set[str] | None = None) -> Scene:
    """A scene.json or workstation XML file as a Scene; its warnings go to stderr (unless -q)."""
    from kitcomp.cli.feedback import warning
    from kitcomp.loaders.scene import read_any_scene

    snapshot, warnings = read_any_scene(path, known_classes, mesh_outside=mesh_outside())
    for said in warnings:
        warning(said)
    return snapshot


def planner_for(planner: str, configuration: str | None, timeout: float | None,
                again: bool = False) -> Planner:
    """A planner for the monitor and the twin: the library's default formulation. `again`: one
    that plans again and again (the monitor's re-plans), the planner's process started before
    each request (kitcomp.planning.session)."""
    from kitcomp import planning

    if again:
        from kitcomp.planning.session import Session

        return Session(planner, configuration, timeout)

    def run(model: Compiled) -> PlanResult:
        return planning.plan(model, planner, configuration, timeout)

    return run


def load_plan(plan_file: Path | None, model: Compiled, planner: Planner) -> list[PlanStep]:
    """The steps of `plan_file`, or of a new plan when none is given (PlannerStopped when the
    planner gives none: the command exits with the planner's status)."""
    if plan_file is not None:
        from kitcomp.loaders.plan import read_cell_plan

        return list(read_cell_plan(plan_file, model))
    result = planner(model)
    if not result.solved:
        raise PlannerStopped(result)
    return list(result.steps)
