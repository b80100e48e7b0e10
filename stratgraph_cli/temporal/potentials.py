"""Incremental consistency of difference constraints by potentials (sparse, no matrix).

Same distance-graph convention as :mod:`stratgraph_cli.temporal.stp`: an edge
``u → v`` of weight ``w`` is ``x_v − x_u ≤ w`` (seconds). The graph is kept as
adjacency lists together with a *potential* ``x`` — an assignment satisfying every
edge, i.e. a solution of the current STP. Inserting an edge the potential already
satisfies costs O(1); otherwise the potential is repaired by a Dijkstra-like pass over
the reduced costs that visits only the nodes whose value must drop (Cotton & Maler
2006, in the spirit of Ramalingam–Reps). If that pass reaches the edge's own source,
the edge closes a negative cycle: it is rejected and the cycle's edges are its
explanation. Removing edges (``undo``) keeps the potential valid, so backtracking is
free. Memory is O(n + m).
"""

from __future__ import annotations

import heapq
from collections.abc import Iterable

from stratgraph_cli.temporal.stp import Edge

#: Slack (s) within which an edge counts as satisfied by the potential: a cycle must be
#: shorter than −SLACK to be negative. Point windows and [0, 0] arcs give edge pairs
#: w, −w whose sums round to −1e-16 instead of 0, which exact comparison took for an
#: inconsistency.
SLACK = 1e-9


class IncrementalPotentials:
    """A growing/shrinking set of edges with a feasible potential and negative-cycle explanations.

    ``state`` is the number of inserted edges; ``undo(s)`` removes the edges inserted
    after state s. ``initially_consistent`` tells whether the initial edges admit a
    solution (if not, they are not all inserted).
    """

    def __init__(self, n: int, edges: Iterable[Edge] = ()) -> None:
        self.n = n
        self.x: list[float] = [0.0] * n
        self._out: list[list[tuple[int, float, int]]] = [[] for _ in range(n)]
        self._edges: list[tuple[int, int, float, int]] = []  # (u, v, w, tag) in insertion order
        self.initially_consistent = all(self.add_edge(u, v, w) is None for u, v, w in edges)
        self.base = self.state

    @property
    def state(self) -> int:
        return len(self._edges)

    def edges(self) -> list[Edge]:
        """The current edges (u, v, w) in insertion order."""
        return [(u, v, w) for u, v, w, _ in self._edges]

    def add_edge(self, u: int, v: int, w: float, tag: int = -1) -> set[int] | None:
        """Insert ``x_v − x_u ≤ w``. None when accepted; otherwise (and nothing changes)
        the set of tags (≥ 0) of the edges that close a negative cycle with it
        (the new edge's own tag included)."""
        x = self.x
        gamma_v = x[u] + w - x[v]
        if gamma_v >= -SLACK:
            self._out[u].append((v, w, len(self._edges)))
            self._edges.append((u, v, w, tag))
            return None
        if u == v:
            return {tag} if tag >= 0 else set()
        out = self._out
        new: dict[int, float] = {}
        gamma = {v: gamma_v}
        pred: dict[int, int] = {}
        heap = [(gamma_v, v)]
        while heap:
            g, s = heapq.heappop(heap)
            if s in new or g > gamma[s]:
                continue
            xs = x[s] + g
            new[s] = xs
            for t, wt, eid in out[s]:
                if t in new:
                    continue
                gt = xs + wt - x[t]
                if gt < gamma.get(t, -SLACK):
                    if t == u:
                        return self._cycle_tags(u, v, s, eid, pred, tag)
                    gamma[t] = gt
                    pred[t] = eid
                    heapq.heappush(heap, (gt, t))
        for s, xs in new.items():
            x[s] = xs
        self._out[u].append((v, w, len(self._edges)))
        self._edges.append((u, v, w, tag))
        return None

    def _cycle_tags(self, u: int, v: int, last: int, last_edge: int, pred: dict[int, int], tag: int) -> set[int]:
        """Tags of the cycle u → v (new edge) ⇝ last → u (``last_edge``) along ``pred``."""
        edges = self._edges
        tags = {tag} if tag >= 0 else set()
        t_edge = edges[last_edge][3]
        if t_edge >= 0:
            tags.add(t_edge)
        node = last
        while node != v:
            eid = pred[node]
            a, _, _, t_edge = edges[eid]
            if t_edge >= 0:
                tags.add(t_edge)
            node = a
        return tags

    def undo(self, state: int) -> None:
        """Remove the edges inserted after ``state`` (the potential stays feasible)."""
        edges, out = self._edges, self._out
        while len(edges) > state:
            u = edges.pop()[0]
            out[u].pop()

    def satisfied(self, u: int, v: int, w: float) -> bool:
        """Whether the current potential satisfies ``x_v − x_u ≤ w`` (not entailment)."""
        return self.x[v] - self.x[u] <= w + SLACK
