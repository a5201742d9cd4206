"""Hostile syntax: deep nesting, byte-order marks, UTF-16, parser messages.

Deep nesting crashed the native parsers (py-horned-owl, owlready2: the process died with no
message); it is refused by a byte-level scan before any parser sees the file, in every syntax
and every command that reads ontologies. Those cases run in a process of their own, so that a
crash is seen as one. A byte-order mark is read in every syntax, UTF-16 XML is decoded, and the
parsers' own error reports become `line L, column C: ...`.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import kitcomp
from kitcomp import emit_domain, emit_problem

from .conftest import EXAMPLE, ONTOLOGIES
from .refusals import invoke, line_of, nothing_in, refused, run
from .test_syntaxes import _convert

N = 20_000  # levels: 10,000 passed the parsers, 20,000 crashed them
GOAL = EXAMPLE / "goal.owl"


def _deep_ofn(path: Path) -> Path:
    path.write_text("Prefix(:=<http://x/>)\nOntology(<http://x/o>\nSubClassOf(:A "
                    + "ObjectComplementOf(" * N + ":B" + ")" * N + "))\n", encoding="utf-8")
    return path


def _deep_owx(path: Path) -> Path:
    path.write_text('<?xml version="1.0"?>\n<Ontology xmlns="http://www.w3.org/2002/07/owl#" '
                    'ontologyIRI="http://x/o">\n<SubClassOf><Class IRI="http://x/A"/>'
                    + "<ObjectComplementOf>" * N + '<Class IRI="http://x/B"/>'
                    + "</ObjectComplementOf>" * N + "</SubClassOf>\n</Ontology>\n",
                    encoding="utf-8")
    return path


def _deep_rdfxml(path: Path) -> Path:
    path.write_text('<?xml version="1.0"?>\n<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/'
                    '22-rdf-syntax-ns#" xmlns:x="http://x/">\n' + "<x:a><x:B>" * N
                    + "</x:B></x:a>" * N + "\n</rdf:RDF>\n", encoding="utf-8")
    return path


def _deep_turtle(path: Path) -> Path:
    path.write_text("@prefix : <http://x/> .\n:a :b " + "( " * N + ":c " + ") " * N + ".\n",
                    encoding="utf-8")
    return path


DEEP = {"ofn": (_deep_ofn, "line 3"), "owx": (_deep_owx, "line 3"),
        "rdf": (_deep_rdfxml, "line 3"), "ttl": (_deep_turtle, "line 2")}


@pytest.mark.parametrize(("suffix", "place"), [
    ("ofn", "init"), ("owx", "ontology"), ("rdf", "init"), ("ttl", "ontology")])
def test_deep_nesting_is_refused_by_compile(suffix: str, place: str, tmp_path: Path) -> None:
    make, line = DEEP[suffix]
    deep = make(tmp_path / f"deep.{suffix}")
    out = tmp_path / "out"
    if place == "init":
        argv = ["compile", "--init", deep, "--goal", GOAL, "-o", out]
    else:
        argv = ["compile", ONTOLOGIES / "kitting.owl", deep, "--init", EXAMPLE / "init.owl",
                "--goal", GOAL, "-o", out]
    refused(run(argv), deep, line, ("nested more than 256 levels deep", "not allowed"))
    nothing_in(out)


@pytest.mark.parametrize("command", ["convert", "check-predicates", "check-models"])
def test_deep_nesting_is_refused_by_every_command(command: str, tmp_path: Path) -> None:
    deep = _deep_owx(tmp_path / "deep.owx") if command == "convert" else _deep_ofn(
        tmp_path / "deep.ofn")
    argv = {"convert": ["convert", deep, "-o", tmp_path / "out" / "x.xml"],
            "check-predicates": ["check-predicates", EXAMPLE / "scenes" / "00-initial.json",
                                 "--ontology", deep],
            "check-models": ["check-models", "--owl", deep]}[command]
    refused(run(argv), deep, "line 3", ("nested more than 256 levels deep",))
    nothing_in(tmp_path / "out")


def test_attribute_values_do_not_hide_nesting(tmp_path: Path) -> None:
    """`/>` or `</` inside attribute values is no end of an element to the scan."""
    deep = tmp_path / "deep.owx"
    head = ('<?xml version="1.0"?>\n<Ontology xmlns="http://www.w3.org/2002/07/owl#" '
            'ontologyIRI="http://x/o">\n<SubClassOf><Class IRI="http://x/A"/>')
    deep.write_text(head + "<ObjectComplementOf y='\"' x=\"/>\">" * N + '<Class IRI="http://x/B"/>'
                    + "</ObjectComplementOf>" * N + "</SubClassOf></Ontology>\n", "utf-8")
    refused(run(["compile", "--init", deep, "--goal", GOAL, "-o", tmp_path / "out"]), deep,
            "line 3", ("nested more than 256 levels deep",))


def test_ordinary_nesting_is_read(tmp_path: Path) -> None:
    """A class expression 200 levels deep is not refused (real ontologies nest a few levels)."""
    ofn = tmp_path / "nested.ofn"
    ofn.write_text("Prefix(:=<http://x/>)\nOntology(<http://x/o>\nSubClassOf(:A "
                   + "ObjectComplementOf(" * 200 + ":B" + ")" * 200 + "))\n", encoding="utf-8")
    result = invoke(["compile", ONTOLOGIES / "kitting.owl", ONTOLOGIES / "soap.owl", ofn,
                     "--init", EXAMPLE / "init.owl", "--goal", GOAL, "-o", tmp_path / "out"])
    assert result.exit_code == 0, result.stderr


@pytest.mark.parametrize("levels", [245, 256])
@pytest.mark.parametrize("open_close", [("( ", ") "), ("[ :p ", "] ")], ids=["lists", "blanks"])
def test_turtle_nested_to_the_limit_is_read(levels: int, open_close: tuple[str, str],
                                            tmp_path: Path, reference: tuple[str, str]) -> None:
    """rdflib's Turtle parser recursed past Python's limit at 245 levels of blank nodes (about
    8 frames a level): a file the depth scan lets through is read whole."""
    opening, closing = open_close
    init = _convert(EXAMPLE / "init.owl", "turtle", tmp_path)
    deep = tmp_path / "deep.ttl"
    deep.write_text(init.read_text(encoding="utf-8") + "@prefix : <http://x/> .\n:a :b "
                    + opening * levels + ":c " + closing * levels + ".\n", encoding="utf-8")
    _compiles_like_the_example(deep, tmp_path / "out", reference)


NT = "<http://x/a> <http://x/b> <http://x/c> .\n"


@pytest.mark.parametrize(("line", "column", "words"), [
    ('<http://x/a> <http://x/b> "never closed .', 27, ("expected an object",
                                                      "a string that is not closed")),
    ("<http://x/a b> <http://x/b> <http://x/c> .", 1, ("expected a subject",)),
    ("<http://x/a> b <http://x/c> .", 14, ("expected a predicate (an <IRI>)",)),
    ("<http://x/a> <http://x/b> <http://x/c>", 39, ("expected '.' ending the triple",
                                                  "found the end of the line")),
    ("<http://x/a> <http://x/b> <http://x/c> . <http://x/d>", 42, ("one triple per line",)),
    ("@prefix x: <http://x/> .", 1, ("expected a subject",)),
])
def test_an_ntriples_error_names_its_line_and_column(line: str, column: int,
                                                     words: tuple[str, ...],
                                                     tmp_path: Path) -> None:
    """owlready2's parser read these lines as something else, without a word."""
    bad = tmp_path / "bad.nt"
    bad.write_text(NT + "# a comment\n\n" + line + "\n" + NT, encoding="utf-8")
    refused(invoke(["compile", "--init", bad, "--goal", GOAL, "-o", tmp_path / "out"]), bad,
            f"line 4, column {column}", ("not valid N-Triples", *words))
    nothing_in(tmp_path / "out")


# ----------------------------------------------------------------------- encodings

@pytest.fixture(scope="module")
def reference() -> tuple[str, str]:
    model = kitcomp.load(EXAMPLE)
    return emit_domain(model), emit_problem(model)


def _compiles_like_the_example(init: Path, out: Path, reference: tuple[str, str]) -> None:
    result = invoke(["compile", "--init", init, "--goal", GOAL, "-o", out])
    assert result.exit_code == 0, result.stderr
    assert (out / "domain.pddl").read_text() == reference[0]
    assert (out / "problem.pddl").read_text() == reference[1]


@pytest.mark.parametrize("syntax", ["turtle", "ntriples", "ofn", "owlxml", "rdfxml"])
def test_a_byte_order_mark_is_read_in_every_syntax(
    syntax: str, tmp_path: Path, reference: tuple[str, str]
) -> None:
    plain = _convert(EXAMPLE / "init.owl", syntax, tmp_path)
    marked = tmp_path / f"marked{plain.suffix}"
    marked.write_bytes(b"\xef\xbb\xbf" + plain.read_bytes())
    _compiles_like_the_example(marked, tmp_path / "out", reference)


@pytest.mark.parametrize("codec", ["utf-16", "utf-16-le", "utf-16-be"])
def test_utf16_xml_is_decoded(codec: str, tmp_path: Path, reference: tuple[str, str]) -> None:
    text = (EXAMPLE / "init.owl").read_text(encoding="utf-8")
    assert text.startswith('<?xml version="1.0" encoding="utf-8"?>')
    init = tmp_path / "init.owl"
    init.write_bytes(text.replace('encoding="utf-8"', 'encoding="UTF-16"', 1).encode(codec))
    _compiles_like_the_example(init, tmp_path / "out", reference)


def test_an_internal_entity_in_owlxml_is_read(tmp_path: Path, reference: tuple[str, str]) -> None:
    text = (EXAMPLE / "init.owl").read_text(encoding="utf-8")
    start = text.index("<Ontology")
    init = tmp_path / "init.owl"
    init.write_text(text[:start] + '<!DOCTYPE Ontology [\n<!ENTITY cell "https://kitcomp.org/'
                    'examples/a2b2c1#">\n]>\n' + text[start:].replace(
                        'abbreviatedIRI="cell:robot_1"', 'IRI="&cell;robot_1"'), "utf-8")
    _compiles_like_the_example(init, tmp_path / "out", reference)


def test_a_device_is_not_read(tmp_path: Path) -> None:
    result = run(["compile", "--init", "/dev/zero", "--goal", GOAL, "-o", tmp_path / "out"],
                 timeout=60)
    refused(result, "/dev/zero", None, ("not a regular file",))


# ----------------------------------------------------------------------- messages

def _ofn_init(tmp_path: Path) -> str:
    return _convert(EXAMPLE / "init.owl", "ofn", tmp_path).read_text(encoding="utf-8")


def test_truncated_ofn_names_line_and_column(tmp_path: Path) -> None:
    text = _ofn_init(tmp_path)
    cut = text.index("ObjectPropertyAssertion(", len(text) // 2) + len("ObjectProp")
    init = tmp_path / "cut.ofn"
    init.write_text(text[:cut], encoding="utf-8")
    line = f"line {text[:cut].count(chr(10)) + 1}, column 5"
    refused(invoke(["compile", "--init", init, "--goal", GOAL, "-o", tmp_path / "out"]), init,
            line, ("not valid OWL functional syntax", "expected an axiom", "ObjectProp"))


def test_misspelt_ofn_keyword_names_line_and_column(tmp_path: Path) -> None:
    text = _ofn_init(tmp_path)
    init = tmp_path / "typo.ofn"
    init.write_text(text.replace("Declaration(", "Declaratio(", 1), encoding="utf-8")
    line = f"line {text[:text.index('Declaration(')].count(chr(10)) + 1}"
    refused(invoke(["compile", "--init", init, "--goal", GOAL, "-o", tmp_path / "out"]), init,
            line, ("expected an axiom or an annotation", "found 'Declaratio("))


def test_owlxml_validity_error_names_the_line(tmp_path: Path) -> None:
    text = (EXAMPLE / "init.owl").read_text(encoding="utf-8")
    init = tmp_path / "init.owl"
    init.write_text(text.replace("<Declaration>", "<Declaratio>", 1).replace(
        "</Declaration>", "</Declaratio>", 1), encoding="utf-8")
    line = f"line {text[:text.index('<Declaration>')].count(chr(10)) + 1}"
    refused(invoke(["compile", "--init", init, "--goal", GOAL, "-o", tmp_path / "out"]), init,
            line, ("not valid OWL/XML", "unexpected tag", "Declaratio"))


@pytest.mark.parametrize("text", ["@", "@prefix : <http://x/> .\n:a :b \"unfinished"])
def test_turtle_cut_short_names_the_line(text: str, tmp_path: Path) -> None:
    init = tmp_path / "init.ttl"
    init.write_text(text, encoding="utf-8")
    line = f"line {text.count(chr(10)) + 1}"
    refused(invoke(["compile", "--init", init, "--goal", GOAL, "-o", tmp_path / "out"]), init,
            line, ("not valid Turtle", "is it cut short?"))


def test_a_declared_latin1_xml_file_is_decoded(tmp_path: Path) -> None:
    text = (EXAMPLE / "goal.owl").read_text(encoding="utf-8")
    goal = tmp_path / "goal.owl"
    goal.write_bytes(text.replace('encoding="utf-8"', 'encoding="ISO-8859-1"', 1).replace(
        "kitting-goal", "kitting-goäl", 1).encode("latin-1"))
    result = invoke(["compile", "--init", EXAMPLE / "init.owl", "--goal", goal,
                     "-o", tmp_path / "out"])
    assert result.exit_code == 0, result.stderr


def test_an_unknown_declared_encoding_is_refused(tmp_path: Path) -> None:
    """Found by tests/test_fuzz.py: a flipped byte in `utf-8` was an internal error."""
    text = (EXAMPLE / "goal.owl").read_text(encoding="utf-8")
    goal = tmp_path / "goal.owl"
    goal.write_text(text.replace('encoding="utf-8"', 'encoding="ttf-8"', 1), encoding="utf-8")
    refused(invoke(["compile", "--init", EXAMPLE / "init.owl", "--goal", goal,
                    "-o", tmp_path / "out"]), goal, "line 1", ("unknown encoding 'ttf-8'",))


def test_owlxml_cut_inside_a_literal_is_refused_at_once(tmp_path: Path) -> None:
    """Found by tests/test_fuzz.py: py-horned-owl loops forever on OWL/XML cut short there."""
    text = (EXAMPLE / "init.owl").read_bytes()
    init = tmp_path / "init.owl"
    init.write_bytes(text[: text.index(b"<Literal>") + len(b"<Literal>")])
    result = run(["compile", "--init", init, "--goal", GOAL, "-o", tmp_path / "out"], timeout=60)
    refused(result, init, None, ("not valid OWL/XML", "is it cut short?"))


def test_a_nul_in_the_declared_encoding_is_refused(tmp_path: Path) -> None:
    """Found by tests/test_fuzz.py: `encoding="utf-\\0"` was an internal error."""
    goal = tmp_path / "goal.owl"
    goal.write_bytes((EXAMPLE / "goal.owl").read_bytes().replace(b'"utf-8"', b'"utf-\x00"', 1))
    refused(invoke(["compile", "--init", EXAMPLE / "init.owl", "--goal", goal,
                    "-o", tmp_path / "out"]), goal, "line 1", ("encoding",))


def _bad_literal_init(syntax: str, tmp_path: Path) -> Path:
    """The example's init file with the value 'four' for an xsd:decimal, in `syntax`."""
    text = (EXAMPLE / "init.owl").read_text(encoding="utf-8")
    good = '<Literal datatypeIRI="http://www.w3.org/2001/XMLSchema#decimal">4</Literal>'
    assert good in text
    init = tmp_path / "init.owl"
    init.write_text(text.replace(good, good.replace(">4<", ">four<"), 1), encoding="utf-8")
    if syntax in ("ofn", "turtle", "rdfxml"):
        init = _convert(init, syntax, tmp_path)
    return init


BAD_LITERAL = ("<https://kitcomp.org/examples/a2b2c1#init.quantity-partstray.part_a_tray>: ",
               "hasFunction_Value value 'four' is not a valid xsd:decimal")


@pytest.mark.parametrize("syntax", ["owlxml", "ofn", "turtle"])
def test_a_bad_literal_in_a_converted_syntax_names_its_individual_not_a_hidden_line(
        syntax: str, tmp_path: Path) -> None:
    """OWL/XML, OWL functional syntax and Turtle are read through RDF/XML or N-Triples made
    from them: the error names what the user wrote (individual, property, value), never a line
    of the text they did not write."""
    init = _bad_literal_init(syntax, tmp_path)
    out = tmp_path / "out"
    line = refused(invoke(["compile", "--init", init, "--goal", GOAL, "-o", out]), init, None,
                   BAD_LITERAL)
    assert "line" not in line and "RDF/XML" not in line and "N-Triples" not in line
    nothing_in(out)


def test_a_bad_literal_in_rdfxml_names_its_line_and_individual(tmp_path: Path) -> None:
    init = _bad_literal_init("rdfxml", tmp_path)
    out = tmp_path / "out"
    refused(invoke(["compile", "--init", init, "--goal", GOAL, "-o", out]), init,
            line_of(init, ">four<"), BAD_LITERAL)
    nothing_in(out)


def test_a_non_ascii_iri_prefix_in_owlxml_is_refused_not_a_panic(tmp_path: Path) -> None:
    """py-horned-owl panicked (a Rust backtrace on stderr, the process ended by an exception
    no handler expects) on an IRI whose part before ':' holds a non-ASCII character."""
    init = tmp_path / "init.owl"
    text = (EXAMPLE / "init.owl").read_text(encoding="utf-8")
    init.write_text(text.replace('datatypeIRI="http:', 'datatypeIRI="kit_\u00e4:', 1), "utf-8")
    refused(run(["compile", "--init", init, "--goal", GOAL, "-o", tmp_path / "out"]), init,
            line_of(init, "kit_\u00e4:"),
            ("the IRI prefix 'kit_\u00e4' holds a character that is not ASCII",))
    nothing_in(tmp_path / "out")


def test_the_xml_depth_scan_needs_no_numpy() -> None:
    """Every XML file a command reads is scanned; for a small cell's files the scan must not
    cost numpy's import (`kitcomp plan` pays it before its planner gets the problem)."""
    code = ("import sys; from pathlib import Path; from kitcomp.loaders.depth import check_depth; "
            "[check_depth(p.read_bytes(), 'owlxml' if p.parent.name == 'a2b2c1' else 'rdfxml', p)"
            " for p in map(Path, sys.argv[1:])]; print('numpy' in sys.modules)")
    files = [EXAMPLE / "init.owl", EXAMPLE / "goal.owl", ONTOLOGIES / "soap.owl"]
    done = subprocess.run([sys.executable, "-c", code, *map(str, files)], capture_output=True,
                          text=True, check=True)
    assert done.stdout.strip() == "False"
