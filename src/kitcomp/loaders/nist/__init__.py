"""NIST's SOAP dialect (usnistgov/el-robotics-core: soapClasses.owl, soapInstances.owl), read
into the same typed model as kitcomp's own dialect. Which dialect a set of files is in is told by
the namespaces present (`dialect_of`); no flag is needed. Its readers (domain, spatial, xml) are
imported where a cell in that dialect is read: a cell in kitcomp's own dialect loads none."""

from __future__ import annotations

from kitcomp.errors import ModelError
from kitcomp.loaders import vocab as v
from kitcomp.loaders.graph import Graph
from kitcomp.loaders.nist import vocab as n
from kitcomp.model.knowledge import Dialect

__all__ = ["KITTING_ROOTS", "dialect_of"]

KITTING_ROOTS = n.KITTING_ROOTS


def dialect_of(graph: Graph) -> Dialect:
    """NIST's when the files use NIST's SOAP namespace, kitcomp's otherwise."""
    classes = set(graph.instances(v.OWL_CLASS))
    ours, theirs = v.ACTION in classes, n.ACTION in classes
    if ours and theirs:
        raise ModelError(f"the files hold both kitcomp's SOAP ontology (<{v.SOAP}>) and NIST's "
                         f"(<{n.SOAP}>); give the files of one", graph.source)
    return Dialect.NIST if theirs else Dialect.KITCOMP
