"""The README's "Benchmarks" section, rebuilt from the tables `make bench` wrote.

`python -m benchmarks.readme` replaces what stands between the section's two markers with the
results files, in the pipeline's order, so the README always shows the latest run (a test checks
that it does).
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
README = ROOT / "README.md"
START, END = "<!-- benchmarks: start -->", "<!-- benchmarks: end -->"
#: Results files in the order the README shows them.
ORDER = ("cell", "plan", "counting", "startup", "scale", "reasons", "perception", "compile",
         "relations", "twin")


def _part(path: Path) -> str:
    lines = path.read_text(encoding="utf-8").strip().splitlines()
    title = lines[0].lstrip("# ").strip()
    body = [f"##{line}" if line.startswith("#") else line for line in lines[1:]]
    link = f"benchmarks/results/{path.name}"
    return f"### {title} ([{path.name}]({link}))\n" + "\n".join(body).rstrip()


def section(results: Path = RESULTS) -> str:
    """The text between the markers: every results file that exists, in ORDER."""
    parts = [_part(results / f"{name}.md") for name in ORDER
             if (results / f"{name}.md").is_file()]
    return "\n\n".join(parts)


def rebuilt(readme: str, results: Path = RESULTS) -> str:
    """`readme` with its benchmarks section replaced; ValueError when the markers are missing."""
    head, start, rest = readme.partition(START)
    _, end, tail = rest.partition(END)
    if not start or not end:
        raise ValueError(f"README.md has no {START} ... {END} section")
    return f"{head}{START}\n{section(results)}\n{END}{tail}"


def main() -> None:
    README.write_text(rebuilt(README.read_text(encoding="utf-8")), encoding="utf-8")
    print(f"README.md: benchmarks section rebuilt from {RESULTS.relative_to(ROOT)}/")


if __name__ == "__main__":
    main()
