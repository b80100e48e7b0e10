"""The formatter: one canonical layout, comments kept, idempotent, meaning unchanged."""

from __future__ import annotations

import pytest

from stratgraph_cli.errors import LanguageError
from stratgraph_cli.lang.compiler import compile_text
from stratgraph_cli.lang.formatter import format_source, scan_comments

from stratgraph_cli.resources import strategies_dir

LIBRARY_FILES = sorted(strategies_dir().glob("*.sg"))


MESSY = '''# header comment
use Cup,Bottle from "objects"   # kb
strategy A(bottle:Bottle,cup : Cup){start s   # the start
target t node a,b at [0s,5 s]|[6 s,inf] {bottle.r in Sphere(r0=0mm,r1=2 m)} , c
  # about the arc
  s->a[0 s,1 s]{ }
  a -> b { bottle.q in Cone(a0=0deg,a1=30 deg,h=1) at cup.opening*Pose(xyz=[0 mm,0 mm,20mm],rpy=[0 deg,0 deg,90 deg]) # trailing
   H1.theta[0..3, 5] in Cube(r=[1 deg, 1 deg, 1 deg, 1 deg, 1 deg]) }


  b->c : X(cup=cup)
  c -> t
  cond a->b priority 2 when {}  # cond
  a { bottle.opening.r in cup.opening
    # inside at end
  }
  # last in block
}
strategy X(cup: Cup) { start s target t s -> t }
# end of file
'''

CANONICAL = '''# header comment
use Cup, Bottle from "objects"  # kb

strategy A(bottle: Bottle, cup: Cup) {
    start s  # the start
    target t
    node a, b at [0 s, 5 s] | [6 s, inf] {
        bottle.r in Sphere(r0 = 0 mm, r1 = 2 m)
    }, c
    # about the arc
    s -> a [0 s, 1 s]
    a -> b {
        bottle.q in Cone(a0 = 0 deg, a1 = 30 deg, h = 1) at cup.opening * Pose(xyz = [0 mm, 0 mm, 20 mm], rpy = [0 deg, 0 deg, 90 deg])  # trailing
        H1.theta[0..3, 5] in Cube(r = [1 deg, 1 deg, 1 deg, 1 deg, 1 deg])
    }

    b -> c : X(cup = cup)
    c -> t
    cond a -> b priority 2 when {}  # cond
    a {
        bottle.opening.r in cup.opening
        # inside at end
    }
    # last in block
}

strategy X(cup: Cup) {
    start s
    target t
    s -> t
}
# end of file
'''


def graphs(text: str):
    return compile_text(text, "t.sg", ).strategies


def test_messy_input_gets_the_canonical_layout():
    assert format_source(MESSY, "t.sg") == CANONICAL


def test_formatting_is_idempotent_and_keeps_every_comment():
    once = format_source(MESSY, "t.sg")
    assert format_source(once, "t.sg") == once
    assert [c for _, _, c in scan_comments(MESSY)] == [c for _, _, c in scan_comments(once)]


@pytest.mark.parametrize("path", LIBRARY_FILES, ids=lambda p: p.name)
def test_library_files_are_canonical_and_round_trip(path):
    text = path.read_text(encoding="utf-8")
    formatted = format_source(text, str(path))
    assert formatted == text  # shipped files are formatted
    assert format_source(formatted, str(path)) == formatted


@pytest.mark.parametrize("path", LIBRARY_FILES, ids=lambda p: p.name)
def test_parse_format_parse_gives_equal_graphs(path):
    text = path.read_text(encoding="utf-8")
    squashed = " ".join(line.split("#", 1)[0] for line in text.splitlines())  # one line, no comments
    before = compile_text(text, str(path)).strategies
    after = compile_text(format_source(squashed, str(path)), str(path)).strategies
    assert before and before == after


def test_numbers_and_units_are_kept_as_written():
    text = "strategy A() {\n    start s\n    target t\n    s -> t [0.50 s, 2000 ms]\n}\n"
    assert format_source(text, "t.sg") == text


def test_blank_lines_collapse_to_one_and_blocks_are_separated():
    text = 'use Cup from "objects"\nstrategy A() { start s\n\n\n\n target t s -> t }\nstrategy B() { start s target t s -> t }'
    assert format_source(text, "t.sg") == ('use Cup from "objects"\n\nstrategy A() {\n    start s\n\n    target t\n'
                                           '    s -> t\n}\n\nstrategy B() {\n    start s\n    target t\n    s -> t\n}\n')


def test_text_that_does_not_parse_is_not_formatted():
    with pytest.raises(LanguageError) as info:
        format_source("strategy A( {", "t.sg")
    assert info.value.diagnostics[0].code == "E001"


def test_comments_in_strings_are_not_comments():
    assert scan_comments('use A from "x#y.sg"  # real\n') == [(1, 22, "# real")]


def test_a_strategy_without_parentheses_is_formatted_with_them():
    from stratgraph_cli.lang.formatter import format_source
    out = format_source("strategy Reach {\n    start s\n    target t\n    s -> t\n}\n", "reach.sg")
    assert out.startswith("strategy Reach() {\n") and format_source(out, "reach.sg") == out
