"""Syntax errors in words: lark's exceptions → diagnostics that name what was expected.

lark reports terminal names (``_RPAR``, ``NAME``); users read "expected ')'" or
"expected a unit such as mm, s or deg". Every terminal of the grammar has an entry
here (a test checks it).
"""

from __future__ import annotations

from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from stratgraph_cli.diagnostics import Diagnostic, Span, error
from stratgraph_cli.lang.codes import SYNTAX_EOF, SYNTAX_TOKEN, SYNTAX_CHARACTER

#: terminal name → (words, rank): lower ranks are listed first.
TERMINAL_WORDS: dict[str, tuple[str, int]] = {
    "UNIT": ("a unit such as mm, s or deg", 0),
    "NAME": ("a name", 1),
    "NUMBER": ("a number", 2),
    "STRING": ('a quoted source such as "objects"', 3),
    "INF": ("'inf'", 4),
    "WORLD": ("'world'", 4),
    "_USE": ("'use'", 5),
    "_STRATEGY": ("'strategy'", 5),
    "_FROM": ("'from'", 5),
    "_START": ("'start'", 6),
    "_TARGET": ("'target'", 6),
    "_NODE": ("'node'", 6),
    "_COND": ("'cond'", 6),
    "_PRIORITY": ("'priority'", 6),
    "_WHEN": ("'when'", 6),
    "_IN": ("'in'", 6),
    "_AT": ("'at'", 6),
    "_ARROW": ("'->'", 7),
    "_RANGE": ("'..'", 7),
    "_LPAR": ("'('", 8),
    "_RPAR": ("')'", 8),
    "_LBRACE": ("'{'", 8),
    "_RBRACE": ("'}'", 8),
    "_LBRACKET": ("'['", 8),
    "_RBRACKET": ("']'", 8),
    "_COMMA": ("','", 8),
    "_COLON": ("':'", 8),
    "_DOT": ("'.'", 8),
    "_EQUALS": ("'='", 8),
    "_BAR": ("'|'", 8),
    "_STAR": ("'*'", 8),
    "COMMENT": ("a comment", 9),
    "WHITESPACE": ("white space", 9),
    "$END": ("the end of the file", 10),
}

_STATEMENT_STARTS = {"_START", "_TARGET", "_NODE", "_COND"}
_TOP_LEVEL_STARTS = {"_USE", "_STRATEGY"}


def expected_words(expected: set[str] | frozenset[str]) -> str:
    """'a name, ')' or ','' for a set of terminal names (grouping statement keywords)."""
    names = set(expected)
    words: list[tuple[int, str]] = []
    if _STATEMENT_STARTS <= names:
        names -= _STATEMENT_STARTS | {"NAME"}
        words.append((1, "a statement (start, target, node, cond or an arc such as a -> b)"))
    if _TOP_LEVEL_STARTS <= names:
        names -= _TOP_LEVEL_STARTS
        words.append((5, "'use' or 'strategy'"))
    for name in names:
        text, rank = TERMINAL_WORDS.get(name, (None, 11))
        if text is None:  # not a terminal of this grammar: say nothing misleading
            continue
        words.append((rank, text))
    words.sort()
    texts = [w for _, w in words]
    if len(texts) > 6:
        texts = texts[:5] + ["..."]
    if not texts:
        return "something else"
    if len(texts) == 1:
        return texts[0]
    return ", ".join(texts[:-1]) + " or " + texts[-1]


def _token_words(token) -> str:
    kind = token.type
    text = str(token)
    if kind == "$END":
        return "end of file"
    if kind == "NAME":
        return f"name '{text}'"
    if kind == "NUMBER":
        return f"number '{text}'"
    if kind == "UNIT":
        return f"'{text}'"
    if kind == "STRING":
        return f"string {text}"
    if kind.startswith("_") and text.isalpha():
        return f"keyword '{text}'"
    return f"'{text}'"


def _end_position(text: str) -> tuple[int, int]:
    """Line and column just after the last non-blank character of ``text``."""
    stripped = text.rstrip()
    line = stripped.count("\n") + 1
    col = len(stripped) - (stripped.rfind("\n") + 1) + 1
    return line, col


def _expected(exc: UnexpectedInput) -> set[str]:
    """The terminals that could follow: exactly (lark's interactive parser) when known."""
    interactive = getattr(exc, "interactive_parser", None)
    if interactive is not None:
        return set(interactive.accepts())
    return set(getattr(exc, "expected", None) or getattr(exc, "allowed", None) or ())


def syntax_diagnostic(exc: UnexpectedInput, path: str, text: str, at_file_end: bool = True,
                      expected: set[str] | None = None) -> Diagnostic:
    """One diagnostic for a lark parse error, positioned at the offending text.

    ``text`` is the source up to the end of the block that was parsed; ``expected``
    the terminals that could have followed, when the caller knows them exactly.
    """
    if expected is not None:
        words = expected_words(expected)
    else:
        words = expected_words(_expected(exc))
    if isinstance(exc, UnexpectedToken) and exc.token.type != "$END":
        tok = exc.token
        span = Span(path, tok.line, tok.column, tok.end_line, tok.end_column)
        return error(SYNTAX_TOKEN, f"unexpected {_token_words(tok)}; expected {words}",
                     span)
    if isinstance(exc, UnexpectedCharacters):
        char = exc.char or "?"
        shown = repr(char)[1:-1] if not char.isprintable() or char == "'" else char
        span = Span(path, exc.line, exc.column, exc.line, exc.column + 1)
        return error(SYNTAX_CHARACTER, f"unexpected character '{shown}'; expected {words}", span)
    # end of input (of the file, or of a block cut short before the next top-level block)
    line, col = _end_position(text)
    where = "end of file" if at_file_end else "end of block (before the next 'use' or 'strategy')"
    return error(SYNTAX_EOF, f"unexpected {where}; expected {words}",
                 Span(path, line, col, line, col + 1))
