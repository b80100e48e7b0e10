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


def test_subgoal_pieces_join_the_parts_between_subgoals_in_order():
    from stratgraph_cli.model.pieces import subgoal_pieces

    g = build([("s", "a"), ("a", "b"), ("b", "c"), ("c", "d"), ("d", "t")])
    g.nodes["c"].constraints = (position_in("cup"),)  # the one subgoal
    first, second = subgoal_pieces(g)
    assert (first.start, first.target, second.start, second.target) == ("s", "c", "c", "t")
    assert list(first.nodes) == ["s", "a", "b", "c"] and list(second.nodes) == ["c", "d", "t"]
    assert [first.nodes[n].kind for n in "sabc"] == [NodeKind.START, NodeKind.INNER, NodeKind.INNER, NodeKind.TARGET]
    assert [(x.source, x.target) for x in first.arcs] == [("s", "a"), ("a", "b"), ("b", "c")]


def test_a_boundary_node_carries_the_leaving_constraints_back_and_the_arriving_velocities_on():
    from stratgraph_cli.model.constraints import ConstrainedObject, DomainConstraint, FrameRef, Quantity, RegionKind, \
        RegionSpec
    from stratgraph_cli.model.pieces import planning_pieces

    def speed(subject: str, least: float) -> DomainConstraint:  # subject.v in Sphere(least, 1 m/s)
        region = RegionSpec(RegionKind.SPHERE, (("r0", least), ("r1", 1.0)), FrameRef(None, None), None)
        return DomainConstraint(ConstrainedObject(subject, Quantity.VELOCITY), region)

    g = build([("s", "c"), ("c", "t")])
    g.nodes["c"].constraints = (position_in("cup"),)  # the subgoal between the two pieces
    into, out_of = g.arcs
    into.constraints = (position_in("hand", "cup"), speed("hand", 0.05))
    out_of.constraints = (position_in("bottle"), speed("bottle", 0.0))
    first, second = planning_pieces(g)

    def at(piece, node: str) -> list:  # the constraints of a split node's [0, 0] arc
        (arc,) = [a for a in piece.arcs if a.node == node]
        return list(arc.constraints)

    # the first piece ends where the arc out of c begins: all its constraints hold there
    assert at(first, "c") == [position_in("cup"), position_in("bottle"), speed("bottle", 0.0)]
    # the second begins where the arc into c ends: its velocities hold there (the node is
    # passed with one velocity); its positions the first piece's end already meets
    assert at(second, "c") == [position_in("cup"), speed("hand", 0.05)]


def test_a_long_chain_without_subgoals_is_one_piece_in_linear_work():
    from stratgraph_cli.model import graph as graph_module
    from stratgraph_cli.model.pieces import subgoal_pieces

    n = 3000
    g = build([(f"n{k}", f"n{k + 1}") for k in range(n)], start="n0", target=f"n{n}")
    looked = [0]
    original = graph_module.StrategyGraph.target

    def counted(self):
        looked[0] += len(self.nodes)  # the nodes a target lookup scans
        return original.fget(self)

    graph_module.StrategyGraph.target = property(counted)
    try:
        (piece,) = subgoal_pieces(g)
    finally:
        graph_module.StrategyGraph.target = original
    assert (piece.start, piece.target, len(piece.arcs), len(piece.nodes)) == ("n0", f"n{n}", n, n + 1)
    assert all(piece.nodes[f"n{k}"].kind is NodeKind.INNER for k in range(1, n))
    assert looked[0] < 10 * n  # pairwise joining scanned the growing piece each time: ~n²/2
