"""The temporal side of one search tree: restrictions, Constraints(q) (Fig. 6), pruning (Fig. 7/8).

A :class:`Timeline` wraps the temporal problem of a TDCSP — the original one for the
forward tree, the inverted one (time counted backwards from the target, §VII end) for
the backward tree — and answers, for a tree node's restrictions and a time:

* which arcs with domain constraints may cover that time (``candidates``);
* a random admissible set of mutually parallel arcs (``constraints``, Fig. 6): the
  arcs that must cover the time first (all of them: two in sequence share a node pinned
  at the time), then the others in a random order, an arc joins unless it is ordered
  before or after an arc already in the set (``IsConnected``), and only if it may cover
  the time; when a split node's [0, 0] arc joins, the arcs meeting it at that instant
  join too (eq. 3 with closed intervals: at x_n the arcs into and out of the node hold
  as well);
* the restrictions after a new configuration at that time, given which arcs' domain
  constraints fail there (``restrict``: Fig. 7 with the split of Fig. 8, then AC-3).
"""

from __future__ import annotations

import networkx as nx
import numpy as np

from stratgraph_cli.model.tdcsp import TDCSP
from stratgraph_cli.temporal.ac3 import (
    DEFAULT_EPSILON, Restrictions, ac3, arc_table, covers, ended_or_later, initial_restrictions, restrict_at,
)
from stratgraph_cli.temporal.problem import TemporalProblem


def reachability(tdcsp: TDCSP) -> dict[str, set[str]]:
    """For each variable, the variables reachable from it along arcs (itself included)."""
    g = nx.DiGraph()
    g.add_nodes_from(tdcsp.variables)
    g.add_edges_from((a.source, a.target) for a in tdcsp.arcs)
    return {v: set(nx.descendants(g, v)) | {v} for v in tdcsp.variables}


class Timeline:
    """Restriction bookkeeping of one tree on ``tdcsp`` (``inverted`` for the backward tree).

    ``arcs`` are the indices (``TemporalArc.index``) of the arcs whose domain constraints
    the planner evaluates, in TDCSP order.
    """

    def __init__(self, tdcsp: TDCSP, arcs: list[int], inverted: bool = False,
                 problem: TemporalProblem | None = None) -> None:
        forward = problem if problem is not None else TemporalProblem.from_tdcsp(tdcsp)
        self.tdcsp = tdcsp
        self.inverted = inverted
        self.problem = forward.inverted() if inverted else forward
        self.arcs = list(arcs)
        self.all_arcs = [a.index for a in tdcsp.arcs]  # Fig. 6 orders every arc, constrained or not
        by_index = {a.index: a for a in tdcsp.arcs}
        self.constraint = {k: forward.constraint_of_arc(k) for k in self.all_arcs}
        reach = reachability(tdcsp)
        ends = {k: (by_index[k].source, by_index[k].target) for k in self.all_arcs}
        # ordered[k]: the arcs entirely before or after arc k (IsConnected), k itself included
        self.ordered: dict[int, frozenset[int]] = {
            k: frozenset(m for m in self.all_arcs
                         if m == k or ends[m][0] in reach[ends[k][1]] or ends[k][0] in reach[ends[m][1]])
            for k in self.all_arcs}
        # a split node's [0, 0] arc n -> n.out holds at one instant x_n = x_n.out, at which
        # (closed intervals, eq. 3) the arcs into n and out of n.out hold too
        self.instant: dict[int, tuple[int, ...]] = {
            k: tuple(m for m in self.all_arcs if m != k and (ends[m][1] == ends[k][0] or ends[m][0] == ends[k][1]))
            for k in self.all_arcs if by_index[k].intervals == ((0.0, 0.0),)}
        self.index = self.problem.index
        self.constraint_set = frozenset(self.arcs)
        table = arc_table(self.problem)
        # per arc, (i, j, U) of its AC-3 arc x_j − x_i ∈ U in this tree's problem
        self._arc = {k: table.arcs[table.arc_of_constraint[self.constraint[k]]][1:] for k in self.all_arcs}

    def _may_cover(self, restrictions: Restrictions, k: int, time: float) -> bool:
        """Whether arc ``k`` may cover ``time`` (Fig. 6, line 6: ``may_be_active``)."""
        i, j, union = self._arc[k]
        return covers(restrictions[i], restrictions[j], union, time)

    def initial(self, pin: dict[str, float]) -> Restrictions | None:
        """Arc-consistent restrictions with variables pinned to times (s), or None."""
        return initial_restrictions(self.problem, pin)

    def candidates(self, restrictions: Restrictions, time: float) -> list[int]:
        """Arcs (indices) that may cover ``time`` under ``restrictions``, in TDCSP order."""
        return [k for k in self.arcs if self._may_cover(restrictions, k, time)]

    def constraints(self, restrictions: Restrictions, time: float, rng: np.random.Generator,
                    instants: bool = True) -> list[int]:
        """Fig. 6: a random admissible set of parallel arcs that may be active at ``time``;
        every arc takes part in the choice, the constrained ones of it are returned.
        ``instants=False`` leaves out the split nodes' [0, 0] arcs that need not cover the
        time: the set of a state that has not yet arrived at those nodes."""
        chosen: list[int] = []
        blocked: set[int] = set()
        for k in self.all_arcs:  # an arc that must cover the time is in every admissible set
            # (its ends in this tree's time: the backward tree's are swapped); two such arcs
            # in sequence share a node pinned at the time, where both hold (closed intervals)
            i, j, _ = self._arc[k]
            if restrictions[i].hi <= time <= restrictions[j].lo:
                chosen.append(k)
                blocked |= self.ordered[k]
        for k in _shuffled(self.all_arcs, rng):
            if k in blocked or (not instants and k in self.instant):
                continue
            if self._may_cover(restrictions, k, time):
                chosen.append(k)
                blocked |= self.ordered[k]
        for k in list(chosen):
            for m in self.instant.get(k, ()):
                if m not in chosen and self._may_cover(restrictions, m, time):
                    chosen.append(m)
        return sorted(k for k in chosen if k in self.constraint_set)

    def restrict(self, restrictions: Restrictions, time: float, invalid: list[int],
                 before: float | None = None) -> Restrictions | None:
        """Restrictions after a configuration at ``time`` where the arcs ``invalid`` fail.

        Fig. 7/8 on a path of waypoints: the motion from the parent (at time ``before``)
        to this waypoint has no waypoint in between, so a failing arc either ended by the
        parent (x_to ≤ before) or starts after this waypoint (x_from ≥ time + ε); with
        ``before=None`` (a root) the split of Fig. 8 at time ± ε. Then AC-3.
        """
        if not invalid:
            return restrictions
        if before is None:
            return restrict_at(self.problem, restrictions, time, [self.constraint[k] for k in invalid])
        dom = list(restrictions)
        changed: set[int] = set()
        for k in invalid:
            i, j, union = self._arc[k]
            new_i, new_j = ended_or_later(dom[i], dom[j], union, before, time + DEFAULT_EPSILON)
            if not new_i.intervals or not new_j.intervals:
                return None
            for v, new in ((i, new_i), (j, new_j)):
                if new != dom[v]:
                    dom[v] = new
                    changed.add(v)
        return ac3(self.problem, tuple(dom), changed) if changed else restrictions

    def value(self, restrictions: Restrictions, var: str):
        """The restriction (IntervalUnion) of variable ``var``."""
        return restrictions[self.index[var]]


def _shuffled(items: list[int], rng: np.random.Generator) -> list[int]:
    """``items`` in a random order (Fisher-Yates on ``rng.random()``: a piece has a few
    arcs, for which NumPy's ``permutation`` costs several times as much)."""
    order = list(items)
    for i in range(len(order) - 1, 0, -1):
        j = int(rng.random() * (i + 1))
        order[i], order[j] = order[j], order[i]
    return order
