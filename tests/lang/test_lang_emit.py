"""The emitter: model graphs → canonical text that compiles back to equal graphs."""

from __future__ import annotations

import math

import pytest

from stratgraph_cli.lang.compiler import compile_file, compile_text
from stratgraph_cli.lang.emit import emit_source
from stratgraph_cli.lang.formatter import format_source
from stratgraph_cli.model.units import Dimension, format_quantity, to_si
from stratgraph_cli.model.constraints import (
    ConstrainedObject, DomainConstraint, FrameRef, Quantity, RegionKind, RegionSpec)
from stratgraph_cli.model.graph import Arc, ConditionalArc, Node, NodeKind, Parameter, StrategyGraph
from stratgraph_cli.pose import Pose
from stratgraph_cli.regions.rules import validate_params
from stratgraph_cli.resources import strategies_dir

LIBRARY_FILES = sorted(strategies_dir().glob("*.sg"))



@pytest.mark.parametrize("value, dimension, text", [
    (0.25, Dimension.LENGTH, "250 mm"),
    (1e-5, Dimension.LENGTH, "0.01 mm"),
    (math.radians(30), Dimension.ANGLE, "30 deg"),
    (0.3, Dimension.ANGLE, "0.3 rad"),
    (5.0, Dimension.TIME, "5000 ms"),
    (math.pi, Dimension.ANGLE, "180 deg"),
    (1.0 / 3.0, Dimension.TIME, "333.3333333333333 ms"),
    (0.1, Dimension.VELOCITY, "100 mm/s"),
    (12.5, Dimension.FORCE, "12.5 N"),
    (1.0, Dimension.NONE, "1"),
])
def test_values_are_written_in_canonical_units_when_exact(value, dimension, text):
    assert format_quantity(value, dimension) == text
    number, _, unit = text.partition(" ")
    assert to_si(float(number), unit or None) == value


def learned_graph() -> StrategyGraph:
    bottle_q = DomainConstraint(ConstrainedObject("bottle", Quantity.ORIENTATION),
                                RegionSpec(RegionKind.CONE, (("a0", 0.0), ("a1", 0.5236), ("h", 1.0))))
    around = DomainConstraint(
        ConstrainedObject("bottle", Quantity.POSITION, "opening"),
        RegionSpec(RegionKind.CYLINDER, (("r0", 0.0), ("r1", 0.0312345), ("h", 0.1)),
                   FrameRef("cup", "opening", Pose((0.001, -0.002, 0.03), (0.1, -0.2, 1.234)))))
    joints = DomainConstraint(ConstrainedObject("H1", Quantity.JOINTS, indices=(0, 1, 2, 5)),
                              RegionSpec(RegionKind.CUBE, (("r", (0.1, 0.2, 0.3, 0.4)),)))
    force = DomainConstraint(ConstrainedObject("F1", Quantity.FORCE),
                             RegionSpec(RegionKind.SPHERE, (("r0", 4.0), ("r1", 60.0)), FrameRef("H1")))
    return StrategyGraph(
        "Learned", (Parameter("bottle", "Bottle"), Parameter("cup", "Cup")),
        {"s": Node("s", NodeKind.START), "m": Node("m", window=((0.5, 7.25), (8.0, math.inf)), constraints=(around,)),
         "t": Node("t", NodeKind.TARGET)},
        [Arc("s", "m", ((0.0, 2.123456),), (bottle_q, joints)), Arc("m", "t", ((0.1, 3.0), (4.0, 5.0)), (around,))],
        [ConditionalArc("m", "m", (force,), 3)])


def test_emitted_graph_compiles_back_to_an_equal_graph():
    graph = learned_graph()
    graph.conditional_arcs.clear()  # a conditional arc back to its own source would not be a cut node
    text = emit_source([graph], [])
    result = compile_text(text, "learned.sg")
    assert result.diagnostics == []
    assert result.strategies["Learned"] == graph
    assert text.startswith('use Bottle, Cup from "objects"\n')
    assert format_source(text, "x.sg") == text


def test_conditional_arcs_and_explicit_uses_are_written():
    graph = learned_graph()
    graph.conditional_arcs[0] = ConditionalArc("s", "m", graph.conditional_arcs[0].condition, 3)
    text = emit_source([graph], ['use PourIn from "pour_in.sg"', "Table"])
    assert 'use PourIn from "pour_in.sg"' in text and 'use Table, Bottle, Cup from "objects"' in text
    assert "cond s -> m priority 3 when {" in text
    assert "F1.f in Sphere(r0 = 4 N, r1 = 60 N) at H1" in text
    assert "H1.theta[0..2, 5] in Cube(" in text


@pytest.mark.parametrize("path", LIBRARY_FILES, ids=lambda p: p.name)
def test_library_graphs_emit_and_compile_back(path):
    result = compile_file(path)
    uses = [line for line in result.source.splitlines() if line.startswith("use ") and ".sg" in line]
    text = emit_source(list(result.strategies.values()), uses)
    again = compile_text(text, str(path))
    assert again.diagnostics == []
    assert again.strategies == result.strategies


def test_names_the_language_cannot_write_are_refused():
    graph = learned_graph()
    graph.nodes["Grasp/approach"] = Node("Grasp/approach")
    with pytest.raises(ValueError, match="cannot be written"):
        emit_source([graph], [])


# -- random model graphs round trip through the text ------------------------------------------------

from hypothesis import assume, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


_length = st.floats(0.0, 5.0, allow_nan=False)
_angle = st.floats(0.0, 2 * math.pi, allow_nan=False)
_time = st.floats(0.0, 100.0, allow_nan=False)


@st.composite
def regions(draw, quantity: Quantity):
    kind = draw(st.sampled_from(list(RegionKind)))
    if kind is RegionKind.CUBE:
        params = (("r", tuple(draw(st.lists(_length, min_size=3, max_size=3)))),)
    elif kind is RegionKind.CONE:
        a0, a1 = sorted(draw(st.lists(_angle, min_size=2, max_size=2, unique=True)))
        h = 1.0 if quantity is Quantity.ORIENTATION else draw(_length)
        params = (("a0", a0), ("a1", a1), ("h", h))
    else:
        r0, r1 = sorted(draw(st.lists(_length, min_size=2, max_size=2, unique=True)))
        params = (("r0", r0), ("r1", r1)) + ((("h", draw(_length)),) if kind is RegionKind.CYLINDER else ())
    assume(not validate_params(kind, params, quantity=quantity))  # a model graph holds only valid regions
    frame = draw(st.sampled_from([FrameRef(), FrameRef("cup"), FrameRef("cup", "opening"), FrameRef("H1")]))
    if draw(st.booleans()):
        xyz = tuple(draw(st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3)))
        rpy = tuple(draw(st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3)))
        frame = FrameRef(frame.subject, frame.frame, Pose(xyz, rpy))
    return RegionSpec(kind, params, frame)


@st.composite
def constraints(draw):
    subject, quantity, frame = draw(st.sampled_from([
        ("bottle", Quantity.POSITION, None), ("bottle", Quantity.POSITION, "opening"),
        ("bottle", Quantity.ORIENTATION, None), ("H1", Quantity.VELOCITY, None), ("F1", Quantity.FORCE, None)]))
    return DomainConstraint(ConstrainedObject(subject, quantity, frame), draw(regions(quantity)))


@st.composite
def interval_unions(draw):
    bounds = sorted(draw(st.lists(_time, min_size=2, max_size=6, unique=True)))
    pairs = [(bounds[i], bounds[i + 1]) for i in range(0, len(bounds) - 1, 2)]
    if draw(st.booleans()):
        pairs[-1] = (pairs[-1][0], math.inf)
    return tuple(pairs)


@st.composite
def chain_graphs(draw):
    count = draw(st.integers(2, 5))
    names = ["s"] + [f"n{i}" for i in range(1, count - 1)] + ["t"]
    nodes = {}
    for i, name in enumerate(names):
        kind = NodeKind.START if i == 0 else NodeKind.TARGET if i == count - 1 else NodeKind.INNER
        window = draw(st.none() | interval_unions())
        nodes[name] = Node(name, kind, window, tuple(draw(st.lists(constraints(), max_size=2))))
    arcs = [Arc(a, b, draw(interval_unions()), tuple(draw(st.lists(constraints(), max_size=3))))
            for a, b in zip(names, names[1:])]
    return StrategyGraph("Random", (Parameter("bottle", "Bottle"), Parameter("cup", "Cup")), nodes, arcs)


@settings(max_examples=60, deadline=None)
@given(chain_graphs())
def test_random_graphs_emit_to_text_that_compiles_back_to_them(graph):
    text = emit_source([graph], [])
    result = compile_text(text, "random.sg")
    assert [d for d in result.diagnostics if d.code != "E310"] == []
    assert result.strategies["Random"] == graph
