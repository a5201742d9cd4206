"""Working with the files: generate a cell, compare the OWL and XSD models, convert."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from kitcomp.cli.common import EXIT_FAILED_CHECK, JSON_OPTION, echo_json, reported
from kitcomp.cli.feedback import done, warning
from kitcomp.cli.outputs import OUTPUT, refuse_overwrite
from kitcomp.errors import LoadError
from kitcomp.tools.formats import FORMATS, LABEL, SUFFIX


@click.command("generate")
@click.option("--parts-types", "part_types", type=click.IntRange(1, 702), required=True,
              help="Number of part types (one parts tray each).")
@click.option("--parts-per-kit", "parts_per_kit", type=click.IntRange(1), required=True,
              help="Parts in one kit, spread evenly over the part types.")
@click.option("--kits", type=click.IntRange(1), default=1, show_default=True,
              help="Number of kits to build.")
@click.option("--stock", type=click.IntRange(0), default=0,
              help="Minimum parts per parts tray; 0 (the default) stocks exactly what the kits "
                   "need.")
@click.option("--name", default="", help="Cell name (default: from the kit design).")
@click.option("-o", "--out", "out", type=OUTPUT, required=True,
              help="Folder for init.owl, goal.owl and catalog-v001.xml.")
@JSON_OPTION
@reported
def generate_command(part_types: int, parts_per_kit: int, kits: int, stock: int, name: str,
                     out: Path, as_json: bool) -> None:
    """Write init and goal files for a generated kitting workcell of any size.

    \b
      kitcomp generate --parts-types 3 --parts-per-kit 6 -o cell
      kitcomp generate --parts-types 10 --parts-per-kit 50 --kits 20 --stock 100 -o big
      kitcomp plan big
    """
    from dataclasses import replace

    from kitcomp.tools.generate import spec_for, write_cell

    spec = replace(spec_for(part_types, parts_per_kit, kits, name), stock=stock)
    written = write_cell(spec, out)
    parts = sum(spec.tray_stock(n) for _, n in spec.per_kit)
    if as_json:
        echo_json({"files": [str(w) for w in written], "parts": parts, "kits": kits,
                   "design": spec.design})
        return
    done(f"{', '.join(map(str, written))}: {parts} parts, {kits} kit(s) of design "
               f"{spec.design}")


@click.command("check-models")
@click.option("--owl", "owl", type=click.Path(path_type=Path),
              help="Kitting ontology (default: the shipped ontologies/kitting.owl).")
@click.option("--xsd", "xsd", type=click.Path(path_type=Path),
              help="Kitting XML Schema (default: the shipped schemas/kitting.xsd).")
@JSON_OPTION
@reported
def check_models_command(owl: Path | None, xsd: Path | None, as_json: bool) -> None:
    """Compare the Kitting ontology (OWL) with its XML Schema twin.

    Classes map to complexTypes named <Class>Type, OWL properties has<Class>_<Attribute> to
    elements <Attribute> (or <Attribute>Name, a reference by Name) of that type; functional
    properties to maxOccurs 1, cardinality restrictions to minOccurs. Lists every class or
    attribute in one model and not the other, or with another parent, type or cardinality.
    Exit status 0 when the two agree, 1 when a difference is listed.
    """
    from kitcomp.tools.models_check import compare_models

    report = compare_models(owl, xsd)
    if as_json:
        echo_json({"agree": not report.differences, "differences": list(report.differences),
                   "summary": report.summary()})
        sys.exit(EXIT_FAILED_CHECK if report.differences else 0)
    for difference in report.differences:
        click.echo(difference)
    click.echo(report.summary())
    if report.differences:
        sys.exit(EXIT_FAILED_CHECK)


@click.command("convert")
@click.argument("source", type=click.Path(path_type=Path))
@click.option("-o", "--out", "out", type=OUTPUT, required=True,
              help="File to write (or a folder: the source's name with the new suffix).")
@click.option("--to", "to", type=click.Choice(FORMATS),
              help="Format to write (default: from the output's suffix, else the other one of "
                   "OWL and XML).")
@click.option("--ontology", "ontologies", multiple=True, type=click.Path(path_type=Path),
              help="Ontology file (repeatable; default: the shipped Kitting, SOAP and FMEA).")
@JSON_OPTION
@reported
def convert_command(source: Path, out: Path, to: str | None,
                    ontologies: tuple[Path, ...], as_json: bool) -> None:
    """Write an instance file in the other format: OWL <-> XML, or XML -> scene.json.

    \b
      kitcomp convert examples/a2b2c1/init.owl -o init.xml
      kitcomp convert examples/a2b2c1/xml/goal.xml -o goal.owl
      kitcomp convert examples/a2b2c1/workstation.xml -o scene.json
    """
    from kitcomp.fileio import write_texts
    from kitcomp.tools.convert import convert, target_format

    if not source.exists():
        raise LoadError("no such file", str(source))
    fmt = target_format(source, out, to)
    if out.is_dir():
        out = out / (source.stem + SUFFIX[fmt])
    refuse_overwrite([out], source, ontologies)
    text, warnings = convert(source, fmt, ontologies)
    for said in warnings:
        warning(said)
    written = write_texts(out.parent, {out.name: text})[0]
    if as_json:
        echo_json({"file": str(written), "format": fmt, "source": str(source),
                   "warnings": list(warnings)})
        return
    done(f"{written}: {LABEL[fmt]}, from {source}")


@click.command("example")
@click.argument("name", required=False)
@click.option("-o", "--out", "out", type=OUTPUT,
              help="Folder to copy the example into (new or empty).")
@JSON_OPTION
@reported
def example_command(name: str | None, out: Path | None, as_json: bool) -> None:
    """Copy a shipped example cell out of the package: init, goal, scenes, runs, catalog.

    Without NAME (or without -o), list the shipped examples.

    \b
      kitcomp example a2b2c1 -o cell
      kitcomp plan cell
      kitcomp check-predicates cell/scenes/00-initial.json
    """
    from kitcomp.resources import examples
    from kitcomp.tools.example import write_example

    if name is None or out is None:
        if as_json:
            echo_json({"examples": examples(), "example": None, "out": None, "files": []})
            return
        for shipped in examples():
            click.echo(shipped)
        return
    written = write_example(name, out)
    if as_json:
        echo_json({"examples": examples(), "example": name, "out": str(out),
                   "files": [str(w) for w in written]})
        return
    done(f"{out}: example {name}, {len(written)} files (try: kitcomp plan {out})")
