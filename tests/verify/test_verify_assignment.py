"""The node-time search on hand-made grids: it finds an assignment exactly when one exists
(brute force over all node times), what it returns satisfies eq. 3, parallel arcs need
both branches to hold, and a node that cannot be placed is named."""

from __future__ import annotations

import itertools

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from stratgraph_cli.model.tdcsp import TDCSP, TemporalArc, TemporalWindow
from stratgraph_cli.verify.assignment import AssignmentSearch

N = 9
TIMES = 0.5 * np.arange(N)  # s


def _diamond(intervals) -> TDCSP:
    """s -> a -> t and s -> b -> t: two parallel branches (like D3)."""
    ends = [("s", "a"), ("a", "t"), ("s", "b"), ("b", "t")]
    arcs = tuple(TemporalArc(k, u, v, (iv,), label=f"{u} -> {v}") for k, ((u, v), iv) in enumerate(zip(ends, intervals)))
    return TDCSP("Diamond", ("s", "a", "b", "t"), "s", "t", arcs=arcs)


def _holds(tdcsp: TDCSP, masks, idx: dict[str, int]) -> bool:
    """Eq. 3 on the grid, directly: intervals met, every arc's samples all valid."""
    for arc in tdcsp.arcs:
        i, j = idx[arc.source], idx[arc.target]
        if j < i or not masks[arc.index][i:j + 1].all():
            return False
        if not any(lo - 1e-9 <= TIMES[j] - TIMES[i] <= hi + 1e-9 for lo, hi in arc.intervals):
            return False
    for w in tdcsp.windows:
        if not any(lo - 1e-9 <= TIMES[idx[w.var]] <= hi + 1e-9 for lo, hi in w.intervals):
            return False
    return idx[tdcsp.start] == 0 and idx[tdcsp.target] == N - 1


def _brute(tdcsp: TDCSP, masks) -> bool:
    inner = [v for v in tdcsp.variables if v not in (tdcsp.start, tdcsp.target)]
    for values in itertools.product(range(N), repeat=len(inner)):
        idx = {tdcsp.start: 0, tdcsp.target: N - 1, **dict(zip(inner, values))}
        if _holds(tdcsp, masks, idx):
            return True
    return False


interval = st.tuples(st.integers(0, 6), st.integers(0, 8)).map(lambda p: (0.5 * min(p), 0.5 * max(p)))


@settings(max_examples=150, deadline=None)
@given(intervals=st.lists(interval, min_size=4, max_size=4),
       masks=st.lists(st.lists(st.booleans(), min_size=N, max_size=N), min_size=4, max_size=4),
       window=st.one_of(st.none(), interval))
def test_an_assignment_is_found_exactly_when_one_exists(intervals, masks, window):
    tdcsp = _diamond(intervals)
    if window is not None:
        tdcsp.windows = (TemporalWindow("a", (window,)),)
    arrays = {k: np.array(m) for k, m in enumerate(masks)}
    result = AssignmentSearch(tdcsp, TIMES, arrays).solve()
    assert (result.assignment is not None) == _brute(tdcsp, arrays)
    if result.assignment is not None:
        idx = {v: int(np.argmin(np.abs(TIMES - t))) for v, t in result.assignment.items()}
        assert _holds(tdcsp, arrays, idx)
    else:
        assert result.unplaced is not None and result.unplaced.node in tdcsp.variables


def test_preferred_times_are_taken_when_they_are_consistent():
    tdcsp = _diamond([(0.0, 4.0)] * 4)
    masks = {k: np.ones(N, dtype=bool) for k in range(4)}
    result = AssignmentSearch(tdcsp, TIMES, masks, preferred={"a": 1.5, "b": 3.0}).solve()
    assert result.assignment["a"] == 1.5 and result.assignment["b"] == 3.0
    wrong = AssignmentSearch(tdcsp, TIMES, masks, preferred={"a": 9.0}).solve()  # beyond the end
    assert wrong.assignment is not None and wrong.assignment["a"] <= TIMES[-1]


def test_a_branch_whose_constraints_break_names_its_arc():
    tdcsp = _diamond([(0.0, 4.0), (0.0, 4.0), (0.0, 4.0), (0.0, 2.5)])
    masks = {k: np.ones(N, dtype=bool) for k in range(4)}
    masks[2][3] = False  # s -> b fails at 1.5 s: b is at 1.0 s at the latest, b -> t would last ≥ 3 s
    result = AssignmentSearch(tdcsp, TIMES, masks).solve()
    assert result.assignment is None and not _brute(tdcsp, masks)
    assert result.unplaced.node == "t" and result.unplaced.arc.label == "b -> t"
    assert "no duration in [0 s, 2.5 s]" in result.unplaced.reason
    masks[2][3] = True
    assert AssignmentSearch(tdcsp, TIMES, masks).solve().assignment is not None


@settings(max_examples=200, deadline=None)
@given(inner=st.tuples(st.integers(0, N - 1), st.integers(0, N - 1)),
       ends=st.sampled_from([(0, N - 1), (0, N - 1), (0, N - 1), (0, N - 2), (1, N - 1)]),
       broken=st.one_of(st.none(), st.tuples(st.integers(0, 3), st.sampled_from(["early", "late", "constraint"]),
                                             st.integers(0, N - 1))))
def test_claimed_times_are_a_witness_exactly_when_consistent_and_then_the_search_result(inner, ends, broken):
    """Claimed times against arcs whose intervals contain the claimed durations and whose
    constraints hold everywhere, but for at most one arc: its interval ends just before or
    starts just after the claimed duration, or its constraints fail at one sample."""
    idx = dict(zip(("s", "a", "b", "t"), (ends[0], *inner, ends[1])))
    ends_of = [("s", "a"), ("a", "t"), ("s", "b"), ("b", "t")]
    intervals = [(max(0.0, TIMES[idx[v]] - TIMES[idx[u]] - 0.5), max(0.0, TIMES[idx[v]] - TIMES[idx[u]]) + 0.5)
                 for u, v in ends_of]
    arrays = {k: np.ones(N, dtype=bool) for k in range(4)}
    if broken is not None:
        k, how, sample = broken
        lo, hi = intervals[k]
        duration = TIMES[idx[ends_of[k][1]]] - TIMES[idx[ends_of[k][0]]]
        if how == "early":
            intervals[k] = (lo, max(lo, duration - 0.5))
        elif how == "late":
            intervals[k] = (duration + 0.5, hi + 0.5)
        else:
            arrays[k][sample] = False
    tdcsp = _diamond(intervals)
    search = AssignmentSearch(tdcsp, TIMES, arrays, preferred={v: float(TIMES[i]) for v, i in idx.items()})
    witness = search.witness()
    assert (witness is not None) == _holds(tdcsp, arrays, idx)
    if witness is not None:
        assert witness.assignment == search.solve().assignment == {v: float(TIMES[i]) for v, i in idx.items()}


def test_no_witness_without_a_claimed_time_for_every_node():
    tdcsp = _diamond([(0.0, 4.0)] * 4)
    masks = {k: np.ones(N, dtype=bool) for k in range(4)}
    assert AssignmentSearch(tdcsp, TIMES, masks, preferred={"a": 1.5, "b": 3.0}).witness() is None
    claimed = {"s": 0.0, "a": 1.5, "b": 3.0, "t": 4.0}
    assert AssignmentSearch(tdcsp, TIMES, masks, preferred=claimed).witness().assignment == claimed


def test_windows_count_from_the_origin_a_later_piece_passes():
    """A piece planned from 2 s on: its start's window [1.5 s, 3 s] holds on the strategy's
    clock (origin 0), not when its first sample is taken for the origin."""
    tdcsp = _diamond([(0.0, 4.0)] * 4)
    tdcsp.windows = (TemporalWindow("s", ((1.5, 3.0),)),)
    masks = {k: np.ones(N, dtype=bool) for k in range(4)}
    later = 2.0 + TIMES
    assert AssignmentSearch(tdcsp, later, masks, origin=0.0).solve().assignment["s"] == 2.0
    assert AssignmentSearch(tdcsp, later, masks).solve().assignment is None
    assert AssignmentSearch(tdcsp, later - 2.0, masks).solve().assignment is None
