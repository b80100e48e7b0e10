"""Simple temporal problems: Floyd–Warshall, Bellman–Ford and Johnson agree, the
incremental matrix equals the batch one, and its provenance names real negative cycles."""

from __future__ import annotations

import math

import numpy as np

from stratgraph_cli.temporal.stp import (
    IncrementalSTP,
    bellman_ford,
    floyd_warshall,
    interval_edges,
    johnson,
    shortest_paths,
    weight_matrix,
)


def random_edges(rng, n, m, low=-3, high=10):
    return [(int(u), int(v), float(rng.integers(low, high))) for u, v in
            (rng.choice(n, size=2, replace=False) for _ in range(m))]


def test_all_pairs_methods_agree_and_detect_negative_cycles(rng):
    consistent = inconsistent = 0
    for _ in range(60):
        n = int(rng.integers(2, 9))
        edges = random_edges(rng, n, int(rng.integers(1, 3 * n)))
        dense = floyd_warshall(weight_matrix(n, edges))
        sparse = johnson(n, edges)
        if dense is None:
            inconsistent += 1
            assert sparse is None and bellman_ford(n, edges) is None
            continue
        consistent += 1
        np.testing.assert_array_equal(dense, sparse)
        np.testing.assert_array_equal(dense, shortest_paths(n, edges))
        for s in range(n):
            assert bellman_ford(n, edges, s) == dense[s].tolist()
    assert consistent > 5 and inconsistent > 5


def test_minimal_network_is_the_tightest_interval():
    # 1 ≤ b − a ≤ 4, 2 ≤ c − b ≤ 3, c − a ≤ 5 → b − a ∈ [1, 3], c − a ∈ [3, 5]
    edges = interval_edges(0, 1, 1, 4) + interval_edges(1, 2, 2, 3) + interval_edges(0, 2, -math.inf, 5)
    d = floyd_warshall(weight_matrix(3, edges))
    assert (-d[1, 0], d[0, 1]) == (1.0, 3.0) and (-d[2, 0], d[0, 2]) == (3.0, 5.0)


def path_weight(edges, start, end):
    """Total weight of the edges, which must chain from start to end using each once."""
    total, at, remaining = 0.0, start, list(edges)
    while at != end:
        step = next(e for e in remaining if e[0] == at)
        remaining.remove(step)
        total += step[2]
        at = step[1]
    assert not remaining
    return total


def test_incremental_insertion_matches_batch_and_undo_restores(rng):
    for _ in range(30):
        n = int(rng.integers(2, 8))
        stp = IncrementalSTP(n, track=True, capacity=2)
        accepted = []
        by_tag = {}
        for tag, (u, v, w) in enumerate(random_edges(rng, n, 3 * n)):
            mark = stp.state
            before = stp.matrix.copy()
            if stp.add_edge(u, v, w, tag):
                accepted.append((u, v, w))
                by_tag[tag] = (u, v, w)
                np.testing.assert_array_equal(stp.matrix, floyd_warshall(weight_matrix(n, accepted)))
            else:
                # rejected: it would close a negative cycle; the provenance names one
                assert floyd_warshall(weight_matrix(n, accepted + [(u, v, w)])) is None
                assert stp.state == mark
                np.testing.assert_array_equal(stp.matrix, before)
                cycle = [by_tag[t] for t in stp.path_tags(v, u)]
                assert path_weight(cycle, v, u) + w < 0
        if len(accepted) > 2:
            stp.undo(1)
            np.testing.assert_array_equal(stp.matrix, floyd_warshall(weight_matrix(n, accepted[:1])))


def test_path_tags_are_a_path_of_the_claimed_length(rng):
    for _ in range(30):
        n = int(rng.integers(3, 8))
        stp = IncrementalSTP(n, track=True)
        edges = {}
        for tag, (u, v, w) in enumerate(random_edges(rng, n, 3 * n, low=0)):
            if stp.add_edge(u, v, w, tag):
                edges[tag] = (u, v, w)
        for p in range(n):
            for q in range(n):
                if p == q or math.isinf(stp.distance(p, q)):
                    continue
                chosen = [edges[t] for t in stp.path_tags(p, q)]
                assert path_weight(chosen, p, q) == stp.distance(p, q)
