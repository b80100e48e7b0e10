"""Linearisation (§VII end, §VIII): cut a strategy graph at its cut nodes into pieces.

Piece k runs from boundary b_k to b_{k+1}, where b = start, cut nodes..., target;
each piece is a StrategyGraph with those boundaries as its start and target, the
nodes between them and every arc among them, so the pieces can be planned one after
the other. Nodes hanging off a boundary without leading on (dead ends, which
``check`` reports) go into the piece that starts there (the last piece for the target).

Node windows are kept unchanged, so they stay absolute: seconds since the start of
the whole strategy. A boundary keeps its own window and constraints in both pieces
it belongs to. A planner planning piece k+1 after piece k starts it at the time
piece k reached b_{k+1}; with that start time, every absolute window keeps its
meaning. Conditional arcs are kept in a piece when both their ends lie in it; jumps
between pieces are branches of the execution, not part of any one planning problem.
"""

from __future__ import annotations

import dataclasses
import math

from stratgraph_cli.model.analysis import cut_nodes
from stratgraph_cli.model.graph import NodeKind, StrategyGraph
from stratgraph_cli.model.tdcsp import domain_constraint_to_dict


def linearise(g: StrategyGraph) -> list[StrategyGraph]:
    """The pieces of ``g`` between consecutive cut nodes, in order start → target.

    A graph without cut nodes is a single piece. Piece names are ``<name>.1``,
    ``<name>.2``, ...
    """
    boundaries = [g.start, *cut_nodes(g), g.target]
    rank = {name: k for k, name in enumerate(boundaries)}
    last = len(boundaries) - 2
    piece_of: dict[str, int] = {}
    rest: dict[str, list[str]] = {n: [] for n in g.nodes if n not in rank}  # inner node → inner neighbours
    touches: dict[str, set[int]] = {n: set() for n in rest}
    for a in g.arcs:
        if a.source in rest and a.target in rest:
            rest[a.source].append(a.target)
            rest[a.target].append(a.source)
        for inner, other in ((a.source, a.target), (a.target, a.source)):
            if inner not in rank and other in rank:
                touches[inner].add(rank[other])
    for seed in rest:
        if seed in piece_of:
            continue
        component, todo = {seed}, [seed]
        while todo:
            for near in rest[todo.pop()]:
                if near not in component:
                    component.add(near)
                    todo.append(near)
        ranks = set().union(*(touches[n] for n in component))
        piece = min(min(ranks), last) if ranks else 0
        piece_of.update(dict.fromkeys(component, piece))

    def arc_piece(source: str, target: str) -> int:
        if source not in rank:
            return piece_of[source]
        if target not in rank:
            return piece_of[target]
        return min(rank[source], rank[target], last)

    members: list[list[str]] = [[] for _ in range(last + 1)]
    for name in g.nodes:
        if name not in rank:
            members[piece_of[name]].append(name)
    arcs: list[list] = [[] for _ in range(last + 1)]
    for arc in g.arcs:
        arcs[arc_piece(arc.source, arc.target)].append(arc)
    declared = {name: i for i, name in enumerate(g.nodes)}
    pieces = []
    for k in range(last + 1):
        first, final = boundaries[k], boundaries[k + 1]
        names = sorted([first, final, *members[k]], key=declared.__getitem__)
        kinds = {first: NodeKind.START, final: NodeKind.TARGET}
        nodes = {name: dataclasses.replace(g.nodes[name], kind=kinds.get(name, NodeKind.INNER)) for name in names}
        pieces.append(StrategyGraph(
            name=f"{g.name}.{k + 1}",
            parameters=g.parameters,
            nodes=nodes,
            arcs=arcs[k],
            conditional_arcs=[c for c in g.conditional_arcs if c.source in nodes and c.target in nodes],
            span=g.span,
        ))
    return pieces


def graph_to_dict(g: StrategyGraph) -> dict:
    """JSON form of a (piece of a) strategy graph: nodes with windows and constraints, arcs."""
    def intervals(values) -> list:
        return [[None if math.isinf(lo) else lo, None if math.isinf(hi) else hi] for lo, hi in values]

    return {
        "name": g.name,
        "start": g.start,
        "target": g.target,
        "parameters": {p.name: p.type_name for p in g.parameters},
        "nodes": [{"name": n.name, "kind": n.kind.value,
                   "window": None if n.window is None else intervals(n.window),
                   "constraints": [domain_constraint_to_dict(c) for c in n.constraints]}
                  for n in g.nodes.values()],
        "arcs": [{"from": a.source, "to": a.target, "intervals": intervals(a.intervals),
                  "constraints": [domain_constraint_to_dict(c) for c in a.constraints],
                  **({"call": {"strategy": a.call.strategy, "arguments": dict(a.call.arguments)}} if a.call else {})}
                 for a in g.arcs],
        "conditional_arcs": [{"from": c.source, "to": c.target, "priority": c.priority,
                              "condition": [domain_constraint_to_dict(d) for d in c.condition]}
                             for c in g.conditional_arcs],
    }
