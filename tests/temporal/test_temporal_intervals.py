"""IntervalUnion: canonical form and the laws of set algebra (hypothesis), checked
against a naive model (membership of sample points)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stratgraph_cli.temporal.intervals import EMPTY, EVERYTHING, IntervalUnion

bound = st.integers(min_value=-20, max_value=20).map(float)
raw_interval = st.tuples(bound, bound).map(lambda p: (min(p), max(p)))
unions = st.lists(raw_interval, max_size=4).map(IntervalUnion)
proper_unions = st.lists(raw_interval.filter(lambda p: p[1] > p[0]), max_size=4).map(IntervalUnion)
SAMPLES = [x / 4 for x in range(-120, 121)]  # includes every integer bound and midpoints


def members(u: IntervalUnion) -> set[float]:
    return {x for x in SAMPLES if x in u}


def naive_contains(pieces, x) -> bool:
    return any(lo <= x <= hi for lo, hi in pieces)


def test_canonical_form_merges_sorts_and_drops_empty():
    u = IntervalUnion([(3, 4), (0, 1), (1, 2), (5, 4), (0.5, 0.7)])
    assert u.intervals == ((0.0, 2.0), (3.0, 4.0))
    assert u == IntervalUnion([(3, 4), (0, 2)]) and hash(u) == hash(IntervalUnion([(0, 2), (3, 4)]))
    assert IntervalUnion([(2, 1)]).is_empty and not IntervalUnion([(2, 1)])


def test_infinite_bounds_and_nan():
    u = IntervalUnion([(0, math.inf)])
    assert 1e300 in u and -1 not in u and u.measure() == math.inf
    assert EVERYTHING.complement() == EMPTY
    with pytest.raises(ValueError):
        IntervalUnion([(math.nan, 1)])


def test_json_form_uses_null_for_infinity():
    assert IntervalUnion([(-math.inf, -0.0), (2, math.inf)]).to_list() == [[None, 0.0], [2.0, None]]


@given(st.lists(raw_interval, max_size=5), st.sampled_from(SAMPLES))
def test_membership_agrees_with_naive_model(pieces, x):
    u = IntervalUnion(pieces)
    assert (x in u) == naive_contains(pieces, x)
    assert all(a <= b for a, b in u.intervals)
    assert all(u.intervals[i][1] < u.intervals[i + 1][0] for i in range(len(u) - 1))


@given(unions, unions)
def test_intersection_and_union_are_commutative_and_exact(a, b):
    assert a & b == b & a
    assert a | b == b | a
    assert members(a & b) == members(a) & members(b)
    assert members(a | b) == members(a) | members(b)


@given(unions, unions)
def test_union_is_the_canonical_form_of_both_pieces(a, b):
    assert (a | b).intervals == IntervalUnion(a.intervals + b.intervals).intervals


@given(unions, unions, unions)
def test_associativity_and_distributivity(a, b, c):
    assert (a & b) & c == a & (b & c)
    assert (a | b) | c == a | (b | c)
    assert a & (b | c) == (a & b) | (a & c)
    assert a | (b & c) == (a | b) & (a | c)


@given(proper_unions)
def test_complement_is_an_involution_within_bounds(a):
    lo, hi = -30.0, 30.0
    comp = a.complement(lo, hi)
    assert comp.complement(lo, hi) == a.clip(lo, hi)
    # complement and set agree away from the boundary points
    interior = [x for x in SAMPLES if all(x != p for piece in a for p in piece)]
    assert all((x in comp) != (x in a) for x in interior if lo <= x <= hi)


@given(unions, unions)
def test_measure_is_additive(a, b):
    assert (a | b).measure() == pytest.approx(a.measure() + b.measure() - (a & b).measure())
    lo, hi = -30.0, 30.0
    assert a.measure() + a.complement(lo, hi).measure() == pytest.approx(hi - lo)


@given(unions, bound, bound)
def test_shift_and_minkowski_operations(a, x, y):
    lo, hi = min(x, y), max(x, y)
    assert a.shift(x).shift(-x) == a
    s = a.minkowski_sum(lo, hi)
    d = a.minkowski_difference(lo, hi)
    for p in SAMPLES:
        in_sum = any(lo <= p - q <= hi for q in SAMPLES if q in a) if not a.is_empty else False
        if in_sum:
            assert p in s
        in_diff = any(lo <= q - p <= hi for q in SAMPLES if q in a)
        if in_diff:
            assert p in d
    assert s == IntervalUnion([(alo + lo, ahi + hi) for alo, ahi in a])  # ⊕ distributes over ∪
    for p in SAMPLES:  # and nothing outside the dilation
        if p in s:
            assert any(alo + lo <= p <= ahi + hi for alo, ahi in a)
    assert d == a.mirror().minkowski_sum(lo, hi).mirror()


@settings(max_examples=50)
@given(unions, bound, bound)
def test_erosion_is_the_largest_set_whose_dilation_fits(a, x, y):
    lo, hi = min(x, y), max(x, y)
    e = a.erosion(lo, hi)
    assert e.minkowski_sum(lo, hi).issubset(a)
    for p in SAMPLES:
        if p not in e:
            assert not IntervalUnion.interval(p + lo, p + hi).issubset(a)


def test_fast_paths_return_equal_results():
    a = IntervalUnion.interval(0, 5)
    assert a.intersection(IntervalUnion.interval(-1, 6)) is a
    assert a.clip(1, 2) == IntervalUnion.interval(1, 2)
    assert a.intersection(IntervalUnion.interval(6, 7)) is EMPTY
    assert IntervalUnion([(0, 1), (2, 3)]).clip(0.5, 2.5) == IntervalUnion([(0.5, 1), (2, 2.5)])
