"""The complete disjunctive solver: agreement with brute force and with z3, verified
assignments, unsatisfiable cores, timeouts, the TDCSP entry points and the minimal network."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stratgraph_cli.errors import TemporallyInconsistent
from stratgraph_cli.model.tdcsp import TDCSP, TemporalArc, TemporalWindow
from stratgraph_cli.temporal.intervals import IntervalUnion
from stratgraph_cli.temporal.network import minimal_network, tighten
from stratgraph_cli.temporal.problem import Constraint, Disjunct, TemporalProblem
from stratgraph_cli.temporal.random_dtp import stergiou_koubarakis
from stratgraph_cli.temporal import solver as solver_module
from stratgraph_cli.temporal.solver import check_tdcsp, solve
from stratgraph_cli.temporal.z3_oracle import z3_consistent


def random_tcsp(rng: np.random.Generator, n: int, m: int) -> TemporalProblem:
    """Small mixed problems: windows and relative constraints with 1–3 interval disjuncts,
    half-open bounds included."""
    names = [f"v{i}" for i in range(n)]
    cons = []
    for _ in range(m):
        if rng.random() < 0.2:
            v = names[int(rng.integers(n))]
            lo = float(rng.integers(0, 6))
            cons.append([(v, lo, lo + float(rng.integers(0, 4)))])
            continue
        i, j = (names[int(x)] for x in rng.choice(n, size=2, replace=False))
        pieces = []
        for _ in range(int(rng.integers(1, 4))):
            lo = float(rng.integers(-6, 7))
            hi = lo + float(rng.integers(0, 4))
            r = rng.random()
            pieces.append((i, j, -math.inf if r < 0.1 else lo, math.inf if r > 0.9 else hi))
        cons.append(pieces)
    return TemporalProblem.build(names, cons)


def assert_valid(problem: TemporalProblem, solution) -> None:
    if solution.status == "consistent":
        assert problem.violated(solution.assignment) == []
        assert all(t >= 0 for t in solution.assignment.values())
    else:
        assert solution.status == "inconsistent"
        core = problem.subproblem(solution.core)
        assert solve(core, domains=False, minimise_core=False).status == "inconsistent"


def test_agrees_with_brute_force_on_small_random_problems(rng, brute):
    seen = {"consistent": 0, "inconsistent": 0}
    for _ in range(150):
        problem = random_tcsp(rng, int(rng.integers(2, 5)), int(rng.integers(1, 6)))
        solution = solve(problem)
        assert solution.consistent == brute.consistent(problem)
        assert_valid(problem, solution)
        seen[solution.status] += 1
        if solution.consistent:  # exact feasible values: the union over component STPs
            assert solution.domains_exact
            assert list(solution.domains.values()) == brute.domains(problem)
    assert min(seen.values()) > 20


def test_cores_are_minimal_for_small_problems(rng):
    for _ in range(60):
        problem = random_tcsp(rng, 3, 5)
        solution = solve(problem)
        if solution.status != "inconsistent":
            continue
        for k in solution.core:  # deletion filtering: dropping any member makes it consistent
            rest = [x for x in solution.core if x != k]
            assert solve(problem.subproblem(rest), domains=False).status == "consistent"


@pytest.mark.parametrize("n", [10, 20])
@pytest.mark.parametrize("ratio", [4, 5, 6, 7, 8])
def test_agrees_with_z3_on_stergiou_koubarakis_problems(n, ratio):
    rng = np.random.default_rng(1000 * n + ratio)
    for _ in range(3 if n == 10 else 2):
        problem = stergiou_koubarakis(rng, n, ratio * n, k=2, bound=100)
        solution = solve(problem, domains=False, minimise_core=False)
        assert solution.consistent == z3_consistent(problem)
        if solution.status == "consistent":
            assert problem.violated(solution.assignment) == []
        else:  # the core alone is unsatisfiable for z3 too
            assert z3_consistent(problem.subproblem(solution.core)) is False


def test_compiled_search_resumes_across_chunks_and_nogood_growth(monkeypatch):
    """The compiled dense search returns to Python every few steps (for the timeout) and
    whenever its nogood arrays or reason pool are full; each call continues the same
    search, so a run in one-step chunks from one-entry arrays gives the same answer,
    counts and core."""
    rng = np.random.default_rng(42)
    problems = [stergiou_koubarakis(rng, 20, ratio * 20) for ratio in (5, 6, 6, 7, 8)]
    reference = [solve(problem, domains=False, minimise_core=False) for problem in problems]
    monkeypatch.setattr(solver_module._DenseSearch, "FIRST_CHUNK", 1)
    monkeypatch.setattr(solver_module._DenseSearch, "NOGOODS", 1)
    monkeypatch.setattr(solver_module._DenseSearch, "LITERALS", 1)
    monkeypatch.setattr(solver_module._DenseSearch, "REASONS", 1)
    for problem, ref in zip(problems, reference):
        chunked = solve(problem, domains=False, minimise_core=False)
        assert (chunked.status, chunked.core, chunked.assignment, chunked.stats) == \
            (ref.status, ref.core, ref.assignment, ref.stats)
        assert chunked.consistent == z3_consistent(problem)
    assert sum(ref.stats["conflicts"] for ref in reference) > 50  # many nogoods learned, arrays grown


def test_timeout_reports_unknown():
    problem = stergiou_koubarakis(np.random.default_rng(7), 35, 6 * 35)
    assert solve(problem, timeout=0.0).status == "unknown"


def tdcsp(arc_ab=((1.0, 2.0),), window_b=((0.0, 10.0),)) -> TDCSP:
    return TDCSP(strategy="S", variables=("s", "a", "b"), start="s", target="b",
                 windows=(TemporalWindow("s", ((0.0, 0.0),)), TemporalWindow("b", window_b)),
                 arcs=(TemporalArc(0, "s", "a", ((1.0, 3.0),), label="first"),
                       TemporalArc(1, "a", "b", arc_ab, label="second")))


def test_check_tdcsp_core_indexes_windows_then_arcs():
    ok = check_tdcsp(tdcsp())
    assert ok.consistent and ok.assignment["s"] == 0.0 and 2.0 <= ok.assignment["b"] <= 5.0
    bad = check_tdcsp(tdcsp(window_b=((0.0, 1.5),)))
    assert bad.status == "inconsistent"
    constraints = tdcsp().to_dict()["constraints"]
    # b ≥ s + 2 ≥ 2 (every time is ≥ 0): the window of b (index 1) and both arcs (2, 3)
    assert list(bad.core) == [1, 2, 3]
    assert [constraints[k]["kind"] for k in bad.core] == ["window", "arc", "arc"]


def test_check_tdcsp_decides_a_few_disjunctions_without_the_compiled_search(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("the compiled dense search was loaded")

    monkeypatch.setattr(solver_module._DenseSearch, "__init__", refuse)
    # b − a ∈ [1, 2] ∪ [6, 8] with b ≤ 5.5 leaves only the first disjunct; b ≤ 1.5 none
    ok = check_tdcsp(tdcsp(arc_ab=((1.0, 2.0), (6.0, 8.0)), window_b=((0.0, 5.5),)), domains=False)
    assert ok.consistent and 2.0 <= ok.assignment["b"] <= 5.0
    bad = check_tdcsp(tdcsp(arc_ab=((1.0, 2.0), (6.0, 8.0)), window_b=((0.0, 1.5),)), domains=False)
    assert bad.status == "inconsistent" and list(bad.core) == [1, 2, 3]


def test_minimal_network_tightens_arcs_exactly():
    net = minimal_network(tdcsp(arc_ab=((1.0, 2.0), (6.0, 8.0)), window_b=((0.0, 5.5),)))
    assert net.exact
    # a ∈ [1, 3]; b − a ∈ [1, 2] ∪ [6, 8] and b ≤ 5.5 → b − a ∈ [1, 2] only
    assert net.arcs[1] == IntervalUnion.interval(1.0, 2.0)
    assert net.arcs[0] == IntervalUnion.interval(1.0, 3.0)
    assert net.variables["b"] == IntervalUnion.interval(2.0, 5.0)
    with pytest.raises(TemporallyInconsistent) as info:
        minimal_network(tdcsp(window_b=((0.0, 1.5),)))
    assert info.value.core == [1, 2, 3]


def test_tighten_falls_back_to_ac3_past_the_component_limit(rng):
    problem = TemporalProblem.build(["a", "b", "c"], [
        [("a", "b", 0, 1), ("a", "b", 3, 4)], [("b", "c", 0, 1), ("b", "c", 3, 4)], [("a", 0, 1)]])
    exact = tighten(problem)
    approx = tighten(problem, limit=1)
    assert exact.exact and not approx.exact
    for e, a in zip(exact.variables, approx.variables):
        assert e.issubset(a)


def test_sparse_search_agrees_with_brute_force_and_gives_valid_cores(rng, brute):
    seen = {"consistent": 0, "inconsistent": 0}
    for _ in range(150):
        problem = random_tcsp(rng, int(rng.integers(2, 5)), int(rng.integers(1, 6)))
        solution = solve(problem, domains=False, sparse=True)
        assert solution.consistent == brute.consistent(problem)
        assert_valid(problem, solution)
        seen[solution.status] += 1
    assert min(seen.values()) > 20


@pytest.mark.parametrize("ratio", [4, 6, 8])
def test_sparse_search_agrees_with_z3(ratio):
    rng = np.random.default_rng(77 + ratio)
    for _ in range(3):
        problem = stergiou_koubarakis(rng, 10, ratio * 10, k=2, bound=100)
        solution = solve(problem, domains=False, minimise_core=False, sparse=True)
        assert solution.consistent == z3_consistent(problem)
        if solution.status == "inconsistent":
            assert z3_consistent(problem.subproblem(solution.core)) is False


def large_sparse_problem(rng: np.random.Generator, n: int, m: int, disjunctive: int) -> tuple[TemporalProblem, np.ndarray]:
    """n variables around hidden times in [0, 1000] s, m relative constraints that hold
    at those times, ``disjunctive`` of them with a second, false disjunct."""
    times = rng.uniform(0.0, 1000.0, n)
    names = [f"x{i}" for i in range(n)]
    cons = []
    for k in range(m):
        i, j = (int(v) for v in rng.choice(n, size=2, replace=False))
        d = times[j] - times[i]
        true = (names[i], names[j], d - float(rng.uniform(0, 5)), d + float(rng.uniform(0, 5)))
        if k < disjunctive:
            cons.append([(names[i], names[j], d + 50.0, d + 60.0), true])
        else:
            cons.append([true])
    return TemporalProblem.build(names, cons), times


def test_large_sparse_disjunctive_problem_is_decided_without_dense_matrices(rng):
    import tracemalloc

    problem, times = large_sparse_problem(rng, 1000, 2000, 8)
    tracemalloc.start()
    try:
        solution = solve(problem, timeout=60.0)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert solution.status == "consistent"
    assert problem.violated(solution.assignment) == []
    assert not solution.domains_exact  # the exact enumeration would need the matrices
    assert peak < 200 * 2**20  # a dense stack would be ~45 GiB
    # tie the first disjunctive constraint's true disjunct into a negative cycle
    i, j = problem.constraints[0].disjuncts[1].source, problem.constraints[0].disjuncts[1].target
    names = problem.variables
    d = times[j] - times[i]
    extra = [[(names[j], names[i], -d - 40.0, -d - 30.0)], [(names[i], names[j], d + 40.0, d + 45.0)]]
    bad = TemporalProblem.build(names, [[(names[x.source], names[x.target], x.lo, x.hi) for x in c.disjuncts]
                                        for c in problem.constraints] + extra)
    tracemalloc.start()
    try:
        refuted = solve(bad, timeout=60.0, minimise_core=False)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert refuted.status == "inconsistent" and peak < 200 * 2**20
    assert solve(bad.subproblem(refuted.core), domains=False, minimise_core=False).status == "inconsistent"


def test_round_off_on_point_windows_is_not_an_inconsistency():
    """A node-time problem of the planner (a strike of 0.1–0.8 s between two pinned
    times): its point windows and [0, 0] arcs give edge pairs w, −w whose sums round to
    about −1e-16, which the sparse search used to take for a negative cycle."""
    t0, t1 = 2.7389011199787983, 2.9179564079086147
    names = ("aimed", "aimed.out", "struck", "struck.out")
    arcs = [Constraint((Disjunct(0, 1, 0.0, 0.0),)), Constraint((Disjunct(1, 2, 0.1, 0.8),)),
            Constraint((Disjunct(2, 3, 0.0, 0.0),))]
    windows = [(0, t0, t0), (3, t1, t1), *((v, t0, t1) for v in range(4)), (0, t0, t1), (1, t0, t1),
               (1, t0, t1), (2, t0, t1), (2, t1, t1), (3, t1, t1)]
    problem = TemporalProblem(names, tuple(arcs) + tuple(Constraint((Disjunct(None, v, lo, hi),), kind="window")
                                                        for v, lo, hi in windows), "aimed", "struck.out")
    for sparse in (True, False):
        solution = solve(problem, domains=False, sparse=sparse)
        assert solution.status == "consistent", sparse
        assert_valid(problem, solution)
