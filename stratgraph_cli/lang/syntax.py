"""The syntax tree of a ``.sg`` file: what was written, with spans, before resolution.

Built by the recursive-descent parser (:mod:`~stratgraph_cli.lang.fast_parse`), or
while lark parses text with errors (:mod:`~stratgraph_cli.lang.lark_builder`); read
by the resolver (which turns it into StrategyGraphs) and by the formatter (which
prints it canonically).
Numbers keep their source text so formatting never changes a value.
"""

from __future__ import annotations

from dataclasses import dataclass, field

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
    """``world`` (parts empty) or ``subject[.frame]`` (``start(subject[.frame])`` when
    ``start``: that frame where it was at the start), then ``* Pose(...)`` factors."""

    parts: list[Name]
    poses: list[Call]
    span: Span
    start: bool = False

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
