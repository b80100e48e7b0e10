"""The engine's exact form of a temporal problem: integer time units, flat arrays.

Every bound is converted once, here, from seconds to an integer number of units
(:data:`NS` = nanoseconds by default): ``0.1 + 0.2 == 0.3`` holds in the engine because
100,000,000 + 200,000,000 = 300,000,000. The Python searches compute on Python
integers (exact at any size); the compiled search holds the same integers in float64
arrays, exact while path sums stay below 2^53 ns (104 days). ±inf stays ±inf.

Atom g is disjunct g (numbered across constraints in order). Literal 2g asserts the
disjunct, literal 2g + 1 its negation; for a one-sided disjunct the negation's closure
is an edge too (semantic branching), for a two-sided one it has none. Node n is the
time origin. An edge ``(u, v, w)`` is ``x_v − x_u ≤ w`` (units).
"""

from __future__ import annotations

import math
from functools import cached_property

from stratgraph_cli.errors import InputError
from stratgraph_cli.temporal.problem import MAX_BOUND_SECONDS, TemporalProblem
from stratgraph_cli.temporal.stp import interval_edges

INF = math.inf
#: Engine units per second: nanoseconds.
NS = 10**9

Edge = tuple[int, int, int]  #: (u, v, w): x_v − x_u ≤ w (integer units)


def to_units(seconds: float, scale: int = NS) -> int | float:
    """A bound (s) as an integer number of units (the nearest one); ±inf unchanged.
    InputError past ±:data:`~stratgraph_cli.temporal.problem.MAX_BOUND_SECONDS`."""
    if math.isinf(seconds):
        return seconds
    if not -MAX_BOUND_SECONDS <= seconds <= MAX_BOUND_SECONDS:
        raise InputError(f"temporal bound {seconds:g} s is outside ±{MAX_BOUND_SECONDS:g} s (the engine's limit)")
    return round(seconds * scale)


class CompiledProblem:
    """A problem in integer units (``scale`` per second) as lists (and numpy arrays on first use)."""

    def __init__(self, problem: TemporalProblem, scale: int = NS) -> None:
        n = len(problem.variables)
        self.scale = scale
        self.n = n
        self.nodes = n + 1
        self.origin = n
        source, target, lo, hi, owner, starts = [], [], [], [], [], []
        self.disjuncts_of: list[list[int]] = []
        for k, c in enumerate(problem.constraints):
            starts.append(len(source))
            ids = []
            for d in c.disjuncts:
                ids.append(len(source))
                source.append(n if d.source is None else d.source)
                target.append(d.target)
                lo.append(to_units(d.lo, scale))
                hi.append(to_units(d.hi, scale))
                owner.append(k)
            self.disjuncts_of.append(ids)
        self.source_list, self.target_list, self.lo_list, self.hi_list = source, target, lo, hi
        self.owner_list = owner
        self.starts_list = starts
        self.edges: list[list[Edge]] = []  # per literal
        for s_, t_, a_, b_ in zip(source, target, lo, hi):
            self.edges.append(interval_edges(s_, t_, a_, b_))
            if a_ == -INF and b_ != INF:  # ¬(x_t − x_s ≤ hi), closed: x_t − x_s ≥ hi
                self.edges.append([(t_, s_, -b_)])
            elif b_ == INF and a_ != -INF:  # ¬(x_t − x_s ≥ lo), closed: x_t − x_s ≤ lo
                self.edges.append([(s_, t_, a_)])
            else:
                self.edges.append([])
        self.base_edges: list[Edge] = [(v, n, 0) for v in range(n)]  # x_v ≥ 0
        self._flat: tuple | None = None

    # The searches' arrays, made on first use: a problem decided as a plain STP
    # (:func:`~stratgraph_cli.temporal.decision.decide`) loads no numpy.
    @cached_property
    def source(self):
        import numpy as np

        return np.array(self.source_list, dtype=np.int64)

    @cached_property
    def target(self):
        import numpy as np

        return np.array(self.target_list, dtype=np.int64)

    @cached_property
    def lo(self):
        import numpy as np

        return np.array(self.lo_list, dtype=float)

    @cached_property
    def hi(self):
        import numpy as np

        return np.array(self.hi_list, dtype=float)

    @cached_property
    def owner(self):
        import numpy as np

        return np.array(self.owner_list, dtype=np.int64)

    @cached_property
    def starts(self):
        import numpy as np

        return np.array(self.starts_list, dtype=np.int64)

    def holds(self, g: int, values: list[int]) -> bool:
        """Whether integer values (node-indexed, origin last) satisfy disjunct g exactly."""
        diff = values[self.target_list[g]] - values[self.source_list[g]]
        return self.lo_list[g] <= diff <= self.hi_list[g]

    def satisfied_by(self, values: list[int]) -> bool:
        """Whether the values meet every constraint and x ≥ 0, exactly."""
        if any(v < values[self.origin] for v in values):
            return False
        return all(any(self.holds(g, values) for g in ids) for ids in self.disjuncts_of)

    def seconds(self, value: int | float) -> float:
        """Units back to seconds (the nearest float)."""
        return value / self.scale

    def flat(self) -> tuple:
        """Arrays of the compiled search: constraint bounds (n_c + 1) and per literal its
        edge count (≤ 2) and edges (lit_u → lit_v, lit_w)."""
        if self._flat is None:
            import numpy as np

            n_l = len(self.edges)
            count = np.zeros(n_l, dtype=np.int64)
            lit_u = np.zeros((n_l, 2), dtype=np.int64)
            lit_v = np.zeros((n_l, 2), dtype=np.int64)
            lit_w = np.zeros((n_l, 2))
            for lit, edges in enumerate(self.edges):
                count[lit] = len(edges)
                for e, (u, v, w) in enumerate(edges):
                    lit_u[lit, e], lit_v[lit, e], lit_w[lit, e] = u, v, w
            bounds = np.append(self.starts, len(self.source_list)).astype(np.int64)
            self._flat = (bounds, count, lit_u, lit_v, lit_w)
        return self._flat


def compiled(problem: TemporalProblem, scale: int = NS) -> CompiledProblem:
    """The (cached) compiled form of a problem."""
    key = ("compiled", scale)
    c = problem.cache.get(key)
    if c is None:
        c = problem.cache[key] = CompiledProblem(problem, scale)
    return c
