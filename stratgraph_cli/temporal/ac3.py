"""Arc consistency (§III-B) and the planner's restriction updates (§VII, Figs. 7 and 8).

*Restrictions* are a tuple of :class:`IntervalUnion`, one per variable of the
:class:`TemporalProblem` (same order), in seconds. AC-3 works on the TCSP constraints
(those with a ``scope``): global ones are applied to the domains once, relative ones
are the arcs; general disjunctive constraints over several pairs are skipped (AC-3 is a
relaxation anyway: the planner's goal test checks full consistency).

Exact times: the round-off of every sum of a revision is removed (:func:`on_grid`:
back to the engine's 1 ns grid when within 10^-12 of it), so decimal bounds add up exactly (100 ms + 200 ms meets a 300 ms
window) and AC-3 agrees with the exact decision.

Time resolution: the paper works in integer milliseconds and splits a restriction at
``q.time ± 1``. With float seconds the split uses a resolution ``epsilon``
(:data:`DEFAULT_EPSILON` = 1 ms): "the arc ended before t" means x_j ≤ t − epsilon and
"the arc starts after t" means x_i ≥ t + epsilon.

On continuous domains AC-3 may shrink a bounded cyclic network by tiny steps for a
long time; the number of revisions is capped (``max_revisions``) and the result is
then still a sound over-approximation.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Mapping

from stratgraph_cli.temporal.intervals import INF, NONNEGATIVE, IntervalUnion, _merge
from stratgraph_cli.temporal.problem import TemporalProblem

Restrictions = tuple[IntervalUnion, ...]

#: Split resolution of Fig. 8 in seconds (the paper's 1 ms).
DEFAULT_EPSILON = 1e-3


class ArcTable:
    """The AC-3 view of a problem: unary domains and binary arcs (built once, cached)."""

    __slots__ = ("arcs", "arcs_of", "arc_of_constraint", "unary", "contradiction")

    def __init__(self, problem: TemporalProblem) -> None:
        n = len(problem.variables)
        unary = [NONNEGATIVE] * n
        self.arcs: list[tuple[int, int, int, IntervalUnion]] = []  # (constraint, i, j, U): x_j − x_i ∈ U
        self.arc_of_constraint: dict[int, int] = {}
        self.contradiction = False
        for k, c in enumerate(problem.constraints):
            scope = c.scope
            if scope is None:
                continue
            source, target = scope
            union = c.union
            if source is None:
                unary[target] = unary[target].intersection(union)
            elif source == target:
                if 0.0 not in union:
                    self.contradiction = True
            else:
                self.arc_of_constraint[k] = len(self.arcs)
                self.arcs.append((k, source, target, union))
        self.unary = tuple(unary)
        self.arcs_of: list[list[int]] = [[] for _ in range(n)]
        for a, (_, i, j, _) in enumerate(self.arcs):
            self.arcs_of[i].append(a)
            self.arcs_of[j].append(a)


def arc_table(problem: TemporalProblem) -> ArcTable:
    table = problem.cache.get("arc_table")
    if table is None:
        table = problem.cache["arc_table"] = ArcTable(problem)
    return table


#: Relative distance from the 1 ns grid below which a sum counts as float round-off.
ROUND_OFF = 1e-12


def on_grid(t: float) -> float:
    """``t`` (s) with its float round-off removed: the float nearest to a whole number of
    nanoseconds when ``t`` is within :data:`ROUND_OFF` of it, so that sums of decimal
    bounds compare exactly (0.1 + 0.2 is 0.30000000000000004, on the grid 0.3); any
    other value (a planner's node time) unchanged; ±inf unchanged."""
    if t - t != 0.0:  # ±inf (the planner's hot loop calls this: no tuple, no max())
        return t
    grid = round(t * 1e9) / 1e9
    if grid == t:
        return t
    return grid if abs(grid - t) <= ROUND_OFF * (t if t > 1.0 else -t if t < -1.0 else 1.0) else t


def _on_grid(u: IntervalUnion) -> IntervalUnion:
    """``u`` with every bound :func:`on_grid` (pieces the rounding makes touch are merged)."""
    return _merge([(on_grid(a), on_grid(b)) for a, b in u.intervals])


def revise(domain_from: IntervalUnion, domain_to: IntervalUnion, union: IntervalUnion) -> IntervalUnion:
    """Remove-Inconsistent-Values (§III-B): the values of x_i (``domain_from``) that have a
    support x_j ∈ ``domain_to`` with x_j − x_i ∈ ``union`` (computed on the 1 ns grid)."""
    u = union.intervals
    if len(u) == 1:
        lo, hi = u[0]
        t = domain_to.intervals
        if len(t) == 1:  # single intervals: plain floats
            c, d = t[0]
            return domain_from.clip(on_grid(c - hi), on_grid(d - lo))
        return domain_from.intersection(_on_grid(domain_to.minkowski_sum(-hi, -lo)))
    return domain_from.intersection(_on_grid(domain_to.difference_union(union)))


def revise_target(domain_from: IntervalUnion, domain_to: IntervalUnion, union: IntervalUnion) -> IntervalUnion:
    """The mirror of :func:`revise`: the values of x_j with a support x_i ∈ ``domain_from``."""
    u = union.intervals
    if len(u) == 1:
        lo, hi = u[0]
        f = domain_from.intervals
        if len(f) == 1:
            a, b = f[0]
            return domain_to.clip(on_grid(a + lo), on_grid(b + hi))
        return domain_to.intersection(_on_grid(domain_from.minkowski_sum(lo, hi)))
    return domain_to.intersection(_on_grid(domain_from.sum_union(union)))


def ac3(problem: TemporalProblem, restrictions: Restrictions, changed: Iterable[int] | None = None,
        max_revisions: int | None = None) -> Restrictions | None:
    """AC-3 to a fixpoint; ``None`` when a domain becomes empty.

    ``changed`` lists variable indices whose domains changed since the restrictions were
    last arc consistent (only their arcs are queued); ``None`` queues every arc.
    """
    table = arc_table(problem)
    arcs = table.arcs
    if not arcs:
        return restrictions
    dom = list(restrictions)
    if changed is None:
        queue = deque(range(len(arcs)))
    else:
        queue = deque(dict.fromkeys(a for v in changed for a in table.arcs_of[v]))
    queued = [False] * len(arcs)
    for a in queue:
        queued[a] = True
    arcs_of = table.arcs_of
    budget = max_revisions if max_revisions is not None else 200 * len(arcs) + 1000
    while queue and budget > 0:
        budget -= 1
        a = queue.popleft()
        queued[a] = False
        _, i, j, union = arcs[a]
        di = dom[i]
        dj = dom[j]
        new_i = revise(di, dj, union)
        if not new_i.intervals:
            return None
        new_j = revise_target(new_i, dj, union)
        if not new_j.intervals:
            return None
        if new_i != di:
            dom[i] = new_i
            for b in arcs_of[i]:
                if b != a and not queued[b]:
                    queued[b] = True
                    queue.append(b)
        if new_j != dj:
            dom[j] = new_j
            for b in arcs_of[j]:
                if b != a and not queued[b]:
                    queued[b] = True
                    queue.append(b)
    return tuple(dom)


def initial_restrictions(problem: TemporalProblem, pin: Mapping[str, float] | None = None) -> Restrictions | None:
    """Arc-consistent restrictions of the whole problem: x ≥ 0, the global constraints,
    then AC-3; ``pin`` fixes variables to times (e.g. ``{start: 0.0}`` for the forward
    tree, ``{target: 0.0}`` on the inverted problem). ``None`` if AC-3 empties a domain."""
    table = arc_table(problem)
    if table.contradiction:
        return None
    dom = list(table.unary)
    for name, t in (pin or {}).items():
        v = problem.index[name]
        dom[v] = dom[v].clip(t, t)
    if any(not d.intervals for d in dom):
        return None
    return ac3(problem, tuple(dom))


def ended_or_later(di: IntervalUnion, dj: IntervalUnion, union: IntervalUnion, ended: float,
                   later: float) -> tuple[IntervalUnion, IntervalUnion]:
    """The restrictions (x_i's, x_j's) of an arc x_i → x_j (x_j − x_i ∈ ``union``) that
    either ended by ``ended`` (x_j ≤ ended) or starts from ``later`` (x_i ≥ later), s,
    each revised against the other end. Single intervals (the planner's common case) are
    computed as floats with the operations of the clips and revisions of the general case."""
    a, b, u = di.intervals, dj.intervals, union.intervals
    if not (len(a) == 1 and len(b) == 1 and len(u) == 1):
        dj_ended = dj.clip(-INF, ended)
        di_later = di.clip(later, INF)
        return (revise(di, dj_ended, union).union(revise(di_later, dj, union)),
                revise_target(di, dj_ended, union).union(revise_target(di_later, dj, union)))
    (alo, ahi), (blo, bhi), (lo, hi) = a[0], b[0], u[0]
    pieces_i: list[tuple[float, float]] = []
    pieces_j: list[tuple[float, float]] = []
    e_hi = bhi if bhi < ended else ended  # x_j ∈ [blo, e_hi]: ended
    if blo <= e_hi:
        c, d = on_grid(blo - hi), on_grid(e_hi - lo)  # revise(di, ended)
        pieces_i.append((alo if alo > c else c, ahi if ahi < d else d))
        c, d = on_grid(alo + lo), on_grid(ahi + hi)  # revise_target(di, ended)
        pieces_j.append((blo if blo > c else c, e_hi if e_hi < d else d))
    l_lo = alo if alo > later else later  # x_i ∈ [l_lo, ahi]: later
    if l_lo <= ahi:
        c, d = on_grid(blo - hi), on_grid(bhi - lo)  # revise(later, dj)
        pieces_i.append((l_lo if l_lo > c else c, ahi if ahi < d else d))
        c, d = on_grid(l_lo + lo), on_grid(ahi + hi)  # revise_target(later, dj)
        pieces_j.append((blo if blo > c else c, bhi if bhi < d else d))
    return _merge(pieces_i), _merge(pieces_j)


def remove_inconsistent_values(problem: TemporalProblem, restrictions: Restrictions, constraint: int,
                               time: float, valid: bool, *, epsilon: float = DEFAULT_EPSILON) -> Restrictions | None:
    """The planner's Remove-Inconsistent-Values (Fig. 7) for one arc, then AC-3.

    ``constraint`` is the arc's constraint index (``problem.constraint_of_arc``),
    ``time`` the new tree node's time (seconds), ``valid`` whether the arc's domain
    constraints hold at the node's configuration. When not valid, the restrictions of
    both endpoints are split around ``time`` (Fig. 8) so that the arc cannot cover it.
    Returns the new restrictions, or ``None`` when a variable's restriction empties
    (drop the node). With ``valid`` the (arc-consistent) restrictions are returned as they are.
    """
    if valid:
        return restrictions
    return restrict_at(problem, restrictions, time, (constraint,), epsilon=epsilon)


def restrict_at(problem: TemporalProblem, restrictions: Restrictions, time: float, invalid: Iterable[int],
                *, epsilon: float = DEFAULT_EPSILON) -> Restrictions | None:
    """Batch form of :func:`remove_inconsistent_values`: split around ``time`` for every
    arc constraint in ``invalid``, then one AC-3 propagation. ``None`` if a variable empties."""
    table = arc_table(problem)
    dom = list(restrictions)
    changed: set[int] = set()
    for k in invalid:
        a = table.arc_of_constraint.get(k)
        if a is None:
            raise ValueError(f"constraint {k} is not a relative TCSP constraint (arc)")
        _, i, j, union = table.arcs[a]
        # Fig. 8: the arc must not cover ``time`` (its constraints fail there), so either
        # x_j ≤ time − ε (it ended before) or x_i ≥ time + ε (it starts after)
        new_i, new_j = ended_or_later(dom[i], dom[j], union, time - epsilon, time + epsilon)
        if not new_i.intervals or not new_j.intervals:
            return None
        if new_i != dom[i]:
            dom[i] = new_i
            changed.add(i)
        if new_j != dom[j]:
            dom[j] = new_j
            changed.add(j)
    if not changed:
        return restrictions
    return ac3(problem, tuple(dom), changed)


def may_be_active(problem: TemporalProblem, restrictions: Restrictions, constraint: int, time: float) -> bool:
    """Whether the arc can cover ``time`` (x_i ≤ time ≤ x_j for some supported pair):
    the exact form of the test of Fig. 6, line 6."""
    table = arc_table(problem)
    _, i, j, union = table.arcs[table.arc_of_constraint[constraint]]
    return covers(restrictions[i], restrictions[j], union, time)


def covers(domain_from: IntervalUnion, domain_to: IntervalUnion, union: IntervalUnion, time: float) -> bool:
    """Whether an arc x_i → x_j (x_j − x_i ∈ ``union``) with restrictions ``domain_from``,
    ``domain_to`` can cover ``time`` (s): :func:`may_be_active` once the arc is looked up.
    Single intervals (the planner's common case) are compared as floats, with the same
    operations as the clip and revision of the general case, so both decide alike."""
    a, b, u = domain_from.intervals, domain_to.intervals, union.intervals
    if len(a) == 1 and len(b) == 1 and len(u) == 1:
        (alo, ahi), (blo, bhi), (ulo, uhi) = a[0], b[0], u[0]
        hi_i = ahi if ahi < time else time  # x_i ∈ [alo, hi_i]: x_i ≤ time
        if alo > hi_i:
            return False
        lo_j = blo if blo > time else time  # x_j ∈ [lo_j, bhi]: x_j ≥ time
        if lo_j > bhi:
            return False
        c, d = on_grid(alo + ulo), on_grid(hi_i + uhi)  # ... with a support (revise_target)
        return not ((lo_j if lo_j > c else c) > (bhi if bhi < d else d))
    started = domain_from.clip(-INF, time)
    if not started.intervals:
        return False
    return bool(revise_target(started, domain_to.clip(time, INF), union).intervals)


def by_name(problem: TemporalProblem, restrictions: Restrictions) -> dict[str, IntervalUnion]:
    """Restrictions keyed by variable name."""
    return dict(zip(problem.variables, restrictions))

