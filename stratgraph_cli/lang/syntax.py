"""The syntax tree of a ``.sg`` file: what was written, with spans, before resolution.

Built from lark's parse tree by :func:`build_source`; read by the resolver (which
turns it into StrategyGraphs) and by the formatter (which prints it canonically).
Numbers keep their source text so formatting never changes a value.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from lark import Token, Tree

from stratgraph_cli.diagnostics import Diagnostic, Span, error

#: Words of the grammar; the contextual lexer would accept some of them as names, the
#: language does not (so a name means the same everywhere).
KEYWORDS = frozenset({"use", "from", "strategy", "start", "target", "node", "cond", "priority", "when", "in",
                      "at", "world", "inf"})
#: Code of a keyword used as a name (a syntax error).
KEYWORD_AS_NAME = "E001"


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


# ---- building from lark's tree -------------------------------------------------------


class _Builder:
    """Converts a lark tree (``propagate_positions=True``) into syntax dataclasses."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.diagnostics: list[Diagnostic] = []

    def tok_span(self, tok: Token) -> Span:
        return Span(self.path, tok.line, tok.column, tok.end_line, tok.end_column)

    def tree_span(self, tree: Tree) -> Span:
        m = tree.meta
        return Span(self.path, m.line, m.column, m.end_line, m.end_column)

    def name(self, tok: Token) -> Name:
        text = str(tok)
        if text in KEYWORDS:
            self.diagnostics.append(error(KEYWORD_AS_NAME, f"unexpected keyword '{text}'; expected a name",
                                          self.tok_span(tok), "keywords cannot be used as names"))
        return Name(text, self.tok_span(tok))

    def items(self, tree: Tree) -> list:
        out = []
        for child in tree.children:
            if child.data == "use_decl":
                out.append(self.use_decl(child))
            else:
                out.append(self.strategy(child))
        return out

    def use_decl(self, tree: Tree) -> UseDecl:
        names_tree, string = tree.children
        names = [self.name(t) for t in names_tree.children]
        source = Name(str(string)[1:-1], self.tok_span(string))
        return UseDecl(names, source, self.tree_span(tree))

    def strategy(self, tree: Tree) -> StrategyDecl:
        children = tree.children
        name = self.name(children[0])
        params: list[Param] = []
        statements: list[Statement] = []
        for child in children[1:]:
            if child is None:
                continue
            if child.data == "param":
                params.append(Param(self.name(child.children[0]), self.name(child.children[1]),
                                    self.tree_span(child)))
            else:
                statements.append(self.statement(child))
        return StrategyDecl(name, params, statements, self.tree_span(tree))

    def statement(self, tree: Tree) -> Statement:
        kind = tree.data
        if kind in ("start_decl", "target_decl", "node_decl"):
            return NodeDecl(kind[:-5], [self.node_item(c) for c in tree.children], self.tree_span(tree))
        if kind == "node_constraints":
            return NodeConstraints(self.name(tree.children[0]), self.block(tree.children[1]),
                                   self.tree_span(tree))
        if kind == "arc":
            source, target, *rest = tree.children
            intervals = block = call = None
            for child in rest:
                if child.data == "intervals":
                    intervals = self.intervals(child)
                elif child.data == "block":
                    block = self.block(child)
                else:  # call_label
                    call = self.call(child.children[0])
            return ArcDecl(self.name(source), self.name(target), intervals, block, call, self.tree_span(tree))
        # cond_arc
        source, target, *rest = tree.children
        priority = None
        block = None
        for child in rest:
            if isinstance(child, Token):
                priority = Quantity(str(child), None, self.tok_span(child))
            else:
                block = self.block(child)
        return CondArcDecl(self.name(source), self.name(target), priority, block, self.tree_span(tree))

    def node_item(self, tree: Tree) -> NodeItem:
        name = self.name(tree.children[0])
        window = block = None
        for child in tree.children[1:]:
            if child.data == "window":
                window = self.intervals(child.children[0])
            else:
                block = self.block(child)
        return NodeItem(name, window, block, self.tree_span(tree))

    def intervals(self, tree: Tree) -> Intervals:
        items = []
        for iv in tree.children:
            lo, hi = (self.bound(b) for b in iv.children)
            items.append(Interval(lo, hi, self.tree_span(iv)))
        return Intervals(items, self.tree_span(tree))

    def bound(self, node) -> Quantity | Infinity:
        if isinstance(node, Token):  # INF
            return Infinity(self.tok_span(node))
        return self.quantity(node)

    def quantity(self, tree: Tree) -> Quantity:
        number = tree.children[0]
        unit = tree.children[1] if len(tree.children) > 1 else None
        return Quantity(str(number), str(unit) if unit is not None else None, self.tree_span(tree),
                        self.tok_span(unit) if unit is not None else None)

    def block(self, tree: Tree) -> Block:
        return Block([self.constraint(c) for c in tree.children], self.tree_span(tree))

    def constraint(self, tree: Tree) -> Constraint:
        obj_tree, region_tree = tree.children
        return Constraint(self.object_ref(obj_tree), self.region(region_tree), self.tree_span(tree))

    def object_ref(self, tree: Tree) -> ObjectRef:
        parts: list[Name] = []
        selection = None
        for child in tree.children:
            if isinstance(child, Token):
                parts.append(self.name(child))
            else:
                selection = []
                for index in child.children:
                    lo = index.children[0]
                    hi = index.children[1] if len(index.children) > 1 else None
                    selection.append(Index(Quantity(str(lo), None, self.tok_span(lo)),
                                           Quantity(str(hi), None, self.tok_span(hi)) if hi is not None else None,
                                           self.tree_span(index)))
        return ObjectRef(parts, selection, self.tree_span(tree))

    def region(self, tree: Tree) -> ShapedRegion | NamedRegion:
        if tree.data == "named_region":
            subject, name = tree.children
            return NamedRegion(self.name(subject), self.name(name), self.tree_span(tree))
        call = self.call(tree.children[0])
        placement = None
        if len(tree.children) > 1:
            p = tree.children[1]
            frame_tree = p.children[0]
            parts = [] if frame_tree.data == "world_frame" else [self.name(t) for t in frame_tree.children]
            placement = FrameExpr(parts, [self.call(c) for c in p.children[1:]], self.tree_span(p))
        return ShapedRegion(call, placement, self.tree_span(tree))

    def call(self, tree: Tree) -> Call:
        name = self.name(tree.children[0])
        arguments = []
        for arg in tree.children[1:]:
            if arg is None:
                continue
            arguments.append(Argument(self.name(arg.children[0]), self.value(arg.children[1])))
        return Call(name, arguments, self.tree_span(tree))

    def value(self, tree: Tree) -> Value:
        if tree.data == "quantity":
            return self.quantity(tree)
        if tree.data == "vector":
            return Vector([self.quantity(q) for q in tree.children if q is not None], self.tree_span(tree))
        return self.name(tree.children[0])  # name_value


def build_source(tree: Tree, path: str) -> tuple[list, list[Diagnostic]]:
    """The top-level items (UseDecl / StrategyDecl) of a parsed ``start`` tree, and
    the syntax errors the grammar leaves to it (keywords used as names)."""
    builder = _Builder(path)
    items = builder.items(tree)
    return items, builder.diagnostics
