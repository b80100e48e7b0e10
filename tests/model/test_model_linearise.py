"""Linearisation at cut nodes: the ordered pieces and what each keeps."""

from __future__ import annotations

from model_graphs import build, position_in

from stratgraph_cli.model.graph import NodeKind
from stratgraph_cli.model.linearise import graph_to_dict, linearise


def ends(pieces):
    return [(p.start, p.target) for p in pieces]


def test_chain_is_cut_into_one_piece_per_arc():
    g = build([("s", "a"), ("a", "b"), ("b", "t")])
    pieces = linearise(g)
    assert ends(pieces) == [("s", "a"), ("a", "b"), ("b", "t")]
    assert [[(x.source, x.target) for x in p.arcs] for p in pieces] == [[("s", "a")], [("a", "b")], [("b", "t")]]
    assert [p.name for p in pieces] == ["G.1", "G.2", "G.3"]


def test_parallel_section_stays_in_one_piece():
    g = build([("s", "a"), ("a", "l"), ("a", "r"), ("l", "b"), ("r", "b"), ("b", "t")])
    pieces = linearise(g)
    assert ends(pieces) == [("s", "a"), ("a", "b"), ("b", "t")]
    middle = pieces[1]
    assert list(middle.nodes) == ["a", "l", "r", "b"]
    assert middle.nodes["a"].kind is NodeKind.START and middle.nodes["b"].kind is NodeKind.TARGET
    assert middle.nodes["l"].kind is NodeKind.INNER and len(middle.arcs) == 4


def test_graph_without_cut_nodes_is_one_piece():
    g = build([("s", "a"), ("a", "t"), ("s", "t")])
    (piece,) = linearise(g)
    assert (piece.start, piece.target, len(piece.arcs)) == ("s", "t", 3)


def test_every_arc_lands_in_exactly_one_piece():
    g = build([("s", "a"), ("a", "b"), ("s", "b"), ("b", "c"), ("c", "t"), ("b", "t"), ("t", "dead")])
    pieces = linearise(g)
    assert ends(pieces) == [("s", "b"), ("b", "t")]
    assert sorted(id(a) for p in pieces for a in p.arcs) == sorted(id(a) for a in g.arcs)
    assert "dead" in pieces[-1].nodes


def test_windows_and_constraints_are_kept_and_boundaries_shared():
    g = build([("s", "a"), ("a", "t")], conditional=[("a", "a"), ("t", "a")])
    g.nodes["a"].window = ((2.0, 4.0),)
    g.nodes["a"].constraints = (position_in("cup"),)
    first, second = linearise(g)
    assert first.nodes["a"].window == second.nodes["a"].window == ((2.0, 4.0),)
    assert first.nodes["a"].constraints == second.nodes["a"].constraints
    assert g.nodes["a"].kind is NodeKind.INNER  # the input is untouched
    assert [(c.source, c.target) for c in second.conditional_arcs] == [("a", "a"), ("t", "a")]
    assert [(c.source, c.target) for c in first.conditional_arcs] == [("a", "a")]


def test_graph_to_dict_is_json_ready():
    import json

    g = build([("s", "a"), ("a", "t")])
    g.arcs[0].constraints = (position_in("cup"),)
    d = json.loads(json.dumps(graph_to_dict(g)))
    assert d["start"] == "s" and d["arcs"][0]["constraints"][0]["object"] == "cup.r"
    assert d["arcs"][1]["intervals"] == [[0.0, None]]
