"""RDF/XML and N-Triples parsing with owlready2's compiled parser, the fastest here.

The parser hands over batches of plain-string triples; they go straight into our Graph, without
owlready2's SQLite quadstore. Where the compiled module is missing, owlready2's pure-Python RDF/XML
parser is used the same way.
"""

from __future__ import annotations

import io
import re
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from kitcomp.errors import LoadError
from kitcomp.loaders.graph import OWL, XSD, Lit, Term, Triple, local_name

_LABEL = {"rdfxml": "RDF/XML", "ntriples": "N-Triples"}
_BATCH = 100_000
#: The datatypes whose literals owlready2's parsers turn into Python floats.
_FLOATS = frozenset({XSD + "decimal", XSD + "double", XSD + "float", OWL + "real"})
_PARSING = threading.Lock()
#: expat's words for a file that stops early, said plainly.
_XML_REASONS = {
    "no element found": "the file ends before its elements are closed (is it cut short?)",
    "unclosed token": "the file ends inside a tag (is it cut short?)",
    "unbound prefix": "undefined (unbound) namespace prefix",
}


def xml_reason(text: str) -> str:
    """An XML parser's (expat's) reason, in words a modeller recognises."""
    for words, plain in _XML_REASONS.items():
        text = text.replace(words, plain)
    return text


class _Collector:
    """Stands in for owlready2's import queue: keeps every batch of triples."""

    def __init__(self) -> None:
        self.objs: list[tuple[str, str, str]] = []
        self.datas: list[tuple[str, str, Any, Any]] = []

    def put(self, item: tuple[str, Any]) -> None:
        kind, batch = item
        if kind == "objs":
            self.objs.extend(batch)
        elif kind == "datas":
            self.datas.extend(batch)
        elif kind == "error":
            raise ValueError(" ".join(str(a) for a in batch))


class _BadNumber(ValueError):
    """A literal of a floating datatype whose text is no number of that datatype."""

    def __init__(self, subject: str, prop: str, text: str, datatype: str) -> None:
        super().__init__(f"<{subject}>: {local_name(prop)} value {text!r} is not a valid "
                         f"xsd:{local_name(datatype)}")
        self.text = text


def _parser(syntax: str) -> tuple[Callable[[Any, _Collector], None], Any]:
    """The parse function for `syntax`, and the module whose FLOAT_DATATYPES it reads."""
    try:
        import owlready2_optimized as fast
    except ImportError:
        fast = None
    if fast is not None:
        function = fast.parse_rdfxml if syntax == "rdfxml" else fast.parse_ntriples
        return (lambda f, sink: function(f, sink, "", _BATCH)), fast
    if syntax != "rdfxml":
        raise LoadError("N-Triples needs owlready2's compiled parser; use RDF/XML or Turtle")
    from owlready2 import rdfxml_2_ntriples

    def pure(f: Any, sink: _Collector) -> None:
        rdfxml_2_ntriples.parse(
            f, lambda *t: sink.objs.append(t), lambda *t: sink.datas.append(t), None, None, ""
        )

    return pure, rdfxml_2_ntriples


@contextmanager
def _numbers_as_written(module: Any) -> Iterator[None]:
    """owlready2's parsers turn a literal of a floating datatype (xsd:decimal, xsd:double)
    into a Python float as they read it, and so lose the number as written (1e-400 becomes 0,
    0.30000000000000005 becomes 0.30000000000000004); they look those datatypes up in their
    module's FLOAT_DATATYPES set at every literal. While kitcomp parses, that set is empty, so
    the text comes through and `_triples` converts it, keeping it beside the float."""
    with _PARSING:
        saved = set(module.FLOAT_DATATYPES)
        module.FLOAT_DATATYPES.clear()
        try:
            yield
        finally:
            module.FLOAT_DATATYPES.update(saved)


def parse(data: bytes, syntax: str, source: str, blank_prefix: str,
          written_as: str | None = None) -> list[Triple]:
    """The triples of `data` (RDF/XML or N-Triples); imports are not followed.

    `written_as` names the syntax of the user's file when `data` was converted from it (OWL
    functional syntax, OWL/XML, Turtle): an error then names no line of `data` (a text the user
    never saw) but the individual, property and value that are wrong, and the user's syntax.
    """
    import owlready2

    sink = _Collector()
    parse_file, module = _parser(syntax)
    try:
        with _numbers_as_written(module):
            parse_file(io.BytesIO(data), sink)
        return _triples(sink, blank_prefix)
    except _BadNumber as e:
        line = _line_of(data, e.text) if written_as is None else 0
        raise LoadError(f"line {line}: {e}" if line else str(e), source) from None
    except owlready2.OwlReadyOntologyParsingError as e:
        if written_as is not None:
            raise LoadError(_converted_message(e, data, written_as), source) from None
        raise LoadError(_message(e, syntax, data), source) from None
    except (ValueError, UnicodeDecodeError, IndexError) as e:
        if written_as is not None:
            raise LoadError(f"not valid {written_as} ({_detail(e)})", source) from None
        raise LoadError(f"not valid {_LABEL[syntax]} ({_detail(e)})", source) from None


def _line_of(data: bytes, text: str) -> int:
    """The first line holding the literal `text` (RDF/XML or N-Triples), or 0."""
    import html  # for messages only

    wanted = (f">{html.escape(text, quote=False)}<".encode(), f'"{text}"'.encode())
    for number, line in enumerate(data.split(b"\n"), start=1):
        if any(w in line for w in wanted):
            return number
    return 0


def _detail(error: BaseException) -> str:
    return " ".join(str(error).split()) or type(error).__name__


def _message(error: BaseException, syntax: str, data: bytes) -> str:
    text = _detail(error)
    line = re.search(r"line (\d+)(, column (\d+))?", text)
    cause = error.__cause__ or error.__context__
    reason = ""
    if cause is not None:
        reason = re.sub(r":?\s*line \d+, column \d+$", "", _detail(cause))
        prefix = ""
        if reason == "unbound prefix" and line and line.group(3):
            prefix = _unbound_prefix(data, int(line.group(1)), int(line.group(3)))
        reason = ": " + xml_reason(reason) + (f" '{prefix}:'" if prefix else "")
    where = f"line {line.group(1)}: " if line else ""
    literal = _bad_literal(error, data) if syntax == "rdfxml" else None
    if literal is not None:
        return f"{where}{literal}"
    return f"{where}not valid {_LABEL[syntax]}{reason}"


#: A literal in RDF/XML, on one line: (property, datatype, lexical form).
_LITERAL = re.compile(rb"<([\w.:-]+)\b[^>]*\brdf:datatype=\"([^\"]*)\"[^>]*>([^<]*)</")
_SUBJECT = re.compile(rb"rdf:about=\"([^\"]*)\"")


def _bad_literal(error: BaseException, data: bytes) -> str | None:
    """`<individual>: property value 'v' is not a valid xsd:type` when the parser stopped at a
    literal it cannot convert to its datatype (None otherwise)."""
    line = re.search(r"line (\d+)", _detail(error))
    if line is None or not isinstance(error.__cause__ or error.__context__, ValueError):
        return None
    number = int(line.group(1))
    lines = data.split(b"\n", number)
    found = _LITERAL.search(lines[number - 1]) if len(lines) >= number else None
    if found is None:
        return None
    subjects = _SUBJECT.findall(b"\n".join(lines[: number - 1]))
    who = f"<{subjects[-1].decode(errors='replace')}>: " if subjects else ""
    prop, datatype, value = (g.decode(errors="replace") for g in found.groups())
    kind = datatype.rpartition("#")[2] or datatype
    import html  # for messages only

    return (f"{who}{prop.rpartition(':')[2]} value {html.unescape(value)!r} is not a valid "
            f"xsd:{kind}")


def _converted_message(error: BaseException, data: bytes, written_as: str) -> str:
    """What is wrong in a file converted to RDF/XML, in terms of the file the user wrote: the
    literal that does not read as its datatype, and its individual, when that is the cause."""
    literal = _bad_literal(error, data)
    if literal is not None:
        return literal
    cause = error.__cause__ or error.__context__
    reason = re.sub(r":?\s*line \d+, column \d+$", "", _detail(cause)) if cause else ""
    return f"not valid {written_as}" + (f": {xml_reason(reason)}" if reason else "")


def _unbound_prefix(data: bytes, line: int, column: int) -> str:
    """The undeclared prefix in the start tag where expat stopped ('' when not found)."""
    lines = data.split(b"\n", line)
    if len(lines) < line:
        return ""
    tag = re.sub(rb"\"[^\"]*\"|'[^']*'", b"", lines[line - 1][column:].split(b">", 1)[0])
    declared = set(re.findall(rb"xmlns:([\w.-]+)\s*=", data)) | {b"xml", b"xmlns"}
    for use in re.finditer(rb"([A-Za-z_][\w.-]*):[A-Za-z_]", tag):
        if use.group(1) not in declared:
            return use.group(1).decode(errors="replace")
    return ""


def _triples(sink: _Collector, blank_prefix: str) -> list[Triple]:
    def node(term: str) -> str:
        return f"_:{blank_prefix}{term[2:]}" if term.startswith("_:") else term

    triples: list[Triple] = [(node(s), p, node(o)) for s, p, o in sink.objs]
    for s, p, o, d in sink.datas:
        value: Term = Lit(o, d if isinstance(d, str) else "")
        if d in _FLOATS and isinstance(o, str):
            try:
                value = Lit(float(o), d, o.strip())
            except ValueError:
                raise _BadNumber(node(s), p, o, d) from None
        triples.append((node(s), p, value))
    return triples
