"""Rendering with the real Graphviz: every node and arc drawn, icons, conditional arcs, clusters."""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET

import pytest
from model_graphs import build, position_in

from stratgraph_cli.errors import InputError
from stratgraph_cli.model.constraints import REGION_ICONS, ConstrainedObject, DomainConstraint, Quantity, RegionKind, RegionSpec
from stratgraph_cli.model.graph import Arc, ConditionalArc, Parameter, StrategyCall
from stratgraph_cli.model.render import format_intervals, render_graph, write_rendering
from stratgraph_cli.pose import Pose

SVG = "{http://www.w3.org/2000/svg}"
PARAMS = {
    RegionKind.SPHERE: (("r0", 0.25), ("r1", 2.0)),
    RegionKind.CUBE: (("r", (0.1, 0.2, 0.3)),),
    RegionKind.CONE: (("a0", 0.0), ("a1", 0.5235987755982988), ("h", 1.0)),
    RegionKind.CYLINDER: (("r0", 0.0), ("r1", 0.035), ("h", 0.15)),
    RegionKind.CLEARANCE: (("d", 0.15),),
}


def constraint(kind: RegionKind, subject: str = "bottle", quantity: Quantity = Quantity.POSITION) -> DomainConstraint:
    return DomainConstraint(ConstrainedObject(subject, quantity), RegionSpec(kind, PARAMS[kind]))


def pour():
    g = build([("s", "ready"), ("ready", "above"), ("above", "tilted"), ("tilted", "t")], name="Pour")
    g.arcs[0] = dataclasses.replace(g.arcs[0], intervals=((0.0, 5.0),), constraints=(constraint(RegionKind.SPHERE, "cup"),))
    g.arcs[1] = dataclasses.replace(g.arcs[1], intervals=((0.5, 1.0), (2.0, 3.0)),
                                    constraints=(constraint(RegionKind.CONE, "bottle", Quantity.ORIENTATION),))
    g.arcs[2] = dataclasses.replace(g.arcs[2], constraints=(constraint(RegionKind.CYLINDER),))
    g.arcs[3] = dataclasses.replace(g.arcs[3], constraints=(constraint(RegionKind.CLEARANCE, "cup", Quantity.BODY),))
    g.nodes["above"].constraints = (constraint(RegionKind.CUBE, "H1", Quantity.FORCE),)
    g.nodes["above"].window = ((1.0, 8.0),)
    g.conditional_arcs = [ConditionalArc("tilted", "above", (constraint(RegionKind.CUBE, "H1", Quantity.FORCE),), 3)]
    return g


def svg_of(source: str, tmp_path) -> ET.Element:
    out = tmp_path / "g.svg"
    write_rendering(source, out)
    return ET.parse(out).getroot()


def titles(root: ET.Element, kind: str) -> list[str]:
    return [g.find(f"{SVG}title").text for g in root.iter(f"{SVG}g") if g.get("class") == kind]


def texts(element: ET.Element) -> str:
    return " ".join(t.text or "" for t in element.iter(f"{SVG}text"))


def test_svg_has_every_node_and_arc(tmp_path):
    g = pour()
    root = svg_of(render_graph(g), tmp_path)
    assert sorted(titles(root, "node")) == sorted(g.nodes)
    edges = titles(root, "edge")
    expected = [f"{a.source}->{a.target}" for a in g.arcs] + ["tilted->above"]
    assert sorted(edges) == sorted(expected)


def test_labels_show_intervals_windows_icons_and_objects(tmp_path):
    root = svg_of(render_graph(pour()), tmp_path)
    all_text = texts(root)
    for kind in RegionKind:
        assert REGION_ICONS[kind] in all_text
    assert "[0 s, 5 s]" in all_text and "[500 ms, 1 s] | [2 s, 3 s]" in all_text
    assert "at [1 s, 8 s]" in all_text
    assert "cup.r ∈ Sphere(r0 = 250 mm, r1 = 2 m) at world" in all_text
    assert "bottle.q ∈ Cone(a0 = 0°, a1 = 30°, h = 1) at world" in all_text
    assert "H1.f ∈ Cube(r = [0.1 N, 0.2 N, 0.3 N]) at world" in all_text


def test_start_and_target_are_highlighted_and_conditional_arcs_grey_with_priority(tmp_path):
    source = render_graph(pour())
    root = svg_of(source, tmp_path)
    nodes = {g.find(f"{SVG}title").text: g for g in root.iter(f"{SVG}g") if g.get("class") == "node"}
    assert len(nodes["s"].findall(f"{SVG}ellipse")) == 2 and len(nodes["t"].findall(f"{SVG}ellipse")) == 2
    assert len(nodes["ready"].findall(f"{SVG}ellipse")) == 1
    edges = {g.find(f"{SVG}title").text: g for g in root.iter(f"{SVG}g") if g.get("class") == "edge"}
    conditional = edges["tilted->above"]
    assert conditional.find(f"{SVG}path").get("stroke") == "#999999"  # grey60
    assert "3" in [t.text for t in conditional.iter(f"{SVG}text")]
    assert edges["s->ready"].find(f"{SVG}path").get("stroke") == "black"


def test_unbounded_arc_without_constraints_shows_its_interval():
    source = render_graph(build([("s", "t")]))
    assert format_intervals(((0.0, float("inf")),)) == "[0 s, ∞]"
    assert "[0 s, ∞]" in source


def grasp():
    g = build([("s", "approach"), ("approach", "t")], name="Grasp")
    g.parameters = (Parameter("obj", "Box"),)
    g.arcs[0] = dataclasses.replace(g.arcs[0], constraints=(position_in("H1", "obj", "grasp"),))
    return g


def serve():
    g = build([("s", "m"), ("m", "t")], name="Serve")
    g.arcs[0] = Arc("s", "m", call=StrategyCall("Grasp", (("obj", "box"),)))
    return g


def test_sub_strategy_call_is_a_cluster_of_the_callee(tmp_path):
    root = svg_of(render_graph(serve(), {"Grasp": grasp()}), tmp_path)
    (cluster,) = [g for g in root.iter(f"{SVG}g") if g.get("class") == "cluster"]
    assert "Grasp(obj = box)" in texts(cluster)
    nodes = titles(root, "node")
    assert sorted(nodes) == ["call0/approach", "m", "s", "t"]
    assert sorted(titles(root, "edge")) == ["call0/approach->m", "m->t", "s->call0/approach"]
    assert "H1.r ∈ Sphere" in texts(root) and "at obj.grasp" in texts(root)


def test_expanded_rendering_inlines_with_clusters_by_origin(tmp_path):
    root = svg_of(render_graph(serve(), {"Grasp": grasp()}, expand=True), tmp_path)
    assert sorted(titles(root, "node")) == ["Grasp/approach", "m", "s", "t"]
    (cluster,) = [g for g in root.iter(f"{SVG}g") if g.get("class") == "cluster"]
    assert "Grasp" in texts(cluster)
    assert "at box.grasp" in texts(root)  # parameters substituted


def test_nested_calls_nest_clusters():
    middle = build([("s", "x"), ("x", "t")], name="Middle")
    middle.arcs[1] = Arc("x", "t", call=StrategyCall("Grasp", (("obj", "box"),)))
    top = build([("s", "t")], name="Top")
    top.arcs[0] = Arc("s", "t", call=StrategyCall("Middle", ()))
    source = render_graph(top, {"Middle": middle, "Grasp": grasp()})
    assert source.count("subgraph cluster_") == 2
    assert '"call0/call1/approach"' in source
    expanded = render_graph(top, {"Middle": middle, "Grasp": grasp()}, expand=True)
    assert expanded.count("subgraph cluster_") == 2 and '"Middle/Grasp/approach"' in expanded


def test_unknown_callee_is_a_bold_labelled_arc():
    source = render_graph(serve())
    assert "Grasp(obj = box)" in source and "style=bold" in source and "cluster" not in source


def test_arc_and_window_overrides_replace_labels():
    g = build([("s", "a"), ("a", "t")])
    source = render_graph(g, arc_intervals={1: ((2.0, 3.0),)}, node_windows={"a": ((1.0, 4.0),)})
    assert "[2 s, 3 s]" in source and "at [1 s, 4 s]" in source


@pytest.mark.parametrize("suffix, magic", [(".png", b"\x89PNG"), (".pdf", b"%PDF"), (".svg", b"<?xml")])
def test_binary_formats_by_suffix(tmp_path, suffix, magic):
    out = tmp_path / f"g{suffix}"
    write_rendering(render_graph(pour()), out)
    assert out.read_bytes().startswith(magic)
    assert [p.name for p in tmp_path.iterdir()] == [out.name]  # no temporary file left


def test_dot_works_without_graphviz_and_other_formats_explain_how_to_install(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", "")
    source = render_graph(pour())
    write_rendering(source, tmp_path / "g.dot")
    assert (tmp_path / "g.dot").read_text() == source
    with pytest.raises(InputError, match="apt-get install graphviz.*brew install graphviz"):
        write_rendering(source, tmp_path / "g.svg")
    assert not (tmp_path / "g.svg").exists()


def test_unsupported_suffix_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="unsupported output format '.jpg'"):
        write_rendering("digraph {}", tmp_path / "g.jpg")


def test_top_down_layout_and_unknown_layout():
    assert "rankdir=TB" in render_graph(pour(), layout="tb")
    assert "rankdir=LR" in render_graph(pour())
    with pytest.raises(InputError, match="layout"):
        render_graph(pour(), layout="diagonal")


def test_callee_windows_in_clusters_count_from_the_call_start():
    callee = grasp()
    callee.nodes["approach"].window = ((1.0, 2.0),)
    assert "at start + [1 s, 2 s]" in render_graph(serve(), {"Grasp": callee})


def test_callee_without_inner_nodes_heads_its_arcs_with_the_call():
    callee = build([("s", "t")], name="Close")
    callee.nodes["t"].constraints = (position_in("G1"),)
    g = build([("s", "m"), ("m", "t")], name="Main")
    g.arcs[0] = Arc("s", "m", call=StrategyCall("Close", ()))
    source = render_graph(g, {"Close": callee})
    assert "cluster" not in source
    assert '"Close()\\npost: ○ G1.r ∈ Sphere(r0 = 0 mm, r1 = 100 mm) at world\\n[0 s, ∞]"' in source


def test_frame_offsets_are_shown_in_units():
    c = position_in("H1", "box", "top")
    offset = dataclasses.replace(c.region.frame, offset=Pose((0.0, 0.0, 0.15), (0.0, 0.0, 1.5707963267948966)))
    c = dataclasses.replace(c, region=dataclasses.replace(c.region, frame=offset))
    g = build([("s", "t")])
    g.arcs[0].constraints = (c,)
    assert "at box.top * Pose(xyz = [0 mm, 0 mm, 150 mm], rpy = [0°, 0°, 90°])" in render_graph(g)
