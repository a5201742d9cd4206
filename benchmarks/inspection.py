"""The inspection variant of the kitting domain, as a user makes it: the shipped
examples/inspection/inspection.owl (inspect-part makes `part-inspected ?part` true; put-part
requires it: a per-part flag set by one action and needed by another), given with the shipped
ontologies to any cell, e.g. a generated order. Nothing in Python changes the domain.

`with_inspection(cell)` loads a cell folder that way; the benchmark
(`python -m benchmarks.counting`) and the tests plan it.
"""

from __future__ import annotations

from pathlib import Path

from kitcomp.model import Compiled

INSPECTED = "part-inspected"
INSPECT = "inspect-part"
#: The inspection domain of the shipped example: an ontology file on the kitting domain.
ONTOLOGY = Path(__file__).resolve().parents[1] / "examples" / "inspection" / "inspection.owl"


def with_inspection(cell: Path) -> Compiled:
    """The cell folder `cell` (init.owl, goal.owl) planned with the inspection domain."""
    import kitcomp
    from kitcomp.resources import default_ontologies

    return kitcomp.load(ontologies=[*default_ontologies(), ONTOLOGY],
                        init=cell / "init.owl", goal=cell / "goal.owl")
