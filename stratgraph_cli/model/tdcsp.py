"""The TDCSP of §III: the lowered form of a StrategyGraph, consumed by the planner.

Variables are time points x_i ≥ 0 (seconds), one per node; after lowering, every node
with domain constraints has been split (§VII) into an entry variable carrying the
node's name and an exit variable ``<name>.out`` joined by a [0, 0] arc that carries
the node constraints, so all domain constraints sit on arcs.

The temporal part alone (windows and arc intervals) is what
:mod:`stratgraph_cli.temporal` solves; it knows nothing of domain constraints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from stratgraph_cli.diagnostics import Span
from stratgraph_cli.model.constraints import DomainConstraint
from stratgraph_cli.model.graph import Interval

#: Suffix of the exit variable of a split node (§VII).
SPLIT_SUFFIX = ".out"


@dataclass(frozen=True)
class TemporalArc:
    """Relative constraint ``t_target − t_source ∈ ∪ intervals`` with its C_r^d.

    ``node`` names the strategy node whose constraints this arc carries when it comes
    from a split node (then ``intervals == ((0, 0),)``); ``origin`` is the source span;
    ``arc`` the index of the StrategyGraph arc it was lowered from.
    """

    index: int
    source: str
    target: str
    intervals: tuple[Interval, ...]
    constraints: tuple[DomainConstraint, ...] = ()
    node: str | None = None
    label: str = ""
    origin: Span | None = field(default=None, compare=False)
    #: Index into the lowered StrategyGraph's ``arcs`` of the arc this one comes from
    #: (None for a split node's [0, 0] arc).
    arc: int | None = field(default=None, compare=False)


@dataclass(frozen=True)
class TemporalWindow:
    """Global constraint ``t_var ∈ ∪ intervals`` (C_g^t)."""

    var: str
    intervals: tuple[Interval, ...]
    origin: Span | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Condition:
    """A conditional arc of the strategy, carried along for planning branches."""

    source: str
    target: str
    condition: tuple[DomainConstraint, ...]
    priority: int
    origin: Span | None = field(default=None, compare=False)


@dataclass
class TDCSP:
    """(X, C_g^t, C_r^t, C_g^d → arcs, C_r^d) of one strategy, plus its conditions.

    ``variables`` are in a topological order with ``start`` first and ``target`` last.
    ``parameters`` maps strategy parameter names to knowledge-base type names.
    """

    strategy: str
    variables: tuple[str, ...]
    start: str
    target: str
    windows: tuple[TemporalWindow, ...] = ()
    arcs: tuple[TemporalArc, ...] = ()
    conditions: tuple[Condition, ...] = ()
    parameters: dict[str, str] = field(default_factory=dict)

    def arcs_from(self, var: str) -> list[TemporalArc]:
        """The arcs leaving variable ``var`` (in index order)."""
        return [a for a in self.arcs if a.source == var]

    def arcs_to(self, var: str) -> list[TemporalArc]:
        """The arcs entering variable ``var`` (in index order)."""
        return [a for a in self.arcs if a.target == var]

    def to_dict(self) -> dict:
        """JSON form: the temporal-problem format of DESIGN.md plus domain constraints.

        ``constraints`` lists the windows first, then the arcs, in index order, so a
        core returned by the temporal solver indexes into this list.
        """
        def bound(v: float):
            return None if math.isinf(v) else v

        constraints: list[dict] = []
        for w in self.windows:
            constraints.append({"kind": "window", "disjuncts": [
                {"var": w.var, "lo": bound(lo), "hi": bound(hi)} for lo, hi in w.intervals]})
        for a in self.arcs:
            entry = {"kind": "arc", "label": a.label, "disjuncts": [
                {"from": a.source, "to": a.target, "lo": bound(lo), "hi": bound(hi)} for lo, hi in a.intervals],
                "domain": [domain_constraint_to_dict(c) for c in a.constraints]}
            if a.node is not None:
                entry["node"] = a.node
            constraints.append(entry)
        return {
            "format": "stratgraph.tdcsp/1",
            "strategy": self.strategy,
            "parameters": dict(self.parameters),
            "variables": list(self.variables),
            "start": self.start,
            "target": self.target,
            "constraints": constraints,
            "conditions": [{"from": c.source, "to": c.target, "priority": c.priority,
                            "condition": [domain_constraint_to_dict(d) for d in c.condition]}
                           for c in self.conditions],
        }


def domain_constraint_to_dict(c: DomainConstraint) -> dict:
    """JSON form of one domain constraint (SI units)."""
    frame = c.region.frame
    out = {
        "object": str(c.obj),
        "region": {
            "type": c.region.kind.value,
            "params": {k: (list(v) if isinstance(v, tuple) else v) for k, v in c.region.params},
            "frame": frame.name,
            "offset": {"xyz": list(frame.offset.xyz), "rpy": list(frame.offset.rpy)},
        },
    }
    if c.region.named:
        out["region"]["named"] = c.region.named
    return out
