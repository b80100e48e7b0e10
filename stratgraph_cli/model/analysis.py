"""Structural analysis of a StrategyGraph: reachability, cut nodes, cycles, topological order.

Only normal arcs count (conditional arcs are branches of the execution, §IV-D).
Cut nodes (§IV-D, §VII end) are the nodes whose removal leaves start and target in
different components of the undirected graph of normal arcs; they are where a
conditional arc may lead and where a graph is linearised. Every function is linear
in the size of the graph and iterative (no Python recursion, so a chain of 100,000
arcs is fine); neighbours are visited in arc order, nodes in declaration order.
"""

from __future__ import annotations

import heapq

from stratgraph_cli.model.graph import StrategyGraph


def successors(g: StrategyGraph) -> dict[str, list[str]]:
    """Node → targets of its normal arcs, in arc order (an arc repeated is listed once per arc)."""
    out: dict[str, list[str]] = {name: [] for name in g.nodes}
    for arc in g.arcs:
        out[arc.source].append(arc.target)
    return out


def reachable(g: StrategyGraph, origin: str) -> set[str]:
    """``origin`` and every node a directed path of normal arcs leads to from it."""
    return _reachable(successors(g), origin)


def _reachable(adjacent: dict[str, list[str]], origin: str) -> set[str]:
    seen = {origin}
    todo = [origin]
    while todo:
        for nxt in adjacent[todo.pop()]:
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return seen


def has_path(g: StrategyGraph, source: str, target: str) -> bool:
    """Whether a directed path of normal arcs leads from ``source`` to ``target``."""
    return target in reachable(g, source)


def nodes_off_path(g: StrategyGraph) -> list[str]:
    """Nodes on no directed start → target path of normal arcs, in declaration order.

    A node is on a path when it is reachable from start and target is reachable from
    it. Start and target themselves are never listed (when target cannot be reached
    from start, every inner node is listed).
    """
    predecessors: dict[str, list[str]] = {name: [] for name in g.nodes}
    for arc in g.arcs:
        predecessors[arc.target].append(arc.source)
    start, target = g.start, g.target
    forward = _reachable(successors(g), start)
    on_path = (forward & _reachable(predecessors, target)) if target in forward else set()
    return [name for name in g.nodes if name not in on_path and name not in (start, target)]


def find_cycle(g: StrategyGraph) -> list[int] | None:
    """Indices into ``g.arcs`` of one directed cycle of normal arcs, in cycle order; None if acyclic.

    The first cycle a depth-first search meets (from the nodes in declaration order,
    arcs in arc order; of parallel arcs the first counts), starting at the arc that
    leaves the node where it closes.
    """
    first_arc: dict[tuple[str, str], int] = {}
    out: dict[str, list[str]] = {name: [] for name in g.nodes}
    for index, arc in enumerate(g.arcs):
        key = (arc.source, arc.target)
        if key not in first_arc:
            first_arc[key] = index
            out[arc.source].append(arc.target)
    finished: set[str] = set()
    for root in g.nodes:
        if root in finished:
            continue
        path = [root]  # the active nodes, root first
        on_path = {root}
        cursors = [0]
        while path:
            node = path[-1]
            targets = out[node]
            if cursors[-1] == len(targets):
                path.pop()
                cursors.pop()
                on_path.discard(node)
                finished.add(node)
                continue
            nxt = targets[cursors[-1]]
            cursors[-1] += 1
            if nxt in on_path:
                loop = path[path.index(nxt):] + [nxt]
                return [first_arc[(a, b)] for a, b in zip(loop, loop[1:])]
            if nxt not in finished:
                path.append(nxt)
                on_path.add(nxt)
                cursors.append(0)
    return None


def topological_order(g: StrategyGraph) -> list[str] | None:
    """The nodes so that every normal arc points forward; of the nodes that could come
    next, the one declared first. None when the arcs have a cycle."""
    declared = {name: i for i, name in enumerate(g.nodes)}
    waiting = dict.fromkeys(g.nodes, 0)
    out = successors(g)
    for arc in g.arcs:
        waiting[arc.target] += 1
    ready = [declared[name] for name, count in waiting.items() if count == 0]
    heapq.heapify(ready)
    names = list(g.nodes)
    order: list[str] = []
    while ready:
        node = names[heapq.heappop(ready)]
        order.append(node)
        for nxt in out[node]:
            waiting[nxt] -= 1
            if waiting[nxt] == 0:
                heapq.heappush(ready, declared[nxt])
    return order if len(order) == len(names) else None


def _undirected(g: StrategyGraph) -> dict[str, list[str]]:
    """Node → its neighbours over normal arcs (either direction; no self-loops, no repeats)."""
    adjacent: dict[str, dict[str, None]] = {name: {} for name in g.nodes}
    for arc in g.arcs:
        if arc.source != arc.target:
            adjacent[arc.source][arc.target] = None
            adjacent[arc.target][arc.source] = None
    return {name: list(near) for name, near in adjacent.items()}


def cut_nodes(g: StrategyGraph) -> list[str]:
    """Nodes separating start from target (start and target excluded), ordered start → target.

    One depth-first search from the start with low points (Hopcroft–Tarjan): a node
    ``v`` on the search tree's path to the target separates them exactly when the
    subtree of its child on that path reaches no node above ``v``. Empty when start
    and target are not connected at all.
    """
    adjacent = _undirected(g)
    start, target = g.start, g.target
    discovered = {start: 0}  # node → its number in the order of discovery
    low = {start: 0}
    parent: dict[str, str | None] = {start: None}
    stack = [(start, iter(adjacent[start]))]
    while stack:
        node, neighbours = stack[-1]
        for nxt in neighbours:
            if nxt not in discovered:
                discovered[nxt] = low[nxt] = len(discovered)
                parent[nxt] = node
                stack.append((nxt, iter(adjacent[nxt])))
                break
            if nxt != parent[node]:
                low[node] = min(low[node], discovered[nxt])
        else:
            stack.pop()
            above = parent[node]
            if above is not None:
                low[above] = min(low[above], low[node])
    if target not in discovered:
        return []
    cuts: list[str] = []
    child = target
    while parent[child] != start and parent[child] is not None:
        above = parent[child]
        if low[child] >= discovered[above]:
            cuts.append(above)
        child = above
    return cuts[::-1]

