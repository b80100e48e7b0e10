"""The recursive-descent parser gives exactly lark's syntax tree, or None where lark raises."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from lark.exceptions import UnexpectedInput

from stratgraph_cli.lang.fast_parse import parse_fast
from stratgraph_cli.lang.recovery import lark_parse
from stratgraph_cli.resources import strategies_dir

HERE = Path(__file__).resolve().parent
FILES = sorted(strategies_dir().glob("*.sg")) + sorted((HERE / "bad").glob("*.sg")) + sorted(
    (HERE.parent / "data").glob("*.sg"))


def both(text: str):
    fast = parse_fast(text, "f.sg")
    try:
        slow = lark_parse(text, "f.sg")
    except UnexpectedInput:
        slow = None
    return fast, slow


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_the_same_tree_as_lark_on_every_library_corpus_and_data_file(path):
    text = path.read_bytes().decode("utf-8", "replace").replace("\r\n", "\n").replace("\r", "\n")
    fast, slow = both(text)
    assert fast == slow
    if path.parent == strategies_dir():
        assert fast  # the library parses


@pytest.mark.parametrize("text", [
    "", "strategy A {}", "use A, B from \"x\"\nstrategy A(a: B) { start s target t node a, b, c s -> a [0 s, inf] | [1 ms, 2 ms] }",
    "strategy A() { start s\n target t\n s -> t : B(x = y, z = [1 mm, 2 mm]) { H1.theta[0..2, 4] in Cube(r = [1 deg]) } }",
    "strategy A() { cond a -> b priority 3 when { x.r in y.z } }", "strategy A() { start s", "strategy ) {", "@",
    "strategy A() { node a at [0 s, 1 s] { x.p in Sphere(r = 1 mm) at world * Pose(x = 1 mm) * P() } a { x.r in y.z } }",
    "strategy A() { s -> t [1 s, 2 mm/s] { x.p[1] in B() at y.z } }", "strategy A() { s -> t [1 s, 2 s] [3 s, 4 s] }",
    "strategy A() { s -> a/b }", "strategy A() { s -> t [1, inf] : C() }", "strategy A() { s -> t [inf mm, 1 s] }",
    "strategy A() { s -> t { x in y.z } }", "strategy A() { s -> t { x.y in z.w.v } }", "strategy A() { node }",
    "strategy A() { s { } }", "strategy A() { cond a -> b priority 1 mm when { } }", "use from \"x\"", "use A from x",
    "strategy A() { s -> t { x.y[1..2, 3 ..4] in B(v = [], w = inf) } }", "strategy A(a: B,) {}", "strategy A(a) {}",
    "strategy A() { s -> t { x.y in B() at } }", "strategy A() { s -> t [1 s, 2 s] | }", "strategy A() { s -> t [",
    "strategy A() { 5 -> t }", "strategy world() {}", "strategy A() { s -> t \"x\" }", "strategy A() {} }",
])
def test_the_same_tree_or_none_on_small_texts(text):
    fast, slow = both(text)
    assert fast == slow


def test_the_same_tree_or_none_on_token_level_mutants_of_the_library():
    """Every library file with a token dropped, doubled or swapped with its neighbour (seeded)."""
    rng = random.Random(17)
    for path in sorted(strategies_dir().glob("*.sg")):
        words = path.read_text(encoding="utf-8").replace("(", " ( ").replace(")", " ) ").replace(",", " , ").split(" ")
        for _ in range(40):
            mutant = list(words)
            i = rng.randrange(len(mutant))
            how = rng.randrange(3)
            if how == 0:
                del mutant[i]
            elif how == 1:
                mutant.insert(i, mutant[i])
            elif i + 1 < len(mutant):
                mutant[i], mutant[i + 1] = mutant[i + 1], mutant[i]
            text = " ".join(mutant)
            fast, slow = both(text)
            assert fast == slow, (path.name, text)


def test_its_spans_are_ordinary_spans():
    """Equal to and hashed like spans made by Span(...), and as immutable."""
    import dataclasses

    from stratgraph_cli.diagnostics import Span

    (strategy,) = parse_fast("strategy A() { start s }", "f.sg")
    span = strategy.name.span
    assert span == Span("f.sg", 1, 10, 1, 11) and hash(span) == hash(Span("f.sg", 1, 10, 1, 11))
    assert type(span) is Span and str(span) == "f.sg:1:10"
    with pytest.raises(dataclasses.FrozenInstanceError):
        span.line = 2
