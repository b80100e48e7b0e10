"""Lowering to the TDCSP: variable order, split nodes with [0, 0] arcs, windows; inversion."""

from __future__ import annotations

import dataclasses
import math

import pytest
from model_graphs import build, position_in

from stratgraph_cli.errors import InputError
from stratgraph_cli.model.graph import Arc, ConditionalArc, Parameter, StrategyCall
from stratgraph_cli.model.lower import invert, lower
from stratgraph_cli.model.tdcsp import SPLIT_SUFFIX


def pour() -> "StrategyGraph":
    g = build([("s", "ready"), ("ready", "above"), ("above", "t")], name="Pour")
    g.parameters = (Parameter("cup", "Cup"),)
    g.arcs[0] = dataclasses.replace(g.arcs[0], intervals=((0.0, 5.0),), constraints=(position_in("cup"),))
    g.arcs[1] = dataclasses.replace(g.arcs[1], intervals=((0.5, 1.0), (2.0, 3.0)))
    g.nodes["above"].constraints = (position_in("bottle", "cup", "opening"),)
    g.nodes["above"].window = ((1.0, 8.0),)
    g.nodes["s"].window = ((0.0, 0.0),)
    g.conditional_arcs = [ConditionalArc("above", "ready", (position_in("H1"),), 2)]
    return g


def test_variables_are_topological_with_exit_after_entry():
    t = lower(pour())
    assert t.variables == ("s", "ready", "above", "above" + SPLIT_SUFFIX, "t")
    assert (t.start, t.target) == ("s", "t")
    assert t.parameters == {"cup": "Cup"}


def test_constrained_node_is_split_by_a_zero_arc_carrying_its_constraints():
    t = lower(pour())
    (split,) = [a for a in t.arcs if a.node is not None]
    assert (split.source, split.target, split.intervals) == ("above", "above.out", ((0.0, 0.0),))
    assert split.node == "above" and split.constraints[0].obj.subject == "bottle"
    leaving = t.arcs_from("above.out")
    assert [(a.source, a.target) for a in leaving] == [("above.out", "t")]
    assert [a.source for a in t.arcs_to("above")] == ["ready"]


def test_arcs_keep_intervals_constraints_labels_and_consecutive_indices():
    t = lower(pour())
    assert [a.index for a in t.arcs] == list(range(len(t.arcs)))
    first = t.arcs[0]
    assert (first.source, first.target, first.intervals, first.label) == ("s", "ready", ((0.0, 5.0),), "s -> ready")
    middle = [a for a in t.arcs if a.label == "ready -> above"][0]
    assert middle.intervals == ((0.5, 1.0), (2.0, 3.0))
    assert [a.intervals for a in t.arcs if a.label == "above -> t"] == [((0.0, math.inf),)]


def test_windows_and_conditions():
    t = lower(pour())
    assert [(w.var, w.intervals) for w in t.windows] == [("s", ((0.0, 0.0),)), ("above", ((1.0, 8.0),))]
    (c,) = t.conditions
    assert (c.source, c.target, c.priority) == ("above.out", "ready", 2)


def test_variable_order_follows_arcs_not_declaration():
    g = build([("b", "t"), ("s", "a"), ("a", "b")])
    assert lower(g).variables == ("s", "a", "b", "t")


def test_split_target_makes_the_exit_the_tdcsp_target():
    g = build([("s", "t")])
    g.nodes["t"].constraints = (position_in("cup"),)
    t = lower(g)
    assert t.variables[-1] == t.target == "t.out"


def test_lowering_a_call_or_a_cycle_is_an_input_error():
    g = build([("s", "t")])
    g.arcs[0] = Arc("s", "t", call=StrategyCall("Grasp", ()))
    with pytest.raises(InputError, match="expand"):
        lower(g)
    with pytest.raises(InputError, match="cycle"):
        lower(build([("s", "a"), ("a", "b"), ("b", "a"), ("b", "t")]))


def test_to_dict_lists_windows_then_arcs():
    d = lower(pour()).to_dict()
    kinds = [c["kind"] for c in d["constraints"]]
    assert kinds == ["window", "window"] + ["arc"] * 4
    assert d["constraints"][-1]["disjuncts"][0]["hi"] is None


def test_invert_reverses_time():
    t = lower(pour())
    inv = invert(t)
    assert inv.variables == tuple(reversed(t.variables))
    assert (inv.start, inv.target) == (t.target, t.start)
    for a, b in zip(t.arcs, inv.arcs):
        assert (b.index, b.source, b.target, b.intervals) == (a.index, a.target, a.source, a.intervals)
    # the window on "above" (t_above - t_start in [1, 8]) becomes an arc above -> s; the start's is dropped
    extra = inv.arcs[len(t.arcs):]
    assert [(a.source, a.target, a.intervals) for a in extra] == [("above", "s", ((1.0, 8.0),))]
    assert inv.windows == ()
    assert [(c.source, c.target) for c in inv.conditions] == [("ready", "above.out")]
    assert invert(inv).variables == t.variables
