"""Reference decision by an SMT solver (z3, linear real arithmetic with disjunctions).

Only for tests and benchmarks: z3-solver is a test dependency, imported lazily.
"""

from __future__ import annotations

import math

from stratgraph_cli.temporal.problem import TemporalProblem


def z3_consistent(problem: TemporalProblem, timeout: float | None = None) -> bool | None:
    """True/False as z3 decides the problem (every x ≥ 0); None on timeout."""
    import z3

    xs = [z3.Real(f"x{i}") for i in range(len(problem.variables))]
    solver = z3.Solver()
    if timeout is not None:
        solver.set("timeout", max(1, int(timeout * 1000)))
    for x in xs:
        solver.add(x >= 0)
    for c in problem.constraints:
        terms = []
        for d in c.disjuncts:
            diff = xs[d.target] - (0 if d.source is None else xs[d.source])
            parts = []
            if not math.isinf(d.lo):
                parts.append(diff >= d.lo)
            if not math.isinf(d.hi):
                parts.append(diff <= d.hi)
            terms.append(z3.And(*parts) if parts else z3.BoolVal(True))
        solver.add(z3.Or(*terms))
    result = solver.check()
    if result == z3.sat:
        return True
    if result == z3.unsat:
        return False
    return None
