"""Helpers to build StrategyGraphs by hand for the model tests."""

from __future__ import annotations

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
