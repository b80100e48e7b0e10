"""Simple temporal problems (one interval per constraint) by shortest paths.

Distance graph convention: an edge ``u → v`` with weight ``w`` is the constraint
``x_v − x_u ≤ w`` (seconds); ``lo ≤ x_j − x_i ≤ hi`` is the pair of edges ``i → j``
(``hi``) and ``j → i`` (``−lo``). The STP is consistent iff the graph has no negative
cycle; the shortest-path matrix ``D`` is then its minimal network: x_j − x_i ranges
exactly over ``[−D[j, i], D[i, j]]``. ``x_v = −D[v, origin]`` is the earliest solution.

- :func:`floyd_warshall`: vectorised (numpy) O(n³), for dense networks;
- :func:`bellman_ford` / :func:`johnson`: O(n·m) / O(n·m log n), for sparse networks;
- :class:`IncrementalSTP`: the matrix maintained under single-edge insertion in O(n²)
  with undo marks and optional shortest-path provenance (used by the disjunctive
  solver to explain inconsistencies).
"""

from __future__ import annotations

import heapq
import math
from collections import deque
from collections.abc import Iterable, Sequence

import numpy as np

from stratgraph_cli.temporal import kernels

INF = math.inf

Edge = tuple[int, int, float]  #: (u, v, w): x_v − x_u ≤ w


def interval_edges(i: int, j: int, lo: float, hi: float) -> list[Edge]:
    """Edges of ``lo ≤ x_j − x_i ≤ hi`` (infinite bounds give no edge)."""
    out = []
    if hi != INF:
        out.append((i, j, hi))
    if lo != -INF:
        out.append((j, i, -lo))
    return out


def weight_matrix(n: int, edges: Iterable[Edge]) -> np.ndarray:
    """Dense n×n weights: 0 on the diagonal, ``inf`` without an edge, min over parallel edges."""
    w = np.full((n, n), INF)
    np.fill_diagonal(w, 0.0)
    for u, v, c in edges:
        if c < w[u, v]:
            w[u, v] = c
    return w


def floyd_warshall(weights: np.ndarray) -> np.ndarray | None:
    """All-pairs shortest paths (vectorised, one numpy pass per pivot); None on a negative cycle."""
    d = np.array(weights, dtype=float)
    for k in range(d.shape[0]):
        np.minimum(d, d[:, k, None] + d[None, k, :], out=d)
    if (np.diagonal(d) < 0).any():
        return None
    return d


def bellman_ford(n: int, edges: Sequence[Edge], source: int | None = None) -> list[float] | None:
    """Shortest distances from ``source`` (queue-based Bellman–Ford); ``source=None`` is a
    virtual source joined to every node by weight 0 (Johnson's potentials). None on a
    negative cycle reachable from the source."""
    adjacency: list[list[tuple[int, float]]] = [[] for _ in range(n)]
    for u, v, w in edges:
        adjacency[u].append((v, w))
    dist = [INF] * n
    if source is None:
        dist = [0.0] * n
        queue = deque(range(n))
    else:
        dist[source] = 0.0
        queue = deque([source])
    in_queue = [False] * n
    for v in queue:
        in_queue[v] = True
    relaxations = [0] * n
    while queue:
        u = queue.popleft()
        in_queue[u] = False
        du = dist[u]
        for v, w in adjacency[u]:
            if du + w < dist[v]:
                dist[v] = du + w
                if not in_queue[v]:
                    relaxations[v] += 1
                    if relaxations[v] > n:
                        return None
                    in_queue[v] = True
                    queue.append(v)
    return dist


def johnson(n: int, edges: Sequence[Edge]) -> np.ndarray | None:
    """All-pairs shortest paths for sparse graphs: Bellman–Ford potentials, then Dijkstra
    from every node on the reweighted (non-negative) edges. None on a negative cycle."""
    h = bellman_ford(n, edges)
    if h is None:
        return None
    adjacency: list[list[tuple[int, float]]] = [[] for _ in range(n)]
    for u, v, w in edges:
        adjacency[u].append((v, w + h[u] - h[v]))
    d = np.full((n, n), INF)
    for s in range(n):
        dist = [INF] * n
        dist[s] = 0.0
        heap = [(0.0, s)]
        while heap:
            du, u = heapq.heappop(heap)
            if du > dist[u]:
                continue
            for v, w in adjacency[u]:
                nd = du + w
                if nd < dist[v]:
                    dist[v] = nd
                    heapq.heappush(heap, (nd, v))
        row = np.array(dist)
        d[s] = row - h[s] + np.array(h)
    return d


def shortest_paths(n: int, edges: Sequence[Edge]) -> np.ndarray | None:
    """APSP choosing Floyd–Warshall for dense and Johnson for sparse graphs."""
    if len(edges) * 8 >= n * n:
        return floyd_warshall(weight_matrix(n, edges))
    return johnson(n, edges)


def dense_bytes(n: int, capacity: int, track: bool = False) -> int:
    """Memory (bytes) an :class:`IncrementalSTP` of n nodes and ``capacity`` states allocates."""
    return capacity * n * n * (12 if track else 8)


class IncrementalSTP:
    """Shortest-path matrix of a distance graph under edge insertion, with undo.

    ``add_edge`` costs O(n²) (one compiled loop, :mod:`~stratgraph_cli.temporal.kernels`):
    D' = min(D, D[:, u] + w + D[v, :]). States are
    numbered 0 (the initial graph) … ``state``; ``undo(s)`` returns to state s. With
    ``track=True`` it records, per matrix entry, the insertion that last shortened it,
    so :meth:`path_tags` lists the tags of the edges on a shortest path.
    """

    def __init__(self, n: int, edges: Iterable[Edge] = (), *, track: bool = False, capacity: int = 64) -> None:
        d = floyd_warshall(weight_matrix(n, edges))
        self.n = n
        self.initially_consistent = d is not None
        if d is None:
            d = weight_matrix(n, ())
        self.track = track
        self._d = np.empty((capacity, n, n))
        self._d[0] = d
        self._via = np.zeros((capacity if track else 1, n, n), dtype=np.int32)
        # per state e ≥ 1: the edge (u, v) and tag it inserted
        self._edge_u = np.full(capacity, -1, dtype=np.int64)
        self._edge_v = np.full(capacity, -1, dtype=np.int64)
        self._edge_tag = np.full(capacity, -1, dtype=np.int64)
        self.state = 0

    @property
    def matrix(self) -> np.ndarray:
        """The current shortest-path matrix (do not modify)."""
        return self._d[self.state]

    def matrix_at(self, state: int) -> np.ndarray:
        return self._d[state]

    def distance(self, u: int, v: int) -> float:
        """Tightest bound on x_v − x_u."""
        return float(self._d[self.state, u, v])

    def _grow(self) -> None:
        cap = self._d.shape[0] * 2
        d = np.empty((cap,) + self._d.shape[1:])
        d[: self._d.shape[0]] = self._d
        self._d = d
        if self.track:
            via = np.zeros((cap,) + self._via.shape[1:], dtype=np.int32)
            via[: self._via.shape[0]] = self._via
            self._via = via
        for name in ("_edge_u", "_edge_v", "_edge_tag"):
            old = getattr(self, name)
            new = np.full(cap, -1, dtype=np.int64)
            new[: old.shape[0]] = old
            setattr(self, name, new)

    def add_edge(self, u: int, v: int, w: float, tag: int = -1) -> bool:
        """Insert ``x_v − x_u ≤ w``; False (and no change) if it closes a negative cycle."""
        return self._insert(u, v, w, tag, False) > 0

    def tighten(self, u: int, v: int, w: float, tag: int = -1) -> bool | None:
        """:meth:`add_edge` unless the current matrix already implies ``x_v − x_u ≤ w``:
        then None, and no new state."""
        result = self._insert(u, v, w, tag, True)
        return None if result == 0 else result > 0

    def _insert(self, u: int, v: int, w: float, tag: int, skip_entailed: bool) -> int:
        s = self.state
        if s + 1 >= self._d.shape[0]:
            self._grow()
        result = kernels.add_edge(self._d, self._via, self._edge_u, self._edge_v, self._edge_tag,
                                  s, u, v, float(w), tag, self.track, skip_entailed)
        if result > 0:
            self.state = s + 1
        return result

    def add_interval(self, i: int, j: int, lo: float, hi: float, tag: int = -1) -> bool:
        """Insert ``lo ≤ x_j − x_i ≤ hi``; False (and no change) if inconsistent."""
        mark = self.state
        for u, v, w in interval_edges(i, j, lo, hi):
            if not self.add_edge(u, v, w, tag):
                self.undo(mark)
                return False
        return True

    def undo(self, state: int) -> None:
        """Return to an earlier state number."""
        self.state = state

    def path_tags(self, u: int, v: int, state: int | None = None) -> set[int]:
        """Tags (≥ 0) of the inserted edges on a shortest u → v path in ``state``."""
        if not self.track:
            raise ValueError("IncrementalSTP was built without track=True")
        return set(kernels.path_tags(self._via, self._edge_u, self._edge_v, self._edge_tag,
                                     u, v, self.state if state is None else state).tolist())
