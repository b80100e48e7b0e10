"""The canonical layout of ``.sg`` text (``stratgraph fmt``), keeping every comment.

One statement or constraint per line, four spaces per level, blocks always opened
at the end of their statement and closed on a line of their own, single spaces
around operators, an empty block left out, one blank line between top-level blocks
and at most one where the source had blank lines. Numbers and units are kept as
written, so formatting never changes a value. Comments stay before the line they
preceded or at the end of the line they ended.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

from stratgraph_cli.errors import InputError, LanguageError
from stratgraph_cli.lang import syntax
from stratgraph_cli.lang.lexer import scan
from stratgraph_cli.lang.parser import normalise_line_ends, parse_source

INDENT = "    "


@dataclass
class _Line:
    """A printed line and the source lines it stands for."""

    indent: int
    text: str
    first: int
    last: int
    closing: bool = False
    top_level: bool = False


def scan_comments(text: str) -> list[tuple[int, int, str]]:
    """(line, column, text) of every ``#`` comment (1-based), outside strings."""
    out = []
    for number, line in enumerate(text.splitlines(), start=1):
        if "#" not in line:
            continue
        in_string = False
        for col, c in enumerate(line):
            if c == '"':
                in_string = not in_string
            elif c == "#" and not in_string:
                out.append((number, col + 1, line[col:].rstrip()))
                break
    return out


class _Printer:
    def __init__(self) -> None:
        self.lines: list[_Line] = []

    def add(self, indent: int, text: str, first: int, last: int, **flags) -> None:
        self.lines.append(_Line(indent, text, first, last, **flags))

    # -- values
    @staticmethod
    def quantity(q: syntax.Quantity) -> str:
        return q.number if q.unit is None else f"{q.number} {q.unit}"

    def value(self, v) -> str:
        if isinstance(v, syntax.Quantity):
            return self.quantity(v)
        if isinstance(v, syntax.Vector):
            return "[" + ", ".join(self.quantity(q) for q in v.items) + "]"
        return v.text

    def call(self, c: syntax.Call) -> str:
        args = ", ".join(f"{a.name.text} = {self.value(a.value)}" for a in c.arguments)
        return f"{c.name.text}({args})"

    def bound(self, b) -> str:
        return "inf" if isinstance(b, syntax.Infinity) else self.quantity(b)

    def intervals(self, ivs: syntax.Intervals) -> str:
        return " | ".join(f"[{self.bound(i.lo)}, {self.bound(i.hi)}]" for i in ivs.items)

    def object_ref(self, o: syntax.ObjectRef) -> str:
        text = ".".join(p.text for p in o.parts)
        if o.selection is not None:
            text += "[" + ", ".join(i.lo.number + (f"..{i.hi.number}" if i.hi else "") for i in o.selection) + "]"
        return text

    def region(self, r) -> str:
        if isinstance(r, syntax.NamedRegion):
            return f"{r.subject.text}.{r.name.text}"
        text = self.call(r.call)
        if r.placement is not None:
            frame = "world" if r.placement.is_world else ".".join(p.text for p in r.placement.parts)
            if r.placement.start:
                frame = f"start({frame})"
            text += " at " + " * ".join([frame] + [self.call(p) for p in r.placement.poses])
        return text

    # -- statements
    def constraint(self, c: syntax.Constraint, indent: int) -> None:
        self.add(indent, f"{self.object_ref(c.obj)} in {self.region(c.region)}", c.span.line, c.span.end_line)

    def block(self, head: str, block: syntax.Block | None, indent: int, first: int, keep_empty: bool = False) -> None:
        """``head {`` constraints ``}``; an empty block is left out unless ``keep_empty``."""
        if block is None or (not block.constraints and not keep_empty):
            self.add(indent, head, first, block.span.end_line if block else first)
            return
        if not block.constraints:
            self.add(indent, head + " {}", first, block.span.end_line)
            return
        self.add(indent, head + " {", first, block.span.line)
        for c in block.constraints:
            self.constraint(c, indent + 1)
        self.add(indent, "}", block.span.end_line, block.span.end_line, closing=True)

    def node_decl(self, stmt: syntax.NodeDecl, indent: int) -> None:
        """``kind a, b at [...], c { ... }``: one line, broken only where an item has a block."""
        pending = stmt.kind + " "
        first = stmt.span.line
        closing = False
        for number, item in enumerate(stmt.items):
            sep = ", " if number < len(stmt.items) - 1 else ""
            text = item.name.text + (" at " + self.intervals(item.window) if item.window is not None else "")
            if item.block is not None and item.block.constraints:
                self.add(indent, pending + text + " {", first, item.block.span.line, closing=closing)
                for c in item.block.constraints:
                    self.constraint(c, indent + 1)
                pending, first, closing = "}" + sep, item.block.span.end_line, True
            else:
                pending += text + sep
        self.add(indent, pending.rstrip(), first, stmt.span.end_line, closing=closing)

    def statement(self, stmt, indent: int) -> None:
        if isinstance(stmt, syntax.NodeDecl):
            self.node_decl(stmt, indent)
        elif isinstance(stmt, syntax.NodeConstraints):
            self.block(stmt.name.text, stmt.block, indent, stmt.span.line, keep_empty=True)
        elif isinstance(stmt, syntax.ArcDecl):
            text = f"{stmt.source.text} -> {stmt.target.text}"
            if stmt.intervals is not None:
                text += " " + self.intervals(stmt.intervals)
            if stmt.call is not None:
                text += " : " + self.call(stmt.call)
            self.block(text, stmt.block, indent, stmt.span.line)
            if stmt.block is None or not stmt.block.constraints:
                self.lines[-1].last = stmt.span.end_line
        else:
            text = f"cond {stmt.source.text} -> {stmt.target.text}"
            if stmt.priority is not None:
                text += f" priority {stmt.priority.number}"
            self.block(text + " when", stmt.block, indent, stmt.span.line, keep_empty=True)

    def item(self, item) -> None:
        if isinstance(item, syntax.UseDecl):
            names = ", ".join(n.text for n in item.names)
            self.add(0, f'use {names} from "{item.source.text}"', item.span.line, item.span.end_line, top_level=True)
            return
        params = ", ".join(f"{p.name.text}: {p.type.text}" for p in item.params)
        self.add(0, f"strategy {item.name.text}({params}) {{", item.span.line, item.span.line, top_level=True)
        for stmt in item.statements:
            self.statement(stmt, 1)
        self.add(0, "}", item.span.end_line, item.span.end_line, closing=True)


def _header_last_line(text_lines: list[str], first: int) -> int:
    """The line of the first ``{`` at or after line ``first`` (the end of a strategy header)."""
    for number in range(first, len(text_lines) + 1):
        if "{" in text_lines[number - 1].split("#", 1)[0]:
            return number
    return first


def format_tree(source: syntax.SourceFile, text: str) -> str:
    """Canonical text of a parsed file, with the comments of ``text`` put back."""
    printer = _Printer()
    for item in source.items:
        printer.item(item)
    lines = printer.lines
    src_lines = text.splitlines()
    for line in lines:  # a strategy header ends at its '{'
        if line.top_level and line.text.startswith("strategy "):
            line.last = _header_last_line(src_lines, line.first)
    blank = {n for n, t in enumerate(src_lines, start=1) if not t.strip()}

    owner: dict[int, int] = {}  # source line → the last printed line standing for it
    for index, line in enumerate(lines):
        for number in range(line.first, line.last + 1):
            owner[number] = index
    firsts = [line.first for line in lines]
    trailing: dict[int, list[str]] = {}
    before: dict[int, list[tuple[int, str]]] = {}
    end_comments: list[tuple[int, str]] = []
    for line_no, col, comment in scan_comments(text):
        code_before = src_lines[line_no - 1][: col - 1].strip() != ""
        if code_before and line_no in owner:
            trailing.setdefault(owner[line_no], []).append(comment)
            continue
        # the first printed line that starts after the comment (or on its line, after it)
        following = bisect.bisect_left(firsts, line_no + 1 if code_before else line_no)
        if following == len(lines):
            end_comments.append((line_no, comment))
        else:
            before.setdefault(following, []).append((line_no, comment))

    out: list[str] = []
    previous = 0  # the last source line emitted so far

    def emit(indent: int, body: str, first: int, last: int, allow_blank: bool) -> None:
        nonlocal previous
        gap = any(n in blank for n in range(previous + 1, first))
        if allow_blank and gap and out and out[-1] != "" and not out[-1].endswith("{"):
            out.append("")
        out.append(INDENT * indent + body)
        previous = max(previous, last)

    for index, line in enumerate(lines):
        comments = before.get(index, [])
        if line.top_level and out:
            gap = any(n in blank for n in range(previous + 1, line.first))
            if out[-1] != "" and (line.text.startswith("strategy ") or not out[-1].startswith("use ")
                                  or (gap and not comments)):
                out.append("")
        comment_indent = line.indent + 1 if line.closing else line.indent
        for line_no, comment in comments:
            emit(comment_indent, comment, line_no, line_no, allow_blank=True)
        body = line.text
        if index in trailing:
            body += "  " + "  ".join(trailing[index])
        emit(line.indent, body, line.first, line.last,
             allow_blank=not line.closing and not line.top_level and not comments)
    for line_no, comment in end_comments:
        emit(0, comment, line_no, line_no, allow_blank=True)
    while out and out[-1] == "":
        out.pop()
    return "\n".join(out) + "\n" if out else ""


class FormatRefused(InputError):
    """The formatted text would not mean what the source means; nothing is written (exit 2)."""


def format_source(text: str, path: str = "<string>") -> str:
    """The canonical layout of ``text`` (any line ends; LF out); LanguageError (with
    diagnostics) if it does not parse, :class:`FormatRefused` if the layout would lose
    or change a token or a comment (a formatter bug: the file is left alone)."""
    text = normalise_line_ends(text)
    parsed = parse_source(text, path)
    if parsed.diagnostics:
        raise LanguageError(parsed.diagnostics, f"{path}: cannot format: {len(parsed.diagnostics)} syntax error(s)")
    formatted = format_tree(parsed.source, text)
    _check_same_meaning(text, formatted, path)
    return formatted


def _check_same_meaning(source: str, formatted: str, path: str) -> None:
    """FormatRefused unless both texts have the same tokens (up to empty blocks and a
    strategy's empty parameter list, which the layout adds or leaves out) and the same comments."""
    before, after = meaningful_tokens(source), meaningful_tokens(formatted)
    if before != after:
        index = next((i for i, (a, b) in enumerate(zip(before, after)) if a != b), min(len(before), len(after)))
        token = before[index] if index < len(before) else after[index]
        raise FormatRefused(f"{path}: cannot format: the layout would change the tokens from "
                            f"{token[1]!r} (token {index + 1}); the file is left unchanged")
    if sorted(c for _l, _c, c in scan_comments(source)) != sorted(c for _l, _c, c in scan_comments(formatted)):
        raise FormatRefused(f"{path}: cannot format: the layout would lose or change a comment; "
                            "the file is left unchanged")


def meaningful_tokens(text: str) -> list[tuple[str, str]]:
    """(type, text) of every token of ``text``, without empty ``{}`` pairs, with ``()`` after
    every strategy name that has no parameter list."""
    out: list[tuple[str, str]] = []
    last_two = ("", "")
    for token in scan(text):
        kind = token.type
        if kind == "_RBRACE" and out and out[-1][0] == "_LBRACE":
            out.pop()
        elif kind == "_LBRACE" and last_two[0] == "_STRATEGY":
            out.extend([("_LPAR", "("), ("_RPAR", ")"), (kind, str(token))])
        else:
            out.append((kind, str(token)))
        last_two = (last_two[1], kind)
    return out
