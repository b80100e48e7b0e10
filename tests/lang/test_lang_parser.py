"""The grammar and parser: what parses, and syntax errors in words at the right place."""

from __future__ import annotations

from pathlib import Path

import re

import pytest

from stratgraph_cli.lang import syntax
from stratgraph_cli.lang.parser import parse_source
from stratgraph_cli.lang.recovery import lark_parser
from stratgraph_cli.lang.syntax_errors import TERMINAL_WORDS

DESIGN_EXAMPLE = (Path(__file__).parents[1] / "data" / "design_example.sg").read_text(encoding="utf-8")


def parse_ok(text: str) -> syntax.SourceFile:
    result = parse_source(text, "t.sg")
    assert result.diagnostics == []
    return result.source


def test_parser_is_built_once():
    assert lark_parser() is lark_parser()


def test_every_terminal_has_words():
    names = {t.name for t in lark_parser().terminals}
    assert names - set(TERMINAL_WORDS) == set()
    assert not any(n.startswith("__ANON") for n in names)


def test_design_example_parses():
    source = parse_ok(DESIGN_EXAMPLE)
    assert [s.name.text for s in source.strategies] == ["PourIn", "Serve"]
    assert [n.text for n in source.uses[0].names] == ["Cup", "Bottle"]
    pour = source.strategies[0]
    kinds = [type(s).__name__ for s in pour.statements]
    assert kinds.count("ArcDecl") == 5 and kinds.count("CondArcDecl") == 1
    serve_call = source.strategies[1].statements[3]
    assert serve_call.call.name.text == "PourIn"
    assert [a.value.text for a in serve_call.call.arguments] == ["bottle", "cup"]


def test_constrained_objects_selections_and_composed_frames():
    source = parse_ok('''strategy A() {
        start s
        target t at [1 s, 2 s] | [3 s, inf]
        s -> t [0 s, 1 s] | [2 s, 3 s] {
            H1.theta[0..3, 5] in Cube(r = [1 deg, 1 deg, 1 deg, 1 deg, 1 deg])
            H1.theta[2] in Cube(r = [1 deg])
            X.frame.r in Cylinder(r0 = 0 mm, r1 = 1 cm, h = 2 m) at cup.opening * Pose(xyz = [0 mm, 0 mm, 20 mm], rpy = [0 deg, 0 deg, 90 deg])
            H1.v in Sphere(r0 = 0 mm/s, r1 = 1 m/s) at world
        }
    }''')
    stmts = source.strategies[0].statements
    assert len(stmts[1].items[0].window.items) == 2
    block = stmts[2].block.constraints
    assert [(i.lo.number, i.hi.number if i.hi else None) for i in block[0].obj.selection] == [("0", "3"), ("5", None)]
    placement = block[2].region.placement
    assert [p.text for p in placement.parts] == ["cup", "opening"] and placement.poses[0].name.text == "Pose"
    assert block[3].region.call.arguments[1].value.unit == "m/s"


def test_positions_are_one_based_and_exact():
    source = parse_ok("strategy A() {\n  start s\n  target t\n  s -> t [0 s, 5 s]\n}\n")
    arc = source.strategies[0].statements[2]
    assert (arc.span.line, arc.span.col) == (4, 3)
    assert (arc.target.span.line, arc.target.span.col, arc.target.span.end_col) == (4, 8, 9)


@pytest.mark.parametrize("text, line, col, words", [
    ("strategy A() { a -> b [0 s, 1 s %] }", 1, 33, "unexpected character '%'"),
    ("strategy A() { node 5 }", 1, 21, "unexpected number '5'; expected a name"),
    ("strategy A() { s -> t [0 s, 5", 1, 30, "expected a unit such as mm, s or deg"),
    ("strategy A( { }", 1, 13, "unexpected '{'; expected a name or ')'"),
    ("strategy A() { start s target t s -> t : }", 1, 42, "unexpected '}'; expected a name"),
    ("strategy strategy() {}", 1, 10, "unexpected keyword 'strategy'; expected a name"),
    ("use Cup from objects", 1, 14, 'expected a quoted source such as "objects"'),
])
def test_syntax_errors_say_what_was_expected_in_words(text, line, col, words):
    result = parse_source(text, "t.sg")
    assert len(result.diagnostics) == 1
    d = result.diagnostics[0]
    assert (d.span.line, d.span.col) == (line, col)
    assert words in d.message
    assert not re.search(r"\b_?[A-Z]{3,}\b|__ANON|\$END", d.message), d.message


def test_a_syntax_error_does_not_hide_other_blocks():
    text = ("strategy A() { start s target t s -> t [0 s 1 s] }\n"
            "strategy B() { node x, }\n"
            "strategy C() { start s target t s -> t }\n")
    result = parse_source(text, "t.sg")
    assert [(d.span.line, d.code) for d in result.diagnostics] == [(1, "E001"), (2, "E001")]
    assert result.broken_strategies == {"A", "B"}
    assert [s.name.text for s in result.source.strategies] == ["C"]


def test_a_missing_closing_brace_is_contained_by_the_next_top_level_line():
    text = "strategy A() {\n  start s\n\nstrategy B() { start s target t s -> t }\n"
    result = parse_source(text, "t.sg")
    assert [d.code for d in result.diagnostics] == ["E003"]
    assert "end of block" in result.diagnostics[0].message
    assert [s.name.text for s in result.source.strategies] == ["B"]


@pytest.mark.parametrize("text", ["", "   \n\n", "# only a comment\n"])
def test_empty_input_parses_to_nothing(text):
    assert parse_ok(text).items == []


def test_keywords_are_reserved():
    result = parse_source("strategy A() { node at }", "t.sg")
    assert result.diagnostics and "keyword 'at'" in result.diagnostics[0].message


def test_the_fast_lexer_yields_the_tokens_of_the_grammar():
    """The grammar is the authority: lark's own contextual lexer gives the same tokens."""
    from types import SimpleNamespace

    from lark import Lark

    from stratgraph_cli.lang.lexer import StrategyLexer
    from stratgraph_cli.resources import grammar_path, strategies_dir


    reference = Lark(grammar_path().read_text(encoding="utf-8"), parser="lalr", lexer="contextual")
    fast = StrategyLexer(lark_parser().lexer_conf)
    for path in sorted(strategies_dir().glob("*.sg")):
        text = path.read_text(encoding="utf-8")
        expected = [(t.type, str(t), t.line, t.column, t.end_column)
                    for t in reference.parse_interactive(text).iter_parse() if t.type != "$END"]
        got = [(t.type, str(t), t.line, t.column, t.end_column) for t in fast.lex(SimpleNamespace(text=text), None)]
        assert got == expected, path.name


def test_compiling_a_file_that_parses_imports_neither_lark_nor_networkx():
    """lark is for explaining syntax errors only, and the graph checks are plain Python (start-up of check)."""
    import subprocess
    import sys

    from stratgraph_cli.resources import strategies_dir

    probe = ("import sys; from stratgraph_cli.lang.compiler import compile_file; "
             f"r = compile_file({str(strategies_dir() / 'pour_in.sg')!r}); assert r.ok, r.diagnostics; "
             "print(sorted(m for m in ('lark', 'networkx') if m in sys.modules))")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"
    bad = parse_source("strategy A() { start s target t s -> }", "t.sg")
    assert bad.diagnostics  # with an error, lark explains it
