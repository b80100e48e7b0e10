"""The sparse STP (incremental potentials): same verdicts as Bellman–Ford from scratch,
a feasible potential after every insertion and undo, cycles that really are negative."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from stratgraph_cli.temporal.potentials import IncrementalPotentials
from stratgraph_cli.temporal.stp import bellman_ford

N = 6
edge = st.tuples(st.integers(0, N - 1), st.integers(0, N - 1), st.integers(-6, 10).map(float))


def feasible(x, edges) -> bool:
    return all(x[v] - x[u] <= w for u, v, w in edges)


@settings(max_examples=200, deadline=None)
@given(st.lists(edge, min_size=1, max_size=30), st.lists(st.integers(0, 30), max_size=4))
def test_insertions_agree_with_bellman_ford_and_undo_keeps_a_solution(edges, undo_points):
    graph = IncrementalPotentials(N)
    accepted: list[tuple[int, int, float]] = []
    tag_of: list[int] = []
    for tag, (u, v, w) in enumerate(edges):
        if tag in undo_points and accepted:  # drop the newer half of the accepted edges
            keep = len(accepted) // 2
            graph.undo(keep)
            del accepted[keep:], tag_of[keep:]
            assert feasible(graph.x, accepted)
        cycle = graph.add_edge(u, v, w, tag)
        assert (cycle is None) == (bellman_ford(N, accepted + [(u, v, w)]) is not None)
        if cycle is None:
            accepted.append((u, v, w))
            tag_of.append(tag)
            assert feasible(graph.x, accepted)
        else:  # the named edges with the new one form a negative cycle
            assert tag in cycle
            by_tag = dict(zip(tag_of, accepted)) | {tag: (u, v, w)}
            assert bellman_ford(N, [by_tag[t] for t in cycle]) is None
        assert graph.edges() == accepted


def test_self_loop_and_initial_edges():
    assert IncrementalPotentials(2, [(0, 1, 1.0), (1, 0, -1.0)]).initially_consistent
    assert not IncrementalPotentials(2, [(0, 1, 1.0), (1, 0, -2.0)]).initially_consistent
    graph = IncrementalPotentials(1)
    assert graph.add_edge(0, 0, -1.0, 7) == {7}
    assert graph.add_edge(0, 0, 0.0) is None
