"""Shared fixtures: the shipped example, the shipped ontologies, and a CLI runner."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner
from hypothesis import settings

# The machine the tests run on is shared: a property's examples are judged by what they find,
# never by how long one took (hypothesis's default 200 ms deadline fails them under load).
settings.register_profile("kitcomp", deadline=None)
settings.load_profile("kitcomp")

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "a2b2c1"
ONTOLOGIES = ROOT / "ontologies"


@pytest.fixture
def example_copy(tmp_path: Path) -> Path:
    """A writable copy of examples/a2b2c1 with the ontologies beside it."""
    cell = tmp_path / "a2b2c1"
    shutil.copytree(EXAMPLE, cell)
    for name in ("kitting.owl", "soap.owl"):
        shutil.copy(ONTOLOGIES / name, tmp_path / name)
    return cell


@pytest.fixture
def runner() -> CliRunner:
    """A click runner that keeps stderr apart from stdout."""
    return CliRunner()


def _java_missing() -> str | None:
    """Why ENHSP cannot run here (no java, or older than 17), as the planner says it; or None."""
    from kitcomp.errors import PlanningError
    from kitcomp.planning.java import check_java

    try:
        check_java()
    except PlanningError as e:
        return f"ENHSP cannot run here: {e.message()}"
    return None


#: The one test of whether the planner can run: the same as the planner's own (Java 17+), so a
#: test skips exactly where `make check-java` fails.
JAVA_MISSING = _java_missing()
needs_java = pytest.mark.skipif(JAVA_MISSING is not None, reason=JAVA_MISSING or "")


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """The tests marked slow first (each takes a second to a minute on its own), the rest in
    their order after them: on every core the long ones start at once and the short ones fill
    in around them, so no core is left running one long test at the end (make test)."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)
