"""Parsing ``.sg`` text to its syntax tree; never raises on bad input.

Text that parses goes through the recursive-descent parser of
:mod:`~stratgraph_cli.lang.fast_parse` alone (lark is not even imported). Text that
does not is handed to :mod:`~stratgraph_cli.lang.recovery`: lark explains each syntax
error in words, and the blocks that do parse are kept.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from stratgraph_cli.diagnostics import Diagnostic
from stratgraph_cli.lang import syntax
from stratgraph_cli.lang.fast_parse import parse_fast
from stratgraph_cli.collector import collector_paused


@dataclass
class ParseResult:
    """The syntax tree of what parsed, the syntax errors, and the strategies that did not parse."""

    source: syntax.SourceFile
    diagnostics: list[Diagnostic] = field(default_factory=list)
    broken_strategies: set[str] = field(default_factory=set)


def normalise_line_ends(text: str) -> str:
    """``text`` with every line end (CRLF, CR alone, LF) written as LF.

    Lines and columns stay those an editor shows, whatever convention the file uses.
    """
    if "\r" not in text:
        return text
    return text.replace("\r\n", "\n").replace("\r", "\n")


def parse_source(text: str, path: str) -> ParseResult:
    """Parse ``text`` (the contents of ``path``, any line ends); never raises on bad input."""
    text = normalise_line_ends(text)
    with collector_paused():  # a large file's tree is many small objects, and no cycles
        items = parse_fast(text, path)
        if items is not None:
            return ParseResult(syntax.SourceFile(path, items))
        from stratgraph_cli.lang.recovery import parse_with_recovery

        items, diagnostics, broken = parse_with_recovery(text, path)
    return ParseResult(syntax.SourceFile(path, items), diagnostics, broken)

