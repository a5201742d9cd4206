"""How deeply a file nests, counted on its bytes before any parser sees it.

py-horned-owl and owlready2 recurse once per level of nesting and crash the process (no error,
no message) somewhere past ten thousand levels; Python's parsers stop at their recursion limit
with an error that names no line. Real ontologies, instance files and plans nest a few tens of
levels, so anything deeper than `MAX_DEPTH` is refused with the line where it goes too deep.

The count is a scan over the file's tags (XML) or a vectorised one (numpy) over its brackets,
after removing what cannot nest: comments, string literals and IRIs. Whatever it cannot tell
apart is counted as nesting, never skipped, so the scan may over-count but never lets a deep
file through; XML the quick scan cannot vouch for (a `<` that starts no tag, a `/>` that may sit
inside an attribute value) is counted exactly by expat before it is refused.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

from kitcomp.errors import LoadError
from kitcomp.loaders.owlready import xml_reason

#: Deepest nesting of XML elements or of brackets read (lxml's own default limit).
MAX_DEPTH = 256

#: XML comments, CDATA sections, processing instructions and the DOCTYPE: no elements inside
#: (an entity whose text holds markup sends the file to the exact count).
_XML_OPAQUE = re.compile(
    rb"<!--.*?-->|<!\[CDATA\[.*?\]\]>|<\?.*?\?>|<!DOCTYPE\s[^\[>]*(?:\[(?P<subset>.*?)\])?\s*>",
    re.S)

#: Turtle's and OWL functional syntax's string literals, long and short.
_STRINGS = re.compile(
    rb'"""[^"\\]*(?:(?:\\.|"(?!""))[^"\\]*)*"""'
    rb"|'''[^'\\]*(?:(?:\\.|'(?!''))[^'\\]*)*'''"
    rb'|"[^"\\\n]*(?:\\.[^"\\\n]*)*"'
    rb"|'[^'\\\n]*(?:\\.[^'\\\n]*)*'",
)
_IRIS = re.compile(rb"<[^<>\"\s]*>")
_HASH_COMMENTS = re.compile(rb"#[^\n]*")
_SLASH_COMMENTS = re.compile(rb"(?m)^[ \t]*//[^\n]*")
_PDDL_COMMENTS = re.compile(rb";[^\n]*")
#: What each cleaner needs to find in a text before it is worth running.
_MARKS = {_STRINGS: b"", _IRIS: b"<",
          _HASH_COMMENTS: b"#", _SLASH_COMMENTS: b"//", _PDDL_COMMENTS: b";"}

_BRACKETS = {
    "ofn": (_STRINGS, _IRIS, _HASH_COMMENTS, _SLASH_COMMENTS),
    "turtle": (_STRINGS, _IRIS, _HASH_COMMENTS),
    "ntriples": (_STRINGS, _IRIS, _HASH_COMMENTS),
    "pddl": (_PDDL_COMMENTS,),
}
#: The XML syntaxes, and their names in messages.
XML_SYNTAXES = {"rdfxml": "RDF/XML", "owlxml": "OWL/XML", "kitxml": "XML", "xml": "XML"}


def check_depth(data: bytes, syntax: str, path: Path | str) -> None:
    """Refuse `data` (of `syntax`: one of XML_SYNTAXES, "ofn", "turtle", "ntriples" or "pddl")
    when it nests deeper than MAX_DEPTH; the message names the line where it does."""
    if syntax in XML_SYNTAXES:
        _check_xml(data, str(path), XML_SYNTAXES[syntax])
        return
    cleaners = _BRACKETS[syntax]
    if _bracket_deepest(_cleaned(data, cleaners, b"")) <= MAX_DEPTH:
        return
    # Too deep: blank what was removed instead (same offsets: slower, but only when refusing).
    offsets, levels = _bracket_levels(_cleaned(data, cleaners, _blanked))
    import numpy as np

    offset = int(offsets[int(np.argmax(levels > MAX_DEPTH))])
    raise _too_deep(data[:offset].count(b"\n") + 1, "brackets", str(path))


def deepest_line(data: bytes, syntax: str) -> int:
    """The line where brackets nest deepest in `data` ("ofn", "turtle", "ntriples" or "pddl")."""
    import numpy as np

    offsets, levels = _bracket_levels(_cleaned(data, _BRACKETS[syntax], _blanked))
    offset = int(offsets[int(np.argmax(levels))]) if len(levels) else 0
    return data[:offset].count(b"\n") + 1


def _too_deep(line: int, what: str, source: str) -> LoadError:
    return LoadError(f"line {line}: {what} nested more than {MAX_DEPTH} levels deep; not allowed "
                     "(the parsers cannot read deeper nesting safely)", source)


Replacement = bytes | Callable[[re.Match[bytes]], bytes]


def _cleaned(data: bytes, cleaners: tuple[re.Pattern[bytes], ...], by: Replacement) -> bytes:
    for pattern in cleaners:
        if _MARKS[pattern] in data:
            data = pattern.sub(by, data)
    return data


def _blanked(match: re.Match[bytes]) -> bytes:
    return re.sub(rb"[^\n]", b" ", match.group(0))


_NOT_BRACKETS = bytes(c for c in range(256) if c not in b"()[]")


def _bracket_deepest(text: bytes) -> int:
    """The deepest nesting of the brackets of `text`."""
    import numpy as np

    kept = np.frombuffer(text.translate(None, _NOT_BRACKETS), np.uint8)
    levels = np.cumsum(np.where((kept == ord("(")) | (kept == ord("[")), 1, -1))
    return int(levels.max(initial=0))


def _bracket_levels(text: bytes) -> tuple[Any, Any]:
    """Offsets of the brackets of `text` and the depth after each."""
    import numpy as np

    codes = np.frombuffer(text, np.uint8)
    offsets = np.flatnonzero(np.isin(codes, np.frombuffer(b"()[]", np.uint8)))
    signs = np.where(np.isin(codes[offsets], np.frombuffer(b"([", np.uint8)), 1, -1)
    return offsets, np.cumsum(signs)


def _check_xml(data: bytes, source: str, label: str) -> None:
    """Refuse XML nested deeper than MAX_DEPTH: the quick scan, or expat where it cannot tell."""
    markup_in_dtd = False

    def opaque(match: re.Match[bytes]) -> bytes:
        nonlocal markup_in_dtd
        markup_in_dtd |= b"<" in (match.group("subset") or b"")
        return b""

    text = data
    if b"<!" in data or data.count(b"<?") > 1:
        text = _XML_OPAQUE.sub(opaque, data)
    elif data.lstrip().startswith(b"<?"):  # just the XML declaration
        text = data[data.index(b"?>") + 2:] if b"?>" in data else data
    deepest = None if markup_in_dtd else _xml_deepest(text)
    if deepest is None or deepest > MAX_DEPTH:
        _expat_depth(data, source, label)


def _xml_deepest(text: bytes) -> int | None:
    """The deepest element nesting of `text` (comments and the like removed), or None when the
    quick count cannot vouch for it.

    Every `<` must start a tag (a `>` before the next `<`); `<name` opens, `</` closes, `<!`
    and `<?` neither. A `/>` closes its tag at once when it is the tag's first `>` and only one
    kind of quote, an even number of times, stands between the tag's `<` and it (so it is not
    inside a value). The text is cut at each `<` (bytes.split, no numpy: this runs for every
    XML file a command reads, and importing numpy would cost more than the scan).
    """
    depth = deepest = 0
    for tag in text.split(b"<")[1:]:
        end = tag.find(b">")
        if end < 0:
            return None
        kind = tag[:1]
        if kind == b"/":
            depth -= 1
        elif kind not in (b"!", b"?"):
            depth += 1
            deepest = max(deepest, depth)
            if end > 0 and tag[end - 1] == ord("/") and _quotes_even(tag[:end]):
                depth -= 1
    return deepest


def _quotes_even(tag: bytes) -> bool:
    """Whether only one kind of quote, an even number of times, stands in `tag`."""
    double, single = tag.count(b'"'), tag.count(b"'")
    return (single == 0 and double % 2 == 0) or (double == 0 and single % 2 == 0)


def _expat_depth(data: bytes, source: str, label: str) -> None:
    """The exact count: expat walks the elements (entities expanded); refuse past MAX_DEPTH.

    Only for XML the quick scan cannot vouch for; the safety checks (no external DTD or entity,
    no nested entities) have run before.
    """
    from xml.parsers import expat

    parser = expat.ParserCreate()
    depth = 0

    def start(name: str, attributes: Any) -> None:
        nonlocal depth
        depth += 1
        if depth > MAX_DEPTH:
            raise _too_deep(parser.CurrentLineNumber, "XML elements", source)

    def end(name: str) -> None:
        nonlocal depth
        depth -= 1

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(data, True)
    except expat.ExpatError as e:
        reason = xml_reason(expat.ErrorString(e.code) or "")
        raise LoadError(f"line {e.lineno}: not valid {label}: {reason}", source) from None
