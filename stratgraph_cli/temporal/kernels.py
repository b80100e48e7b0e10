"""Compiled (numba) shortest-path stack operations of
:class:`~stratgraph_cli.temporal.stp.IncrementalSTP`; :func:`insert_edge` is also the
edge insertion of the compiled search (:mod:`~stratgraph_cli.temporal.dense_search`).

At the sizes the dense search handles (tens of nodes) numpy's per-call overhead, not
arithmetic, dominated: one edge insertion was ~6 numpy calls on a 36×36 matrix. These
kernels do each step in one compiled loop on preallocated arrays, with exactly the
arithmetic of the numpy expressions they replace (results are bit-identical).

Matrices are shortest-path stacks ``d[state, u, v]`` (seconds: bound on x_v − x_u) and
``via[state, u, v]``, the state whose insertion last shortened the entry (0: initial).
``cache=True`` keeps the machine code on disk, so only the first run compiles.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def insert_edge(d: np.ndarray, via: np.ndarray, s: int, u: int, v: int, w: float, track: bool) -> None:
    """State s + 1 := state s with edge u → v (x_v − x_u ≤ w) added:
    d' = min(d, d[:, u] + w + d[v, :]); with ``track`` the shortened entries of ``via``
    get s + 1, the others are copied."""
    n = d.shape[1]
    src = d[s]
    out = d[s + 1]
    row_v = src[v]
    for i in range(n):
        a = src[i, u] + w
        for j in range(n):
            c = a + row_v[j]
            old = src[i, j]
            if c < old:
                out[i, j] = c
                if track:
                    via[s + 1, i, j] = s + 1
            else:
                out[i, j] = old
                if track:
                    via[s + 1, i, j] = via[s, i, j]


@njit(cache=True)
def add_edge(d: np.ndarray, via: np.ndarray, edge_u: np.ndarray, edge_v: np.ndarray, edge_tag: np.ndarray,
             s: int, u: int, v: int, w: float, tag: int, track: bool, skip_entailed: bool) -> int:
    """Insert u → v (x_v − x_u ≤ w, ``tag``) on top of state s as state s + 1 (the
    arrays must hold s + 2 states): 1 if inserted, −1 if it closes a negative cycle
    (nothing changes), 0 if ``skip_entailed`` and state s already implies it."""
    if skip_entailed and d[s, u, v] <= w:
        return 0
    if d[s, v, u] + w < 0:
        return -1
    insert_edge(d, via, s, u, v, w, track)
    edge_u[s + 1] = u
    edge_v[s + 1] = v
    edge_tag[s + 1] = tag
    return 1


@njit(cache=True, inline="always")
def path_tags_into(via: np.ndarray, edge_u: np.ndarray, edge_v: np.ndarray, edge_tag: np.ndarray,
                   u: int, v: int, state: int, out: np.ndarray, mark: np.ndarray, stamp: int, n: int, skip: int,
                   stack: np.ndarray) -> int:
    """Append to ``out[n:]`` the tags (≥ 0, ≠ ``skip``, each once: ``mark[tag]`` is set
    to ``stamp``) of the inserted edges on a shortest u → v path in ``state``
    (``edge_*[e]``: the edge inserted by state e); the new length. ``stack``: (≥ 2·states
    + 4) × 3 scratch. Allocates nothing."""
    top = 1
    stack[0, 0] = u
    stack[0, 1] = v
    stack[0, 2] = state
    while top:
        top -= 1
        p = stack[top, 0]
        q = stack[top, 1]
        s = stack[top, 2]
        if p == q:
            continue
        e = via[s, p, q]
        if e <= 0:
            continue
        tag = edge_tag[e]
        if tag >= 0 and tag != skip and mark[tag] != stamp:
            mark[tag] = stamp
            out[n] = tag
            n += 1
        stack[top, 1] = edge_u[e]
        stack[top, 2] = e - 1
        stack[top + 1, 0] = edge_v[e]
        stack[top + 1, 1] = q
        stack[top + 1, 2] = e - 1
        top += 2
    return n


@njit(cache=True)
def path_tags(via: np.ndarray, edge_u: np.ndarray, edge_v: np.ndarray, edge_tag: np.ndarray,
              u: int, v: int, state: int) -> np.ndarray:
    """The distinct tags (≥ 0) of the inserted edges on a shortest u → v path in ``state``."""
    out = np.empty(edge_tag.shape[0], dtype=np.int64)
    mark = np.zeros(max(edge_tag.max(), 0) + 1, dtype=np.int64)
    stack = np.empty((2 * via.shape[0] + 4, 3), dtype=np.int64)
    n = path_tags_into(via, edge_u, edge_v, edge_tag, u, v, state, out, mark, 1, 0, -1, stack)
    return out[:n]
