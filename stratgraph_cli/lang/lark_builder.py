"""lark callbacks that build the syntax tree of :mod:`stratgraph_cli.lang.syntax` while lark parses.

lark parses only text that the recursive-descent parser (:mod:`~stratgraph_cli.lang.fast_parse`)
turns down, to explain its syntax errors and to recover the blocks that do parse; the
two build equal trees (a test compares them).
"""

from __future__ import annotations

from dataclasses import dataclass

from lark import Token, Transformer

from stratgraph_cli.diagnostics import Span
from stratgraph_cli.lang.syntax import (
    Argument, ArcDecl, Block, Call, CondArcDecl, Constraint, FrameExpr, Index, Infinity, Interval, Intervals, Name,
    NamedRegion, NodeConstraints, NodeDecl, NodeItem, ObjectRef, Param, Quantity, ShapedRegion, StrategyDecl, UseDecl,
    Vector)


@dataclass(slots=True)
class _FrameName:
    parts: list[Name]
    end: Token
    start: bool = False


@dataclass(slots=True)
class _Selection:
    indices: list[Index]
    end: Token  # the closing ']'


class SyntaxBuilder(Transformer):
    """lark callbacks (one per rule) that build the syntax dataclasses while parsing.

    Used as the parser's inline transformer with ``keep_all_tokens=True``: every
    callback receives all tokens of its rule, punctuation included, so spans cover
    the full text of a construct (a block from its ``{`` to its ``}``).
    """

    def __init__(self, path: str = "<string>") -> None:
        super().__init__(visit_tokens=False)
        self.path = path  # set before each parse: spans name this file

    # -- spans
    def span(self, first, last) -> Span:
        """From the start of ``first`` to the end of ``last`` (tokens or syntax nodes)."""
        if type(first) is Token:
            line, col = first.line, first.column
        else:
            line, col = first.span.line, first.span.col
        if type(last) is Token:
            return Span(self.path, line, col, last.end_line, last.end_column)
        b = last.span
        return Span(self.path, line, col, b.end_line, b.end_col)

    def tok(self, t: Token) -> Name:
        return Name(str(t), Span(self.path, t.line, t.column, t.end_line, t.end_column))

    # -- rules
    def start(self, c):
        return list(c)

    def use_decl(self, c):
        string = c[3]
        return UseDecl(c[1], Name(str(string)[1:-1], self.span(string, string)), self.span(c[0], string))

    def name_list(self, c):
        return [self.tok(t) for t in c if t.type == "NAME"]

    def strategy(self, c):
        params = [x for x in c if isinstance(x, Param)]
        statements = [x for x in c[2:] if not isinstance(x, (Token, Param))]
        return StrategyDecl(self.tok(c[1]), params, statements, self.span(c[0], c[-1]))

    def param(self, c):
        return Param(self.tok(c[0]), self.tok(c[2]), self.span(c[0], c[2]))

    def _node_decl(self, kind, c):
        return NodeDecl(kind, [x for x in c[1:] if isinstance(x, NodeItem)], self.span(c[0], c[-1]))

    def start_decl(self, c):
        return self._node_decl("start", c)

    def target_decl(self, c):
        return self._node_decl("target", c)

    def node_decl(self, c):
        return self._node_decl("node", c)

    def node_item(self, c):
        window = next((x for x in c[1:] if isinstance(x, Intervals)), None)
        block = next((x for x in c[1:] if isinstance(x, Block)), None)
        return NodeItem(self.tok(c[0]), window, block, self.span(c[0], c[-1]))

    def window(self, c):
        return c[1]

    def node_constraints(self, c):
        return NodeConstraints(self.tok(c[0]), c[1], self.span(c[0], c[1]))

    def arc(self, c):
        intervals = next((x for x in c[3:] if isinstance(x, Intervals)), None)
        call = next((x for x in c[3:] if isinstance(x, Call)), None)
        block = next((x for x in c[3:] if isinstance(x, Block)), None)
        return ArcDecl(self.tok(c[0]), self.tok(c[2]), intervals, block, call, self.span(c[0], c[-1]))

    def call_label(self, c):
        return c[1]

    def cond_arc(self, c):
        priority = None
        if c[4].type == "_PRIORITY":
            t = c[5]
            priority = Quantity(str(t), None, self.span(t, t))
        return CondArcDecl(self.tok(c[1]), self.tok(c[3]), priority, c[-1], self.span(c[0], c[-1]))

    def intervals(self, c):
        items = [x for x in c if isinstance(x, Interval)]
        return Intervals(items, self.span(items[0], items[-1]))

    def interval(self, c):
        return Interval(self.bound(c[1]), self.bound(c[3]), self.span(c[0], c[-1]))

    def bound(self, x):
        if isinstance(x, Token):  # INF
            return Infinity(self.span(x, x))
        return x

    def block(self, c):
        return Block([x for x in c if isinstance(x, Constraint)], self.span(c[0], c[-1]))

    def constraint(self, c):
        return Constraint(c[0], c[2], self.span(c[0], c[2]))

    def constrained_object(self, c):
        parts = [self.tok(t) for t in c if isinstance(t, Token) and t.type == "NAME"]
        if isinstance(c[-1], _Selection):
            return ObjectRef(parts, c[-1].indices, self.span(c[0], c[-1].end))
        return ObjectRef(parts, None, self.span(c[0], c[-1]))

    def selection(self, c):
        return _Selection([x for x in c if isinstance(x, Index)], c[-1])

    def index(self, c):
        lo = Quantity(str(c[0]), None, self.span(c[0], c[0]))
        hi = Quantity(str(c[2]), None, self.span(c[2], c[2])) if len(c) > 1 else None
        return Index(lo, hi, self.span(c[0], c[-1]))

    def shaped_region(self, c):
        placement = c[1] if len(c) > 1 else None
        return ShapedRegion(c[0], placement, self.span(c[0], c[-1]))

    def named_region(self, c):
        return NamedRegion(self.tok(c[0]), self.tok(c[2]), self.span(c[0], c[2]))

    def placement(self, c):
        frame = c[1]
        poses = [x for x in c[2:] if isinstance(x, Call)]
        return FrameExpr(frame.parts, poses, self.span(c[0], c[-1] if poses else frame.end), frame.start)

    def world_frame(self, c):
        return _FrameName([], c[0])

    def object_frame(self, c):
        return _FrameName([self.tok(t) for t in c if t.type == "NAME"], c[-1])

    def start_frame(self, c):
        return _FrameName([self.tok(t) for t in c if t.type == "NAME"], c[-1], True)

    def call(self, c):
        arguments = [x for x in c if isinstance(x, Argument)]
        return Call(self.tok(c[0]), arguments, self.span(c[0], c[-1]))

    def argument(self, c):
        return Argument(self.tok(c[0]), c[2])

    def name_value(self, c):
        return self.tok(c[0])

    def vector(self, c):
        return Vector([x for x in c if isinstance(x, Quantity)], self.span(c[0], c[-1]))

    def quantity(self, c):
        number = c[0]
        if len(c) == 1:
            return Quantity(str(number), None, self.span(number, number))
        unit = c[1]
        return Quantity(str(number), str(unit), self.span(number, unit), self.span(unit, unit))
