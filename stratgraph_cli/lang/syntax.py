"""The syntax tree of a ``.sg`` file: what was written, with spans, before resolution.

Built while lark parses, by :class:`SyntaxBuilder` (no intermediate lark tree); read
by the resolver (which turns it into StrategyGraphs) and by the formatter (which
prints it canonically).
Numbers keep their source text so formatting never changes a value.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from lark import Token, Transformer

from stratgraph_cli.diagnostics import Span


@dataclass(slots=True)
class Name:
    text: str
    span: Span


@dataclass(slots=True)
class Quantity:
    """``NUMBER UNIT?``: the number's source text and the unit as written (None: none)."""

    number: str
    unit: str | None
    span: Span
    unit_span: Span | None = None

    @property
    def value(self) -> float:
        return float(self.number)


@dataclass(slots=True)
class Infinity:
    span: Span


@dataclass(slots=True)
class Vector:
    items: list[Quantity]
    span: Span


Value = Quantity | Vector | Name


@dataclass(slots=True)
class Argument:
    name: Name
    value: Value


@dataclass(slots=True)
class Call:
    """``NAME(arg = value, ...)``: a region, a pose or a sub-strategy call."""

    name: Name
    arguments: list[Argument]
    span: Span


@dataclass(slots=True)
class Interval:
    lo: Quantity | Infinity
    hi: Quantity | Infinity
    span: Span


@dataclass(slots=True)
class Intervals:
    items: list[Interval]
    span: Span


@dataclass(slots=True)
class Index:
    lo: Quantity
    hi: Quantity | None
    span: Span


@dataclass(slots=True)
class ObjectRef:
    """``subject[.frame].quantity[selection]`` as written."""

    parts: list[Name]
    selection: list[Index] | None
    span: Span


@dataclass(slots=True)
class FrameExpr:
    """``world`` (parts empty) or ``subject[.frame]``, then ``* Pose(...)`` factors."""

    parts: list[Name]
    poses: list[Call]
    span: Span

    @property
    def is_world(self) -> bool:
        return not self.parts


@dataclass(slots=True)
class ShapedRegion:
    call: Call
    placement: FrameExpr | None
    span: Span


@dataclass(slots=True)
class NamedRegion:
    subject: Name
    name: Name
    span: Span


@dataclass(slots=True)
class Constraint:
    obj: ObjectRef
    region: ShapedRegion | NamedRegion
    span: Span


@dataclass(slots=True)
class Block:
    constraints: list[Constraint]
    span: Span


@dataclass(slots=True)
class NodeItem:
    name: Name
    window: Intervals | None
    block: Block | None
    span: Span


@dataclass(slots=True)
class NodeDecl:
    """``start x``, ``target x`` or ``node a, b, c`` (kind "start", "target", "node")."""

    kind: str
    items: list[NodeItem]
    span: Span


@dataclass(slots=True)
class NodeConstraints:
    name: Name
    block: Block
    span: Span


@dataclass(slots=True)
class ArcDecl:
    source: Name
    target: Name
    intervals: Intervals | None
    block: Block | None
    call: Call | None
    span: Span


@dataclass(slots=True)
class CondArcDecl:
    source: Name
    target: Name
    priority: Quantity | None
    block: Block
    span: Span


Statement = NodeDecl | NodeConstraints | ArcDecl | CondArcDecl


@dataclass(slots=True)
class Param:
    name: Name
    type: Name
    span: Span


@dataclass(slots=True)
class StrategyDecl:
    name: Name
    params: list[Param]
    statements: list[Statement]
    span: Span


@dataclass(slots=True)
class UseDecl:
    names: list[Name]
    source: Name  # the quoted text without quotes; span covers the quotes
    span: Span


@dataclass(slots=True)
class SourceFile:
    path: str
    items: list[UseDecl | StrategyDecl] = field(default_factory=list)

    @property
    def uses(self) -> list[UseDecl]:
        return [i for i in self.items if isinstance(i, UseDecl)]

    @property
    def strategies(self) -> list[StrategyDecl]:
        return [i for i in self.items if isinstance(i, StrategyDecl)]


# ---- building during the parse -------------------------------------------------------


@dataclass(slots=True)
class _FrameName:
    parts: list[Name]
    end: Token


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
        return FrameExpr(frame.parts, poses, self.span(c[0], c[-1] if poses else frame.end))

    def world_frame(self, c):
        return _FrameName([], c[0])

    def object_frame(self, c):
        return _FrameName([self.tok(t) for t in c if t.type == "NAME"], c[-1])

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
