"""Every strategy of the shipped library renders with all its nodes and arcs (real Graphviz)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from stratgraph_cli.lang.compiler import compile_file
from stratgraph_cli.model.expand import expand
from stratgraph_cli.model.render import render_graph, write_rendering
from stratgraph_cli.resources import strategies_dir

SVG = "{http://www.w3.org/2000/svg}"
LIBRARY = sorted(strategies_dir().glob("*.sg"))


def drawn(source: str, tmp_path) -> tuple[list[str], list[str]]:
    out = tmp_path / "g.svg"
    write_rendering(source, out)
    root = ET.parse(out).getroot()
    groups = [g for g in root.iter(f"{SVG}g")]
    nodes = [g.find(f"{SVG}title").text for g in groups if g.get("class") == "node"]
    edges = [g.find(f"{SVG}title").text for g in groups if g.get("class") == "edge"]
    return nodes, edges


@pytest.mark.parametrize("path", LIBRARY, ids=[p.name for p in LIBRARY])
def test_library_strategy_expanded_rendering_has_every_node_and_arc(path, tmp_path):
    result = compile_file(path)
    assert result.ok, [str(d) for d in result.errors]
    for graph in result.strategies.values():
        expanded = expand(graph, result.available)
        nodes, edges = drawn(render_graph(graph, result.available, expand=True), tmp_path)
        assert sorted(nodes) == sorted(expanded.nodes)
        expected = [f"{a.source}->{a.target}" for a in expanded.arcs] + \
            [f"{c.source}->{c.target}" for c in expanded.conditional_arcs]
        assert sorted(edges) == sorted(expected)


@pytest.mark.parametrize("path", LIBRARY, ids=[p.name for p in LIBRARY])
def test_library_strategy_clustered_rendering_has_every_own_node(path, tmp_path):
    result = compile_file(path)
    for graph in result.strategies.values():
        nodes, _ = drawn(render_graph(graph, result.available), tmp_path)
        assert set(graph.nodes) <= set(nodes)
        calls = [a for a in graph.arcs if a.call is not None]
        inner = sum(len(result.available[a.call.strategy].nodes) - 2 for a in calls)
        assert len(nodes) >= len(graph.nodes) + inner


def test_docs_diagram_is_up_to_date_with_the_library(tmp_path):
    """docs/pour_in.svg shows the current pour_in.sg (regenerate with tools/render_docs.sh)."""
    docs = strategies_dir().parents[1] / "docs" / "pour_in.svg"
    if not docs.is_file():
        pytest.skip("not a checkout (docs/ is not shipped in the wheel)")
    result = compile_file(strategies_dir() / "pour_in.sg")
    fresh = tmp_path / "fresh.svg"
    write_rendering(render_graph(result.strategies["PourIn"], result.available, layout="tb"), fresh)

    def content(path):
        root = ET.parse(path).getroot()
        return sorted(" ".join(t.text or "" for t in g.iter(f"{SVG}text")) + g.find(f"{SVG}title").text
                      for g in root.iter(f"{SVG}g") if g.get("class") in ("node", "edge", "cluster"))

    assert content(docs) == content(fresh), "run tools/render_docs.sh"
