"""Feasible values (domains, minimal network): exact against brute force, a sound
superset past the timeout, shared learning across the sweep's queries."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stratgraph_cli.errors import TemporallyInconsistent
from stratgraph_cli.model.tdcsp import TDCSP, TemporalArc, TemporalWindow
from stratgraph_cli.temporal.intervals import IntervalUnion
from stratgraph_cli.temporal.problem import Constraint, Disjunct, TemporalProblem
from stratgraph_cli.temporal.random_dtp import stergiou_koubarakis
from stratgraph_cli.temporal.solver import solve
from stratgraph_cli.temporal.tightening import minimal_network, tighten

from .conftest import component_matrices
from .test_temporal_decision import random_tcsp, tdcsp


def brute_constraints(problem: TemporalProblem) -> dict[int, IntervalUnion]:
    """Per scoped constraint the union over components of x_target − x_source."""
    mats = list(component_matrices(problem))
    n = len(problem.variables)
    out = {}
    for k, c in enumerate(problem.constraints):
        if c.scope is None:
            continue
        s, t = c.scope
        s = n if s is None else s
        out[k] = IntervalUnion((-m[t, s], m[s, t]) for m in mats)
    return out


def test_domains_and_constraint_values_equal_brute_force(rng, brute):
    consistent = 0
    for _ in range(150):
        problem = random_tcsp(rng, int(rng.integers(2, 5)), int(rng.integers(1, 6)))
        result = tighten(problem)
        if not brute.consistent(problem):
            assert result is None
            continue
        consistent += 1
        assert result.exact
        assert list(result.variables) == brute.domains(problem)
        assert result.constraints == brute_constraints(problem)
    assert consistent > 40


def test_gaps_of_one_nanosecond_are_kept():
    """b − a ∈ [0, 1 s] ∪ [1.000000001 s, 2 s]: two pieces a nanosecond apart, which only
    the half-nanosecond queries can tell from one."""
    problem = TemporalProblem.build(["a", "b"], [[("a", 0, 0)], [("a", "b", 0, 1), ("a", "b", 1.000000001, 2)]])
    result = tighten(problem)
    assert result.exact
    assert result.variables[1] == IntervalUnion([(0.0, 1.0), (1.000000001, 2.0)])
    joined = TemporalProblem.build(["a", "b"], [[("a", 0, 0)], [("a", "b", 0, 1), ("a", "b", 1, 2)]])
    assert tighten(joined).variables[1] == IntervalUnion.interval(0.0, 2.0)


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


def test_decimal_arcs_tighten_to_their_exact_values():
    tdcsp_ms = TDCSP(strategy="S", variables=("s", "a", "t"), start="s", target="t",
                     windows=(TemporalWindow("s", ((0.0, 0.0),)),),
                     arcs=(TemporalArc(0, "s", "a", ((0.1, 0.1),)), TemporalArc(1, "a", "t", ((0.2, 0.2),)),
                           TemporalArc(2, "s", "t", ((0.3, 0.3),))))
    net = minimal_network(tdcsp_ms)
    assert net.exact and net.variables == {"s": IntervalUnion.point(0.0), "a": IntervalUnion.point(0.1),
                                           "t": IntervalUnion.point(0.3)}


def test_timeout_gives_a_sound_superset_with_what_is_proven():
    problem = stergiou_koubarakis(np.random.default_rng(3), 12, 60, bound=50)
    exact = tighten(problem)
    assert exact is not None and exact.exact
    for timeout in (0.0, 0.005, 0.02):
        approx = tighten(problem, timeout)
        assert approx is not None
        for e, a in zip(exact.variables, approx.variables):
            assert e.issubset(a)
        if approx.exact:
            assert approx.variables == exact.variables


def test_solve_with_domains_agrees_with_tighten_and_without_never_tightens(monkeypatch):
    problem = stergiou_koubarakis(np.random.default_rng(11), 10, 40)
    with_domains = solve(problem)
    assert with_domains.domains_exact
    assert list(with_domains.domains.values()) == list(tighten(problem).variables)
    from stratgraph_cli.temporal import tightening

    monkeypatch.setattr(tightening, "feasible_domains", lambda *a, **k: pytest.fail("domains computed"))
    assert solve(problem, domains=False).domains is None


def test_domains_of_random_dtps_hold_their_ends():
    """Each proven end is attained (pinning the variable there is consistent) and nothing
    just below a lower end is (the decision itself is checked against z3 elsewhere)."""
    from stratgraph_cli.temporal.decision import decide

    problem = stergiou_koubarakis(np.random.default_rng(21), 8, 40, bound=30)
    result = tighten(problem)
    assert result is not None and result.exact
    for v, union in enumerate(result.variables):
        for lo, hi in union.intervals:
            for value in (lo, hi):
                if math.isinf(value):
                    continue
                pin = Constraint((Disjunct(None, v, value, value),))
                assert decide(TemporalProblem(problem.variables, problem.constraints + (pin,))).status == "consistent"
            if lo > 0:
                below = Constraint((Disjunct(None, v, lo - 1e-9, lo - 1e-9),))  # 1 ns: the engine unit
                assert decide(TemporalProblem(problem.variables, problem.constraints + (below,))).status == \
                    "inconsistent"


def test_tighten_keeps_its_timeout_under_a_generous_watchdog():
    import time

    problem = stergiou_koubarakis(np.random.default_rng(4), 40, 4 * 40)
    t0 = time.perf_counter()
    result = tighten(problem, timeout=0.2)
    assert time.perf_counter() - t0 < 3.0
    assert result is None or len(result.variables) == 40
