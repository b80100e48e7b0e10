"""The goal test: node times for a timed path, each arc inside one run of valid waypoints."""

from __future__ import annotations

import numpy as np

from stratgraph_cli.model.constraints import ConstrainedObject, DomainConstraint, Quantity, RegionKind, RegionSpec
from stratgraph_cli.model.tdcsp import TDCSP, TemporalArc
from stratgraph_cli.planning.consistency import assign_node_times, runs
from stratgraph_cli.temporal.problem import TemporalProblem

C = (DomainConstraint(ConstrainedObject("H1", Quantity.POSITION), RegionSpec(RegionKind.SPHERE, (("r0", 0.0), ("r1", 1.0)))),)


def test_runs_are_maximal_valid_stretches():
    times = np.arange(6.0)
    assert runs(times, np.array([1, 1, 0, 1, 0, 1], dtype=bool)) == [(0.0, 1.0), (3.0, 3.0), (5.0, 5.0)]
    assert runs(times, np.zeros(6, dtype=bool)) == []


def _chain() -> TDCSP:
    arcs = (TemporalArc(0, "s", "a", ((1.0, 10.0),), C), TemporalArc(1, "a", "t", ((0.0, 10.0),), C))
    return TDCSP("Chain", ("s", "a", "t"), "s", "t", arcs=arcs)


def test_node_times_fall_where_both_arcs_hold():
    tdcsp = _chain()
    times = np.arange(0.0, 5.0, 0.5)  # 0 … 4.5 s
    first = times <= 2.0  # arc 0 valid until 2 s
    second = times >= 1.5  # arc 1 valid from 1.5 s
    assignment = assign_node_times(tdcsp, TemporalProblem.from_tdcsp(tdcsp), times, {0: first, 1: second})
    assert assignment is not None
    assert assignment["s"] == 0.0 and assignment["t"] == 4.5
    assert 1.5 <= assignment["a"] <= 2.0


def test_no_assignment_when_the_runs_do_not_overlap_or_are_too_short():
    tdcsp = _chain()
    problem = TemporalProblem.from_tdcsp(tdcsp)
    times = np.arange(0.0, 5.0, 0.5)
    gap = {0: times <= 1.0, 1: times >= 2.0}  # nothing holds between 1 s and 2 s
    assert assign_node_times(tdcsp, problem, times, gap) is None
    short = {0: times <= 0.5, 1: np.ones_like(times, dtype=bool)}  # arc 0 needs at least 1 s
    assert assign_node_times(tdcsp, problem, times, short) is None


def test_an_arc_valid_in_two_stretches_is_placed_in_one_of_them():
    arcs = (TemporalArc(0, "s", "a", ((0.0, 10.0),)), TemporalArc(1, "a", "b", ((1.0, 1.0),), C),
            TemporalArc(2, "b", "t", ((0.0, 10.0),)))
    tdcsp = TDCSP("Pick", ("s", "a", "b", "t"), "s", "t", arcs=arcs)
    times = np.arange(0.0, 6.0, 0.5)
    valid = (times <= 0.5) | ((times >= 3.0) & (times <= 4.0))  # only the second stretch is 1 s long
    assignment = assign_node_times(tdcsp, TemporalProblem.from_tdcsp(tdcsp), times, {1: valid})
    assert assignment is not None
    assert 3.0 <= assignment["a"] and assignment["b"] <= 4.0
