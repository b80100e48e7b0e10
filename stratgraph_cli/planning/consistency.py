"""The goal test: is a timed path consistent with the TDCSP (§VII, eq. 3)?

Given waypoint times τ_0 < … < τ_K and, for every arc with domain constraints, whether
they hold at each waypoint, a consistent assignment of node times must put each arc
[x_from, x_to] inside one *run* of consecutive waypoints where the arc's constraints
hold, meet every temporal constraint, and have x_start = τ_0, x_target = τ_K. The
temporal constraints are disjunctive, so the complete solver of
:mod:`stratgraph_cli.temporal` decides each candidate; the choice of run per arc is
searched lazily: first every arc gets the union of its runs as windows on both ends,
then an arc whose ends fall into different runs is branched on, one run at a time.
"""

from __future__ import annotations

import numpy as np

from stratgraph_cli.model.tdcsp import TDCSP
from stratgraph_cli.temporal.problem import Constraint, Disjunct, TemporalProblem

#: Solver calls per goal test before giving up.
MAX_SOLVES = 40


def runs(times: np.ndarray, valid: np.ndarray) -> list[tuple[float, float]]:
    """Maximal time intervals [τ_i, τ_j] of consecutive waypoints where ``valid`` holds."""
    out = []
    start = None
    for k, ok in enumerate(valid):
        if ok and start is None:
            start = k
        if not ok and start is not None:
            out.append((float(times[start]), float(times[k - 1])))
            start = None
    if start is not None:
        out.append((float(times[start]), float(times[-1])))
    return out


def _window(problem: TemporalProblem, var: str, intervals, label: str) -> Constraint:
    v = problem.index[var]
    return Constraint(tuple(Disjunct(None, v, lo, hi) for lo, hi in intervals), label=label, kind="window")


def assign_node_times(tdcsp: TDCSP, problem: TemporalProblem, times: np.ndarray,
                      valid: dict[int, np.ndarray], timeout: float | None = 2.0) -> dict[str, float] | None:
    """A consistent node-time assignment (variable → s) for the timed path, or None.

    ``valid[arc_index]`` is a boolean per waypoint (arcs absent from it have no
    plannable domain constraints).
    """
    from stratgraph_cli.temporal.solver import solve

    by_index = {a.index: a for a in tdcsp.arcs}
    arc_runs: dict[int, list[tuple[float, float]]] = {}
    for k, flags in valid.items():
        r = runs(times, flags)
        if not r:
            return None
        arc_runs[k] = r
    base = list(problem.constraints)
    t0, t1 = float(times[0]), float(times[-1])
    base.append(_window(problem, tdcsp.start, [(t0, t0)], "path start"))
    base.append(_window(problem, tdcsp.target, [(t1, t1)], "path end"))
    for v in tdcsp.variables:
        base.append(_window(problem, v, [(t0, t1)], "on the path"))
    budget = [MAX_SOLVES]

    def attempt(choice: dict[int, tuple[float, float]]) -> dict[str, float] | None:
        if budget[0] <= 0:
            return None
        budget[0] -= 1
        extra = []
        for k, r in arc_runs.items():
            arc = by_index[k]
            pieces = [choice[k]] if k in choice else r
            extra.append(_window(problem, arc.source, pieces, f"arc {k} from"))
            extra.append(_window(problem, arc.target, pieces, f"arc {k} to"))
        candidate = TemporalProblem(problem.variables, tuple(base + extra), problem.start, problem.target)
        # a few node times: the uncompiled sparse search is as fast here, and spares the
        # first plan on a machine the compiled dense search's one-off compilation (≈ 25 s)
        solution = solve(candidate, timeout=timeout, domains=False, minimise_core=False, sparse=True)
        if solution.status != "consistent":
            return None
        assignment = {name: float(value) for name, value in solution.assignment.items()}
        for k, r in arc_runs.items():
            if k in choice:
                continue
            arc = by_index[k]
            a, b = assignment[arc.source], assignment[arc.target]
            if not any(lo - 1e-9 <= a and b <= hi + 1e-9 for lo, hi in r):
                ordered = sorted(r, key=lambda run: abs(run[0] - a) + abs(run[1] - b))
                for run in ordered:
                    found = attempt({**choice, k: run})
                    if found is not None:
                        return found
                return None
        return assignment

    return attempt({})

