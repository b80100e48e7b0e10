"""Sub-strategy expansion: naming, parameter substitution, windows, nesting, recursion."""

from __future__ import annotations

import dataclasses

import pytest
from model_graphs import build, position_in

from stratgraph_cli.errors import InputError
from stratgraph_cli.model.analysis import find_cycle
from stratgraph_cli.model.constraints import FrameRef
from stratgraph_cli.model.expand import ExpansionError, call_id_parent, call_id_strategy, expand
from stratgraph_cli.model.graph import Arc, Parameter, StrategyCall


def grasp() -> "StrategyGraph":
    g = build([("s", "approach"), ("approach", "t")], name="Grasp")
    g.parameters = (Parameter("obj", "Box"),)
    g.arcs[0] = dataclasses.replace(g.arcs[0], intervals=((0.0, 2.0),),
                                    constraints=(position_in("H1", "obj", "grasp", named=None),))
    g.arcs[1] = dataclasses.replace(g.arcs[1], constraints=(position_in("obj", "obj", None, named="obj.top"),))
    g.nodes["approach"].window = ((1.0, 3.0),)
    g.nodes["t"].constraints = (position_in("obj", None),)
    return g


def caller(*calls: tuple[str, str, str]) -> "StrategyGraph":
    g = build([(a, b) for a, b, _ in calls], name="Main")
    g.parameters = (Parameter("box", "Box"), Parameter("other", "Box"))
    for i, (_, _, arg) in enumerate(calls):
        g.arcs[i] = Arc(g.arcs[i].source, g.arcs[i].target, call=StrategyCall("Grasp", (("obj", arg),)))
    return g


def test_call_is_inlined_between_the_arc_ends_with_prefixed_names():
    g = expand(caller(("s", "t", "box")), {"Grasp": grasp()})
    assert list(g.nodes) == ["s", "t", "Grasp/approach"]
    assert [(a.source, a.target) for a in g.arcs] == [("s", "Grasp/approach"), ("s", "Grasp/approach"), ("Grasp/approach", "t")]
    assert all(a.call is None for a in g.arcs)
    assert g.nodes["Grasp/approach"].origin_call == "Grasp"


def test_parameters_are_substituted_in_objects_frames_and_named_regions():
    g = expand(caller(("s", "t", "box")), {"Grasp": grasp()})
    along = [a for a in g.arcs if a.constraints]
    first, second = along
    assert first.constraints[0].obj.subject == "H1"
    assert first.constraints[0].region.frame == FrameRef("box", "grasp")
    assert second.constraints[0].obj.subject == "box"
    assert second.constraints[0].region.named == "box.top"
    # the callee's target constraints land on the caller's arc target
    assert g.nodes["t"].constraints[0].obj.subject == "box"


def test_callee_windows_become_arcs_from_the_call_source():
    g = expand(caller(("s", "t", "box")), {"Grasp": grasp()})
    assert g.nodes["Grasp/approach"].window is None
    window_arcs = [a for a in g.arcs if a.intervals == ((1.0, 3.0),)]
    assert [(a.source, a.target) for a in window_arcs] == [("s", "Grasp/approach")]


def test_two_calls_of_one_strategy_get_distinct_deterministic_prefixes():
    strategies = {"Grasp": grasp()}
    main = caller(("s", "m", "box"), ("m", "t", "other"))
    g = expand(main, strategies)
    assert "Grasp/approach" in g.nodes and "Grasp#2/approach" in g.nodes
    second = [a for a in g.arcs if a.origin_call == "Grasp#2" and a.constraints]
    assert {c.obj.subject for a in second for c in a.constraints} == {"H1", "other"}
    assert list(expand(main, strategies).nodes) == list(g.nodes)


def test_the_input_graph_is_not_changed():
    main = caller(("s", "t", "box"))
    before = (list(main.nodes), [dataclasses.astuple(a) for a in main.arcs])
    expand(main, {"Grasp": grasp()})
    assert (list(main.nodes), [dataclasses.astuple(a) for a in main.arcs]) == before
    assert main.nodes["t"].constraints == ()


def test_nested_calls_are_expanded_with_path_names():
    middle = build([("s", "x"), ("x", "t")], name="Middle")
    middle.parameters = (Parameter("thing", "Box"),)
    middle.arcs[1] = Arc("x", "t", call=StrategyCall("Grasp", (("obj", "thing"),)))
    top = build([("s", "t")], name="Top")
    top.parameters = (Parameter("box", "Box"),)
    top.arcs[0] = Arc("s", "t", call=StrategyCall("Middle", (("thing", "box"),)))
    g = expand(top, {"Grasp": grasp(), "Middle": middle})
    assert set(g.nodes) == {"s", "t", "Middle/x", "Middle/Grasp/approach"}
    assert g.nodes["Middle/Grasp/approach"].origin_call == "Middle/Grasp"
    assert call_id_parent("Middle/Grasp") == "Middle" and call_id_strategy("Middle/Grasp#2") == "Grasp"
    subjects = {c.obj.subject for a in g.arcs for c in a.constraints}
    assert subjects == {"H1", "box"}
    assert find_cycle(g) is None


def test_recursion_raises_naming_the_cycle():
    a = build([("s", "t")], name="A")
    a.arcs[0] = Arc("s", "t", call=StrategyCall("B", ()))
    b = build([("s", "t")], name="B")
    b.arcs[0] = Arc("s", "t", call=StrategyCall("A", ()))
    with pytest.raises(ExpansionError, match="A -> B -> A"):
        expand(a, {"A": a, "B": b})
    assert issubclass(ExpansionError, InputError)


def test_unknown_strategy_and_bad_arguments_raise():
    with pytest.raises(ExpansionError, match="unknown strategy 'Grasp'"):
        expand(caller(("s", "t", "box")), {})
    bad = caller(("s", "t", "box"))
    bad.arcs[0] = Arc("s", "t", call=StrategyCall("Grasp", (("thing", "box"),)))
    with pytest.raises(ExpansionError, match="missing argument.*obj.*unknown argument.*thing"):
        expand(bad, {"Grasp": grasp()})


def test_call_arc_intervals_are_kept_as_an_arc():
    main = caller(("s", "t", "box"))
    main.arcs[0] = dataclasses.replace(main.arcs[0], intervals=((0.0, 10.0),))
    g = expand(main, {"Grasp": grasp()})
    assert [(a.source, a.target, a.intervals) for a in g.arcs if a.intervals == ((0.0, 10.0),)] == [("s", "t", ((0.0, 10.0),))]
