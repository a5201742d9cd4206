"""The README's benchmarks section is the latest results, as `make bench` wrote them."""

from __future__ import annotations

from pathlib import Path

import pytest
from benchmarks import readme


def test_the_readme_shows_the_results_files() -> None:
    text = readme.README.read_text(encoding="utf-8")
    assert readme.rebuilt(text) == text, "run `python -m benchmarks.readme` (make bench does)"


def test_every_table_of_the_results_is_in_the_section(tmp_path: Path) -> None:
    (tmp_path / "plan.md").write_text("# Planning benchmark\n\nHow.\n\n| a |\n|---|\n| 1 |\n"
                                      "\n## More\n\n| b |\n", encoding="utf-8")
    out = readme.rebuilt(f"intro\n{readme.START}\nold\n{readme.END}\nrest\n", tmp_path)
    assert "old" not in out
    assert "### Planning benchmark ([plan.md](benchmarks/results/plan.md))" in out
    assert "| 1 |" in out and "#### More" in out
    assert out.startswith("intro\n") and out.endswith(f"{readme.END}\nrest\n")


def test_a_readme_without_the_markers_is_refused() -> None:
    with pytest.raises(ValueError, match="no <!-- benchmarks: start -->"):
        readme.rebuilt("no section here")
