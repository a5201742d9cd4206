"""The formats kitcomp convert writes, and their file suffixes: no imports, so that the command
line can offer them as choices without loading the converter."""

from __future__ import annotations

#: What `convert` writes: kitcomp XML, OWL/XML, or a scene snapshot (JSON).
FORMATS = ("xml", "owl", "scene")

#: The suffix of a file written in each format.
SUFFIX = {"xml": ".xml", "owl": ".owl", "scene": ".json"}

#: The format a suffix asks for.
BY_SUFFIX = {".xml": "xml", ".owl": "owl", ".owx": "owl", ".json": "scene"}

#: How each format is named to a person.
LABEL = {"xml": "kitcomp XML", "owl": "OWL/XML", "scene": "scene snapshot (JSON)"}
