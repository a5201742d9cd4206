"""PDDL text -> the typed model, through the `pddl` package's parser.

Reads the subset kitcomp writes and NIST's kitting files use: STRIPS with typing, negative
preconditions and numeric fluents (comparisons of function terms and numbers; increase, decrease
and assign by a number). Preconditions and goals are conjunctions; anything else (or, forall,
conditional effects, arithmetic) is refused with a LoadError naming the construct.

Names stay as the text spells them; a type of `object` (or none) is "object". Numeric values the
init does not give stay absent: the model has no value for them. Keywords are read in any letter
case (`DEFINE`, `:ACTION`), as PDDL has them (`normal_case`). What the problem names is checked
against what its domain declares (kitcomp.pddl.declared): an error names the line.

    >>> from kitcomp.pddl.read import read_pddl
    >>> model = read_pddl(domain_text, problem_text)           # doctest: +SKIP

`pddl` is imported inside functions only.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import pickle
import re
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from kitcomp import kept
from kitcomp.errors import LoadError
from kitcomp.model import soap
from kitcomp.model.kitting import KittingClass, KittingObject
from kitcomp.model.numbers import Number, UnplannableNumber, plannable
from kitcomp.model.problem import Compiled, Problem
from kitcomp.pddl.declared import check_domain, check_problem
from kitcomp.resources import cache_folder

OBJECT = "object"
#: Words that are PDDL keywords right after an opening parenthesis.
_OPENING = ("define", "domain", "problem", "and", "or", "not", "imply", "exists", "forall",
            "when", "either", "increase", "decrease", "assign", "scale-up", "scale-down",
            "minimize", "maximize")
_KEYWORD = re.compile(r"(?<=\()(\s*)(" + "|".join(_OPENING) + r")(?![\w-])"
                      r"|:[a-z][\w-]*|(?<=\s-\s)(?:object|number)(?![\w-])",
                      re.IGNORECASE | re.ASCII)
#: A keyword with an upper-case letter in it: only then is there anything to lower-case.
_UPPER_KEYWORD = re.compile(r"\(\s*(?=[a-z-]*[A-Z])(?i:" + "|".join(_OPENING) + r")(?![\w-])"
                            r"|:(?=[\w-]*[A-Z])[a-zA-Z][\w-]*"
                            r"|\s-\s(?=[a-z]*[A-Z])(?i:object|number)(?![\w-])", re.ASCII)


class Unsupported(LoadError):
    """PDDL that is well formed but uses a construct outside the subset kitcomp reads."""


def normal_case(text: str) -> str:
    """`text` with its keywords in lower case (`(DEFINE (DOMAIN k)` -> `(define (domain k)`),
    names as they are; every line and column stays where it was. (A keyword in a comment is
    lower-cased too: a comment says nothing to a reader.)"""
    return _KEYWORD.sub(_lower, text) if _UPPER_KEYWORD.search(text) else text


def _lower(found: re.Match[str]) -> str:
    return found.group(0).lower()


def _fail(what: str, where: str) -> LoadError:
    return LoadError(what, where)


def _parse(parser: Any, text: str, where: str) -> Any:
    try:
        return parser(text)
    except Exception as e:  # lark and pddl raise many kinds on bad text
        raise _fail(_parse_message(e), where) from None


def _parse_message(error: Exception) -> str:
    """`line L, column C: not PDDL kitcomp can read: reason`, in a modeller's words."""
    line, column = getattr(error, "line", None), getattr(error, "column", None)
    place = f"line {line}, column {column}: " if isinstance(line, int) and line > 0 and (
        isinstance(column, int)) else (f"line {line}: " if isinstance(line, int) and line > 0
                                       else "")
    token = getattr(error, "token", None)
    if token is not None:  # lark's UnexpectedToken
        reason = ("the file ends here (is it cut short?)" if getattr(token, "type", "") == "$END"
                  else f"unexpected '{token}'")
    elif getattr(error, "char", None) is not None:  # lark's UnexpectedCharacters
        reason = f"unexpected character {error.char!r}"  # type: ignore[attr-defined]
    else:
        text = str(error).strip()
        reason = text.splitlines()[0] if text else type(error).__name__
    return f"{place}not PDDL kitcomp can read: {reason}"


#: kitcomp's modules and the libraries whose code decides the model of a PDDL text.
_CODE = (("kept.py", "pddl/*.py", "model/*.py"), ("pddl", "lark"))


def read_pddl(domain_text: str, problem_text: str, *, domain_where: str = "domain.pddl",
              problem_where: str = "problem.pddl") -> Compiled:
    """The model of a PDDL domain and problem; LoadError (file, line, what) when they cannot be
    read or use a construct outside the subset. A text read before is not parsed again: its
    model is kept (kitcomp.kept; the parser's imports alone take a fifth of a second)."""
    key = kept.key_of(kept.code_of(*_CODE), domain_text, problem_text, domain_where,
                      problem_where)
    found = kept.kept("pddl", key)
    if found is not None:
        with contextlib.suppress(Exception):  # damaged, or of other code: read the text
            model = pickle.loads(found)
            if isinstance(model, Compiled):
                return model
    model = _read_pddl(domain_text, problem_text, domain_where, problem_where)
    if len(domain_text) + len(problem_text) <= kept.MAX_TEXT:
        kept.keep("pddl", key, pickle.dumps(model, protocol=pickle.HIGHEST_PROTOCOL))
    return model


def _read_pddl(domain_text: str, problem_text: str, domain_where: str,
               problem_where: str) -> Compiled:
    domain_text, problem_text = normal_case(domain_text), normal_case(problem_text)
    domain = _domain(_parse(_parser("domain"), domain_text, domain_where), domain_text,
                     domain_where)
    problem = _problem(_parse(_parser("problem"), problem_text, problem_where), domain,
                       problem_text, problem_where)
    try:
        return Compiled(domain, problem)
    except ValueError as e:  # the problem uses what its domain does not declare
        raise _fail(str(e), problem_where) from None


def _parser(start: str) -> Any:
    """The `pddl` package's parser of a domain or a problem (its grammar, LALR, with a new
    transformer of its own), as its `parse` method. The grammar's analysis, a tenth of a second
    to make, is kept in kitcomp's cache folder and read back in milliseconds."""
    from lark import Lark
    from pddl.parser import GRAMMAR_FILE, PARSERS_DIRECTORY
    from pddl.parser.domain import DomainTransformer
    from pddl.parser.problem import ProblemTransformer

    class ExactDomain(DomainTransformer):  # type: ignore[misc]
        def num_literal(self, args: list[Any]) -> Any:
            return args[0]  # the token: the number as written (not a float) and its line

    class ExactProblem(ProblemTransformer):  # type: ignore[misc]
        def num_literal(self, args: list[Any]) -> Any:
            return args[0]

    grammar = GRAMMAR_FILE.read_text(encoding="utf-8")
    transformer = ExactDomain() if start == "domain" else ExactProblem()
    options: dict[str, Any] = {"parser": "lalr", "import_paths": [PARSERS_DIRECTORY],
                               "start": start, "transformer": transformer}
    kept = _grammar_file(grammar, start)
    if kept is None or kept.is_file():
        return Lark(grammar, cache=str(kept) if kept else False, **options).parse
    made = kept.with_name(f"{kept.name}.{os.getpid()}.{threading.get_ident()}.tmp")
    parser = Lark(grammar, cache=str(made), **options)
    try:
        os.replace(made, kept)  # whole or not at all: another process may be reading it
    except OSError:
        made.unlink(missing_ok=True)
    return parser.parse


def _grammar_file(grammar: str, start: str) -> Path | None:
    """Where the grammar's analysis is kept (None: nowhere), named by what it depends on."""
    import sys

    import lark
    import pddl

    folder = cache_folder()
    if folder is None:
        return None
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    key = hashlib.sha256(repr((grammar, start, lark.__version__, pddl.__version__,
                               sys.version_info[:2])).encode()).hexdigest()[:20]
    return folder / f"pddl-{start}-{key}.lark"


# ------------------------------------------------------------------------------------- domain


def _type_of(term: Any, where: str) -> str:
    tags = sorted(str(t) for t in term.type_tags)
    if len(tags) > 1:
        raise Unsupported(f"{term.name} is of more than one type ({' '.join(tags)}); use one",
                          where)
    return tags[0] if tags else OBJECT


def _types(parsed: Any) -> tuple[KittingClass, ...]:
    classes = []
    for name, parent in parsed.types.items():
        if str(name) == OBJECT:
            continue
        up = None if parent is None or str(parent) == OBJECT else str(parent)
        classes.append(KittingClass(str(name), "", up))
    return tuple(sorted(classes, key=lambda c: c.name))


def _domain(parsed: Any, text: str, where: str) -> soap.Domain:
    if parsed.constants:
        raise Unsupported("domain constants are not supported; declare them as problem objects",
                          where)
    predicates = sorted(
        (soap.PredicateDef(str(p.name), tuple(_type_of(t, where) for t in p.terms))
         for p in parsed.predicates), key=lambda p: p.name)
    functions = sorted(
        (soap.FunctionDef(str(f.name), tuple(_type_of(t, where) for t in f.terms))
         for f in parsed.functions), key=lambda f: f.name)
    actions = sorted((_action(a, where) for a in parsed.actions), key=lambda a: a.name)
    types = _types(parsed)
    check_domain(types, predicates, functions, actions, text, where)
    try:
        return soap.Domain(str(parsed.name), types, tuple(predicates), tuple(functions),
                           tuple(actions))
    except ValueError as e:
        raise _fail(str(e), where) from None


def _action(parsed: Any, where: str) -> soap.Action:
    here = f"{where}: action {parsed.name}"
    params = tuple(soap.Parameter(str(v.name), _type_of(v, here)) for v in parsed.parameters)
    pre = sorted(set(_conditions(parsed.precondition, here)), key=soap.condition_key)
    effect = sorted(set(_effects(parsed.effect, here)), key=soap.effect_key)
    try:
        return soap.Action(str(parsed.name), params, tuple(pre), tuple(effect))
    except ValueError as e:
        raise _fail(str(e), where) from None


# ------------------------------------------------------------------------------------ formulas


def _conjuncts(formula: Any) -> Iterator[Any]:
    from pddl.logic.base import And

    if formula is None:
        return
    if isinstance(formula, And):
        for operand in formula.operands:
            yield from _conjuncts(operand)
    else:
        yield formula


def _name(term: Any) -> str:
    return str(term.name)


def _atom(formula: Any) -> soap.Atom | None:
    from pddl.logic.predicates import Predicate

    if isinstance(formula, Predicate):
        return soap.Atom(str(formula.name), tuple(_name(t) for t in formula.terms))
    return None


def _numeric(expr: Any, where: str) -> soap.Numeric:
    from pddl.logic.functions import NumericFunction, NumericValue

    if isinstance(expr, NumericValue):
        return _number(expr.value, where)
    if isinstance(expr, NumericFunction):
        return soap.FunctionTerm(str(expr.name), tuple(_name(t) for t in expr.terms))
    raise Unsupported(f"unsupported numeric expression {expr}: kitcomp reads function terms "
                      "and numbers only", where)


def _number(value: Any, where: str) -> Number:
    """A number of the text (its token, as written), exactly; LoadError naming its line for one
    a planner cannot hold as written."""
    line = getattr(value, "line", None)
    at = f"line {line}: " if isinstance(line, int) else ""
    try:
        return plannable(str(value))
    except UnplannableNumber as e:
        raise _fail(f"{at}{'the number ' if e.unholdable else ''}{e}", where) from None


def _comparator(formula: Any) -> str | None:
    from pddl.logic import functions as f

    kinds = {f.LesserThan: "<", f.LesserEqualThan: "<=", f.EqualTo: "=",
             f.GreaterEqualThan: ">=", f.GreaterThan: ">"}
    return kinds.get(type(formula))


def _conditions(formula: Any, where: str) -> Iterator[soap.Condition]:
    from pddl.logic.base import Not

    for item in _conjuncts(formula):
        atom = _atom(item)
        if atom is not None:
            yield soap.Literal(atom)
            continue
        if isinstance(item, Not) and _atom(item.argument) is not None:
            negated = _atom(item.argument)
            assert negated is not None
            yield soap.Literal(negated, positive=False)
            continue
        comparator = _comparator(item)
        if comparator is None or len(item.operands) != 2:
            raise Unsupported(f"unsupported condition {item}: kitcomp reads conjunctions of "
                              "literals and comparisons", where)
        yield soap.Comparison(comparator, _numeric(item.operands[0], where),
                              _numeric(item.operands[1], where))


def _effects(formula: Any, where: str) -> Iterator[soap.EffectItem]:
    from pddl.logic import functions as f
    from pddl.logic.base import Not

    updates = {f.Increase: "increase", f.Decrease: "decrease", f.Assign: "assign"}
    for item in _conjuncts(formula):
        atom = _atom(item)
        if atom is not None:
            yield soap.Literal(atom)
        elif isinstance(item, Not) and _atom(item.argument) is not None:
            negated = _atom(item.argument)
            assert negated is not None
            yield soap.Literal(negated, positive=False)
        elif type(item) in updates:
            target, value = (_numeric(o, where) for o in item.operands)
            if not isinstance(target, soap.FunctionTerm) or isinstance(value, soap.FunctionTerm):
                raise Unsupported(f"unsupported numeric effect {item}: kitcomp reads a "
                                  "function term changed by a number", where)
            yield soap.NumericEffect(updates[type(item)], target, value)
        else:
            raise Unsupported(f"unsupported effect {item}: kitcomp reads literals and "
                              "numeric updates", where)


# ------------------------------------------------------------------------------------- problem


def _problem(parsed: Any, domain: soap.Domain, text: str, where: str) -> Problem:
    from pddl.logic.functions import EqualTo, NumericFunction, NumericValue

    objects = sorted(KittingObject(str(o.name), _type_of(o, where), "") for o in parsed.objects)
    atoms: set[soap.Atom] = set()
    values: dict[soap.FunctionTerm, Number] = {}
    for fact in parsed.init:
        atom = _atom(fact)
        if atom is not None:
            atoms.add(atom)
        elif (isinstance(fact, EqualTo) and isinstance(fact.operands[0], NumericFunction)
              and isinstance(fact.operands[1], NumericValue)):
            term = _numeric(fact.operands[0], where)
            assert isinstance(term, soap.FunctionTerm)
            values[term] = _number(fact.operands[1].value, where)
        else:
            raise Unsupported(f"unsupported initial fact {fact}", where)
    goal = tuple(sorted(set(_conditions(parsed.goal, f"{where}: goal")), key=soap.condition_key))
    check_problem(domain, objects, atoms, values, goal, text, where)
    domain_name = str(parsed.domain_name) if parsed.domain_name is not None else domain.name
    try:
        return Problem(str(parsed.name), domain_name, tuple(_unique(objects, where)),
                       tuple(sorted(atoms)), tuple(sorted(values.items())), goal)
    except ValueError as e:
        raise _fail(str(e), where) from None


def _unique(objects: list[KittingObject], where: str) -> list[KittingObject]:
    seen: dict[str, str] = {}
    for o in objects:
        if o.name in seen and seen[o.name] != o.type:
            raise _fail(f"object {o.name} is declared as {seen[o.name]} and as {o.type}", where)
        seen[o.name] = o.type
    return [KittingObject(n, t, "") for n, t in sorted(seen.items())]
