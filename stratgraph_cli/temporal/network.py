"""Feasible values and the minimal network of a (disjunctive) temporal problem.

Exact method: enumerate the consistent *component STPs* — choices of one disjunct per
constraint, branching only on constraints the current network does not already entail
— and take, over all of them, the union of each component's minimal network (shortest
paths). Every solution lies in some component and every value of a component's
minimal range is attained, so the union is exact.

The number of components can grow exponentially; past ``limit`` components or the
deadline the result falls back to the AC-3 restrictions (a sound superset), and
``exact`` is False. For a TCSP with one interval per constraint there is exactly one
component, so the result is always exact there.
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from stratgraph_cli.errors import TemporallyInconsistent
from stratgraph_cli.temporal.ac3 import initial_restrictions
from stratgraph_cli.temporal.intervals import NONNEGATIVE, IntervalUnion
from stratgraph_cli.temporal.problem import TemporalProblem
from stratgraph_cli.temporal.solver import DENSE_MEMORY_LIMIT, _capacity, _compiled, solve
from stratgraph_cli.temporal.stp import IncrementalSTP, dense_bytes

if TYPE_CHECKING:
    from stratgraph_cli.model.tdcsp import TDCSP

#: Default cap on the number of component STPs enumerated.
COMPONENT_LIMIT = 2000


@dataclass(frozen=True)
class Tightened:
    """Per variable its feasible values; per TCSP constraint (index → union) the feasible
    values of ``x_target − x_source`` (seconds). ``exact`` False: AC-3 superset."""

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


def component_networks(problem: TemporalProblem, limit: int = COMPONENT_LIMIT,
                       deadline: float | None = None) -> tuple[list[np.ndarray], bool]:
    """Shortest-path matrices (node n = time origin) of the consistent components, and
    whether the enumeration completed (not attempted, so False, when the matrices would
    exceed :data:`DENSE_MEMORY_LIMIT`)."""
    c = _compiled(problem)
    if dense_bytes(c.nodes, _capacity(c)) > DENSE_MEMORY_LIMIT:
        return [], False
    stp = IncrementalSTP(c.nodes, c.base_edges, capacity=_capacity(c))
    if not stp.initially_consistent:
        return [], True
    leaves: list[np.ndarray] = []
    complete = True

    def visit() -> None:
        nonlocal complete
        if len(leaves) >= limit or (deadline is not None and _time.perf_counter() > deadline):
            complete = False
            return
        d = stp.matrix.ravel()
        d_st = d[c.idx_st]
        d_ts = d[c.idx_ts]
        ok = (c.hi + d_ts >= 0) & (d_st - c.lo >= 0)
        entailed = (d_st <= c.hi) & (-d_ts >= c.lo)
        if not np.logical_or.reduceat(ok, c.starts).all():
            return
        open_c = ~np.logical_or.reduceat(entailed, c.starts)
        if not open_c.any():
            leaves.append(stp.matrix.copy())
            return
        counts = np.add.reduceat(ok.astype(np.int64), c.starts)
        k = int(np.argmin(np.where(open_c, counts, np.iinfo(np.int64).max)))
        for g in c.disjuncts_of[k]:
            if not ok[g]:
                continue
            mark = stp.state
            if stp.add_interval(int(c.source[g]), int(c.target[g]), float(c.lo[g]), float(c.hi[g])):
                visit()
                stp.undo(mark)
            if not complete:
                return

    try:
        visit()
    except RecursionError:  # very deep branching: give up on exactness
        complete = False
    return leaves, complete


def tighten(problem: TemporalProblem, limit: int = COMPONENT_LIMIT, deadline: float | None = None) -> Tightened | None:
    """Feasible values per variable and per TCSP constraint; None if inconsistent
    (only detected when the enumeration completes or AC-3 empties a domain)."""
    leaves, complete = component_networks(problem, limit, deadline)
    n = len(problem.variables)
    scoped = {k: c.scope for k, c in enumerate(problem.constraints) if c.scope is not None}
    if complete:
        if not leaves:
            return None
        stack = np.stack(leaves)
        z = n
        variables = tuple(IntervalUnion(zip((-stack[:, v, z]).tolist(), stack[:, z, v].tolist()))
                          for v in range(n))
        constraints = {}
        for k, (s, t) in scoped.items():
            s = z if s is None else s
            constraints[k] = IntervalUnion(zip((-stack[:, t, s]).tolist(), stack[:, s, t].tolist()))
        return Tightened(variables, constraints, True)
    restrictions = initial_restrictions(problem)
    if restrictions is None:
        return None
    constraints = {}
    for k, (s, t) in scoped.items():
        origin = IntervalUnion.point(0.0) if s is None else restrictions[s]
        constraints[k] = problem.constraints[k].union.intersection(restrictions[t].difference_union(origin))
    return Tightened(tuple(r.intersection(NONNEGATIVE) for r in restrictions), constraints, False)


def feasible_domains(problem: TemporalProblem, limit: int = COMPONENT_LIMIT,
                     deadline: float | None = None) -> tuple[dict[str, IntervalUnion] | None, bool]:
    """(variable → feasible times, exact?) — see :func:`tighten`."""
    result = tighten(problem, limit, deadline)
    if result is None:
        return None, False
    return dict(zip(problem.variables, result.variables)), result.exact


def minimal_network(tdcsp: TDCSP, timeout: float | None = None, limit: int = COMPONENT_LIMIT) -> MinimalNetwork:
    """The minimal network of a TDCSP's temporal part (for ``render --tightened``).

    Raises :class:`TemporallyInconsistent` (with the core, indexing
    ``tdcsp.to_dict()["constraints"]``) when there is no consistent assignment.
    """
    problem = TemporalProblem.from_tdcsp(tdcsp)
    start = _time.perf_counter()
    deadline = None if timeout is None else start + timeout
    result = tighten(problem, limit, deadline)
    if result is None:
        solution = solve(problem, None if deadline is None else max(0.0, deadline - _time.perf_counter()),
                         domains=False)
        raise TemporallyInconsistent(f"strategy {tdcsp.strategy!r} is temporally inconsistent",
                                     list(solution.core or ()))
    arcs = {problem.constraints[k].ref: u for k, u in result.constraints.items() if problem.constraints[k].kind == "arc"}
    return MinimalNetwork(arcs, dict(zip(problem.variables, result.variables)), result.exact)
