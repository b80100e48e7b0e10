"""Feasible values of a (disjunctive) temporal problem: domains and the minimal network.

For an expression e = x_t − x_s (a variable is x_v − x_origin) the feasible values are
the union, over the consistent *component STPs* (one disjunct per constraint), of e's
range in each component. Here that union is swept from below by repeated decisions of
one incremental search (:class:`~stratgraph_cli.temporal.sparse_search.SparseSearch`
under assumptions, so every query reuses the nogoods learned by the previous ones):

1. every solution found gives its component; e's range there is two shortest paths
   (Dijkstra on the solution's reduced costs). The union of the ranges seen is a sound
   *under*-approximation of the feasible values;
2. *descent*: with ``a`` the least known value ≥ the frontier, "is there a solution with
   frontier ≤ e ≤ a − ½?" — yes gives a component with a smaller minimum, no proves ``a``;
3. *extension*: with ``[a, h]`` the known piece from ``a``, "is there one with e = h + ½?"
   — yes gives a component reaching past h (it contains h and h + 1: component ranges
   have integer ends), no proves that the piece ends at h; the frontier moves to h + ½.

Units are half nanoseconds (every bound doubled), so the ½ queries are integers and
every answer is exact. A problem without disjunctions has one component and needs no
query. Cost: per expression, one decision per proven end and one per component met
(2 per interval of the answer when the first solutions already show it); each decision
is NP-hard in general, cheap in practice with the shared nogoods.

``timeout``: what is proven so far is kept, the rest of each expression is bounded by
the AC-3 restrictions (a sound superset, ``exact`` False).
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass
from typing import TYPE_CHECKING

from stratgraph_cli.errors import TemporallyInconsistent
from stratgraph_cli.temporal.ac3 import initial_restrictions
from stratgraph_cli.temporal.compiled import INF, NS, CompiledProblem, compiled
from stratgraph_cli.temporal.decision import decide
from stratgraph_cli.temporal.intervals import NONNEGATIVE, IntervalUnion
from stratgraph_cli.temporal.potentials import distances
from stratgraph_cli.temporal.problem import TemporalProblem
from stratgraph_cli.collector import collector_paused
from stratgraph_cli.temporal.search_state import SearchTimeout
from stratgraph_cli.temporal.sparse_search import SparseSearch
from stratgraph_cli.temporal.stp import interval_edges

if TYPE_CHECKING:
    from stratgraph_cli.model.tdcsp import TDCSP

#: Units per second of the sweep: half nanoseconds.
HALF_NS = 2 * NS


@dataclass(frozen=True)
class Tightened:
    """Per variable its feasible values; per TCSP constraint (index → union) the feasible
    values of ``x_target − x_source`` (seconds). ``exact`` False: a sound superset."""

    variables: tuple[IntervalUnion, ...]
    constraints: dict[int, IntervalUnion]
    exact: bool


@dataclass(frozen=True)
class MinimalNetwork:
    """The tightened TDCSP for ``render --tightened``: ``arcs`` maps TemporalArc.index
    to the feasible values of t_target − t_source, ``variables`` each variable's
    feasible times (seconds)."""

    arcs: dict[int, IntervalUnion]
    variables: dict[str, IntervalUnion]
    exact: bool


class _Sweep:
    """The component ranges seen so far and the queries of one problem."""

    def __init__(self, c: CompiledProblem, pairs: list[tuple[int, int]], deadline: float | None) -> None:
        self.c = c
        self.pairs = pairs
        self.search = SparseSearch(c, deadline)
        self.known: dict[tuple[int, int], list[tuple]] = {p: [] for p in pairs}
        self.base = list(c.base_edges)
        self.queries = 0

    def record(self) -> None:
        """Add the ranges of every pair in the component of the search's solution."""
        c, search = self.c, self.search
        edges = self.base + [e for g in search.scenario() for e in c.edges[2 * g]]
        x = search.stp.x
        sources = {s for s, _ in self.pairs}
        for s in sources:
            out = distances(c.nodes, edges, x, s)
            back = distances(c.nodes, edges, x, s, reverse=True)
            for pair in self.pairs:
                if pair[0] == s:
                    t = pair[1]
                    self.known[pair].append((-back[t], out[t]))

    def feasible(self, s: int, t: int, lo, hi) -> bool:
        """Whether some solution has lo ≤ x_t − x_s ≤ hi (units); records its component."""
        self.queries += 1
        lit = self.search.add_atom(interval_edges(s, t, lo, hi))
        status, _ = self.search.run(assumptions=(lit,))
        if status == "consistent":
            self.record()
            return True
        return False

    def piece(self, pair: tuple[int, int], a) -> tuple:
        """The end of the connected union of known ranges from value ``a`` on."""
        h = a
        grown = True
        ranges = self.known[pair]
        while grown:
            grown = False
            for lo, hi in ranges:
                if lo <= h < hi:
                    h = hi
                    grown = True
        return h

    def sweep(self, pair: tuple[int, int], proven: list, state: dict) -> None:
        """Prove the feasible values of one pair into ``proven`` (pieces in units);
        ``state["frontier"]``: everything below it is decided."""
        s, t = pair
        while state["frontier"] != INF:
            frontier = state["frontier"]
            above = [max(lo, frontier) for lo, hi in self.known[pair] if hi >= frontier]
            if not above:
                if frontier == -INF or not self.feasible(s, t, frontier, INF):
                    state["frontier"] = INF
                    return
                continue
            a = min(above)
            if a > frontier and self.feasible(s, t, frontier, a - 1):
                continue  # a component with a smaller minimum
            h = self.piece(pair, a)
            while h != INF and self.feasible(s, t, h + 1, h + 1):
                h = self.piece(pair, h)
            proven.append((a, h))
            state["frontier"] = h + 1 if h != INF else INF


def _pairs(problem: TemporalProblem, c: CompiledProblem) -> tuple[list[tuple[int, int]], dict[int, tuple[int, int]]]:
    """Node pairs to sweep: (origin, v) per variable, (s, t) per scoped relative constraint."""
    pairs = [(c.origin, v) for v in range(c.n)]
    scoped = {}
    for k, con in enumerate(problem.constraints):
        scope = con.scope
        if scope is not None:
            s, t = scope
            scoped[k] = (c.origin if s is None else s, t)
    for pair in scoped.values():
        if pair not in pairs:
            pairs.append(pair)
    return pairs, scoped


def tighten(problem: TemporalProblem, timeout: float | None = None, *,
            deadline: float | None = None) -> Tightened | None:
    """Feasible values per variable and per TCSP constraint; None if inconsistent.

    ``timeout`` (s, or an absolute ``deadline`` of ``time.perf_counter()``): past it the
    result is a sound superset (``exact`` False)."""
    if deadline is None and timeout is not None:
        deadline = _time.perf_counter() + timeout
    with collector_paused():
        return _tighten(problem, deadline)


def _tighten(problem: TemporalProblem, deadline: float | None) -> Tightened | None:
    c = compiled(problem, HALF_NS)
    pairs, scoped = _pairs(problem, c)
    sweep = _Sweep(c, pairs, deadline)
    proven: dict[tuple[int, int], list] = {p: [] for p in pairs}
    states = {p: {"frontier": 0 if p[0] == c.origin else -INF} for p in pairs}  # x ≥ 0: nothing below 0
    try:
        status, _ = sweep.search.run()
        if status == "inconsistent":
            return None
        sweep.record()
        if not problem.disjunctive:  # one component: its ranges are exact
            for p in pairs:
                proven[p] = list(sweep.known[p])
                states[p]["frontier"] = INF
        for p in pairs:
            sweep.sweep(p, proven[p], states[p])
        exact = True
    except SearchTimeout:
        exact = False
    return _result(problem, c, pairs, scoped, proven, states, exact)


def _result(problem: TemporalProblem, c: CompiledProblem, pairs, scoped, proven, states, exact: bool) -> Tightened | None:
    """Seconds; each unfinished pair: its proven pieces plus the AC-3 bound above its frontier."""
    bounds: dict[tuple[int, int], IntervalUnion] = {}
    if not exact:
        restrictions = initial_restrictions(problem)
        if restrictions is None:
            return None
        for k, (s, t) in scoped.items():
            origin = IntervalUnion.point(0.0) if s == c.origin else restrictions[s]
            bounds[(s, t)] = problem.constraints[k].union.intersection(restrictions[t].difference_union(origin))
        for v in range(c.n):
            bounds[(c.origin, v)] = restrictions[v].intersection(NONNEGATIVE)
    unions = {}
    for p in pairs:
        union = IntervalUnion([(c.seconds(a), c.seconds(b)) for a, b in proven[p]])
        frontier = states[p]["frontier"]
        if frontier != INF:
            rest = IntervalUnion.interval(c.seconds(frontier), INF) if frontier != -INF else IntervalUnion.interval(-INF, INF)
            union = union.union(rest.intersection(bounds[p]))
        unions[p] = union
    variables = tuple(unions[(c.origin, v)] for v in range(c.n))
    constraints = {k: unions[p] for k, p in scoped.items()}
    return Tightened(variables, constraints, exact)


def feasible_domains(problem: TemporalProblem, timeout: float | None = None, *,
                     deadline: float | None = None) -> tuple[dict[str, IntervalUnion] | None, bool]:
    """(variable → feasible times, exact?) — see :func:`tighten`; (None, False) if inconsistent."""
    result = tighten(problem, timeout, deadline=deadline)
    if result is None:
        return None, False
    return dict(zip(problem.variables, result.variables)), result.exact


def minimal_network(tdcsp: TDCSP, timeout: float | None = None) -> MinimalNetwork:
    """The minimal network of a TDCSP's temporal part (for ``render --tightened``).

    Raises :class:`TemporallyInconsistent` (with the core, indexing
    ``tdcsp.to_dict()["constraints"]``) when there is no consistent assignment.
    """
    problem = TemporalProblem.from_tdcsp(tdcsp)
    deadline = None if timeout is None else _time.perf_counter() + timeout
    result = tighten(problem, deadline=deadline)
    if result is None:
        remaining = None if deadline is None else max(0.0, deadline - _time.perf_counter())
        solution = decide(problem, remaining)
        raise TemporallyInconsistent(f"strategy {tdcsp.strategy!r} is temporally inconsistent",
                                     list(solution.core or ()))
    arcs = {problem.constraints[k].ref: u for k, u in result.constraints.items() if problem.constraints[k].kind == "arc"}
    return MinimalNetwork(arcs, dict(zip(problem.variables, result.variables)), result.exact)
