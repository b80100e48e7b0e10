"""Structural analysis of a StrategyGraph: cut nodes, nodes off every path, cycles.

Only normal arcs count (conditional arcs are branches of the execution, §IV-D).
Cut nodes (§IV-D, §VII end) are the nodes whose removal leaves start and target in
different components of the undirected graph of normal arcs; they are where a
conditional arc may lead and where a graph is linearised. All three functions are
linear in the size of the graph.
"""

from __future__ import annotations

import networkx as nx

from stratgraph_cli.model.graph import StrategyGraph


def _undirected(g: StrategyGraph) -> nx.Graph:
    u = nx.Graph()
    u.add_nodes_from(g.nodes)
    u.add_edges_from((a.source, a.target) for a in g.arcs if a.source != a.target)
    return u


def cut_nodes(g: StrategyGraph) -> list[str]:
    """Nodes separating start from target (start and target excluded), ordered start → target.

    Computed on the block-cut tree of the undirected graph of normal arcs: the cut
    nodes are the articulation points on the tree path from start to target. Empty
    when start and target are not connected at all.
    """
    u = _undirected(g)
    start, target = g.start, g.target
    if not nx.has_path(u, start, target):
        return []
    blocks = list(nx.biconnected_components(u))
    seen: set[str] = set()
    articulation: set[str] = set()
    for block in blocks:
        articulation |= seen & block
        seen |= block
    tree = nx.Graph()
    home: dict[str, tuple[str, object]] = {}
    for index, block in enumerate(blocks):
        tree.add_node(("block", index))
        for node in block:
            if node in articulation:
                tree.add_edge(("block", index), ("cut", node))
            else:
                home[node] = ("block", index)
    for node in articulation:
        home[node] = ("cut", node)
    path = nx.shortest_path(tree, home[start], home[target])
    return [name for kind, name in path if kind == "cut" and name not in (start, target)]


def nodes_off_path(g: StrategyGraph) -> list[str]:
    """Nodes on no directed start → target path of normal arcs, in declaration order.

    A node is on a path when it is reachable from start and target is reachable from
    it. Start and target themselves are never listed (when target cannot be reached
    from start, every inner node is listed).
    """
    d = nx.DiGraph()
    d.add_nodes_from(g.nodes)
    d.add_edges_from((a.source, a.target) for a in g.arcs)
    start, target = g.start, g.target
    forward = nx.descendants(d, start) | {start}
    backward = nx.ancestors(d, target) | {target}
    on_path = (forward & backward) if target in forward else set()
    return [name for name in g.nodes if name not in on_path and name not in (start, target)]


def find_cycle(g: StrategyGraph) -> list[int] | None:
    """Indices into ``g.arcs`` of one directed cycle of normal arcs, in cycle order; None if acyclic."""
    d = nx.DiGraph()
    d.add_nodes_from(g.nodes)
    for index, arc in enumerate(g.arcs):
        if not d.has_edge(arc.source, arc.target):
            d.add_edge(arc.source, arc.target, arc=index)
    if nx.is_directed_acyclic_graph(d):
        return None
    return [d.edges[u, v]["arc"] for u, v in nx.find_cycle(d)]
