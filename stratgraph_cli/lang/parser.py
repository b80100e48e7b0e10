"""Parsing ``.sg`` text with lark (LALR, contextual lexer), with error recovery.

The lark parser is built once per process. A file that does not parse is re-parsed
block by block (each top-level ``use`` or ``strategy``), so a syntax error in one
strategy does not hide the errors of the others. Syntax errors are explained in
words (see :mod:`stratgraph_cli.lang.syntax_errors`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import lru_cache

from lark import Lark
from lark.exceptions import UnexpectedInput

from stratgraph_cli.diagnostics import Diagnostic
from stratgraph_cli.lang import syntax
from stratgraph_cli.lang.syntax_errors import syntax_diagnostic
from stratgraph_cli.resources import grammar_path


@lru_cache(maxsize=1)
def lark_parser() -> Lark:
    """The process-wide lark parser of ``grammar/stratgraph.lark``."""
    return Lark(grammar_path().read_text(encoding="utf-8"), parser="lalr", lexer="contextual",
                propagate_positions=True, maybe_placeholders=True)


@dataclass
class ParseResult:
    """The syntax tree of what parsed, the syntax errors, and the strategies that did not parse."""

    source: syntax.SourceFile
    diagnostics: list[Diagnostic] = field(default_factory=list)
    broken_strategies: set[str] = field(default_factory=set)


_TOP_LEVEL = re.compile(r"(use|strategy)\b")
_STRATEGY_NAME = re.compile(r"strategy\s+([A-Za-z_][A-Za-z0-9_]*)")


def parse_source(text: str, path: str) -> ParseResult:
    """Parse ``text`` (the contents of ``path``); never raises on bad input."""
    parser = lark_parser()
    try:
        tree = parser.parse(text)
    except UnexpectedInput:
        return _parse_by_blocks(text, path)
    items, diagnostics = syntax.build_source(tree, path)
    return ParseResult(syntax.SourceFile(path, items), diagnostics)


def _top_level_chunks(text: str) -> list[tuple[int, int]]:
    """Offsets of the top-level blocks: each starts at ``use``/``strategy``.

    A block starts where the keyword stands at brace depth 0 outside comments and
    strings, or at the beginning of a line (so a missing ``}`` is contained).
    """
    starts: list[int] = []
    depth = 0
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c == "#":
            j = text.find("\n", i)
            i = n if j < 0 else j
            continue
        if c == '"':
            j = i + 1
            while j < n and text[j] not in '"\n':
                j += 1
            i = j + 1
            continue
        if c == "{":
            depth += 1
        elif c == "}":
            depth = max(depth - 1, 0)
        elif c in "us" and _TOP_LEVEL.match(text, i):
            at_line_start = i == 0 or text[i - 1] == "\n"
            after_word = i > 0 and (text[i - 1].isalnum() or text[i - 1] == "_")
            if at_line_start or (depth == 0 and not after_word):
                starts.append(i)
                depth = 0
        i += 1
    if not starts or starts[0] != 0:
        starts.insert(0, 0)
    bounds = starts[1:] + [n]
    return list(zip(starts, bounds))


def _padding(text: str, offset: int) -> str:
    """Whitespace that puts a chunk starting at ``offset`` at its true line and column."""
    line_start = text.rfind("\n", 0, offset) + 1
    return "\n" * text.count("\n", 0, offset) + " " * (offset - line_start)


def _parse_by_blocks(text: str, path: str) -> ParseResult:
    parser = lark_parser()
    result = ParseResult(syntax.SourceFile(path))
    chunks = _top_level_chunks(text)
    for number, (begin, end) in enumerate(chunks):
        chunk = text[begin:end]
        if not chunk.strip():
            continue
        try:
            tree = parser.parse(_padding(text, begin) + chunk)
        except UnexpectedInput as exc:
            last = number == len(chunks) - 1
            result.diagnostics.append(syntax_diagnostic(exc, path, text[:end], at_file_end=last))
            match = _STRATEGY_NAME.match(chunk)
            if match:
                result.broken_strategies.add(match.group(1))
            continue
        items, diagnostics = syntax.build_source(tree, path)
        result.source.items.extend(items)
        result.diagnostics.extend(diagnostics)
    return result
