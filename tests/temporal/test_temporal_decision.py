"""Deciding disjunctive temporal problems: agreement of both searches with brute force
and with z3, verified assignments, unsatisfiable cores, timeouts, exact decimal times,
the TDCSP entry points, large problems in bounded memory."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stratgraph_cli.model.tdcsp import TDCSP, TemporalArc, TemporalWindow
from stratgraph_cli.temporal import decision
from stratgraph_cli.temporal.decision import decide
from stratgraph_cli.temporal.problem import Constraint, Disjunct, TemporalProblem
from stratgraph_cli.temporal.random_dtp import stergiou_koubarakis
from stratgraph_cli.temporal.solver import check_tdcsp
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
        assert decide(core, minimise_core=False).status == "inconsistent"


@pytest.mark.parametrize("engine", ["python", "compiled"])
def test_agrees_with_brute_force_on_small_random_problems(rng, brute, engine):
    seen = {"consistent": 0, "inconsistent": 0}
    for _ in range(150):
        problem = random_tcsp(rng, int(rng.integers(2, 5)), int(rng.integers(1, 6)))
        solution = decide(problem, engine=engine)
        assert solution.consistent == brute.consistent(problem)
        assert_valid(problem, solution)
        assert solution.domains is None  # a decision never computes domains
        seen[solution.status] += 1
    assert min(seen.values()) > 20


def test_cores_are_minimal_for_small_problems(rng):
    for _ in range(60):
        problem = random_tcsp(rng, 3, 5)
        solution = decide(problem)
        if solution.status != "inconsistent":
            continue
        for k in solution.core:  # deletion filtering: dropping any member makes it consistent
            rest = [x for x in solution.core if x != k]
            assert decide(problem.subproblem(rest)).status == "consistent"


@pytest.mark.parametrize("engine", ["python", "compiled", "auto"])
@pytest.mark.parametrize("n", [10, 20])
@pytest.mark.parametrize("ratio", [4, 6, 8])
def test_agrees_with_z3_on_stergiou_koubarakis_problems(n, ratio, engine):
    rng = np.random.default_rng(1000 * n + ratio)
    for _ in range(3 if n == 10 else 2):
        problem = stergiou_koubarakis(rng, n, ratio * n, k=2, bound=100)
        solution = decide(problem, minimise_core=False, engine=engine)
        assert solution.consistent == z3_consistent(problem)
        if solution.status == "consistent":
            assert problem.violated(solution.assignment) == []
        else:  # the core alone is unsatisfiable for z3 too
            assert z3_consistent(problem.subproblem(solution.core)) is False


def test_auto_moves_to_the_compiled_search_only_past_the_python_budget(monkeypatch):
    calls = []
    real = decision._run_compiled
    monkeypatch.setattr(decision, "_run_compiled", lambda *a: calls.append(1) or real(*a))
    monkeypatch.setattr(decision, "compiled_loaded", lambda: False)  # as in a fresh process
    rng = np.random.default_rng(5)
    easy = stergiou_koubarakis(rng, 10, 40)
    assert decide(easy).stats["engine"] == "python" and not calls
    monkeypatch.setattr(decision, "PYTHON_CONFLICTS", 0)
    verdicts = set()
    for _ in range(6):  # consistent and inconsistent ones, handed over at once
        problem = stergiou_koubarakis(rng, 20, 100)
        solution = decide(problem, minimise_core=False)
        assert solution.stats["engine"] == "compiled" and calls
        assert solution.consistent == z3_consistent(problem)
        if solution.consistent:
            assert problem.violated(solution.assignment) == []
        verdicts.add(solution.status)
    assert verdicts == {"consistent", "inconsistent"}


@pytest.mark.parametrize("engine", ["python", "compiled"])
def test_timeout_reports_unknown(engine):
    problem = stergiou_koubarakis(np.random.default_rng(7), 35, 6 * 35)
    assert decide(problem, timeout=0.0, engine=engine).status == "unknown"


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


def test_check_decides_a_few_disjunctions_without_the_compiled_search(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("the compiled dense search was used")

    monkeypatch.setattr(decision, "_run_compiled", refuse)
    monkeypatch.setattr(decision, "compiled_loaded", lambda: False)  # as in a fresh `stratgraph check`
    # b − a ∈ [1, 2] ∪ [6, 8] with b ≤ 5.5 leaves only the first disjunct; b ≤ 1.5 none
    ok = check_tdcsp(tdcsp(arc_ab=((1.0, 2.0), (6.0, 8.0)), window_b=((0.0, 5.5),)), domains=False)
    assert ok.consistent and 2.0 <= ok.assignment["b"] <= 5.0
    bad = check_tdcsp(tdcsp(arc_ab=((1.0, 2.0), (6.0, 8.0)), window_b=((0.0, 1.5),)), domains=False)
    assert bad.status == "inconsistent" and list(bad.core) == [1, 2, 3]


@pytest.mark.parametrize("engine", ["python", "compiled"])
def test_decimal_times_are_exact(engine):
    """100 ms + 200 ms = 300 ms (in floats 0.1 + 0.2 > 0.3): consistent; 1 ns less on
    the closing arc is not."""
    def problem(total: float) -> TemporalProblem:
        return TemporalProblem.build(["s", "a", "t"], [[("s", 0, 0)], [("s", "a", 0.1, 0.1)],
                                                       [("a", "t", 0.2, 0.2)], [("s", "t", total, total)]])
    solution = decide(problem(0.3), engine=engine)
    assert solution.status == "consistent"
    assert solution.assignment == {"s": 0.0, "a": 0.1, "t": 0.3}
    assert decide(problem(0.3 - 1e-9), engine=engine).status == "inconsistent"


def test_a_chain_of_fifty_thousand_arcs_is_decided_in_linear_time():
    """The unit constraints are inserted in one Bellman–Ford pass (edge by edge, each
    insertion moved the whole chain back: quadratic)."""
    n = 50_001
    names = [f"v{i}" for i in range(n)]
    problem = TemporalProblem.build(names, [[(names[0], 0, 0)]] + [[(names[i], names[i + 1], 0.1, 0.2)]
                                                                 for i in range(n - 1)])
    solution = decide(problem, timeout=60.0)
    assert solution.status == "consistent"
    assert solution.assignment[names[-1]] == pytest.approx(0.1 * (n - 1))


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
        solution = decide(problem, timeout=60.0)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert solution.status == "consistent"
    assert problem.violated(solution.assignment) == []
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
        refuted = decide(bad, timeout=60.0, minimise_core=False)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert refuted.status == "inconsistent" and peak < 200 * 2**20
    assert decide(bad.subproblem(refuted.core), minimise_core=False).status == "inconsistent"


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
    for engine in ("python", "compiled"):
        solution = decide(problem, engine=engine)
        assert solution.status == "consistent", engine
        assert_valid(problem, solution)


@pytest.mark.parametrize("engine", ["python", "compiled"])
def test_the_timeout_is_kept_under_a_generous_watchdog(engine):
    import time

    problem = stergiou_koubarakis(np.random.default_rng(2), 60, 6 * 60)  # hard: seconds at least
    t0 = time.perf_counter()
    solution = decide(problem, timeout=0.3, engine=engine)
    assert time.perf_counter() - t0 < 3.0
    assert solution.status in ("unknown", "consistent", "inconsistent")


def test_a_bound_past_the_engines_limit_is_a_clean_input_error():
    from stratgraph_cli.errors import InputError

    problem = TemporalProblem.build(["a"], [[("a", 0, 1e300)]])
    with pytest.raises(InputError, match="outside ±1e\\+09 s"):
        decide(problem)


def random_stp(rng: np.random.Generator, n: int, m: int) -> TemporalProblem:
    """Problems without disjunctions: windows and one interval per relative constraint."""
    names = [f"v{i}" for i in range(n)]
    cons = []
    for _ in range(m):
        lo = float(rng.integers(-6, 7))
        hi = lo + float(rng.integers(0, 4))
        if rng.random() < 0.2:
            cons.append([(names[int(rng.integers(n))], max(lo, 0.0), max(hi, 0.0))])
        else:
            i, j = (names[int(x)] for x in rng.choice(n, size=2, replace=False))
            cons.append([(i, j, lo, hi)])
    return TemporalProblem.build(names, cons)


def test_a_problem_without_disjunctions_is_decided_by_one_bellman_ford_like_the_search():
    """engine="auto" decides an STP without the search (stats engine "stp"), with the
    same verdict and the same earliest times as the Python search; an inconsistent one
    still gets its core from the search."""
    rng = np.random.default_rng(21)
    verdicts = set()
    for _ in range(60):
        problem = random_stp(rng, int(rng.integers(2, 8)), int(rng.integers(1, 14)))
        assert not problem.disjunctive
        fast, search = decide(problem), decide(problem, engine="python")
        assert fast.status == search.status == ("consistent" if z3_consistent(problem) else "inconsistent")
        assert_valid(problem, fast)
        if fast.consistent:
            assert fast.stats["engine"] == "stp" and fast.assignment == search.assignment
        verdicts.add(fast.status)
    assert verdicts == {"consistent", "inconsistent"}
