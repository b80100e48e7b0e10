"""Helpers to build StrategyGraphs by hand for the model tests."""

from __future__ import annotations

from stratgraph_cli.model.constraints import ConstrainedObject, DomainConstraint, FrameRef, Quantity, RegionKind, RegionSpec
from stratgraph_cli.model.graph import Arc, ConditionalArc, Node, NodeKind, StrategyGraph


def build(arcs: list[tuple[str, str]], start: str = "s", target: str = "t", extra: tuple[str, ...] = (),
          name: str = "G", conditional: list[tuple[str, str]] = ()) -> StrategyGraph:
    """A graph with start ``s``, target ``t``, the named arcs and nodes in first-mention order."""
    names: list[str] = [start]
    for a, b in arcs:
        names += [n for n in (a, b) if n not in names]
    names += [n for n in extra if n not in names]
    if target not in names:
        names.append(target)
    names.remove(target)
    names.append(target)
    nodes = {}
    for n in names:
        kind = NodeKind.START if n == start else NodeKind.TARGET if n == target else NodeKind.INNER
        nodes[n] = Node(n, kind)
    return StrategyGraph(name, nodes=nodes, arcs=[Arc(a, b) for a, b in arcs],
                         conditional_arcs=[ConditionalArc(a, b, (), 1) for a, b in conditional])


def position_in(subject: str, region_subject: str | None = None, frame: str | None = None,
                named: str | None = None) -> DomainConstraint:
    """``subject.r in Sphere(0, 0.1) at region_subject.frame`` (world if no subject)."""
    region = RegionSpec(RegionKind.SPHERE, (("r0", 0.0), ("r1", 0.1)), FrameRef(region_subject, frame), named)
    return DomainConstraint(ConstrainedObject(subject, Quantity.POSITION), region)
