"""Parsing text with syntax errors: lark's LALR parser, block by block, with panic-mode recovery.

The recursive-descent parser (:mod:`~stratgraph_cli.lang.fast_parse`) takes every
file that parses; a file it turns down comes here. lark (built once per process, with
the lexer of :mod:`~stratgraph_cli.lang.lexer`) parses it again and raises the
exception its messages are made from (:mod:`~stratgraph_cli.lang.syntax_errors`). The
file is then re-parsed block by block (each top-level ``use`` or ``strategy``), so a
syntax error in one strategy does not hide the errors of the others, and within a
block parsing resumes at the next statement.
"""

from __future__ import annotations

import re
from functools import lru_cache

from lark import Lark
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from stratgraph_cli.diagnostics import Diagnostic
from stratgraph_cli.lang.fast_parse import parse_fast
from stratgraph_cli.lang.lark_builder import SyntaxBuilder
from stratgraph_cli.lang.lexer import StrategyLexer, scan
from stratgraph_cli.lang.syntax_errors import syntax_diagnostic
from stratgraph_cli.resources import grammar_path
from stratgraph_cli.collector import collector_paused

_BUILDER = SyntaxBuilder()
_TOP_LEVEL = re.compile(r"(use|strategy)\b")
_STRATEGY_NAME = re.compile(r"strategy\s+([A-Za-z_][A-Za-z0-9_]*)")


@lru_cache(maxsize=1)
def lark_parser() -> Lark:
    """The process-wide lark parser of ``grammar/stratgraph.lark``; parses to syntax items.

    The syntax tree is built during the parse (an inline transformer that sees every
    token), which avoids lark's intermediate tree.
    """
    return Lark(grammar_path().read_text(encoding="utf-8"), parser="lalr", lexer=StrategyLexer,
                propagate_positions=True, keep_all_tokens=True, maybe_placeholders=False,
                transformer=_BUILDER)


def lark_parse(text: str, path: str) -> list:
    """The syntax items of ``text`` as lark parses it; lark's UnexpectedInput if it does not parse."""
    parser = lark_parser()
    _BUILDER.path = path
    return parser.parse(text)


def _parse(text: str, path: str) -> list:
    """The syntax items of ``text``; lark's UnexpectedInput if it does not parse."""
    items = parse_fast(text, path)
    return lark_parse(text, path) if items is None else items


def parse_with_recovery(text: str, path: str) -> tuple[list, list[Diagnostic], set[str]]:
    """(syntax items that parsed, syntax errors, names of the strategies that did not parse) of ``text``.

    ``text`` has LF line ends and is one the recursive-descent parser turned down.
    """
    try:
        return lark_parse(text, path), [], set()
    except UnexpectedInput:
        return _parse_by_blocks(text, path)


def _top_level_chunks(text: str) -> list[tuple[int, int]]:
    """Offsets of the top-level blocks: each starts at ``use``/``strategy``.

    A block starts where the keyword begins a line (so a missing ``}`` is contained),
    or stands at brace depth 0 right after a ``}``, a quoted source or the file start.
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
            j = i - 1
            while j >= 0 and text[j].isspace():
                j -= 1
            before = text[j] if j >= 0 else ""
            if at_line_start or (depth == 0 and before in ("", "}", '"')):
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


def _parse_by_blocks(text: str, path: str) -> tuple[list, list[Diagnostic], set[str]]:
    items: list = []
    diagnostics: list[Diagnostic] = []
    broken: set[str] = set()
    chunks = _top_level_chunks(text)
    for number, (begin, end) in enumerate(chunks):
        chunk = text[begin:end]
        if not chunk.strip():
            continue
        padded = _padding(text, begin) + chunk
        try:
            chunk_items = _parse(padded, path)
        except UnexpectedInput:
            last = number == len(chunks) - 1
            diagnostics.extend(_block_errors(padded, path, text[:end], last))
            match = _STRATEGY_NAME.match(chunk)
            if match:
                broken.add(match.group(1))
            continue
        items.extend(chunk_items)
    if not diagnostics:  # every block parses alone, but not the whole: report the whole
        try:
            _parse(text, path)
        except UnexpectedInput as exc:
            diagnostics.append(syntax_diagnostic(exc, path, text))
    return items, diagnostics, broken


#: Syntax errors reported per top-level block at most (binary input has no end of them).
MAX_ERRORS_PER_BLOCK = 20
#: Tokens that begin a statement in a strategy body; and the tokens after which a
#: name in the body begins one (it ends the statement before).
_STATEMENT_KEYWORDS = frozenset({"_START", "_TARGET", "_NODE", "_COND"})
_STATEMENT_ENDS = frozenset({"_LBRACE", "_RBRACE", "_RBRACKET", "_RPAR", "NAME"})


def _accepts(interactive) -> set[str]:
    """The terminals the parser would take now."""
    return set(interactive.accepts())


def _block_errors(source: str, path: str, text_to_end: str, at_file_end: bool) -> list[Diagnostic]:
    """Every syntax error of one top-level block that does not parse.

    Panic-mode recovery: after an error, tokens are skipped up to the next statement
    of the strategy body (or its closing brace) and parsing resumes from the state
    before the broken statement. A stray character is reported and skipped.
    """
    interactive = lark_parser().parse_interactive(source)

    def allowed():
        state = interactive.parser_state
        return state.parse_conf.states[state.position]

    diagnostics: list[Diagnostic] = []
    checkpoint = None  # the parser between two statements, before the last good one
    skipping = False
    depth = 0
    previous = None
    tokens = scan(source, allowed=allowed)
    with collector_paused():
        while len(diagnostics) < MAX_ERRORS_PER_BLOCK:
            try:
                token = next(tokens)
            except StopIteration:
                break
            except UnexpectedCharacters as exc:
                diagnostics.append(syntax_diagnostic(exc, path, text_to_end, expected=_accepts(interactive)))
                if checkpoint is None:  # not inside a strategy body: nothing to resume
                    return diagnostics
                after = exc.pos_in_stream + 1
                tokens = scan(source, after, exc.line, exc.pos_in_stream - exc.column + 1, allowed=allowed)
                continue
            kind = token.type
            boundary = depth == 1 and (kind in _STATEMENT_KEYWORDS or kind == "_RBRACE"
                                       or (kind == "NAME" and previous in _STATEMENT_ENDS))
            depth += (kind == "_LBRACE") - (kind == "_RBRACE")
            previous = kind
            if skipping:
                if not boundary:
                    continue
                interactive = checkpoint.copy(deepcopy_values=False)
                skipping = False
            candidate = interactive.copy(deepcopy_values=False) if boundary and kind != "_RBRACE" else None
            try:
                interactive.feed_token(token)
            except UnexpectedToken as exc:
                diagnostics.append(syntax_diagnostic(exc, path, text_to_end, expected=_accepts(interactive)))
                if checkpoint is None:  # before the first statement: nothing to resume from
                    return diagnostics
                skipping = True
                if not boundary:
                    continue
                # the statement before was cut short: this token may still begin the next one
                interactive = checkpoint.copy(deepcopy_values=False)
                candidate = interactive.copy(deepcopy_values=False) if kind != "_RBRACE" else None
                try:
                    interactive.feed_token(token)
                except UnexpectedToken:
                    continue
                skipping = False
            if candidate is not None:
                checkpoint = candidate
        if not skipping and len(diagnostics) < MAX_ERRORS_PER_BLOCK:
            try:
                interactive.feed_eof()
            except UnexpectedInput as exc:
                diagnostics.append(syntax_diagnostic(exc, path, text_to_end, at_file_end,
                                                     expected=_accepts(interactive)))
    return diagnostics
