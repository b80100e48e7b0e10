"""A consistent assignment of node times to a sampled trajectory (§VII, eq. 3).

Node times are searched on the grid of the verification. For each arc ``u -> v``
with interval union U, the pairs (t_u, t_v) it admits are those with t_v − t_u ∈ U and
the arc's domain constraints holding at every sample of [t_u, t_v]: both ends inside
one run of samples where the constraints hold. Windows restrict single variables; the
start is the first sample, the target the last.

The search keeps a domain (a set of samples) per variable, makes every arc
consistent in both directions (AC-3; exact per arc thanks to prefix sums over runs),
then assigns variables in topological order, preferring the node times the trajectory
claims, re-establishing arc consistency after each choice and backtracking — needed
only where parallel arcs meet (for tree-like graphs arc consistency is consistency,
§III-B). When the root domains already empty, a forward pass in topological order
finds the first node that cannot be placed and why.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from stratgraph_cli.model.tdcsp import TDCSP, TemporalArc
from stratgraph_cli.temporal.intervals import IntervalUnion
from stratgraph_cli.temporal.problem import TemporalProblem
from stratgraph_cli.verify.report import times_text
from stratgraph_cli.verify.sampling import runs

#: Slack (s) on interval bounds when comparing grid times.
TIME_SLACK = 1e-6
#: Arc-consistency passes the search may spend before giving up.
DEFAULT_BUDGET = 4000


def time_union(times: np.ndarray, mask: np.ndarray) -> IntervalUnion:
    """The grid times where ``mask`` holds, as closed intervals between consecutive samples."""
    return IntervalUnion((float(times[a]), float(times[b])) for a, b in runs(mask))


def union_mask(times: np.ndarray, union: IntervalUnion, slack: float = TIME_SLACK) -> np.ndarray:
    """Per grid time: is it in ``union`` (bounds widened by ``slack``)?"""
    out = np.zeros(len(times), dtype=bool)
    for lo, hi in union:
        a = np.searchsorted(times, lo - slack, "left")
        b = np.searchsorted(times, hi + slack, "right")
        out[a:b] = True
    return out


@dataclass
class ArcTable:
    """An arc on the grid: where its constraints hold and the runs those samples form."""

    arc: TemporalArc
    ok: np.ndarray
    run_start: np.ndarray
    run_end: np.ndarray
    intervals: tuple[tuple[float, float], ...]
    #: per direction: (the grid times, the index ranges of each interval on them)
    _bounds_on: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def build(cls, arc: TemporalArc, ok: np.ndarray) -> "ArcTable":
        n = len(ok)
        index = np.arange(n)
        # run_start[k] / run_end[k]: first / last index of the run of ok samples around k
        run_start = np.maximum.accumulate(np.concatenate([[-1], np.where(ok, -1, index)]))[1:] + 1
        reverse = np.maximum.accumulate(np.concatenate([[-1], np.where(ok[::-1], -1, index)]))[1:] + 1
        run_end = (n - 1) - reverse[::-1]
        pieces = tuple((max(0.0, float(lo)), float(hi)) for lo, hi in arc.intervals if hi >= 0)
        return cls(arc, ok, run_start, run_end, pieces)

    def forward(self, times: np.ndarray, source: np.ndarray, ok: np.ndarray | None = None) -> np.ndarray:
        """Targets t_v reachable from some t_u in ``source`` along this arc."""
        if ok is None:
            return _reach(source & self.ok, self._bounds(times, "forward"))
        return _reach(source & ok, self._forward_bounds(times, ok, np.zeros(len(times), dtype=int)))

    def backward(self, times: np.ndarray, target: np.ndarray) -> np.ndarray:
        """Sources t_u from which some t_v in ``target`` is reachable along this arc."""
        return _reach(target & self.ok, self._bounds(times, "backward"))

    def _bounds(self, times: np.ndarray, direction: str) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """The index ranges of :meth:`forward` (own constraints) or :meth:`backward` on
        ``times``, computed once per grid."""
        entry = self._bounds_on.get(direction)
        if entry is None or entry[0] is not times:
            bounds = (self._forward_bounds(times, self.ok, self.run_start) if direction == "forward"
                      else self._backward_bounds(times))
            entry = self._bounds_on[direction] = (times, bounds)
        return entry[1]

    def _forward_bounds(self, times: np.ndarray, ok: np.ndarray, run_start: np.ndarray):
        """Per interval: for each target index, the source indices [a, b) that reach it
        within one run of ``ok`` samples, and where such a range exists."""
        n = len(times)
        index = np.arange(n)
        out = []
        for lo, hi in self.intervals:
            a = np.zeros(n, dtype=int) if math.isinf(hi) else np.searchsorted(times, times - hi - TIME_SLACK, "left")
            b = np.searchsorted(times, times - lo + TIME_SLACK, "right") - 1
            a = np.maximum(a, run_start)
            b = np.minimum(b, index)
            out.append((np.clip(a, 0, n - 1), np.clip(b, 0, n - 1) + 1, ok & (b >= a)))
        return out

    def _backward_bounds(self, times: np.ndarray):
        """Per interval: for each source index, the target indices [a, b) it reaches
        within its run of samples where the constraints hold, and where such a range exists."""
        n = len(times)
        index = np.arange(n)
        out = []
        for lo, hi in self.intervals:
            a = np.searchsorted(times, times + lo - TIME_SLACK, "left")
            b = (np.full(n, n - 1) if math.isinf(hi)
                 else np.searchsorted(times, times + hi + TIME_SLACK, "right") - 1)
            a = np.maximum(a, index)
            b = np.minimum(b, self.run_end)
            out.append((np.clip(a, 0, n - 1), np.clip(b, 0, n - 1) + 1, self.ok & (b >= a)))
        return out


def _reach(valid: np.ndarray, bounds) -> np.ndarray:
    """Indices whose range [a, b) of some interval holds a ``valid`` index."""
    prefix = np.zeros(len(valid) + 1, dtype=np.intp)
    np.cumsum(valid, out=prefix[1:])
    reach = np.zeros(len(valid), dtype=bool)
    for a, b, possible in bounds:
        reach |= possible & (prefix[b] > prefix[a])
    return reach


@dataclass
class Unplaced:
    """Why no consistent assignment exists: the node (variable) that could not be placed,
    the arc responsible (if one is), and a sentence."""

    node: str
    arc: TemporalArc | None
    reason: str
    #: when an arc is to blame: the times its source can have (s)
    source_times: IntervalUnion | None = None
    #: the arcs into the source, whose constraints may have cut those times short
    feeding: tuple[TemporalArc, ...] = ()
    #: True when the arc's interval (not its domain constraints) cannot be met
    temporal: bool = False


@dataclass
class SearchResult:
    """A consistent assignment (variable → s) or why there is none."""

    assignment: dict[str, float] | None
    unplaced: Unplaced | None = None
    exhausted: bool = False
    domains: dict[str, IntervalUnion] = field(default_factory=dict)


class AssignmentSearch:
    """Search node times for ``tdcsp`` on the grid ``times`` (s, increasing) given per arc
    index the samples where its constraints hold (``masks``); ``preferred`` node times (s)
    are tried first. Windows count from ``origin`` (s, on the grid's clock: when the
    strategy began; default the first grid time, a piece planned later passes its own)."""

    def __init__(self, tdcsp: TDCSP, times: np.ndarray, masks: dict[int, np.ndarray],
                 preferred: dict[str, float] | None = None, budget: int = DEFAULT_BUDGET,
                 origin: float | None = None) -> None:
        self.tdcsp = tdcsp
        self.times = np.asarray(times, dtype=float)
        self.origin = float(self.times[0]) if origin is None else float(origin)
        self.rel = self.times - self.origin
        self.n = len(self.times)
        self.tables = [ArcTable.build(a, masks[a.index]) for a in tdcsp.arcs]
        self.variables = list(tdcsp.variables)
        self.budget = budget
        self.preferred = {v: int(np.argmin(np.abs(self.times - t))) for v, t in (preferred or {}).items()
                          if v in tdcsp.variables}
        self._spent = 0  # arc-consistency passes of the depth-first search
        self._deepest: str | None = None  # the deepest variable a choice failed at
        self._touching: dict[str, list[int]] = {v: [] for v in self.variables}
        for k, table in enumerate(self.tables):
            self._touching[table.arc.source].append(k)
            self._touching[table.arc.target].append(k)

    # ---- domains ---------------------------------------------------------------------
    def initial_domains(self) -> dict[str, np.ndarray]:
        """Start at the first sample, target at the last, windows applied."""
        domains = {v: np.ones(self.n, dtype=bool) for v in self.variables}
        domains[self.tdcsp.start] = np.zeros(self.n, dtype=bool)
        domains[self.tdcsp.start][0] = True
        domains[self.tdcsp.target] = np.zeros(self.n, dtype=bool)
        domains[self.tdcsp.target][-1] = True
        for w in self.tdcsp.windows:
            domains[w.var] &= union_mask(self.rel, IntervalUnion(w.intervals))
        return domains

    def propagate(self, domains: dict[str, np.ndarray], queue: list[int] | None = None) -> str | None:
        """Arc consistency in place; the first variable whose domain empties, else None."""
        pending = deque(range(len(self.tables)) if queue is None else queue)
        queued = set(pending)
        while pending:
            k = pending.popleft()
            queued.discard(k)
            table = self.tables[k]
            u, v = table.arc.source, table.arc.target
            for var, new in ((v, domains[v] & table.forward(self.rel, domains[u])),
                             (u, domains[u] & table.backward(self.rel, domains[v]))):
                if np.count_nonzero(new) != np.count_nonzero(domains[var]):
                    domains[var] = new
                    if not new.any():
                        return var
                    for m in self._touching[var]:
                        if m not in queued:
                            pending.append(m)
                            queued.add(m)
        return None

    # ---- search ----------------------------------------------------------------------
    def solve(self) -> SearchResult:
        """Arc consistency, then depth-first assignment in topological order."""
        domains = self.initial_domains()
        if any(not d.any() for d in domains.values()) or self.propagate(domains) is not None:
            return SearchResult(None, self.explain())
        root = {v: time_union(self.times, d) for v, d in domains.items()}
        self._spent, self._deepest = 0, None
        found = self._assign(domains, 0)
        if found is None:
            exhausted = self._spent >= self.budget
            reason = ("the search budget ran out before an assignment was found" if exhausted else
                      "every arc admits times on its own, but no assignment satisfies the parallel arcs together")
            return SearchResult(None, Unplaced(self._deepest or self.tdcsp.target, None, reason), exhausted, root)
        assignment = {v: float(self.times[i]) for v, i in found.items()}
        self._check_temporal(assignment)
        return SearchResult(assignment, None, False, root)

    def witness(self) -> SearchResult | None:
        """The preferred node times as the result when they name every variable and are a
        consistent assignment on the grid (start first, target last, windows, every arc's
        interval and its constraints at every sample between its ends), else None.

        Then :meth:`solve`, which tries the preferred times first and whose propagation
        never removes a time of a consistent assignment, returns the same assignment; this
        checks it directly instead of searching (the root ``domains`` are not computed)."""
        if set(self.preferred) != set(self.variables):
            return None
        domains = self.initial_domains()
        if not all(domains[v][i] for v, i in self.preferred.items()):
            return None
        for table in self.tables:
            source = np.zeros(self.n, dtype=bool)
            source[self.preferred[table.arc.source]] = True
            if not table.forward(self.rel, source)[self.preferred[table.arc.target]]:
                return None
        assignment = {v: float(self.times[self.preferred[v]]) for v in self.variables}
        self._check_temporal(assignment)
        return SearchResult(assignment)

    def _candidates(self, var: str, domain: np.ndarray) -> np.ndarray:
        idx = np.flatnonzero(domain)
        if var in self.preferred:
            return idx[np.argsort(np.abs(idx - self.preferred[var]), kind="stable")]
        return idx

    def _assign(self, domains: dict[str, np.ndarray], depth: int) -> dict[str, int] | None:
        if depth == len(self.variables):
            return {v: int(np.flatnonzero(d)[0]) for v, d in domains.items()}
        var = self.variables[depth]
        for i in self._candidates(var, domains[var]):
            if self._spent >= self.budget:
                return None
            self._spent += 1
            trial = {v: d.copy() for v, d in domains.items()}
            trial[var] = np.zeros(self.n, dtype=bool)
            trial[var][i] = True
            if self.propagate(trial, list(self._touching[var])) is None:
                found = self._assign(trial, depth + 1)
                if found is not None:
                    return found
            elif self._deepest is None or self.variables.index(self._deepest) < depth:
                self._deepest = var
        return None

    def _check_temporal(self, assignment: dict[str, float]) -> None:
        """The assignment meets every window and arc interval (checked by the temporal part)."""
        problem = TemporalProblem.from_tdcsp(self.tdcsp)
        shifted = {v: t - self.origin for v, t in assignment.items()}
        bad = [problem.constraints[k].label for k in problem.violated(shifted, tolerance=1e-6)]
        if bad:
            raise AssertionError(f"assignment search produced times violating {bad}")

    # ---- explanation -----------------------------------------------------------------
    def explain(self) -> Unplaced:
        """A forward pass in topological order: the first node no arc can bring it to."""
        domains = self.initial_domains()
        for var in self.variables:
            if var == self.tdcsp.start:
                if not domains[var].any():
                    return Unplaced(var, None, f"the start {var} cannot be at the first sample (its window)")
                continue
            incoming = [t for t in self.tables if t.arc.target == var]
            own = domains[var]
            reaches = []
            for table in incoming:
                reach = table.forward(self.rel, domains[table.arc.source])
                reaches.append(reach)
                if not (reach & own).any():
                    return self._arc_failure(var, table, domains, own)
            combined = own.copy()
            for reach in reaches:
                combined &= reach
            if not combined.any():
                parts = "; ".join(f"{t.arc.label or t.arc.source + ' -> ' + var} reaches {times_text(time_union(self.times, r))}"
                                  for t, r in zip(incoming, reaches))
                return Unplaced(var, None, f"node {var}: the arcs into it admit no common time ({parts})")
            domains[var] = combined
        return Unplaced(self.tdcsp.target, None,
                        "every node can be reached in order, but not with all arcs consistent in both directions")

    def _arc_failure(self, var: str, table: ArcTable, domains, own: np.ndarray) -> Unplaced:
        arc = table.arc
        label = arc.label or f"{arc.source} -> {arc.target}"
        source = domains[arc.source]
        temporal = table.forward(self.rel, source, ok=np.ones(self.n, dtype=bool))
        feeding = tuple(t.arc for t in self.tables if t.arc.target == arc.source)
        reach = time_union(self.times, source)
        if not (temporal & own).any():
            where = (f"the end of the trajectory ({self.times[-1]:.3f} s)" if var == self.tdcsp.target
                     else f"a time in the window of {var}")
            return Unplaced(var, arc, f"arc {label}: no duration in {_intervals(arc.intervals)} from "
                                      f"{arc.source} at {times_text(reach)} reaches {where}", reach, feeding, True)
        return Unplaced(var, arc, f"arc {label}: its constraints fail before {var} can be reached", reach, feeding)


def _intervals(intervals) -> str:
    return " | ".join(f"[{lo:g} s, {hi:g} s]" for lo, hi in intervals)
