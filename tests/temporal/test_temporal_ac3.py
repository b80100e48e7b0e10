"""AC-3 (§III-B) and the planner's restriction updates of Figs. 7 and 8 on hand-made cases,
plus soundness of AC-3 against the brute-force feasible sets."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from stratgraph_cli.temporal.ac3 import (
    DEFAULT_EPSILON,
    ac3,
    by_name,
    covers,
    ended_or_later,
    initial_restrictions,
    may_be_active,
    remove_inconsistent_values,
    restrict_at,
    revise,
    revise_target,
)
from stratgraph_cli.temporal.intervals import INF, IntervalUnion
from stratgraph_cli.temporal.problem import TemporalProblem

I = IntervalUnion.interval


def chain() -> TemporalProblem:
    return TemporalProblem.build(["s", "a", "t"], [[("s", 0, 0)], [("s", "a", 1, 2)], [("a", "t", 1, 3)]],
                                 start="s", target="t")


def test_revise_keeps_exactly_the_supported_values():
    # x_j − x_i ∈ [1, 2], x_j ∈ [3, 4] → x_i ∈ [1, 3]
    assert revise(I(0, 10), I(3, 4), I(1, 2)) == I(1, 3)
    assert revise(I(0, 10), IntervalUnion([(3, 4), (8, 9)]), IntervalUnion([(1, 2), (5, 5)])) == \
        IntervalUnion([(1, 4), (6, 8)])
    assert revise(I(0, 1), I(5, 6), I(0, 1)).is_empty


def test_initial_restrictions_propagate_windows_and_arcs():
    r = by_name(chain(), initial_restrictions(chain()))
    assert r == {"s": I(0, 0), "a": I(1, 2), "t": I(2, 5)}
    assert initial_restrictions(chain(), pin={"t": 6.0}) is None
    assert by_name(chain(), initial_restrictions(chain(), pin={"t": 2.5}))["a"] == I(1, 1.5)


def test_valid_configuration_changes_nothing():
    problem = chain()
    r = initial_restrictions(problem)
    assert remove_inconsistent_values(problem, r, 1, 1.5, True) == r


def test_fig8_arc_failing_at_a_time_must_end_before_it():
    problem = chain()
    r = initial_restrictions(problem)
    out = by_name(problem, remove_inconsistent_values(problem, r, 1, 1.5, False, epsilon=0.25))
    # s is 0 so s -> a covers 1.5 unless a < 1.5 (a ≤ 1.5 − ε); t follows a by [1, 3]
    assert out["a"] == I(1, 1.25) and out["t"] == I(2, 4.25) and out["s"] == I(0, 0)
    default = by_name(problem, remove_inconsistent_values(problem, r, 1, 1.5, False))
    assert default["a"].hi == pytest.approx(1.5 - DEFAULT_EPSILON)


def test_fig8_split_into_two_intervals_around_the_time():
    problem = TemporalProblem.build(["a", "b"], [[("a", 0, 10)], [("b", 0, 20)], [("a", "b", 0, 10)]])
    r = initial_restrictions(problem)
    out = by_name(problem, remove_inconsistent_values(problem, r, 2, 5.0, False, epsilon=0.5))
    # either the arc ended before 5 (b ≤ 4.5, so a ≤ 4.5) or it starts after (a ≥ 5.5)
    assert out["a"] == IntervalUnion([(0, 4.5), (5.5, 10)])
    assert out["b"] == IntervalUnion([(0, 4.5), (5.5, 20)])


def test_fig7_matches_the_papers_integer_millisecond_formula():
    # Fig. 7, lines 7-10, for [a,b] = [0, 1000], [c,d] = [0, 3000], e = [200, 800], q.time = 500 ms
    problem = TemporalProblem.build(["i", "j"], [[("i", 0, 1000)], [("j", 0, 3000)], [("i", "j", 200, 800)]])
    r = initial_restrictions(problem)
    out = by_name(problem, remove_inconsistent_values(problem, r, 2, 500.0, False, epsilon=1.0))
    rr, ss = 0.0, 1000.0  # [r, s] = [c − e.end, d − e.start] ∩ [a, b]
    paper = IntervalUnion([(rr, 500 - 1 - 200), (500 + 1, ss)])
    assert out["i"] == paper


def test_conflict_that_cannot_be_avoided_empties_the_restrictions():
    problem = chain()
    r = initial_restrictions(problem, pin={"a": 2.0})
    # s = 0, a = 2: the arc s -> a covers 1.0 whatever happens
    assert remove_inconsistent_values(problem, r, 1, 1.0, False) is None


def test_batch_update_equals_sequential_updates():
    problem = TemporalProblem.build(["s", "a", "b", "t"], [
        [("s", 0, 0)], [("s", "a", 0, 4)], [("a", "b", 1, 3)], [("b", "t", 0, 4)], [("s", "t", 0, 9)]])
    r = initial_restrictions(problem)
    batch = restrict_at(problem, r, 2.0, [1, 3])
    seq = remove_inconsistent_values(problem, remove_inconsistent_values(problem, r, 1, 2.0, False), 3, 2.0, False)
    assert batch == seq and batch is not None
    with pytest.raises(ValueError):
        restrict_at(problem, r, 2.0, [0])  # a window is not an arc


def test_may_be_active_is_the_exact_fig6_overlap_test():
    problem = chain()
    r = initial_restrictions(problem)
    assert may_be_active(problem, r, 1, 1.5)          # s = 0 ≤ 1.5 ≤ a ∈ [1, 2]
    assert not may_be_active(problem, r, 1, 2.5)      # a ≤ 2 < 2.5
    assert may_be_active(problem, r, 2, 4.0) and not may_be_active(problem, r, 2, 0.5)


# times with decimal round-off (0.1 + 0.2) and zeros, so the float fast paths meet every
# tie the general operations meet; restrictions start at a time and may be unbounded
# above, an arc's intervals (the inverted problem's too) at either end
times = st.sampled_from([-1.0, -0.0, 0.0, 0.1, 0.2, 0.3, 0.30000000000000004, 0.5, 1.0, 2.0])
ends = st.one_of(times, st.sampled_from([-INF, INF]))
domains = st.lists(st.tuples(times, ends).filter(lambda p: p[0] <= p[1]), min_size=1, max_size=3).map(IntervalUnion)
arcs = st.lists(st.tuples(ends, ends).map(lambda p: (min(p), max(p))).filter(lambda p: p[0] < INF and p[1] > -INF),
                min_size=1, max_size=3).map(IntervalUnion)


def _covers_in_general(di, dj, union, time) -> bool:
    started = di.clip(-INF, time)
    return bool(started.intervals) and bool(revise_target(started, dj.clip(time, INF), union).intervals)


def _ended_or_later_in_general(di, dj, union, ended, later):
    dj_ended, di_later = dj.clip(-INF, ended), di.clip(later, INF)
    return (revise(di, dj_ended, union).union(revise(di_later, dj, union)),
            revise_target(di, dj_ended, union).union(revise_target(di_later, dj, union)))


@given(domains, domains, arcs, times)
def test_covers_decides_as_the_clip_and_revision_it_stands_for(di, dj, union, time):
    # single intervals go through floats; the answer is the general operations' one
    assert covers(di, dj, union, time) == _covers_in_general(di, dj, union, time)


@given(domains, domains, arcs, times, times)
def test_ended_or_later_is_the_union_of_the_two_revised_branches(di, dj, union, ended, later):
    # the same bounds (a zero's sign aside: the general clip keeps its operand's −0.0)
    assert ended_or_later(di, dj, union, ended, later) == _ended_or_later_in_general(di, dj, union, ended, later)


def test_inverted_problem_restrictions_mirror_the_forward_ones():
    problem = chain()
    inverted = problem.inverted()
    r = by_name(inverted, initial_restrictions(inverted, pin={"t": 0.0}))
    # y = x_t − x: y_a = x_t − x_a ∈ [1, 3], y_s = x_t ∈ [2, 5]
    assert r["a"] == I(1, 3) and r["s"] == I(2, 5) and r["@origin"] == I(2, 5)


def random_tree_problem(rng: np.random.Generator, n: int) -> TemporalProblem:
    names = [f"v{i}" for i in range(n)]
    cons = [[("v0", 0, 0)]]
    for i in range(1, n):
        parent = int(rng.integers(0, i))
        lo = float(rng.integers(-3, 4))
        cons.append([(names[parent], names[i], lo, lo + float(rng.integers(0, 4)))])
    return TemporalProblem.build(names, cons)


def test_ac3_is_exact_on_tree_shaped_tcsps(rng, brute):
    # §III-B: for tree-like TCSPs arc consistency is equivalent to consistency
    for _ in range(40):
        problem = random_tree_problem(rng, int(rng.integers(2, 7)))
        restrictions = initial_restrictions(problem)
        exact = brute.domains(problem)
        if exact is None:
            assert restrictions is None
        else:
            assert list(restrictions) == exact


def test_ac3_never_removes_a_feasible_value(rng, brute):
    for _ in range(40):
        n = int(rng.integers(2, 5))
        names = [f"v{i}" for i in range(n)]
        cons = [[("v0", 0, 0)]]
        for _ in range(int(rng.integers(1, 5))):
            i, j = rng.choice(n, size=2, replace=False)
            pieces = []
            for _ in range(int(rng.integers(1, 3))):
                lo = float(rng.integers(-5, 6))
                pieces.append((names[i], names[j], lo, lo + float(rng.integers(0, 3))))
            cons.append(pieces)
        problem = TemporalProblem.build(names, cons)
        restrictions = initial_restrictions(problem)
        exact = brute.domains(problem)
        if restrictions is None:
            assert exact is None
            continue
        if exact is not None:
            for got, want in zip(restrictions, exact):
                assert want.issubset(got)
        assert ac3(problem, restrictions) == restrictions  # a fixpoint


def test_revision_cap_stops_ac3_on_an_unbounded_negative_cycle():
    # a ≥ b + 1 and b ≥ a + 1: AC-3 raises both lower bounds by 1 per round forever;
    # the cap ends it with a (sound) over-approximation, the complete solver decides
    problem = TemporalProblem.build(["a", "b"], [[("a", "b", 1, math.inf)], [("b", "a", 1, math.inf)]])
    restrictions = initial_restrictions(problem)
    assert restrictions is not None and restrictions[0].lo > 0 and restrictions[0].hi == math.inf
    assert ac3(problem, restrictions, max_revisions=10)[0].lo <= restrictions[0].lo + 10
    from stratgraph_cli.temporal.solver import solve

    assert solve(problem).status == "inconsistent"
