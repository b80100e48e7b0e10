"""Pieces and branches of an expanded strategy graph: the TDCSPs a planner plans.

A *piece* is the part of a strategy between two consecutive subgoals, where a subgoal
is a cut node that carries node constraints (§VII end: "nodes representing
subgoals"). :func:`~stratgraph_cli.model.linearise.linearise` cuts at every cut node;
the pieces here join the linearised parts that meet at a cut node without
constraints, since such a node does not fix where one piece must end (D1–D3 have
none and are one piece). ``plan`` and ``linearise`` both count these pieces.
A *branch* is the problem of a conditional arc: from its source, an unconstrained
arc into its target, then the graph reachable from there.
"""

from __future__ import annotations

import dataclasses

from stratgraph_cli.model.analysis import reachable
from stratgraph_cli.model.graph import UNBOUNDED, Arc, Node, NodeKind, StrategyGraph
from stratgraph_cli.model.linearise import linearise
from stratgraph_cli.model.lower import lower
from stratgraph_cli.model.tdcsp import TDCSP


def subgoal_pieces(graph: StrategyGraph) -> list[StrategyGraph]:
    """The pieces of an expanded graph between consecutive subgoals, in order start → target.

    The parts of :func:`~stratgraph_cli.model.linearise.linearise` that meet at a cut
    node without node constraints are one piece (module docstring).
    """
    merged: list[StrategyGraph] = []
    for piece in linearise(graph):
        previous = merged[-1] if merged else None
        if previous is not None and not graph.nodes[previous.target].constraints:
            merged[-1] = _join_pieces(previous, piece)
        else:
            merged.append(piece)
    return merged


def planning_pieces(graph: StrategyGraph) -> list[TDCSP]:
    """The TDCSPs of :func:`subgoal_pieces`; each piece's target also carries the
    constraints of the arcs that leave it in the next piece."""
    merged = subgoal_pieces(graph)
    for k in range(len(merged) - 1):
        merged[k] = _with_boundary(merged[k], merged[k + 1])
    return [lower(piece) for piece in merged]


def _with_boundary(piece: StrategyGraph, following: StrategyGraph) -> StrategyGraph:
    """``piece`` whose target also carries the constraints of the arcs leaving it in the
    following piece: they hold from the boundary's time on, so at it too (eq. 3)."""
    boundary = piece.target
    leaving = tuple(c for a in following.arcs if a.source == boundary for c in a.constraints)
    node = piece.nodes[boundary]
    extra = tuple(c for c in leaving if c not in node.constraints)
    if not extra:
        return piece
    nodes = dict(piece.nodes)
    nodes[boundary] = dataclasses.replace(node, constraints=node.constraints + extra)
    return dataclasses.replace(piece, nodes=nodes)


def _join_pieces(first: StrategyGraph, second: StrategyGraph) -> StrategyGraph:
    """Two consecutive pieces as one: the shared boundary becomes an inner node."""
    nodes = dict(first.nodes)
    boundary = first.target
    nodes[boundary] = dataclasses.replace(first.nodes[boundary], kind=NodeKind.INNER)
    for name, node in second.nodes.items():
        if name != boundary:
            nodes[name] = node
    return StrategyGraph(name=first.name, parameters=first.parameters, nodes=nodes,
                         arcs=[*first.arcs, *second.arcs],
                         conditional_arcs=[*first.conditional_arcs, *second.conditional_arcs], span=first.span)



def branch_tdcsp(graph: StrategyGraph, source: str, target: str) -> TDCSP:
    """The TDCSP a branch of the conditional arc ``source -> target`` of the expanded
    ``graph`` is planned on, as one problem: from ``source`` an unconstrained arc into
    ``target`` (the bridge; the target's node constraints hold on arrival), then the part
    of the graph reachable from ``target``. A branch's trajectory verifies against it."""
    reach = reachable(graph, target)
    nodes = {source: Node(source, NodeKind.START)}
    for name in (n for n in graph.nodes if n in reach):
        node = graph.nodes[name]
        nodes[name] = node if node.kind is NodeKind.TARGET else dataclasses.replace(node, kind=NodeKind.INNER)
    arcs = [Arc(source, target, UNBOUNDED), *(a for a in graph.arcs if a.source in reach)]
    return lower(StrategyGraph(f"{graph.name}.branch", parameters=graph.parameters, nodes=nodes, arcs=arcs))
