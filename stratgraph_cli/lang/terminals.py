"""The terminals of ``grammar/stratgraph.lark`` that are fixed words: keywords and punctuation.

Shared by the lexer that feeds lark (:mod:`~stratgraph_cli.lang.lexer`), the
recursive-descent parser (:mod:`~stratgraph_cli.lang.fast_parse`) and the formatter.
"""

from __future__ import annotations

#: Reserved words → terminal names.
KEYWORD_TERMINALS = {
    "use": "_USE", "from": "_FROM", "strategy": "_STRATEGY", "start": "_START", "target": "_TARGET",
    "node": "_NODE", "cond": "_COND", "priority": "_PRIORITY", "when": "_WHEN", "in": "_IN", "at": "_AT",
    "world": "WORLD", "inf": "INF",
}
#: Punctuation → terminal names.
PUNCTUATION_TERMINALS = {
    "->": "_ARROW", "..": "_RANGE", "(": "_LPAR", ")": "_RPAR", "{": "_LBRACE", "}": "_RBRACE", "[": "_LBRACKET",
    "]": "_RBRACKET", ",": "_COMMA", ":": "_COLON", ".": "_DOT", "=": "_EQUALS", "|": "_BAR", "*": "_STAR",
}
