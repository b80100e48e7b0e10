"""Property tests: whatever the input, the front end answers with diagnostics, never a crash."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stratgraph_cli.errors import LanguageError
from stratgraph_cli.lang.compiler import Compiler, decode_source
from stratgraph_cli.lang.formatter import format_source

from stratgraph_cli.resources import strategies_dir

LIBRARY_FILES = sorted(strategies_dir().glob("*.sg"))


CORPUS = [p.read_text(encoding="utf-8") for p in LIBRARY_FILES]
TOKENS = ["{", "}", "(", ")", "[", "]", ",", "->", ":", "=", "|", "*", ".", "..", "in", "at", "world", "inf",
          "start", "target", "node", "cond", "priority", "when", "use", "strategy", "Sphere", "Cube", "Cone",
          "Cylinder", "Pose", "H1.theta[0..2]", "cup.opening", "5 mm", "-3 deg", "1e9 s", "0", "x", "#", "\n",
          '"', "\x00", "é", "mm/s", "\t"]
SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
COMPILER = Compiler(check_time=False)


def compile_any(raw: bytes) -> list:
    text, diagnostics = decode_source(raw, "fuzz.sg")
    if diagnostics:
        return diagnostics
    return COMPILER.compile_source(text, "fuzz.sg").diagnostics


def assert_well_formed(diagnostics) -> None:
    for d in diagnostics:
        assert d.code[0] in "EW" and d.code[1:].isdigit()
        assert d.span is not None and d.span.line >= 1 and d.span.col >= 1
        assert d.message


@SETTINGS
@given(st.binary(max_size=300))
def test_random_bytes_only_yield_diagnostics(raw):
    assert_well_formed(compile_any(raw))


@st.composite
def mutated(draw):
    text = draw(st.sampled_from(CORPUS))
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(text)))
        j = draw(st.integers(i, min(len(text), i + 40)))
        kind = draw(st.sampled_from(["delete", "insert", "duplicate", "truncate"]))
        if kind == "delete":
            text = text[:i] + text[j:]
        elif kind == "insert":
            text = text[:i] + " " + draw(st.sampled_from(TOKENS)) + " " + text[i:]
        elif kind == "duplicate":
            text = text[:j] + text[i:j] + text[j:]
        else:
            text = text[:i]
    return text


@SETTINGS
@given(mutated())
def test_mutated_library_files_only_yield_diagnostics(text):
    assert_well_formed(compile_any(text.encode("utf-8")))


@SETTINGS
@given(mutated())
def test_formatting_a_mutated_file_keeps_its_meaning(text):
    try:
        formatted = format_source(text, "fuzz.sg")
    except LanguageError as exc:
        assert exc.diagnostics
        return
    assert format_source(formatted, "fuzz.sg") == formatted
    before = COMPILER.compile_source(text, "fuzz.sg")
    after = COMPILER.compile_source(formatted, "fuzz.sg")
    assert before.strategies == after.strategies
    assert [d.code for d in before.diagnostics] == [d.code for d in after.diagnostics]


@SETTINGS
@given(st.lists(st.sampled_from(TOKENS + ["a", "b", "s", "t", "A", "r", "q"]), max_size=60).map(" ".join))
def test_random_token_sequences_only_yield_diagnostics(text):
    assert_well_formed(compile_any(text.encode("utf-8")))
