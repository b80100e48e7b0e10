"""Tokens and spans for the recursive-descent parser (:mod:`stratgraph_cli.lang.fast_parse`).

The same tokens as :mod:`stratgraph_cli.lang.lexer`: one regular expression, a word
right after a number is a unit, keywords are reserved; positions are 1-based lines and
columns.
"""

from __future__ import annotations

import re

from stratgraph_cli.diagnostics import Span
from stratgraph_cli.lang.terminals import KEYWORD_TERMINALS, PUNCTUATION_TERMINALS

# Leading white space and comments, then one token (group 1-4), the end, or a bad character.
_TOKEN = re.compile(r"""
    (?:[ \t\f\r\n]+|\#[^\n]*)*
    (?:
        ([+-]?[0-9]+(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?)
      | ([A-Za-z_][A-Za-z0-9_]*(?:/[A-Za-z]+)?)
      | ("[^"\n]*")
      | (->|\.\.|[(){}\[\],:.=|*])
      | (\Z)
      | (.)
    )
""", re.VERBOSE | re.DOTALL)
_NUMBER, _WORD, _STRING, _PUNCT, _END = 1, 2, 3, 4, 5

#: A token: (terminal name, text, line, column), 1-based; a token never spans lines.
Token = tuple[str, str, int, int]


def _span_maker():
    """A function equal to ``Span(path, line, col, end_line, end_col)``, three times faster.

    A frozen dataclass's ``__init__`` sets each field through ``object.__setattr__``; on a
    large file that is a third of the parse. The instances made here hold the same
    fields in their ``__dict__`` (equal, hashable, immutable through ``Span``'s own
    ``__setattr__``). Should ``Span`` ever keep its fields elsewhere (slots), ``Span`` itself.
    """
    new = object.__new__

    def make(path: str, line: int, col: int, end_line: int, end_col: int) -> Span:
        span = new(Span)
        fields = span.__dict__
        fields["path"] = path
        fields["line"] = line
        fields["col"] = col
        fields["end_line"] = end_line
        fields["end_col"] = end_col
        return span

    probe = ("p", 1, 2, 3, 4)
    try:
        same = make(*probe) == Span(*probe) and vars(make(*probe)) == vars(Span(*probe))
    except (AttributeError, TypeError):
        same = False
    return make if same else Span


span = _span_maker()  #: ``Span(path, line, col, end_line, end_col)``, fast


def tokens(text: str) -> list[Token] | None:
    """The tokens of ``text`` (LF line ends), ending with ``$END``; None at a bad character."""
    out: list[Token] = []
    append = out.append
    line, line_start, after_number = 1, 0, False
    keywords, punctuation = KEYWORD_TERMINALS, PUNCTUATION_TERMINALS
    for m in _TOKEN.finditer(text):
        group = m.lastindex
        begin = m.start(group)
        skipped = m.start()
        if begin != skipped:
            newline = text.rfind("\n", skipped, begin)
            if newline >= 0:
                line += text.count("\n", skipped, begin)
                line_start = newline + 1
        if group == _WORD:
            value = m.group(group)
            if after_number and value not in keywords:
                kind = "UNIT"
            elif "/" in value:  # 'a/b' is a unit only after a number; alone, '/' is a bad character
                return None
            else:
                kind = keywords.get(value, "NAME")
            after_number = False
        elif group == _PUNCT:
            value = m.group(group)
            kind = punctuation[value]
            after_number = False
        elif group == _NUMBER:
            value = m.group(group)
            kind = "NUMBER"
            after_number = True
        elif group == _STRING:
            value = m.group(group)
            kind = "STRING"
            after_number = False
        elif group == _END:
            append(("$END", "", line, begin - line_start + 1))
            return out
        else:
            return None
        append((kind, value, line, begin - line_start + 1))
    return None  # not reached: the pattern always ends with the end of the text
