"""A complete solver for disjunctive temporal problems (§III-B: consistency is NP-hard).

Meta-CSP in the spirit of Epilitis (Tsamardinos & Pollack 2003): the meta-variables
are the constraints, their values the disjuncts; a partial choice is a simple temporal
problem kept as a stack of shortest-path matrices with provenance. The whole search runs
as compiled code (:mod:`~stratgraph_cli.temporal.dense_search`, numba); this module
drives it in chunks (the timeout is checked between them) and falls back to the same
search in Python on a sparse STP when the matrices would not fit in memory.

- Forward checking: after every propagation wave all open disjuncts are tested against
  the matrix; a disjunct that would close a negative cycle is refuted, the cycle's
  choices (entry provenance of the matrix) being its explanation.
- Unit propagation: a constraint with one live disjunct takes it; a constraint entailed
  by the matrix needs no choice at all.
- Semantic branching: a one-sided disjunct ruled out by a nogood adds the closure of
  its negation to the network.
- Nogood recording with conflict-directed backjumping: a dead end is analysed back to
  its first unique implication point (as in CDCL SAT solvers); the learned nogood
  (choices that cannot hold together) is watched by two literals, forgotten by LBD when
  the database grows; Luby restarts.
- Unsatisfiable cores: every derivation carries the set of constraints whose
  disjunction it used, so "inconsistent" comes with the constraints that explain it;
  small cores are then minimised by deletion filtering.

Decisions: the unsatisfied constraint most active in recent conflicts (every
constraint met by a conflict analysis is bumped); value: its last choice (phase
saving), else the disjunct with the most slack in the current network.
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from stratgraph_cli.temporal import dense_search
from stratgraph_cli.temporal.dense_search import ACTIVITY_GROWTH, NEGATED, REDUCE_FIRST, REDUCE_GROWTH, RESTART_BASE, \
    TRUE, UNKNOWN, luby_term
from stratgraph_cli.temporal.intervals import IntervalUnion
from stratgraph_cli.temporal.problem import TemporalProblem
from stratgraph_cli.temporal.potentials import IncrementalPotentials
from stratgraph_cli.temporal.stp import bellman_ford, dense_bytes, floyd_warshall, interval_edges, weight_matrix

if TYPE_CHECKING:
    from stratgraph_cli.model.tdcsp import TDCSP

INF = math.inf


@dataclass(frozen=True)
class Solution:
    """Result of :func:`solve`.

    ``status``: "consistent", "inconsistent" or "unknown" (timeout).
    ``assignment``: variable → time (s), when consistent (every x ≥ 0, every
    constraint satisfied; checked before returning). ``domains``: variable → the values
    it takes in some solution (exact when ``domains_exact``, else an arc-consistent
    superset), when consistent and requested. ``core``: sorted constraint indices of an
    unsatisfiable subset (with x ≥ 0), when inconsistent. ``stats``: search counters.
    """

    status: str
    assignment: dict[str, float] | None = None
    domains: dict[str, IntervalUnion] | None = None
    core: tuple[int, ...] | None = None
    domains_exact: bool = False
    stats: dict | None = None

    @property
    def consistent(self) -> bool | None:
        return {"consistent": True, "inconsistent": False}.get(self.status)


class _Compiled:
    """Array form of a problem for the search (built once per problem, cached).

    Atom g is disjunct g (numbered across constraints in order). Literal 2g asserts
    the disjunct, literal 2g + 1 its negation; for a one-sided disjunct the negation's
    closure is an edge too (semantic branching), for a two-sided one it has none.
    """

    def __init__(self, problem: TemporalProblem) -> None:
        n = len(problem.variables)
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
                lo.append(d.lo)
                hi.append(d.hi)
                owner.append(k)
            self.disjuncts_of.append(ids)
        nn = self.nodes
        self.source = np.array(source, dtype=np.int64)
        self.target = np.array(target, dtype=np.int64)
        self.lo = np.array(lo, dtype=float)
        self.hi = np.array(hi, dtype=float)
        self.owner = np.array(owner, dtype=np.int64)
        self.owner_list = owner
        self.starts = np.array(starts, dtype=np.int64)
        self.idx_ts = self.target * nn + self.source  # D[t, s]
        self.idx_st = self.source * nn + self.target  # D[s, t]
        self.edges: list[list] = []  # per literal
        for s_, t_, a_, b_ in zip(source, target, lo, hi):
            self.edges.append(interval_edges(s_, t_, a_, b_))
            if a_ == -INF and b_ != INF:  # ¬(x_t − x_s ≤ hi), closed: x_t − x_s ≥ hi
                self.edges.append([(t_, s_, -b_)])
            elif b_ == INF and a_ != -INF:  # ¬(x_t − x_s ≥ lo), closed: x_t − x_s ≤ lo
                self.edges.append([(s_, t_, a_)])
            else:
                self.edges.append([])
        self.base_edges = [(v, n, 0.0) for v in range(n)]  # x_v ≥ 0
        # the same in flat arrays for the compiled search: constraint k owns disjuncts
        # bounds[k] … bounds[k + 1] − 1; literal l has lit_count[l] ≤ 2 edges lit_u → lit_v (lit_w)
        self.bounds = np.append(self.starts, len(source)).astype(np.int64)
        n_l = len(self.edges)
        self.lit_count = np.zeros(n_l, dtype=np.int64)
        self.lit_u = np.zeros((n_l, 2), dtype=np.int64)
        self.lit_v = np.zeros((n_l, 2), dtype=np.int64)
        self.lit_w = np.zeros((n_l, 2))
        for lit, edges in enumerate(self.edges):
            self.lit_count[lit] = len(edges)
            for e, (u, v, w) in enumerate(edges):
                self.lit_u[lit, e], self.lit_v[lit, e], self.lit_w[lit, e] = u, v, w


def _compiled(problem: TemporalProblem) -> _Compiled:
    c = problem.cache.get("solver")
    if c is None:
        c = problem.cache["solver"] = _Compiled(problem)
    return c


class _Timeout(Exception):
    pass


class _SparseSearch:
    """The CDCL search of :mod:`~stratgraph_cli.temporal.dense_search` in Python on a
    sparse STP (:class:`IncrementalPotentials`, O(n + m) memory), for problems whose
    shortest-path matrices would not fit in :data:`DENSE_MEMORY_LIMIT`.

    No forward checking (there is no matrix to test open disjuncts against): a disjunct
    the network rules out is found when it is asserted, and a refuted decision implies
    its negation with the negative cycle as the reason. Decisions go only to constraints
    the current potential (a solution of the chosen STP) violates; when it satisfies
    every constraint it is a solution.
    """

    def __init__(self, problem: TemporalProblem, deadline: float | None) -> None:
        self.p = problem
        self.c = c = _compiled(problem)
        self.deadline = deadline
        n_g = len(c.owner_list)
        n_c = len(problem.constraints)
        self.stp = IncrementalPotentials(c.nodes, c.base_edges)
        self.st = [UNKNOWN] * n_g
        self.size = [len(ids) for ids in c.disjuncts_of]
        self.nsat = [0] * n_c
        self.sat_mask = np.zeros(n_c, dtype=bool)
        self.nfalse = [0] * n_c
        self.activity = np.zeros(n_c)
        self.bump = 1.0
        self.phase = [-1] * n_c
        n_l = 2 * n_g
        self.trail: list[int] = []
        self.level_of = [0] * n_l
        self.reason: list = [frozenset()] * n_l  # frozenset of literals, or the constraint a unit came from
        self.root_mask: dict[int, int] = {}
        self.kmask = [0] * n_l
        self.undo_log: list[int] = []  # literals put on the trail
        self.level_starts: list[tuple[int, int, int]] = []  # (trail len, stp state, undo len)
        self.nogoods: list[tuple[list[int], int]] = []
        self.watches: list[list[int]] = [[] for _ in range(n_l)]
        self.true_code = [NEGATED if lit & 1 else TRUE for lit in range(n_l)]  # state making a literal true
        self.pending: list[int] = []  # constraints to test for unit / dead end
        self.implied: list[tuple[int, frozenset, int]] = []  # literals implied by nogoods
        self.deleted: set[int] = set()  # forgotten nogoods
        self.learned: list[tuple[int, int]] = []  # (LBD, nogood id) of deletable nogoods
        self.next_reduce = REDUCE_FIRST
        self.reductions = 0
        self.last_seen: set[int] = set()
        self.conflicts = 0
        self.decisions = 0

    def _insert(self, lit: int) -> set[int] | None:
        """Add a literal's edges to the STP: None, or (nothing added) the other literals
        closing a negative cycle with them."""
        stp = self.stp
        mark = stp.state
        for u, v, w in self.c.edges[lit]:
            cycle = stp.add_edge(u, v, w, lit)
            if cycle is not None:
                cycle.discard(lit)
                stp.undo(mark)
                return cycle
        return None

    @property
    def level(self) -> int:
        return len(self.level_starts)

    # --- literal values ---------------------------------------------------------
    def falsity(self, g: int) -> frozenset:
        """Literals on the trail that make disjunct g false (here only its negation)."""
        return frozenset((2 * g + 1,))

    def reason_of(self, lit: int) -> frozenset:
        """The literals that implied ``lit`` (computed on demand for unit literals)."""
        r = self.reason[lit]
        if isinstance(r, int):
            g = lit >> 1
            out: set = set()
            for x in self.c.disjuncts_of[r]:
                if x != g:
                    out |= self.falsity(x)
            r = self.reason[lit] = frozenset(out)
        return r

    def mask_at_root(self, lit: int) -> int:
        """Constraint mask of the whole derivation of a root-level literal."""
        root_mask = self.root_mask
        if lit in root_mask:
            return root_mask[lit]
        stack = [lit]
        while stack:  # post-order over the (acyclic) reasons, without recursion
            x = stack[-1]
            if x in root_mask:
                stack.pop()
                continue
            reasons = self.reason_of(x)
            missing = [y for y in reasons if y not in root_mask]
            if missing:
                stack.extend(missing)
                continue
            m = self.kmask[x]
            for y in reasons:
                m |= root_mask[y]
            root_mask[x] = m
            stack.pop()
        return root_mask[lit]

    # --- assignment -------------------------------------------------------------
    def assign(self, lit: int, reason, mask: int) -> tuple[set, int] | None:
        """Put a literal on the trail (``reason``: literals, or the index of the constraint
        it is the unit of); a conflict (literals, constraint mask) or None."""
        g = lit >> 1
        state = self.st[g]
        if state != UNKNOWN:
            if state == (NEGATED if lit & 1 else TRUE):
                return None
            self.reason[lit] = reason
            return set(self.reason_of(lit)) | {lit ^ 1}, mask
        cycle = self._insert(lit)
        if cycle is not None:
            self.reason[lit] = reason
            return cycle | self.reason_of(lit), mask
        k = self.c.owner_list[g]
        if lit & 1:
            self.st[g] = NEGATED
            self.nfalse[k] += 1
            self.pending.append(k)
        else:
            self.st[g] = TRUE
            self.nsat[k] += 1
            self.sat_mask[k] = True
            self.phase[k] = g
        self.level_of[lit] = len(self.level_starts)
        self.reason[lit] = reason
        self.kmask[lit] = mask
        self.trail.append(lit)
        self.undo_log.append(lit)
        return self.watch(lit)

    def watch(self, lit: int) -> tuple[set, int] | None:
        """Visit the nogoods watching a literal that just became true."""
        watchers = self.watches[lit]
        if not watchers:
            return None
        keep = []
        st = self.st
        true_code = self.true_code
        nogoods = self.nogoods
        deleted = self.deleted
        watches = self.watches
        for ng in watchers:
            if ng in deleted:
                continue
            lits, mask = nogoods[ng]
            other = lits[0]
            if other == lit:
                other = lits[0] = lits[1]
                lits[1] = lit
            state = st[other >> 1]
            if (state == TRUE) if other & 1 else (state >= NEGATED):  # other is false: satisfied
                keep.append(ng)
                continue
            for j in range(2, len(lits)):
                x = lits[j]
                if st[x >> 1] != true_code[x]:
                    lits[1] = x
                    lits[j] = lit
                    watches[x].append(ng)
                    break
            else:
                keep.append(ng)
                self.implied.append((other ^ 1, frozenset(lits[1:]), mask))
        self.watches[lit] = keep
        return None

    def propagate(self) -> tuple[set, int] | None:
        """Unit propagation to a fixpoint; a conflict or None."""
        c = self.c
        while True:
            while self.implied:
                lit, reason, mask = self.implied.pop()
                conflict = self.assign(lit, reason, mask)
                if conflict is not None:
                    return conflict
            if not self.pending:
                return None
            pending = self.pending
            self.pending = []
            for k in pending:
                if self.nsat[k]:
                    continue
                size = self.size[k]
                nf = self.nfalse[k]
                if nf == size:
                    lits: set = set()
                    for g in c.disjuncts_of[k]:
                        lits |= self.falsity(g)
                    return lits, 1 << k
                if nf == size - 1:
                    target = next(g for g in c.disjuncts_of[k] if self.st[g] == UNKNOWN)
                    conflict = self.assign(2 * target, k, 1 << k)
                    if conflict is not None:
                        return conflict
                    while self.implied:
                        lit, reason, mask = self.implied.pop()
                        conflict = self.assign(lit, reason, mask)
                        if conflict is not None:
                            return conflict

    # --- conflict analysis ------------------------------------------------------
    def analyse(self, lits: set, mask: int) -> tuple[list[int], int, int] | int:
        """First-UIP analysis: (nogood with the UIP first, backjump level, mask), or the
        constraint mask of a root-level refutation (an int) when inconsistent.

        Root-level literals are dropped from the nogood (their derivations' constraints
        join the mask); literals implied by others of the nogood are removed."""
        level_of, kmask, reason_of, root = self.level_of, self.kmask, self.reason_of, self.mask_at_root
        top = max((level_of[x] for x in lits), default=0)
        if top == 0:
            for x in lits:
                mask |= root(x)
            return mask
        seen: set[int] = set()
        rest: list[int] = []
        count = 0
        for x in lits:
            seen.add(x)
            level = level_of[x]
            if level == top:
                count += 1
            elif level:
                rest.append(x)
            else:
                mask |= root(x)
        trail = self.trail
        i = len(trail) - 1
        while True:
            x = trail[i]
            i -= 1
            if x not in seen or level_of[x] != top:
                continue
            count -= 1
            if count == 0:
                uip = x
                break
            mask |= kmask[x]
            for y in reason_of(x):
                if y in seen:
                    continue
                seen.add(y)
                level = level_of[y]
                if level == top:
                    count += 1
                elif level:
                    rest.append(y)
                else:
                    mask |= root(y)
        self.last_seen = seen
        keep = set(rest)
        keep.add(uip)
        for x in rest:
            r = reason_of(x)
            if r and all(y in keep or level_of[y] == 0 for y in r):
                keep.discard(x)
                mask |= kmask[x]
                for y in r:
                    if level_of[y] == 0:
                        mask |= root(y)
        rest = sorted((x for x in keep if x != uip), key=level_of.__getitem__, reverse=True)
        back = level_of[rest[0]] if rest else 0
        return [uip] + rest, back, mask

    def backjump(self, level: int) -> None:
        trail_len, stp_state, log_len = self.level_starts[level]
        del self.level_starts[level:]
        c = self.c
        owner = c.owner_list
        st = self.st
        for lit in reversed(self.undo_log[log_len:]):
            g = lit >> 1
            k = owner[g]
            if lit & 1:
                self.nfalse[k] -= 1
            else:
                self.nsat[k] -= 1
                if not self.nsat[k]:
                    self.sat_mask[k] = False
            st[g] = UNKNOWN
        del self.undo_log[log_len:]
        del self.trail[trail_len:]
        self.stp.undo(stp_state)
        self.pending = []
        self.implied = []

    def learn(self, nogood: list[int], mask: int) -> tuple[set, int] | None:
        """Record a nogood (UIP first) and assert the negation of its UIP."""
        ng = len(self.nogoods)
        self.nogoods.append((nogood, mask))
        lbd = len({self.level_of[x] for x in nogood[1:]}) + 1
        if lbd > 2:
            self.learned.append((lbd, ng))
        if self.conflicts >= self.next_reduce:
            self.reduce()
        owner = self.c.owner_list
        for x in self.last_seen:  # every literal the analysis touched, as MiniSat does
            self.activity[owner[x >> 1]] += self.bump
        self.bump *= ACTIVITY_GROWTH
        if self.bump > 1e100:
            self.activity /= 1e100
            self.bump /= 1e100
        if len(nogood) == 1:
            return self.assign(nogood[0] ^ 1, frozenset(), mask)
        self.watches[nogood[0]].append(ng)
        self.watches[nogood[1]].append(ng)
        return self.assign(nogood[0] ^ 1, frozenset(nogood[1:]), mask)

    def reduce(self) -> None:
        """Forget the worse half of the deletable nogoods (high LBD, old first)."""
        self.learned.sort(key=lambda e: (e[0], -e[1]))
        half = len(self.learned) // 2
        self.deleted.update(ng for _, ng in self.learned[half:])
        del self.learned[half:]
        self.reductions += 1
        self.next_reduce = self.conflicts + REDUCE_FIRST + REDUCE_GROWTH * self.reductions

    # --- decisions --------------------------------------------------------------
    def choose(self, done: np.ndarray, slack) -> int | None:
        """Decision among the constraints with no true disjunct and none in ``done`` (per
        disjunct): the most active; value: its saved phase, else the most ``slack``."""
        c = self.c
        candidates = ~self.sat_mask & ~np.logical_or.reduceat(done, c.starts)
        if not candidates.any():
            return None
        return self.value(int(np.argmax(np.where(candidates, self.activity, -1.0))), slack)

    def value(self, k: int, slack) -> int:
        """Decision literal for constraint k: its saved phase, else the open disjunct
        with the most ``slack``."""
        ids = [g for g in self.c.disjuncts_of[k] if self.st[g] == UNKNOWN]
        if self.phase[k] in ids:
            return 2 * self.phase[k]
        return 2 * max(ids, key=slack)

    def run(self) -> tuple[str, object]:
        """("consistent", None) with the solution in the STP, or ("inconsistent", mask)."""
        if not self.stp.initially_consistent:
            return "inconsistent", 0
        self.pending = list(range(len(self.p.constraints)))
        checks = 0
        restarts = 0
        next_restart = RESTART_BASE
        conflict = self.propagate()
        while True:
            while conflict is not None:
                self.conflicts += 1
                result = self.analyse(*conflict)
                if isinstance(result, int):
                    return "inconsistent", result
                nogood, level, mask = result
                self.backjump(level)
                conflict = self.learn(nogood, mask) or self.propagate()
                if conflict is None and self.conflicts >= next_restart and self.level > 0:
                    restarts += 1
                    next_restart = self.conflicts + RESTART_BASE * luby_term(restarts)
                    self.backjump(0)
                    conflict = self.propagate()
            checks += 1
            if self.deadline is not None and checks % 16 == 0 and _time.perf_counter() > self.deadline:
                raise _Timeout
            lit = self.decide()
            if lit is None:
                return "consistent", None
            self.decisions += 1
            self.level_starts.append((len(self.trail), self.stp.state, len(self.undo_log)))
            conflict = self.assign(lit, frozenset(), 0)
            if conflict is not None:  # the theory rules the decision out: its negation is implied
                self.level_starts.pop()
                conflict = self.assign(lit ^ 1, frozenset(conflict[0]), 0)
            conflict = conflict or self.propagate()

    def _potential_values(self) -> tuple[np.ndarray, np.ndarray]:
        """x_target − x_source of every disjunct under the current potential, and which
        disjuncts the potential satisfies."""
        c = self.c
        x = np.array(self.stp.x)
        diff = x[c.target] - x[c.source]
        return diff, (diff <= c.hi) & (diff >= c.lo)

    def decide(self) -> int | None:
        c = self.c
        diff, ok = self._potential_values()
        return self.choose(ok, lambda g: min(c.hi[g] - diff[g], diff[g] - c.lo[g]))

    def earliest(self) -> list[float]:
        """Earliest times (s) of the scenario found: the asserted disjuncts plus, for each
        constraint without one, a disjunct the potential satisfies."""
        c = self.c
        _, ok = self._potential_values()
        edges = self.stp.edges()
        for k, ids in enumerate(c.disjuncts_of):
            if not self.nsat[k]:
                g = next(g for g in ids if ok[g])
                edges += interval_edges(int(c.source[g]), int(c.target[g]), float(c.lo[g]), float(c.hi[g]))
        dist = bellman_ford(c.nodes, [(v, u, w) for u, v, w in edges], c.origin)  # d(v → origin)
        if dist is None:
            raise AssertionError("scenario found by the solver is inconsistent")
        return [max(0.0, -dist[v]) + 0.0 for v in range(c.n)]


class _DenseSearch:
    """The dense search (:mod:`~stratgraph_cli.temporal.dense_search`, compiled whole):
    this class owns its arrays and calls the compiled loop in chunks, checking the
    deadline between them."""

    #: Initial nogood capacity (nogoods, literals) and reason pool (literals); doubled when full.
    NOGOODS = 1024
    LITERALS = 16384
    REASONS = 4096
    #: Conflicts + decisions of the first compiled call; later calls adapt so that each
    #: takes ~10–50 ms (the deadline is checked between calls).
    FIRST_CHUNK = 64

    def __init__(self, problem: TemporalProblem, deadline: float | None) -> None:
        self.c = c = _compiled(problem)
        self.deadline = deadline
        n_g = len(c.owner_list)
        n_c = len(problem.constraints)
        n_l = 2 * n_g
        nn = c.nodes
        words = max(1, (n_c + 63) // 64)
        cap = _capacity(c)
        d0 = floyd_warshall(weight_matrix(nn, c.base_edges))
        self.initially_consistent = d0 is not None
        self.d = np.empty((cap, nn, nn))
        self.d[0] = d0 if d0 is not None else weight_matrix(nn, ())
        i64 = np.int64
        self.stp = [self.d, np.zeros((cap, nn, nn), dtype=np.int32), np.full(cap, -1, dtype=i64),
                    np.full(cap, -1, dtype=i64), np.full(cap, -1, dtype=i64)]
        self.atoms = [np.zeros(n_g, dtype=np.int8), np.ones(n_g, dtype=bool), np.zeros(n_c, dtype=i64),
                      np.zeros(n_c, dtype=i64), np.zeros(n_c, dtype=bool), np.zeros(n_c),
                      np.full(n_c, -1, dtype=i64), np.zeros(n_g, dtype=i64)]
        self.literals = [np.zeros(n_l, dtype=i64), np.zeros(n_l, dtype=i64), np.zeros(n_l, dtype=i64),
                         np.zeros(n_l, dtype=i64), np.zeros((n_l, words), dtype=np.uint64),
                         np.zeros((n_l, words), dtype=np.uint64), np.full(n_l, -1, dtype=i64)]
        self.trail = [np.zeros(n_g + 1, dtype=i64), np.zeros(n_g + 1, dtype=i64)] + \
            [np.zeros(n_g + 2, dtype=i64) for _ in range(4)] + [np.zeros(self.REASONS, dtype=i64)]
        self.nogoods = [np.zeros(self.LITERALS, dtype=i64), np.zeros(self.NOGOODS, dtype=i64),
                        np.zeros(self.NOGOODS, dtype=i64), np.zeros((self.NOGOODS, words), dtype=np.uint64),
                        np.zeros(self.NOGOODS, dtype=bool), np.full(2 * self.NOGOODS, -1, dtype=i64),
                        np.zeros(self.NOGOODS, dtype=i64), np.zeros(self.NOGOODS, dtype=i64)]
        self.learn_buf = np.zeros(n_l + 2, dtype=i64)
        self.learn_mask = np.zeros(words, dtype=np.uint64)
        self.sc = np.zeros(dense_search.SC_SIZE, dtype=i64)
        self.sc[dense_search.NEXT_RESTART] = dense_search.RESTART_BASE
        self.sc[dense_search.NEXT_REDUCE] = dense_search.REDUCE_FIRST
        self.fs = np.ones(1)

    @property
    def conflicts(self) -> int:
        return int(self.sc[dense_search.CONFLICTS])

    @property
    def decisions(self) -> int:
        return int(self.sc[dense_search.DECISIONS])

    def _grow(self) -> None:
        """Enlarge what the compiled search found too small: the reason pool (until a
        decision's reason fits), the nogood literal pool (until the next nogood fits),
        the nogood arrays (doubled)."""
        sc = self.sc
        self.trail[-1] = _widened(self.trail[-1], int(sc[dense_search.POOL_LEN]) + self.learn_buf.shape[0])
        lits, start, length, mask, deleted, wnext, lbd, ids = self.nogoods
        lits = _widened(lits, int(sc[dense_search.NG_POOL] + sc[dense_search.LEARN_LEN]))
        if sc[dense_search.N_NG] + 1 > start.shape[0]:
            cap = 2 * start.shape[0]
            start, length, mask, deleted, lbd, ids = (_widened(a, cap)
                                                      for a in (start, length, mask, deleted, lbd, ids))
            wnext = _widened(wnext, 2 * cap, fill=-1)
        self.nogoods = [lits, start, length, mask, deleted, wnext, lbd, ids]

    def run(self) -> tuple[str, object]:
        """("consistent", None) with the solution in the matrix, or ("inconsistent", mask)."""
        if not self.initially_consistent:
            return "inconsistent", 0
        c = self.c
        problem_arrays = (c.source, c.target, c.lo, c.hi, c.owner, c.bounds, c.lit_count, c.lit_u, c.lit_v, c.lit_w)
        budget = self.FIRST_CHUNK
        while True:
            if self.deadline is not None and _time.perf_counter() > self.deadline:
                raise _Timeout
            t0 = _time.perf_counter()
            result = dense_search.run(problem_arrays, tuple(self.stp), tuple(self.atoms), tuple(self.literals),
                                      tuple(self.trail), tuple(self.nogoods), self.learn_buf, self.learn_mask,
                                      self.sc, self.fs, budget)
            elapsed = _time.perf_counter() - t0
            if result == dense_search.GROW:
                self._grow()
            elif result == dense_search.CONSISTENT:
                return "consistent", None
            elif result == dense_search.INCONSISTENT:
                mask = 0
                for w, word in enumerate(self.learn_mask.tolist()):
                    mask |= int(word) << (64 * w)
                return "inconsistent", mask
            if elapsed < 0.01:
                budget = min(2 * budget, 1 << 30)
            elif elapsed > 0.05:
                budget = max(16, budget // 2)

    def earliest(self) -> list[float]:
        d = self.d[self.sc[dense_search.STP_STATE]]
        return [max(0.0, -float(d[v, self.c.origin])) + 0.0 for v in range(self.c.n)]


def _widened(a: np.ndarray, need: int, fill: int = 0) -> np.ndarray:
    """``a`` if it has ``need`` rows, else a copy with its row count doubled until it has
    (new rows ``fill``)."""
    rows = a.shape[0]
    if rows >= need:
        return a
    while rows < need:
        rows *= 2
    out = np.full((rows,) + a.shape[1:], fill, dtype=a.dtype)
    out[: a.shape[0]] = a
    return out


#: Largest shortest-path matrix stack (bytes) the dense search may allocate; larger
#: problems use :class:`_SparseSearch`.
DENSE_MEMORY_LIMIT = 256 * 2**20


def _capacity(c: _Compiled) -> int:
    """States the dense STP needs: at most two edges per literal on the trail."""
    return 2 * len(c.owner_list) + 8


def _new_search(problem: TemporalProblem, deadline: float | None,
                sparse: bool | None = None) -> _SparseSearch | _DenseSearch:
    """The dense search when its matrices fit in :data:`DENSE_MEMORY_LIMIT` (or ``sparse``
    is False), else the sparse one."""
    if sparse is None:
        c = _compiled(problem)
        sparse = dense_bytes(c.nodes, _capacity(c), track=True) > DENSE_MEMORY_LIMIT
    return (_SparseSearch if sparse else _DenseSearch)(problem, deadline)


def _mask_to_indices(mask: int) -> list[int]:
    out = []
    k = 0
    while mask:
        if mask & 1:
            out.append(k)
        mask >>= 1
        k += 1
    return out


def _search(problem: TemporalProblem, deadline: float | None,
            sparse: bool | None = None) -> tuple[str, list[float] | list[int] | None, dict]:
    search = _new_search(problem, deadline, sparse)
    try:
        status, data = search.run()
    except _Timeout:
        return "unknown", None, {"decisions": search.decisions, "conflicts": search.conflicts}
    stats = {"decisions": search.decisions, "conflicts": search.conflicts}
    if status == "consistent":
        return status, search.earliest(), stats
    return status, _mask_to_indices(data), stats


def solve(problem: TemporalProblem, timeout: float | None = None, *, domains: bool = True,
          minimise_core: bool = True, sparse: bool | None = None) -> Solution:
    """Decide a disjunctive temporal problem (seconds; ``timeout`` in seconds of wall time).

    ``sparse``: search on the sparse STP (potentials, O(n + m) memory) instead of the
    shortest-path matrix; None chooses sparse when the matrices would exceed
    :data:`DENSE_MEMORY_LIMIT`.

    Consistent: ``assignment`` (earliest times of the found scenario, verified against
    every constraint) and, with ``domains``, each variable's feasible values (see
    :func:`stratgraph_cli.temporal.network.feasible_domains`). Inconsistent: ``core``,
    constraint indices of an unsatisfiable subset, minimised by deletion filtering when
    small (``minimise_core``). "unknown" when the timeout expires.
    """
    start = _time.perf_counter()
    deadline = None if timeout is None else start + timeout
    status, data, stats = _search(problem, deadline, sparse)
    if status == "unknown":
        return Solution("unknown", stats=stats)
    if status == "inconsistent":
        core = data
        if minimise_core:
            core = _minimise(problem, core, deadline, sparse)
        return Solution("inconsistent", core=tuple(core), stats=stats)
    values = data
    assignment = dict(zip(problem.variables, values))
    bad = problem.violated(assignment)
    if bad:
        raise AssertionError(f"solver produced an assignment violating constraints {bad}")
    doms, exact = None, False
    if domains:
        from stratgraph_cli.temporal.network import feasible_domains

        doms, exact = feasible_domains(problem, deadline=deadline)
    return Solution("consistent", assignment=assignment, domains=doms, core=None, domains_exact=exact, stats=stats)


def _minimise(problem: TemporalProblem, core: Sequence[int], deadline: float | None,
              sparse: bool | None = None, max_size: int = 40) -> list[int]:
    """Deletion filtering: drop each constraint whose removal keeps the rest inconsistent."""
    core = list(core)
    if len(core) > max_size:
        return core
    i = 0
    while i < len(core):
        if deadline is not None and _time.perf_counter() > deadline:
            break
        trial = core[:i] + core[i + 1:]
        status, data, _ = _search(problem.subproblem(trial), deadline, sparse)
        if status == "inconsistent":
            core = [trial[j] for j in data]  # the sub-core indexes ``trial``
            core.sort()
            i = min(i, len(core))
            continue
        if status == "unknown":
            break
        i += 1
    return core


#: Disjunctive constraints up to which ``check_tdcsp`` decides consistency with the sparse
#: search (measured: random problems of 20–35 variables with 50–100 disjunctive
#: constraints, 0.6–1.3 ms median, 3 ms worst; 210 near the phase transition took the
#: uncompiled search seconds, the compiled one milliseconds).
CHECK_SPARSE_DISJUNCTIONS = 64


def check_tdcsp(tdcsp: TDCSP, timeout: float | None = None, *, domains: bool = True) -> Solution:
    """:func:`solve` on the temporal part of a TDCSP; ``core`` indexes
    ``tdcsp.to_dict()["constraints"]`` (windows first, then arcs).

    Without ``domains`` (consistency only, as ``stratgraph check`` asks), a problem with
    at most :data:`CHECK_SPARSE_DISJUNCTIONS` disjunctive constraints (every strategy of
    the library has none) goes to the sparse search: it decides such a problem in
    milliseconds without loading the compiled kernels, whose load takes ≈ 0.3 s and
    whose first compilation on a machine ≈ 16 s."""
    problem = TemporalProblem.from_tdcsp(tdcsp)
    disjunctive = sum(len(c.disjuncts) > 1 for c in problem.constraints)
    small = disjunctive <= CHECK_SPARSE_DISJUNCTIONS
    return solve(problem, timeout, domains=domains, sparse=True if small and not domains else None)
