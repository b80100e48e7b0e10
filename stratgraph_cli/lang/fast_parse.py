"""A hand-written recursive-descent parser of ``grammar/stratgraph.lark``, for text that parses.

It reads the same tokens as :mod:`stratgraph_cli.lang.lexer` (one regular expression,
a word right after a number is a unit, keywords are reserved) and builds the same
syntax tree (:mod:`stratgraph_cli.lang.syntax`) with the same spans as lark's LALR
parser with :class:`~stratgraph_cli.lang.lark_builder.SyntaxBuilder`, several times
faster and without importing lark. It accepts exactly the grammar's language: at the
first token the grammar does not allow (or a character no token starts with) it
returns None, and the caller parses with lark, whose exception the error messages are
made from. Tests compare the two trees on the library, the bad corpus and generated
and mutated files.
"""

from __future__ import annotations

from stratgraph_cli.diagnostics import Span
from stratgraph_cli.lang.fast_tokens import Token, span, tokens
from stratgraph_cli.lang.syntax import (
    Argument, ArcDecl, Block, Call, CondArcDecl, Constraint, FrameExpr, Index, Infinity, Interval, Intervals, Name,
    NamedRegion, NodeConstraints, NodeDecl, NodeItem, ObjectRef, Param, Quantity, ShapedRegion, StrategyDecl, UseDecl,
    Vector)

class _NoParse(Exception):
    """The text is not in the grammar's language (lark explains why)."""


def parse_fast(text: str, path: str) -> list | None:
    """The syntax items (``use`` and ``strategy``) of ``text`` (LF line ends), or None if it does not parse."""
    found = tokens(text)
    if found is None:
        return None
    try:
        return _Parser(found, path).items()
    except (_NoParse, IndexError):  # IndexError: a rule looked past ``$END``
        return None


class _Parser:
    """Recursive descent over a token list; each method parses one rule of the grammar."""

    __slots__ = ("tokens", "i", "path")

    def __init__(self, found: list[Token], path: str) -> None:
        self.tokens = found
        self.i = 0
        self.path = path

    # -- tokens and spans
    def expect(self, kind: str) -> Token:
        t = self.tokens[self.i]
        if t[0] != kind:
            raise _NoParse
        self.i += 1
        return t

    def peek(self) -> str:
        return self.tokens[self.i][0]

    def name(self, t: Token) -> Name:
        return Name(t[1], span(self.path, t[2], t[3], t[2], t[3] + len(t[1])))

    def token_span(self, first: Token, last: Token) -> Span:
        return span(self.path, first[2], first[3], last[2], last[3] + len(last[1]))

    def token_to(self, first: Token, last) -> Span:
        """From the start of token ``first`` to the end of syntax node ``last``."""
        b = last.span
        return span(self.path, first[2], first[3], b.end_line, b.end_col)

    def node_to(self, first, last) -> Span:
        a, b = first.span, last.span
        return span(self.path, a.line, a.col, b.end_line, b.end_col)

    # -- top level
    def items(self) -> list:
        out: list = []
        while True:
            kind = self.peek()
            if kind == "_STRATEGY":
                out.append(self.strategy())
            elif kind == "_USE":
                out.append(self.use_decl())
            elif kind == "$END":
                return out
            else:
                raise _NoParse

    def use_decl(self) -> UseDecl:
        first = self.expect("_USE")
        names = [self.name(self.expect("NAME"))]
        while self.peek() == "_COMMA":
            self.i += 1
            names.append(self.name(self.expect("NAME")))
        self.expect("_FROM")
        string = self.expect("STRING")
        return UseDecl(names, Name(string[1][1:-1], self.token_span(string, string)), self.token_span(first, string))

    def strategy(self) -> StrategyDecl:
        first = self.expect("_STRATEGY")
        name = self.name(self.expect("NAME"))
        params: list[Param] = []
        if self.peek() == "_LPAR":
            self.i += 1
            if self.peek() == "NAME":
                params.append(self.param())
                while self.peek() == "_COMMA":
                    self.i += 1
                    params.append(self.param())
            self.expect("_RPAR")
        self.expect("_LBRACE")
        statements: list = []
        append = statements.append
        found = self.tokens
        while True:
            kind = found[self.i][0]
            if kind == "NAME":
                after = found[self.i + 1][0]
                if after == "_ARROW":
                    append(self.arc())
                elif after == "_LBRACE":
                    t = found[self.i]
                    self.i += 1
                    block = self.block()
                    append(NodeConstraints(self.name(t), block, self.token_to(t, block)))
                else:
                    raise _NoParse
            elif kind == "_NODE":
                keyword = found[self.i]
                self.i += 1
                items = [self.node_item()]
                while found[self.i][0] == "_COMMA":
                    self.i += 1
                    items.append(self.node_item())
                append(NodeDecl("node", items, self.token_to(keyword, items[-1])))
            elif kind == "_START" or kind == "_TARGET":
                keyword = found[self.i]
                self.i += 1
                item = self.node_item()
                append(NodeDecl("start" if kind == "_START" else "target", [item], self.token_to(keyword, item)))
            elif kind == "_COND":
                append(self.cond_arc())
            elif kind == "_RBRACE":
                last = found[self.i]
                self.i += 1
                return StrategyDecl(name, params, statements, self.token_span(first, last))
            else:
                raise _NoParse

    def param(self) -> Param:
        a = self.expect("NAME")
        self.expect("_COLON")
        b = self.expect("NAME")
        return Param(self.name(a), self.name(b), self.token_span(a, b))

    # -- statements
    def node_item(self) -> NodeItem:
        t = self.expect("NAME")
        name = self.name(t)
        window = block = None
        if self.peek() == "_AT":
            self.i += 1
            window = self.intervals()
        if self.peek() == "_LBRACE":
            block = self.block()
        last = block or window
        return NodeItem(name, window, block, self.token_to(t, last) if last else name.span)

    def arc(self) -> ArcDecl:
        found = self.tokens
        a = found[self.i]
        b = found[self.i + 2]
        if b[0] != "NAME":
            raise _NoParse
        self.i += 3
        source, target = self.name(a), self.name(b)
        intervals = call = block = None
        last = target
        kind = found[self.i][0]
        if kind == "_LBRACKET":
            intervals = last = self.intervals()
            kind = found[self.i][0]
        if kind == "_COLON":
            self.i += 1
            call = last = self.call()
            kind = found[self.i][0]
        if kind == "_LBRACE":
            block = last = self.block()
        return ArcDecl(source, target, intervals, block, call, self.token_to(a, last))

    def cond_arc(self) -> CondArcDecl:
        first = self.expect("_COND")
        source = self.name(self.expect("NAME"))
        self.expect("_ARROW")
        target = self.name(self.expect("NAME"))
        priority = None
        if self.peek() == "_PRIORITY":
            self.i += 1
            t = self.expect("NUMBER")
            priority = Quantity(t[1], None, self.token_span(t, t))
        self.expect("_WHEN")
        block = self.block()
        return CondArcDecl(source, target, priority, block, self.token_to(first, block))

    # -- intervals
    def intervals(self) -> Intervals:
        items = [self.interval()]
        while self.peek() == "_BAR":
            self.i += 1
            items.append(self.interval())
        return Intervals(items, items[0].span if len(items) == 1 else self.node_to(items[0], items[-1]))

    def interval(self) -> Interval:
        first = self.expect("_LBRACKET")
        lo = self.bound()
        self.expect("_COMMA")
        hi = self.bound()
        last = self.expect("_RBRACKET")
        return Interval(lo, hi, self.token_span(first, last))

    def bound(self) -> Quantity | Infinity:
        t = self.tokens[self.i]
        if t[0] == "INF":
            self.i += 1
            return Infinity(self.token_span(t, t))
        return self.quantity()

    def quantity(self) -> Quantity:
        found = self.tokens
        number = found[self.i]
        if number[0] != "NUMBER":
            raise _NoParse
        unit = found[self.i + 1]
        if unit[0] != "UNIT":
            self.i += 1
            return Quantity(number[1], None, self.token_span(number, number))
        self.i += 2
        return Quantity(number[1], unit[1], self.token_span(number, unit), self.token_span(unit, unit))

    # -- constraints
    def block(self) -> Block:
        first = self.expect("_LBRACE")
        constraints: list[Constraint] = []
        while self.peek() == "NAME":
            obj = self.constrained_object()
            self.expect("_IN")
            region = self.region()
            constraints.append(Constraint(obj, region, self.node_to(obj, region)))
        last = self.expect("_RBRACE")
        return Block(constraints, self.token_span(first, last))

    def constrained_object(self) -> ObjectRef:
        first = last = self.expect("NAME")
        parts = [self.name(first)]
        while self.peek() == "_DOT":
            self.i += 1
            last = self.expect("NAME")
            parts.append(self.name(last))
        selection = None
        if self.peek() == "_LBRACKET":
            self.i += 1
            selection = [self.index()]
            while self.peek() == "_COMMA":
                self.i += 1
                selection.append(self.index())
            last = self.expect("_RBRACKET")
        return ObjectRef(parts, selection, self.token_span(first, last))

    def index(self) -> Index:
        first = last = self.expect("NUMBER")
        lo = Quantity(first[1], None, self.token_span(first, first))
        hi = None
        if self.peek() == "_RANGE":
            self.i += 1
            last = self.expect("NUMBER")
            hi = Quantity(last[1], None, self.token_span(last, last))
        return Index(lo, hi, self.token_span(first, last))

    def region(self) -> ShapedRegion | NamedRegion:
        found = self.tokens
        after = found[self.i + 1][0]
        if after == "_DOT":
            subject = self.expect("NAME")
            self.i += 1
            name = self.expect("NAME")
            return NamedRegion(self.name(subject), self.name(name), self.token_span(subject, name))
        call = self.call()
        placement = None
        if self.peek() == "_AT":
            placement = self.placement()
        return ShapedRegion(call, placement, self.node_to(call, placement or call))

    def placement(self) -> FrameExpr:
        first = self.expect("_AT")
        t = self.tokens[self.i]
        start = t[0] == "_START"
        if t[0] == "WORLD":
            self.i += 1
            parts, end = [], t
        elif start:
            self.i += 1
            self.expect("_LPAR")
            parts = [self.name(self.expect("NAME"))]
            if self.peek() == "_DOT":
                self.i += 1
                parts.append(self.name(self.expect("NAME")))
            end = self.expect("_RPAR")
        else:
            end = self.expect("NAME")
            parts = [self.name(end)]
            if self.peek() == "_DOT":
                self.i += 1
                end = self.expect("NAME")
                parts.append(self.name(end))
        poses: list[Call] = []
        while self.peek() == "_STAR":
            self.i += 1
            poses.append(self.call())
        span = self.token_to(first, poses[-1]) if poses else self.token_span(first, end)
        return FrameExpr(parts, poses, span, start)

    def call(self) -> Call:
        first = self.expect("NAME")
        self.expect("_LPAR")
        arguments: list[Argument] = []
        if self.peek() == "NAME":
            arguments.append(self.argument())
            while self.peek() == "_COMMA":
                self.i += 1
                arguments.append(self.argument())
        last = self.expect("_RPAR")
        return Call(self.name(first), arguments, self.token_span(first, last))

    def argument(self) -> Argument:
        name = self.name(self.expect("NAME"))
        self.expect("_EQUALS")
        t = self.tokens[self.i]
        if t[0] == "NAME":
            self.i += 1
            return Argument(name, self.name(t))
        if t[0] == "_LBRACKET":
            return Argument(name, self.vector())
        return Argument(name, self.quantity())

    def vector(self) -> Vector:
        first = self.expect("_LBRACKET")
        items: list[Quantity] = []
        if self.peek() == "NUMBER":
            items.append(self.quantity())
            while self.peek() == "_COMMA":
                self.i += 1
                items.append(self.quantity())
        last = self.expect("_RBRACKET")
        return Vector(items, self.token_span(first, last))
