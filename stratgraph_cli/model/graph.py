"""The StrategyGraph of §IV-C/D: nodes with windows and constraints, arcs, conditional arcs.

A StrategyGraph is what the compiler produces from a ``strategy`` block and what
learning produces from demonstrations. Times are seconds; an interval is a pair
``(lo, hi)`` with ``math.inf`` for an open side; a disjunction is a tuple of them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

from stratgraph_cli.diagnostics import Span
from stratgraph_cli.model.constraints import DomainConstraint

Interval = tuple[float, float]
UNBOUNDED: tuple[Interval, ...] = ((0.0, math.inf),)


class NodeKind(str, Enum):
    START = "start"
    TARGET = "target"
    INNER = "node"


@dataclass
class Node:
    """A time point x_i with its global window C_g^t(i) and node constraints C_g^d(i)."""

    name: str
    kind: NodeKind = NodeKind.INNER
    window: tuple[Interval, ...] | None = None
    constraints: tuple[DomainConstraint, ...] = ()
    span: Span | None = field(default=None, compare=False)
    #: Set by :func:`stratgraph_cli.model.expand.expand` on inlined nodes: the id of the
    #: innermost sub-strategy call that produced it (``"Grasp"``, ``"Serve/Grasp#2"``).
    origin_call: str | None = field(default=None, compare=False)


@dataclass(frozen=True)
class StrategyCall:
    """Hierarchical reuse (§IV-D): an arc labelled with another strategy.

    ``arguments`` binds the callee's parameter names to subjects of the caller.
    """

    strategy: str
    arguments: tuple[tuple[str, str], ...]
    span: Span | None = field(default=None, compare=False)


@dataclass
class Arc:
    """A relative constraint on t_target − t_source with domain constraints along it.

    An arc with ``call`` set stands for a sub-strategy (expanded before lowering) and
    then carries no intervals or constraints of its own.
    """

    source: str
    target: str
    intervals: tuple[Interval, ...] = UNBOUNDED
    constraints: tuple[DomainConstraint, ...] = ()
    call: StrategyCall | None = None
    span: Span | None = field(default=None, compare=False)
    #: Id of the innermost sub-strategy call this arc was inlined from (see Node).
    origin_call: str | None = field(default=None, compare=False)

    @property
    def label(self) -> str:
        return f"{self.source} -> {self.target}"


@dataclass
class ConditionalArc:
    """A conditional arc (§IV-D): instantaneous, a condition and a priority (higher wins)."""

    source: str
    target: str
    condition: tuple[DomainConstraint, ...]
    priority: int = 0
    span: Span | None = field(default=None, compare=False)
    #: Id of the innermost sub-strategy call this arc was inlined from (see Node).
    origin_call: str | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Parameter:
    """A typed strategy parameter, ``bottle: Bottle`` (type from the knowledge base)."""

    name: str
    type_name: str
    span: Span | None = field(default=None, compare=False)


@dataclass
class StrategyGraph:
    """A strategy: parameters, nodes (declaration order), arcs and conditional arcs."""

    name: str
    parameters: tuple[Parameter, ...] = ()
    nodes: dict[str, Node] = field(default_factory=dict)
    arcs: list[Arc] = field(default_factory=list)
    conditional_arcs: list[ConditionalArc] = field(default_factory=list)
    span: Span | None = field(default=None, compare=False)

    @property
    def start(self) -> str:
        return next(n.name for n in self.nodes.values() if n.kind is NodeKind.START)

    @property
    def target(self) -> str:
        return next(n.name for n in self.nodes.values() if n.kind is NodeKind.TARGET)
