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
from stratgraph_cli.model.constraints import Quantity
from stratgraph_cli.model.graph import UNBOUNDED, Arc, Node, NodeKind, StrategyGraph
from stratgraph_cli.model.linearise import linearise
from stratgraph_cli.model.lower import lower
from stratgraph_cli.model.tdcsp import TDCSP


def subgoal_pieces(graph: StrategyGraph) -> list[StrategyGraph]:
    """The pieces of an expanded graph between consecutive subgoals, in order start → target.

    The parts of :func:`~stratgraph_cli.model.linearise.linearise` that meet at a cut
    node without node constraints are one piece (module docstring). Each run of such
    parts is joined at once, so the cost grows with the graph's size, not its square.
    """
    runs: list[list[StrategyGraph]] = []
    for part in linearise(graph):
        if runs and not graph.nodes[runs[-1][-1].target].constraints:
            runs[-1].append(part)
        else:
            runs.append([part])
    return [run[0] if len(run) == 1 else _join_pieces(run) for run in runs]


def planning_pieces(graph: StrategyGraph) -> list[TDCSP]:
    """The TDCSPs of :func:`subgoal_pieces`; each piece's target also carries the
    constraints of the arcs that leave it in the next piece, and each piece's start the
    velocity constraints of the arcs that arrive at it in the previous one."""
    merged = subgoal_pieces(graph)
    carrying = [_with_arrival(piece, merged[k - 1]) if k else piece for k, piece in enumerate(merged)]
    for k in range(len(merged) - 1):
        carrying[k] = _with_boundary(carrying[k], merged[k + 1])
    return [lower(piece) for piece in carrying]


def _with_boundary(piece: StrategyGraph, following: StrategyGraph) -> StrategyGraph:
    """``piece`` whose target also carries the constraints of the arcs leaving it in the
    following piece: they hold from the boundary's time on, so at it too (eq. 3)."""
    boundary = piece.target
    leaving = tuple(c for a in following.arcs if a.source == boundary for c in a.constraints)
    return _carrying(piece, boundary, leaving)


def _with_arrival(piece: StrategyGraph, previous: StrategyGraph) -> StrategyGraph:
    """``piece`` whose start also carries the velocity constraints of the arcs arriving at
    it in the previous piece: they hold up to the boundary's time, so at it too (eq. 3),
    where this piece's start passes the node with the one velocity both pieces share
    (:mod:`~stratgraph_cli.planning.passing`). Their configuration constraints the
    previous piece's end already meets."""
    boundary = piece.start
    arriving = tuple(c for a in previous.arcs if a.target == boundary for c in a.constraints
                     if c.obj.quantity is Quantity.VELOCITY)
    return _carrying(piece, boundary, arriving)


def _carrying(piece: StrategyGraph, boundary: str, constraints: tuple) -> StrategyGraph:
    """``piece`` whose node ``boundary`` also has those of ``constraints`` it has not."""
    node = piece.nodes[boundary]
    extra = tuple(dict.fromkeys(c for c in constraints if c not in node.constraints))
    if not extra:
        return piece
    nodes = dict(piece.nodes)
    nodes[boundary] = dataclasses.replace(node, constraints=node.constraints + extra)
    return dataclasses.replace(piece, nodes=nodes)


def _join_pieces(parts: list[StrategyGraph]) -> StrategyGraph:
    """Consecutive pieces as one: the boundaries between them become inner nodes."""
    nodes: dict[str, Node] = {}
    arcs: list[Arc] = []
    conditional: list = []
    last = len(parts) - 1
    for k, part in enumerate(parts):
        start, target = part.start, part.target
        for name, node in part.nodes.items():
            if k > 0 and name == start:
                continue  # the previous part's target, already an inner node here
            nodes[name] = dataclasses.replace(node, kind=NodeKind.INNER) if name == target and k < last else node
        arcs += part.arcs
        conditional += part.conditional_arcs
    first = parts[0]
    return StrategyGraph(name=first.name, parameters=first.parameters, nodes=nodes, arcs=arcs,
                         conditional_arcs=conditional, span=first.span)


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
