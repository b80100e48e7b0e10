"""Compiled (numba) inner loops of the dense disjunctive search.

At the sizes the dense search handles (tens of nodes) numpy's per-call overhead, not
arithmetic, dominated: one edge insertion was ~6 numpy calls on a 36×36 matrix. These
kernels do each step in one compiled loop on the preallocated arrays of
:class:`~stratgraph_cli.temporal.stp.IncrementalSTP` and the solver, with exactly the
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


@njit(cache=True)
def path_tags(via: np.ndarray, edge_u: np.ndarray, edge_v: np.ndarray, edge_tag: np.ndarray,
              u: int, v: int, state: int) -> np.ndarray:
    """Tags (≥ 0, with repeats) of the inserted edges on a shortest u → v path in
    ``state``, in the order a depth-first walk of the provenance meets them
    (``edge_*[e]``: the edge inserted by state e)."""
    cap = 64
    sp = np.empty(cap, dtype=np.int64)
    sq = np.empty(cap, dtype=np.int64)
    ss = np.empty(cap, dtype=np.int64)
    out = np.empty(16, dtype=np.int64)
    n_out = 0
    top = 1
    sp[0] = u
    sq[0] = v
    ss[0] = state
    while top:
        top -= 1
        p = sp[top]
        q = sq[top]
        s = ss[top]
        if p == q:
            continue
        e = via[s, p, q]
        if e <= 0:
            continue
        tag = edge_tag[e]
        if tag >= 0:
            if n_out == out.shape[0]:
                grown = np.empty(2 * n_out, dtype=np.int64)
                grown[:n_out] = out
                out = grown
            out[n_out] = tag
            n_out += 1
        if top + 2 > cap:
            cap *= 2
            sp2 = np.empty(cap, dtype=np.int64)
            sq2 = np.empty(cap, dtype=np.int64)
            ss2 = np.empty(cap, dtype=np.int64)
            sp2[:top] = sp[:top]
            sq2[:top] = sq[:top]
            ss2[:top] = ss[:top]
            sp, sq, ss = sp2, sq2, ss2
        sp[top] = p
        sq[top] = edge_u[e]
        ss[top] = e - 1
        sp[top + 1] = edge_v[e]
        sq[top + 1] = q
        ss[top + 1] = e - 1
        top += 2
    return out[:n_out]


@njit(cache=True)
def refuted_disjuncts(d: np.ndarray, source: np.ndarray, target: np.ndarray, lo: np.ndarray,
                      hi: np.ndarray, unknown: np.ndarray) -> np.ndarray:
    """Indices (ascending) of the ``unknown`` disjuncts lo ≤ x_t − x_s ≤ hi that the
    shortest-path matrix ``d`` rules out (D[t, s] < −hi or D[s, t] < lo); they are
    cleared in ``unknown``."""
    out = np.empty(source.shape[0], dtype=np.int64)
    m = 0
    for g in range(source.shape[0]):
        if not unknown[g]:
            continue
        s = source[g]
        t = target[g]
        if d[t, s] < -hi[g] or d[s, t] < lo[g]:
            unknown[g] = False
            out[m] = g
            m += 1
    return out[:m]


@njit(cache=True)
def most_active_open(d: np.ndarray, source: np.ndarray, target: np.ndarray, lo: np.ndarray,
                     hi: np.ndarray, starts: np.ndarray, sat: np.ndarray, activity: np.ndarray) -> int:
    """The constraint (first of the most active) with no true disjunct (``sat``) and
    none entailed by ``d`` (D[s, t] ≤ hi and −D[t, s] ≥ lo); −1 if there is none."""
    best = -1
    best_activity = -1.0
    n_g = source.shape[0]
    n_c = starts.shape[0]
    for k in range(n_c):
        if sat[k]:
            continue
        end = starts[k + 1] if k + 1 < n_c else n_g
        entailed = False
        for g in range(starts[k], end):
            s = source[g]
            t = target[g]
            if d[s, t] <= hi[g] and -d[t, s] >= lo[g]:
                entailed = True
                break
        if entailed:
            continue
        if best < 0 or activity[k] > best_activity:
            best = k
            best_activity = activity[k]
    return best
