"""Deciding a disjunctive temporal problem: a verified assignment or an unsatisfiable core.

:func:`decide` is the engine's decision entry point; it never computes feasible domains
(that is :mod:`~stratgraph_cli.temporal.tightening`). Two complete searches share one
method (CDCL over disjunct atoms with difference logic, see
:mod:`~stratgraph_cli.temporal.sparse_search`):

- the Python search (potentials, forward checking on numpy matrices for small
  problems), which needs nothing compiled and answers most problems in milliseconds;
- the compiled dense search (:mod:`~stratgraph_cli.temporal.dense_driver`, numba),
  faster per step on hard random problems, but its machine code takes ~1–2 s to load
  in a fresh process (tens of seconds to compile on a fresh machine).

``engine="auto"`` runs the Python search first, for :data:`PYTHON_CONFLICTS` conflicts,
and moves to the compiled one only if that does not settle it (or at once when the
compiled search is already loaded in this process); problems whose matrices would not
fit :data:`~stratgraph_cli.temporal.dense_driver.DENSE_MEMORY_LIMIT` stay in Python.
Times are integer nanoseconds inside (:mod:`~stratgraph_cli.temporal.compiled`); the
assignment is checked exactly against every constraint before it is returned.
"""

from __future__ import annotations

import sys
import time as _time
from collections.abc import Sequence
from dataclasses import dataclass

from stratgraph_cli.temporal import numba_cache
from stratgraph_cli.temporal.compiled import CompiledProblem, compiled
from stratgraph_cli.temporal.intervals import IntervalUnion
from typing import TYPE_CHECKING

from stratgraph_cli.temporal.potentials import IncrementalPotentials, distances
from stratgraph_cli.temporal.problem import TemporalProblem
from stratgraph_cli.collector import collector_paused
from stratgraph_cli.temporal.search_state import TRUE, SearchTimeout

if TYPE_CHECKING:
    from stratgraph_cli.temporal.sparse_search import SparseSearch

#: Conflicts the Python search may spend under ``engine="auto"`` before the compiled
#: search takes over: about the 1–2 s that loading the compiled search costs a fresh
#: process (the Python search needs ~1–5 ms per conflict on N = 20–40 problems).
PYTHON_CONFLICTS = 400

#: Time (s) the first load of the compiled search may take in a fresh process; with less
#: time left before the deadline the Python search goes on instead.
COMPILED_LOAD_SECONDS = 2.0
#: Time (s) compiling the compiled search takes when the cache does not hold it yet
#: (tens of seconds; more on a loaded machine): the handover waits for that much time left.
COMPILED_BUILD_SECONDS = 60.0

#: Cores up to this many constraints are minimised by deletion filtering.
MINIMISE_CORE_SIZE = 40


@dataclass(frozen=True)
class Solution:
    """Result of :func:`decide` (and of :func:`stratgraph_cli.temporal.solver.solve`).

    ``status``: "consistent", "inconsistent" or "unknown" (timeout).
    ``assignment``: variable → time (s), when consistent (every x ≥ 0, every
    constraint satisfied, checked exactly). ``domains``: variable → the values it takes
    in some solution, only when asked for (exact when ``domains_exact``, else a sound
    superset). ``core``: sorted constraint indices of an unsatisfiable subset (with
    x ≥ 0), when inconsistent. ``stats``: search counters and the engine used.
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


def _mask_to_indices(mask: int) -> list[int]:
    out = []
    k = 0
    while mask:
        if mask & 0xFFFFFFFF == 0:
            mask >>= 32
            k += 32
            continue
        if mask & 1:
            out.append(k)
        mask >>= 1
        k += 1
    return out


def python_earliest(search: SparseSearch) -> list[int]:
    """Earliest times (units) of the scenario the Python search found."""
    c = search.c
    edges = search.stp.edges()
    for g in search.scenario():
        if search.st[g] != TRUE:  # not asserted: its edges join the asserted ones
            edges += search.lit_edges[2 * g]
    to_origin = distances(c.nodes, edges, search.stp.x, c.origin, reverse=True)
    return [max(0, -int(d)) for d in to_origin[: c.n]]


def stp_earliest(c: CompiledProblem) -> list[int] | None:
    """Earliest times (units) of a problem without disjunctions (one Bellman–Ford over
    its edges, pure Python); None when its edges close a negative cycle."""
    edges = list(c.base_edges)
    for g in range(len(c.source_list)):
        edges += c.edges[2 * g]  # literal 2g is disjunct g itself, 2g + 1 its negation
    potentials = IncrementalPotentials(c.nodes)
    if potentials.add_edges([(u, v, w, -1) for u, v, w in edges]) is not None:
        return None
    to_origin = distances(c.nodes, edges, potentials.x, c.origin, reverse=True)
    return [max(0, -int(d)) for d in to_origin[: c.n]]


def compiled_loaded() -> bool:
    """Whether this process has loaded the compiled search already."""
    return "stratgraph_cli.temporal.dense_driver" in sys.modules


def _compiled_fits(c: CompiledProblem) -> bool:
    from stratgraph_cli.temporal.dense_driver import DENSE_MEMORY_LIMIT, dense_bytes

    return dense_bytes(c) <= DENSE_MEMORY_LIMIT


def _run_compiled(c: CompiledProblem, deadline: float | None, stats: dict) -> tuple[str, object]:
    from stratgraph_cli.temporal.dense_driver import DenseSearch

    search = DenseSearch(c, deadline)
    try:
        status, data = search.run()
        numba_cache.mark_warm()  # compiled (or loaded) now: a later process only loads it
    finally:
        stats.update(engine="compiled", decisions=stats.get("decisions", 0) + search.decisions,
                     conflicts=stats.get("conflicts", 0) + search.conflicts)
    return status, (search.earliest() if status == "consistent" else data)


def _search(problem: TemporalProblem, deadline: float | None, engine: str) -> tuple[str, object, dict]:
    """(status, earliest times in units | core indices | None, stats)."""
    c = compiled(problem)
    if engine == "auto" and not problem.disjunctive:
        earliest = stp_earliest(c)
        if earliest is not None:
            return "consistent", earliest, {"engine": "stp"}
        # inconsistent: the search below names the constraints of a core
    from stratgraph_cli.temporal.sparse_search import SparseSearch

    stats: dict = {}
    loaded = compiled_loaded()
    try:
        if engine == "compiled" or (engine == "auto" and loaded and problem.disjunctive and _compiled_fits(c)):
            status, data = _run_compiled(c, deadline, stats)
        else:
            search = SparseSearch(c, deadline)
            budget = PYTHON_CONFLICTS if engine == "auto" and problem.disjunctive else None
            try:
                status, data = search.run(budget=budget)
            finally:
                stats.update(engine="python", decisions=search.decisions, conflicts=search.conflicts)
            if status == "budget":
                left = None if deadline is None else deadline - _time.perf_counter()
                # loading the compiled search takes ~1-2 s, compiling it tens: only with more time left
                ready = COMPILED_LOAD_SECONDS if loaded or numba_cache.is_warm() else COMPILED_BUILD_SECONDS
                try:
                    fits = (left is None or left > ready) and _compiled_fits(c)
                except ImportError:  # numba missing: the Python search goes on
                    fits = False
                if fits:
                    status, data = _run_compiled(c, deadline, stats)  # earliest times already
                else:
                    try:
                        status, data = search.run()
                    finally:
                        stats.update(decisions=search.decisions, conflicts=search.conflicts)
            if status == "consistent" and stats["engine"] == "python":
                data = python_earliest(search)
    except SearchTimeout:
        return "unknown", None, stats
    if status == "consistent":
        return status, data, stats
    return status, _mask_to_indices(data), stats


def decide(problem: TemporalProblem, timeout: float | None = None, *, minimise_core: bool = True,
           engine: str = "auto") -> Solution:
    """Decide a disjunctive temporal problem (seconds; ``timeout``: seconds of wall time
    for the whole call, core minimisation included).

    Consistent: ``assignment``, the earliest times of the scenario found (verified
    exactly). Inconsistent: ``core``, minimised by deletion filtering when it has at most
    :data:`MINIMISE_CORE_SIZE` members and time remains (``minimise_core``). "unknown"
    when the timeout expires first. ``engine``: "auto", "python" or "compiled".
    """
    deadline = None if timeout is None else _time.perf_counter() + timeout
    with collector_paused():
        return _decide(problem, deadline, minimise_core, engine)


def _decide(problem: TemporalProblem, deadline: float | None, minimise_core: bool, engine: str) -> Solution:
    status, data, stats = _search(problem, deadline, engine)
    if status == "unknown":
        return Solution("unknown", stats=stats)
    if status == "inconsistent":
        core = _minimise(problem, data, deadline, engine) if minimise_core else data
        return Solution("inconsistent", core=tuple(core), stats=stats)
    c = compiled(problem)
    if not c.satisfied_by(list(data) + [0]):
        raise AssertionError("the search produced an assignment violating a constraint")
    assignment = {name: c.seconds(v) for name, v in zip(problem.variables, data)}
    return Solution("consistent", assignment=assignment, stats=stats)


def _minimise(problem: TemporalProblem, core: Sequence[int], deadline: float | None, engine: str) -> list[int]:
    """Deletion filtering: drop each constraint whose removal keeps the rest inconsistent
    (stops, keeping a valid core, at the deadline)."""
    core = list(core)
    if len(core) > MINIMISE_CORE_SIZE:
        return core
    i = 0
    while i < len(core):
        if deadline is not None and _time.perf_counter() > deadline:
            break
        trial = core[:i] + core[i + 1:]
        status, data, _ = _search(problem.subproblem(trial), deadline, engine)
        if status == "inconsistent":
            core = sorted(trial[j] for j in data)  # the sub-core indexes ``trial``
            i = min(i, len(core))
            continue
        if status == "unknown":
            break
        i += 1
    return core
