"""The help a new user reads: examples for every command that does work, every option described
with its real default, extras named, and documents that exist where the help says."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main


def _help(*command: str) -> str:
    result = CliRunner().invoke(main, [*command, "--help"], terminal_width=100)
    assert result.exit_code == 0, result.stderr
    return result.stdout


@pytest.mark.parametrize("command", sorted(main.commands))
def test_every_command_shows_how_it_is_run(command: str) -> None:
    if command in ("check-models",):  # takes nothing but the two shipped models
        return
    assert re.search(rf"^\s+kitcomp {command} \S", _help(command), re.M), command


@pytest.mark.parametrize("command", sorted(main.commands))
def test_every_option_is_described(command: str) -> None:
    for param in main.commands[command].params:
        if param.param_type_name == "option":
            assert getattr(param, "help", None), f"{command} {param.opts[0]}"


def test_defaults_and_extras_are_said_as_they_are() -> None:
    assert "Seconds the planner may run (default: no limit)." in " ".join(_help("plan").split())
    stock = " ".join(_help("generate").split()).split("--stock", 1)[1].split("--name")[0]
    assert "0 (the default) stocks exactly what the kits need" in stock
    assert "[default: 0]" not in stock
    assert "pip install 'kitcomp[plot]'" in " ".join(_help("check-predicates").split())


def test_the_documents_the_help_names_are_where_it_says() -> None:
    named = set()
    for command in ("", *main.commands):
        text = " ".join(_help(*([command] if command else [])).split())
        assert "docs/" not in text, command  # a path the wheel does not have
        named |= set(re.findall(r"\b([a-z-]+\.md)\b", text))
    folder = _help().rstrip().splitlines()[-1].strip()
    assert named >= {"json.md", "nist.md"}
    for name in named:
        assert (Path(folder) / name).is_file(), name
