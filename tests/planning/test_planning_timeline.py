"""Constraints(q) of Fig. 6 and the restriction updates a tree node goes through."""

from __future__ import annotations

from collections import Counter

import numpy as np

from stratgraph_cli.model.constraints import ConstrainedObject, DomainConstraint, Quantity, RegionKind, RegionSpec
from stratgraph_cli.model.tdcsp import TDCSP, TemporalArc
from stratgraph_cli.planning.timeline import Timeline

C = (DomainConstraint(ConstrainedObject("H1", Quantity.POSITION), RegionSpec(RegionKind.SPHERE, (("r0", 0.0), ("r1", 1.0)))),)


def _diamond() -> TDCSP:
    """s -> a -> t and s -> b -> t: two parallel chains (both arms moving at once, D1)."""
    arcs = (TemporalArc(0, "s", "a", ((0.0, 2.0),), C), TemporalArc(1, "s", "b", ((0.0, 2.0),), C),
            TemporalArc(2, "a", "t", ((0.0, 2.0),), C), TemporalArc(3, "b", "t", ((0.0, 2.0),), C))
    return TDCSP("Diamond", ("s", "a", "b", "t"), "s", "t", arcs=arcs)


def test_parallel_arcs_are_combined_and_sequential_ones_never():
    timeline = Timeline(_diamond(), [0, 1, 2, 3])
    restrictions = timeline.initial({"s": 0.0})
    rng = np.random.default_rng(0)
    sets = Counter(tuple(timeline.constraints(restrictions, 1.0, rng)) for _ in range(400))
    # every admissible set pairs one arc of each chain; a chain's two arcs never together
    assert set(sets) == {(0, 1), (0, 3), (1, 2), (2, 3)}
    assert min(sets.values()) > 50  # the random order reaches each of them


def test_only_arcs_that_may_cover_the_time_are_chosen():
    timeline = Timeline(_diamond(), [0, 1, 2, 3])
    restrictions = timeline.initial({"s": 0.0})
    # a and b are within [0, 2], so beyond 4 s nothing may be active
    assert timeline.constraints(restrictions, 4.5, np.random.default_rng(1)) == []
    # an arc whose constraints fail at 1 s must have ended before (x_a < 1 s) or start after
    pruned = timeline.restrict(restrictions, 1.0, [0])
    assert pruned[timeline.index["a"]].hi < 1.0
    assert timeline.candidates(pruned, 1.5) == [1, 2, 3]


def test_a_restriction_that_empties_drops_the_node():
    arcs = (TemporalArc(0, "s", "t", ((2.0, 3.0),), C),)
    timeline = Timeline(TDCSP("Long", ("s", "t"), "s", "t", arcs=arcs), [0])
    restrictions = timeline.initial({"s": 0.0})
    # the arc lasts at least 2 s from t = 0, so failing at 1 s leaves no assignment
    assert timeline.restrict(restrictions, 1.0, [0]) is None


def test_a_split_node_brings_its_neighbouring_arcs_to_the_same_instant():
    arcs = (TemporalArc(0, "s", "n", ((0.0, 5.0),), C), TemporalArc(1, "n", "n.out", ((0.0, 0.0),), C, node="n"),
            TemporalArc(2, "n.out", "t", ((0.0, 5.0),), C))
    timeline = Timeline(TDCSP("Split", ("s", "n", "n.out", "t"), "s", "t", arcs=arcs), [0, 1, 2])
    restrictions = timeline.initial({"s": 0.0})
    rng = np.random.default_rng(2)
    sets = {tuple(timeline.constraints(restrictions, 1.0, rng)) for _ in range(200)}
    assert sets == {(0,), (2,), (0, 1, 2)}


def test_the_backward_tree_counts_time_from_the_target():
    timeline = Timeline(_diamond(), [0, 1, 2, 3], inverted=True)
    restrictions = timeline.initial({"t": 0.0})
    assert timeline.value(restrictions, "t").lo == 0.0
    assert timeline.value(restrictions, "s").hi == 4.0
    assert timeline.candidates(restrictions, 0.5) == [0, 1, 2, 3]


def test_the_backward_tree_chooses_as_the_forward_tree_does_at_the_mirrored_time():
    # s -> n -> n.out -> t with n pinned at 2 s and t at 4 s: the backward tree's times are
    # 4 s minus the forward ones, and an arc that must cover a time is found in either
    # tree's own orientation (the inverted problem turns i -> j into j -> i)
    arcs = (TemporalArc(0, "s", "n", ((0.0, 5.0),), C), TemporalArc(1, "n", "n.out", ((0.0, 0.0),), C, node="n"),
            TemporalArc(2, "n.out", "t", ((0.0, 5.0),), C))
    tdcsp = TDCSP("Split", ("s", "n", "n.out", "t"), "s", "t", arcs=arcs)
    forward, backward = Timeline(tdcsp, [0, 1, 2]), Timeline(tdcsp, [0, 1, 2], inverted=True)
    ahead = forward.initial({"s": 0.0, "n": 2.0, "t": 4.0})
    behind = backward.initial({"t": 0.0, "n": 2.0, "s": 4.0})
    for time in (0.0, 1.0, 2.0, 3.0, 4.0):
        for seed in range(20):
            chosen = forward.constraints(ahead, time, np.random.default_rng(seed))
            assert backward.constraints(behind, 4.0 - time, np.random.default_rng(seed)) == chosen
    # at the split instant all three arcs must cover 2 s, and all three hold (closed
    # intervals); between instants one arc is active (1 s before t: n.out -> t)
    assert backward.constraints(behind, 2.0, np.random.default_rng(0)) == [0, 1, 2]
    assert backward.constraints(behind, 1.0, np.random.default_rng(0)) == [2]
