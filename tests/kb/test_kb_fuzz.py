"""Whatever the text of an object file, loading yields an object or diagnostics, never an exception."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from stratgraph_cli.kb import parse_object_text
from stratgraph_cli.resources import objects_dir

CUP = (objects_dir() / "cup.yaml").read_text()
SYMBOLS = st.sampled_from(list("{}[]:,-&*!|>'\"#%@`\n \t0123456789.e+") + ["\x00", "~", "null", "? ", "<<: ", "*a", "&a "])


@st.composite
def mutated(draw) -> str:
    text = list(CUP)
    for _ in range(draw(st.integers(1, 6))):
        pos = draw(st.integers(0, len(text) - 1))
        action = draw(st.sampled_from(["insert", "delete", "replace"]))
        if action == "insert":
            text.insert(pos, draw(SYMBOLS))
        elif action == "delete":
            del text[pos]
        else:
            text[pos] = draw(SYMBOLS)
    return "".join(text)


def check(text: str) -> None:
    obj, diagnostics = parse_object_text(text, "cup.yaml")
    assert (obj is None) == bool(diagnostics)
    for d in diagnostics:
        assert d.code.startswith("K") and d.span.path == "cup.yaml" and d.span.line >= 1 and "\n" not in d.message


@settings(max_examples=300, deadline=None)
@given(mutated())
def test_mutated_object_files_only_yield_diagnostics(text):
    check(text)


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=200))
def test_random_text_only_yields_diagnostics(text):
    check(text)


def test_recursive_aliases_are_diagnostics():
    for text in ("properties: &x {a: *x}\n", "name: A\ngeometry: &g [*g]\n", "name: A\ngeometry:\n- &p {shape: box, size: [1, 1, 1], pose: *p}\n"):
        check(text)
