"""Simple temporal problems (one interval per constraint) by shortest paths.

Distance graph convention: an edge ``u → v`` with weight ``w`` is the constraint
``x_v − x_u ≤ w`` (seconds); ``lo ≤ x_j − x_i ≤ hi`` is the pair of edges ``i → j``
(``hi``) and ``j → i`` (``−lo``). The STP is consistent iff the graph has no negative
cycle; the shortest-path matrix ``D`` is then its minimal network: x_j − x_i ranges
exactly over ``[−D[j, i], D[i, j]]``. ``x_v = −D[v, origin]`` is the earliest solution.

- :func:`floyd_warshall`: vectorised (numpy) O(n³), for dense networks;
- sparse networks: :mod:`~stratgraph_cli.temporal.potentials` (incremental potentials,
  Bellman–Ford in bulk, Dijkstra on reduced costs).

Weights may be floats (seconds) or integers (the engine's units).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np

INF = math.inf

Edge = tuple  #: (u, v, w): x_v − x_u ≤ w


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
    import numpy as np

    w = np.full((n, n), INF)
    np.fill_diagonal(w, 0.0)
    for u, v, c in edges:
        if c < w[u, v]:
            w[u, v] = c
    return w


def floyd_warshall(weights: np.ndarray) -> np.ndarray | None:
    """All-pairs shortest paths (vectorised, one numpy pass per pivot); None on a negative cycle."""
    import numpy as np

    d = np.array(weights, dtype=float)
    for k in range(d.shape[0]):
        np.minimum(d, d[:, k, None] + d[None, k, :], out=d)
    if (np.diagonal(d) < 0).any():
        return None
    return d
