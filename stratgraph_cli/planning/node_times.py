"""Earliest node times: the fastest timing of a planned path that the strategy allows.

The search times its path with random slow-downs (NextTime, §VII), and the shortcut
shortens the path without moving its node times, so after the shortcut most phases
(the spans between consecutive distinct node times) last longer than their motions
need. :func:`earliest_node_times` moves every node time as early as the temporal
constraints allow, given a least duration for every phase. It keeps

* the order of the node times, ties included, so every phase keeps its set of active
  constraints C(t) (eq. 3) and the path stays valid;
* for every disjunctive constraint, the disjunct the current times satisfy;
* ``INSIDE`` (1 µs) off every temporal bound the earliest times come to rest on.

What is left is a simple temporal network (Dechter, Meiri and Pearl 1991): constraints
x_j − x_i ≤ w. Its earliest solution is x_v = −d(v, origin), the shortest-path distance
from v to the time origin in the distance graph, found here by Bellman–Ford (a piece has
a few dozen variables at most).
"""

from __future__ import annotations

import math

from stratgraph_cli.temporal.problem import TemporalProblem

#: Node times closer than this (s) are one instant (a tie that is kept).
TIE = 1e-9
#: Tolerance (s) when finding the disjunct the current node times satisfy.
HOLDS = 1e-6
#: The earliest times keep this far (s) inside every temporal bound they come to rest
#: on, so that round-off in a later check (verify) cannot put them outside.
INSIDE = 1e-6


def active_arcs(ends: dict[int, tuple[str, str]], assignment: dict[str, float], t: float,
                tol: float = 1e-9) -> list[int]:
    """C(t) (eq. 3) for a node-time assignment: the arcs of ``ends`` (index → (from, to)
    variables) with x_from ≤ t ≤ x_to (s, ± ``tol``)."""
    return [k for k, (a, b) in ends.items() if assignment[a] - tol <= t <= assignment[b] + tol]


def distinct_times(assignment: dict[str, float]) -> list[float]:
    """The distinct node times (s) of an assignment, ascending (ties within ``TIE`` merged)."""
    out: list[float] = []
    for t in sorted(assignment.values()):
        if not out or t - out[-1] > TIE:
            out.append(t)
    return out


def earliest_node_times(problem: TemporalProblem, assignment: dict[str, float], least: list[float],
                        start: str) -> dict[str, float] | None:
    """The earliest node times (variable → s) consistent with ``problem`` that keep the
    start where it is, the order of ``assignment`` and, between the p-th and (p+1)-th of
    its :func:`distinct_times`, at least ``least[p]`` seconds; None when there are none
    (a least duration longer than the constraints allow) or when ``assignment`` does not
    satisfy ``problem``."""
    names = problem.variables
    n = len(names)
    origin = n
    values = [assignment[v] for v in names]
    edges: list[tuple[int, int, float]] = []  # (u, v, w): x_v − x_u ≤ w

    def bound(u: int, v: int, lo: float, hi: float, inner: float = 0.0) -> None:
        if hi - lo > 4.0 * inner:  # keep ``inner`` off both ends (a point interval stays one)
            lo, hi = lo + inner, hi - inner
        if hi < math.inf:
            edges.append((u, v, hi))
        if lo > -math.inf:
            edges.append((v, u, -lo))

    for constraint in problem.constraints:
        chosen = next((d for d in constraint.disjuncts if d.holds(values, HOLDS)), None)
        if chosen is None:
            return None
        bound(origin if chosen.source is None else chosen.source, chosen.target, chosen.lo, chosen.hi, INSIDE)
    s = problem.index[start]
    bound(origin, s, values[s], values[s])
    for i in range(n):
        edges.append((i, origin, 0.0))  # every x_i ≥ 0
    order = sorted(range(n), key=lambda i: values[i])
    gap = -1
    for a, b in zip(order, order[1:]):
        if values[b] - values[a] <= TIE:
            bound(a, b, 0.0, 0.0)
        else:
            gap += 1
            bound(a, b, least[gap], math.inf)
    # shortest distances to the origin: relax d(u) ≤ w + d(v) for every edge (u, v, w)
    distance = [math.inf] * (n + 1)
    distance[origin] = 0.0
    for _ in range(n + 1):
        changed = False
        for u, v, w in edges:
            if distance[v] + w < distance[u] - 1e-12:
                distance[u] = distance[v] + w
                changed = True
        if not changed:
            return {name: 0.0 - float(distance[i]) for i, name in enumerate(names)}
    return None  # a negative cycle: no times meet every constraint
