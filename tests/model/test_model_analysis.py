"""Cut nodes, nodes off every start→target path, and cycles of strategy graphs."""

from __future__ import annotations

from model_graphs import build

from stratgraph_cli.model.analysis import cut_nodes, find_cycle, nodes_off_path


def test_every_inner_node_of_a_chain_is_a_cut_node_in_order():
    g = build([("s", "a"), ("a", "b"), ("b", "c"), ("c", "t")])
    assert cut_nodes(g) == ["a", "b", "c"]


def test_chain_declared_out_of_order_is_still_ordered_start_to_target():
    g = build([("c", "t"), ("b", "c"), ("s", "a"), ("a", "b")])
    assert cut_nodes(g) == ["a", "b", "c"]


def test_diamond_has_no_cut_node_inside_but_its_ends_are():
    g = build([("s", "a"), ("a", "l"), ("a", "r"), ("l", "b"), ("r", "b"), ("b", "t")])
    assert cut_nodes(g) == ["a", "b"]


def test_parallel_arcs_between_two_nodes_do_not_hide_a_cut_node():
    g = build([("s", "a"), ("s", "a"), ("a", "t"), ("a", "t")])
    assert cut_nodes(g) == ["a"]


def test_bypass_arc_removes_the_cut_node():
    g = build([("s", "a"), ("a", "b"), ("b", "t"), ("s", "b")])
    assert cut_nodes(g) == ["b"]


def test_cut_node_of_a_dangling_branch_does_not_count():
    # d hangs off a; a separates d from the rest but not start from target.
    g = build([("s", "a"), ("a", "t"), ("s", "t"), ("a", "d")])
    assert cut_nodes(g) == []


def test_conditional_arcs_are_ignored_for_cut_nodes():
    g = build([("s", "a"), ("a", "t")], conditional=[("s", "t")])
    assert cut_nodes(g) == ["a"]


def test_disconnected_start_and_target_have_no_cut_nodes():
    g = build([("s", "a")], extra=("t",))
    assert cut_nodes(g) == []


def test_nodes_off_path_are_the_dead_ends_and_the_unreachable():
    g = build([("s", "a"), ("a", "t"), ("a", "dead"), ("orphan", "t")], extra=("lonely",))
    assert nodes_off_path(g) == ["dead", "orphan", "lonely"]


def test_all_inner_nodes_are_off_path_when_target_is_unreachable():
    g = build([("s", "a"), ("t", "b")])
    assert nodes_off_path(g) == ["a", "b"]


def test_a_dag_has_no_cycle():
    g = build([("s", "a"), ("a", "b"), ("s", "b"), ("b", "t")])
    assert find_cycle(g) is None


def test_cycle_is_returned_as_arc_indices_in_order():
    g = build([("s", "a"), ("a", "b"), ("b", "c"), ("c", "a"), ("c", "t")])
    cycle = find_cycle(g)
    assert sorted(cycle) == [1, 2, 3]
    arcs = [g.arcs[i] for i in cycle]
    assert all(arcs[k].target == arcs[(k + 1) % len(arcs)].source for k in range(len(arcs)))


def test_self_loop_is_a_cycle():
    g = build([("s", "a"), ("a", "a"), ("a", "t")])
    assert find_cycle(g) == [1]


def test_conditional_back_arc_is_not_a_cycle():
    g = build([("s", "a"), ("a", "t")], conditional=[("t", "a")])
    assert find_cycle(g) is None


def test_large_graph_analysis():
    n = 1000
    arcs = [(f"n{i}", f"n{i + 1}") for i in range(n - 1)] + [(f"n{i}", f"n{i + 2}") for i in range(0, n - 2, 4)]
    g = build(arcs, start="n0", target=f"n{n - 1}")
    cuts = cut_nodes(g)
    # every bypass n(4k) -> n(4k+2) removes n(4k+1) from the cut nodes
    assert cuts == [f"n{i}" for i in range(1, n - 1) if i % 4 != 1]
    assert nodes_off_path(g) == [] and find_cycle(g) is None


def test_biconnected_graph_has_no_cut_nodes():
    assert cut_nodes(build([("s", "a"), ("a", "t"), ("s", "t")])) == []
    assert cut_nodes(build([("s", "t")])) == []


def _random_graphs(count: int, seed: int):
    """Seeded random graphs of 2-12 nodes (start 's', target 't'), some with cycles and repeated arcs."""
    import random

    rng = random.Random(seed)
    for _ in range(count):
        names = ["s", "t"] + [f"n{i}" for i in range(rng.randrange(0, 11))]
        arcs = [(rng.choice(names), rng.choice(names)) for _ in range(rng.randrange(1, 3 * len(names)))]
        yield build(arcs, extra=tuple(names))


def _networkx_reference(g):
    """What networkx says of ``g``: cut nodes as a set, the cycle it finds (arc indices), the lexicographic
    topological order (None with a cycle)."""
    import networkx as nx

    d = nx.DiGraph()
    d.add_nodes_from(g.nodes)
    for index, a in enumerate(g.arcs):
        if not d.has_edge(a.source, a.target):
            d.add_edge(a.source, a.target, arc=index)
    u = nx.Graph(d.to_undirected())
    u.remove_edges_from(nx.selfloop_edges(u))
    cuts = set()
    if g.start in u and g.target in u and nx.has_path(u, g.start, g.target):
        for v in list(u.nodes):
            if v in (g.start, g.target):
                continue
            w = u.copy()
            w.remove_node(v)
            if not nx.has_path(w, g.start, g.target):
                cuts.add(v)
    if nx.is_directed_acyclic_graph(d):
        declared = {name: i for i, name in enumerate(g.nodes)}
        return cuts, None, list(nx.lexicographical_topological_sort(d, key=declared.__getitem__))
    return cuts, [d.edges[u, v]["arc"] for u, v in nx.find_cycle(d)], None


def test_cut_nodes_cycles_and_order_agree_with_networkx_on_random_graphs():
    from stratgraph_cli.model.analysis import topological_order

    for g in _random_graphs(400, seed=13):
        cuts, cycle, order = _networkx_reference(g)
        assert set(cut_nodes(g)) == cuts
        assert find_cycle(g) == cycle
        assert topological_order(g) == order
