"""Fuzzing the language front end: strategy files from the grammar and their mutants.

Properties: a generated file compiles without errors; ``fmt`` is idempotent, keeps
every token and comment and gives the same graphs; a mutant only ever yields
diagnostics (or a refused format), never an exception; the CLI on any of them exits
0, 1 or 2 without a traceback, within the watchdogs.
"""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from fuzz_cli import CLI, IN_PROCESS, assert_clean, run_stratgraph
from fuzz_inputs import mutant, sg_file
from stratgraph_cli.errors import LanguageError
from stratgraph_cli.lang.compiler import Compiler, decode_source
from stratgraph_cli.lang.formatter import FormatRefused, format_source, meaningful_tokens, scan_comments
from stratgraph_cli.lang.parser import normalise_line_ends

COMPILER = Compiler(check_time=False)


def graphs(text: str) -> dict:
    return COMPILER.compile_source(text, "fuzz.sg").strategies


@IN_PROCESS
@given(sg_file())
def test_a_file_from_the_grammar_compiles_without_errors(text):
    result = COMPILER.compile_source(text, "fuzz.sg")
    assert result.ok, (result.errors[:3], text)
    assert list(result.strategies) == [f"S{i}" for i in range(len(result.strategies))]


@IN_PROCESS
@given(sg_file())
def test_fmt_is_idempotent_and_keeps_tokens_comments_and_graphs(text):
    formatted = format_source(text, "fuzz.sg")
    assert format_source(formatted, "fuzz.sg") == formatted
    assert meaningful_tokens(formatted) == meaningful_tokens(normalise_line_ends(text))
    assert sorted(c for *_, c in scan_comments(formatted)) == sorted(c for *_, c in scan_comments(normalise_line_ends(text)))
    assert graphs(formatted) == graphs(text)


@IN_PROCESS
@given(mutant())
def test_a_mutant_only_yields_diagnostics(text):
    decoded, diagnostics = decode_source(text.encode("utf-8", "surrogatepass"), "fuzz.sg")
    if diagnostics:
        return
    for d in COMPILER.compile_source(decoded, "fuzz.sg").diagnostics:
        assert d.code[0] in "EW" and d.span is not None and d.span.line >= 1 and d.message


@IN_PROCESS
@given(mutant())
def test_formatting_a_mutant_refuses_or_keeps_its_meaning(text):
    try:
        formatted = format_source(text, "fuzz.sg")
    except LanguageError as exc:
        assert exc.diagnostics
        return
    except FormatRefused:
        return
    assert format_source(formatted, "fuzz.sg") == formatted
    assert graphs(formatted) == graphs(text)


@CLI
@given(st.one_of(sg_file(), mutant()), st.sampled_from([("check",), ("fmt", "--check"), ("fmt",), ("lower",)]))
def test_the_language_commands_exit_cleanly(tmp_path_factory, text, command):
    path = tmp_path_factory.mktemp("sg") / "fuzz.sg"
    path.write_bytes(text.encode("utf-8", "surrogatepass"))
    assert_clean(run_stratgraph(*command, path))


@IN_PROCESS
@given(st.one_of(sg_file(), mutant()))
def test_the_lean_parser_gives_lark_s_tree_or_defers_to_it(text):
    from lark.exceptions import UnexpectedInput

    from stratgraph_cli.lang.fast_parse import parse_fast
    from stratgraph_cli.lang.recovery import lark_parse

    text = normalise_line_ends(text)
    fast = parse_fast(text, "fuzz.sg")
    try:
        slow = lark_parse(text, "fuzz.sg")
    except UnexpectedInput:
        slow = None
    assert fast == slow
