"""Reading a file safely and telling its syntax from its content."""

from __future__ import annotations

import codecs
import re
import stat
from pathlib import Path

from kitcomp.errors import LoadError

#: Files larger than this are refused before being read (bytes).
MAX_FILE_BYTES = 512 * 1024 * 1024

SYNTAXES = ("rdfxml", "owlxml", "turtle", "ntriples", "ofn", "kitxml", "nistsoap")
#: Root elements of XML instance files in the kitcomp schemas (schemas/*.xsd).
KITXML_ROOTS = (b"KittingInit", b"KittingGoal", b"KittingDomain", b"KittingWorkstation")

_XML_COMMENT = re.compile(rb"<!--.*?-->", re.S)
_XML_DECL = re.compile(rb"<\?.*?\?>", re.S)
_DOCTYPE = re.compile(rb"<!DOCTYPE\s[^[>]*(\[(?P<subset>.*?)\])?\s*>", re.S)
_ENTITY = re.compile(rb"<!ENTITY\s+(%\s+)?(?P<name>[^\s]+)\s+(?P<rest>.*?)>", re.S)
_ROOT = re.compile(rb"<(?P<tag>[A-Za-z_][\w.:-]*)")


def read_bytes(path: Path, limit: int = MAX_FILE_BYTES) -> bytes:
    """The file's bytes; refused by size before reading when larger than `limit`."""
    try:
        info = path.stat()
    except FileNotFoundError:
        raise LoadError("no such file", str(path)) from None
    except OSError as e:
        raise LoadError(f"cannot read: {e.strerror}", str(path)) from None
    size = info.st_size
    if stat.S_ISDIR(info.st_mode):
        raise LoadError("is a folder, not a file", str(path))
    if not stat.S_ISREG(info.st_mode):
        raise LoadError("not a regular file (a device, pipe or socket); give a file", str(path))
    if size > limit:
        raise LoadError(f"file is {size} bytes, over the limit of {limit}", str(path))
    try:
        return path.read_bytes()
    except OSError as e:
        raise LoadError(f"cannot read: {e.strerror}", str(path)) from None


def read_text(path: Path, limit: int = MAX_FILE_BYTES) -> bytes:
    """The file's text as UTF-8 bytes without a byte-order mark (see `to_utf8`)."""
    return to_utf8(read_bytes(path, limit), path)


_UTF16 = ((b"\xff\xfe", "utf-16"), (b"\xfe\xff", "utf-16"), (b"<\x00", "utf-16-le"),
          (b"\x00<", "utf-16-be"))
_ENCODING_DECL = re.compile(rb"^(<\?xml[^>]*?\bencoding\s*=\s*)([\"'])[^\"']*\2")


def utf8_text(data: bytes, where: str) -> str:
    """`data` (from `read_text`) decoded; LoadError naming the first byte that is not UTF-8."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise LoadError(f"not UTF-8 text (byte {e.start})", where) from None


def to_utf8(data: bytes, path: Path) -> bytes:
    """`data` as UTF-8: a UTF-8 byte-order mark is dropped; UTF-16 text (with a byte-order mark,
    or XML starting with `<` in UTF-16) is decoded, and so is XML whose declaration names
    another encoding; the XML declaration then says UTF-8."""
    if data.startswith(b"\xef\xbb\xbf"):
        return _declared_utf8(data[3:], path)
    if data.startswith((b"\x00\x00\xfe\xff", b"\xff\xfe\x00\x00")):
        raise LoadError("UTF-32 text is not supported; convert the file to UTF-8", str(path))
    codec = next((c for mark, c in _UTF16 if data.startswith(mark)), None)
    if codec is None:
        return _declared_utf8(data, path)
    try:
        text = data.decode(codec).removeprefix("\ufeff")
    except UnicodeDecodeError as e:
        raise LoadError(f"not valid UTF-16 text (byte {e.start}); convert the file to UTF-8",
                        str(path)) from None
    return _ENCODING_DECL.sub(rb"\1\2UTF-8\2", text.encode("utf-8"), count=1)


def _declared_utf8(data: bytes, path: Path) -> bytes:
    """XML in the encoding its declaration names, as UTF-8 (other text as it is)."""
    declared = _ENCODING_DECL.match(data)
    if declared is None:
        return data
    name = data[declared.end(2):declared.end() - 1].decode("ascii", errors="replace")
    try:
        codec = codecs.lookup(name).name
    except (LookupError, ValueError):  # unknown, or not a name at all (a NUL byte)
        raise LoadError(f"line 1: the XML declaration names an unknown encoding {name!r}; "
                        "kitcomp reads UTF-8, UTF-16 and the encodings Python knows",
                        str(path)) from None
    if codec not in ("utf-8", "ascii") and not codec.startswith(("utf-16", "utf-32")):
        try:
            data = data.decode(codec).encode("utf-8")
        except UnicodeDecodeError as e:
            raise LoadError(f"not valid {name} text (byte {e.start}), as its XML declaration "
                            "says it is", str(path)) from None
    # UTF-16 or UTF-32 named in bytes that read as ASCII: they are not; UTF-8 is meant
    return _ENCODING_DECL.sub(rb"\1\2UTF-8\2", data, count=1)


def detect(data: bytes, path: Path) -> str:
    """One of SYNTAXES, from the content (and the suffix only to tell N-Triples from Turtle)."""
    head = data[:65536].lstrip(b"\xef\xbb\xbf \t\r\n")
    if not head:
        raise LoadError("file is empty", str(path))
    _require_text(data[:65536], path)
    if head.startswith(b"<") and not head.startswith(b"<http"):
        return _xml_syntax(head, path)
    text = _strip_line_comments(head)
    if re.match(rb"(Prefix|Ontology)\s*\(", text):
        return "ofn"
    return "ntriples" if path.suffix.lower() == ".nt" else "turtle"


def _require_text(head: bytes, path: Path) -> None:
    """Refuse binary files (a NUL byte, or bytes that are not UTF-8) before any parser sees them."""
    nul = head.find(b"\x00")
    if nul >= 0:
        raise LoadError(f"not a text file: a NUL byte at offset {nul} (binary data?)", str(path))
    try:
        head.decode("utf-8")
    except UnicodeDecodeError as e:
        if e.start < len(head) - 4:  # not just a character cut at the end of the first block
            raise LoadError(f"not UTF-8 text: byte {e.start} cannot be decoded (binary data, or "
                            "another encoding?)", str(path)) from None


def _strip_line_comments(head: bytes) -> bytes:
    lines = [ln for ln in head.splitlines() if not ln.lstrip().startswith((b"#", b"//"))]
    return b"\n".join(lines).lstrip()


def _xml_syntax(head: bytes, path: Path) -> str:
    body = _XML_DECL.sub(b"", _XML_COMMENT.sub(b"", head))
    body = _DOCTYPE.sub(b"", body)
    match = _ROOT.search(body)
    if not match:
        raise LoadError("XML file without a root element", str(path))
    tag = match.group("tag").rsplit(b":", 1)[-1]
    if tag == b"RDF":
        return "rdfxml"
    if tag == b"Ontology":
        return "owlxml"
    if tag in KITXML_ROOTS:
        return "kitxml"
    if tag == b"SOAP":  # NIST's SOAP XML twin (soapInstances.xml)
        return "nistsoap"
    raise LoadError(
        f"XML root element <{match.group('tag').decode(errors='replace')}> is neither "
        "rdf:RDF (RDF/XML) nor Ontology (OWL/XML) nor a kitcomp XML instance file "
        "(KittingInit, KittingGoal, KittingDomain, KittingWorkstation) nor NIST's SOAP XML",
        str(path),
    )


def check_xml_safety(data: bytes, path: Path) -> None:
    """Refuse DTDs that load anything from outside, and entities that expand other entities.

    Ontology editors declare plain entities for namespaces (`<!ENTITY owl "http://...#">`);
    those are kept. External DTDs and entities (SYSTEM/PUBLIC) and entities whose text refers to
    other entities (the shape of an expansion bomb) are refused before any parser sees the file.
    """
    head = data[:1048576]
    doctype = _DOCTYPE.search(head)
    if doctype is None:
        found = re.search(rb"<!(ENTITY|DOCTYPE)", head)
        if found:
            raise LoadError(f"line {_line(head, found.start())}: malformed or unsupported "
                            "DOCTYPE declaration", str(path))
        return
    declaration = doctype.group(0)
    before_subset = declaration.split(b"[", 1)[0]
    if re.search(rb"\b(SYSTEM|PUBLIC)\b", before_subset):
        raise LoadError(f"line {_line(head, doctype.start())}: DOCTYPE names an external DTD "
                        "(SYSTEM/PUBLIC: a file or URL to read); not allowed", str(path))
    for entity in _ENTITY.finditer(doctype.group("subset") or b""):
        name = entity.group("name").decode(errors="replace")
        rest = entity.group("rest")
        line = _line(head, doctype.start("subset") + entity.start())
        if entity.group(1):
            raise LoadError(f"line {line}: parameter entity '%{name}'; not allowed", str(path))
        if re.match(rb"(SYSTEM|PUBLIC)\b", rest):
            raise LoadError(f"line {line}: entity '{name}' is external (SYSTEM/PUBLIC: it names a "
                            "file or URL to read); not allowed", str(path))
        if b"&" in rest or b"%" in rest:
            raise LoadError(f"line {line}: entity '{name}' refers to other entities; not allowed "
                            "(nested entities can expand to gigabytes)", str(path))


def expand_entities(data: bytes) -> bytes:
    """`data` with the plain internal entities of its DOCTYPE written out and the DOCTYPE blanked
    (its lines kept, so that errors name the file's lines), for parsers that read no DTD.

    Call `check_xml_safety` first: only entities whose text refers to no other entity are left.
    """
    doctype = _DOCTYPE.search(data, 0, 1048576)
    if doctype is None:
        return data
    values = {}
    for entity in _ENTITY.finditer(doctype.group("subset") or b""):
        quoted = re.match(rb"([\"'])(.*?)\1", entity.group("rest"), re.S)
        if quoted and not entity.group(1):
            values[entity.group("name")] = quoted.group(2)
    body = data[doctype.end():]
    if values:
        body = re.sub(rb"&([^\s&;<>]+);", lambda m: values.get(m.group(1), m.group(0)), body)
    return data[:doctype.start()] + b"\n" * doctype.group(0).count(b"\n") + body


def place(data: bytes, offset: int) -> str:
    """`line L, column C` of byte `offset` in `data` (columns count characters)."""
    start = data.rfind(b"\n", 0, offset) + 1
    column = len(data[start:offset].decode("utf-8", errors="replace")) + 1
    return f"line {_line(data, offset)}, column {column}"


def _line(data: bytes, offset: int) -> int:
    return data[:offset].count(b"\n") + 1
