"""The highlighters' words are the grammar's: every keyword terminal lark parses with,
every unit the compiler converts, every region kind of Table I."""

from lark.lexer import PatternStr

from stratgraph_cli.highlight import vocabulary
from stratgraph_cli.lang.lexer import KEYWORD_TERMINALS
from stratgraph_cli.lang.recovery import lark_parser
from stratgraph_cli.model.units import UNITS


def test_keywords_are_the_word_terminals_lark_parses_with():
    words = {t.pattern.value for t in lark_parser().terminals
             if isinstance(t.pattern, PatternStr) and t.pattern.value.isalpha()}
    assert words and set(vocabulary.keywords()) == words


def test_keywords_are_the_reserved_words_of_the_fast_lexer():
    assert set(vocabulary.keywords()) == set(KEYWORD_TERMINALS)


def test_every_compiler_unit_is_highlighted_longest_first():
    assert set(vocabulary.units()) == set(UNITS)
    order = vocabulary.units()
    assert order.index("mm/s") < order.index("mm")
