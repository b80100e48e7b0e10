"""A fast lexer for the strategy grammar, plugged into lark's LALR parser.

It produces exactly the terminals of ``grammar/stratgraph.lark`` (one compiled
regular expression, no per-state lexers), which makes parsing large files several
times faster than lark's contextual lexer. The only context it needs: a word right
after a number is a unit (``5 mm``, ``100 mm/s``), and keywords are reserved words.
"""

from __future__ import annotations

import re

from lark.exceptions import UnexpectedCharacters
from lark.lexer import Lexer, Token

from stratgraph_cli.lang.terminals import KEYWORD_TERMINALS, PUNCTUATION_TERMINALS

_SCANNER = re.compile(r"""
    (?P<skip>(?:[ \t\f\r\n]+|\#[^\n]*)+)
  | (?P<number>[+-]?[0-9]+(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?)
  | (?P<word>[A-Za-z_][A-Za-z0-9_]*(?:/[A-Za-z]+)?)
  | (?P<string>"[^"\n]*")
  | (?P<punct>->|\.\.|[(){}\[\],:.=|*])
""", re.VERBOSE)
_new_token = Token._future_new


def scan(text: str, pos: int = 0, line: int = 1, line_start: int = 0, allowed=frozenset):
    """Tokens of ``text`` from offset ``pos`` (on ``line``, which starts at ``line_start``).

    Raises lark's UnexpectedCharacters at a character no token starts with, naming the
    terminals ``allowed()`` returns then; scanning can resume after it with the
    position the error carries.
    """
    match = _SCANNER.match
    end = len(text)
    after_number = False
    while pos < end:
        m = match(text, pos)
        if m is None:
            raise UnexpectedCharacters(text, pos, line, pos - line_start + 1, allowed=set(allowed()))
        kind = m.lastgroup
        value = m.group()
        stop = m.end()
        if kind == "skip":
            newlines = value.count("\n")
            if newlines:
                line += newlines
                line_start = pos + value.rindex("\n") + 1
            pos = stop
            continue
        if kind == "word":
            slash = value.find("/")
            if after_number and value not in KEYWORD_TERMINALS:
                type_ = "UNIT"
            elif slash >= 0:  # 'a/b' is a unit only after a number: give the word alone
                value, stop = value[:slash], pos + slash
                type_ = KEYWORD_TERMINALS.get(value, "NAME")
            else:
                type_ = KEYWORD_TERMINALS.get(value, "NAME")
        elif kind == "number":
            type_ = "NUMBER"
        elif kind == "string":
            type_ = "STRING"
        else:
            type_ = PUNCTUATION_TERMINALS[value]
        column = pos - line_start + 1
        yield _new_token(type_, value, pos, line, column, line, column + (stop - pos), stop)
        after_number = kind == "number"
        pos = stop


class StrategyLexer(Lexer):
    """Tokens of ``.sg`` text for lark (``lexer=StrategyLexer``)."""

    __future_interface__ = 1

    def __init__(self, lexer_conf) -> None:
        self.terminals = {t.name for t in lexer_conf.terminals}

    def lex(self, lexer_state, parser_state):
        text = getattr(lexer_state.text, "text", lexer_state.text)
        def allowed():
            return parser_state.parse_conf.states[parser_state.position] if parser_state else ()

        return scan(text, allowed=allowed)
